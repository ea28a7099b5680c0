"""Arrays for the time integrators: reordered track matrices and element tables.

The track DoFs are renumbered by position along the track (rail deflection and slope,
auxiliary rail, sleeper, ballast at each place), which makes the implicit matrix and
the mass matrix narrow bands (half-bandwidth about 10, narrower than reverse
Cuthill-McKee gives here); the kernels solve with band Cholesky factors.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from ..track.assembly import TrackSystem
from ..track.elements import NonlinearElements, curve_slopes, spring_triplets
from . import _kernels as kern

__all__ = [
    "DynamicArrays",
    "prepare",
    "band_factor",
    "shared_pattern",
    "rail_columns",
    "symmetric_permutation",
    "reference_slopes",
    "position_order",
    "largest_eigenvalue",
    "stable_time_step",
]


@dataclass(frozen=True)
class DynamicArrays:
    """Track arrays in the integrators' DoF order (``perm[new] = old``)."""

    perm: np.ndarray
    iperm: np.ndarray
    K: sp.csr_matrix  #: linear stiffness with the reference of the non-linear elements
    C: sp.csr_matrix
    M: sp.csr_matrix
    K_lin: sp.csr_matrix  #: linear stiffness alone (explicit integration)
    C_lin: sp.csr_matrix
    fg: np.ndarray  #: self-weight [N]
    elements: NonlinearElements  #: in this order, with gaps and reference slopes
    rail_dof: np.ndarray  #: new index of main-rail DoF 2k (deflection), 2k+1 (slope)
    sleeper_dof: np.ndarray  #: new index per seat
    ballast_dof: np.ndarray  #: new index per seat, -1 where none
    dof_x: np.ndarray  #: position of each DoF in this order [m]


def band_factor(a: sp.spmatrix) -> tuple[np.ndarray, np.ndarray]:
    """Band Cholesky factor of a symmetric positive matrix as (rows, columns).

    ``lrow[i, k] = L[i, i - b + k]``, ``lcol[j, k] = L[j + k, j]`` (see
    :func:`_kernels.band_solve`).
    """
    a = sp.tril(sp.coo_matrix(a)).tocoo()
    b = int(np.max(a.row - a.col)) if a.nnz else 0
    n = a.shape[0]
    ab = np.zeros((b + 1, n))
    np.add.at(ab, (a.row - a.col, a.col), a.data)
    lb = sla.cholesky_banded(ab, lower=True, check_finite=False)
    lcol = np.ascontiguousarray(lb.T)
    lrow = np.zeros((n, b + 1))
    for k in range(b + 1):
        # L[i, i - b + k] = lb[b - k, i - b + k]
        i = np.arange(max(0, b - k), n)
        lrow[i, k] = lb[b - k, i - b + k]
    return lrow, lcol


def shared_pattern(*mats: sp.spmatrix):
    """CSR index arrays of the union pattern and the values of each matrix on it."""
    total: Any = sum(abs(sp.csr_matrix(m)) for m in mats)  # a sparse matrix: mats is not empty
    pattern = total.tocsr()
    pattern.sort_indices()
    r = np.repeat(np.arange(pattern.shape[0]), np.diff(pattern.indptr))
    c = pattern.indices
    vals = [np.asarray(sp.csr_matrix(m)[r, c]).ravel().astype(float) for m in mats]
    return (pattern.indptr.astype(np.int64), c.astype(np.int64), *vals)


def reference_slopes(track: TrackSystem, u0: np.ndarray) -> np.ndarray:
    """Slope of each fastening curve at its static deformation [N/m].

    The implicit matrix holds this slope; the pseudo-force corrects the difference
    to the actual curve.
    """
    out = np.zeros(len(track.elements.f_r))
    curve_slopes(u0, track.elements, out)
    return out


def linearised(track: TrackSystem, state) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
    """K, C, M of the track linearised about a static state, in the track's DoF order.

    The sleeper contacts closed in ``state`` act as their springs and dampers, open ones
    not at all; auxiliary-rail fastenings act with the slope of their curve there.

    Parameters
    ----------
    track : the assembled track
    state : a :class:`~tracktransition.static.equilibrium.StaticState` of it
    """
    n = track.n_dof
    el = track.elements
    closed = np.asarray(state.gap, float) <= 1e-12
    k = np.where(closed, el.c_k, 0.0)
    c = np.where(closed, el.c_c, 0.0)
    slopes = reference_slopes(track, state.u)
    K = track.K + _springs(n, el.c_s, el.c_b, k) + _springs(n, el.f_r, el.f_s, slopes)
    C = track.C + _springs(n, el.c_s, el.c_b, c)
    return K.tocsr(), C.tocsr(), track.M.tocsr()


def _springs(n: int, a, b, k) -> sp.csr_matrix:
    rows, cols, vals = spring_triplets(a, b, k)
    return sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )


def dof_positions(track: TrackSystem) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and kind (0 rail, 1 auxiliary rail, 2 sleeper, 3 ballast, 4 deck or
    slab) of each DoF."""
    n = track.n_dof
    x, kind = np.zeros(n), np.zeros(n)
    nr = len(track.rail_x)
    x[0 : 2 * nr : 2] = x[1 : 2 * nr : 2] = track.rail_x
    for xa, d0 in zip(track.aux_x, track.aux_dof0):
        x[d0 : d0 + 2 * len(xa) : 2] = x[d0 + 1 : d0 + 2 * len(xa) : 2] = xa
        kind[d0 : d0 + 2 * len(xa)] = 1
    x[track.sleeper_dof] = track.layout.x
    kind[track.sleeper_dof] = 2
    b = track.ballast_dof >= 0
    x[track.ballast_dof[b]] = track.layout.x[b]
    kind[track.ballast_dof[b]] = 3
    for xd, d0 in zip(track.deck_x, track.deck_dof0):
        x[d0 : d0 + 2 * len(xd) : 2] = x[d0 + 1 : d0 + 2 * len(xd) : 2] = xd
        kind[d0 : d0 + 2 * len(xd)] = 4
    return x, kind


def position_order(track: TrackSystem) -> np.ndarray:
    """DoFs sorted by position, then by kind (rail, auxiliary rail, sleeper, ballast, deck)."""
    x, kind = dof_positions(track)
    return np.lexsort((np.arange(track.n_dof), kind, x)).astype(np.int64)


def prepare(track: TrackSystem, u0: np.ndarray, gap: np.ndarray) -> DynamicArrays:
    """Reorder the track and tabulate its non-linear elements for the kernels.

    ``u0`` (the static state) fixes the reference slope of each fastening; ``gap`` is
    the support offset per seat (eq. 2) [m].
    """
    n = track.n_dof
    el = track.with_gap(gap)
    slopes = reference_slopes(track, u0)
    K = track.K + _springs(n, el.c_s, el.c_b, el.c_k) + _springs(n, el.f_r, el.f_s, slopes)
    C = track.C + _springs(n, el.c_s, el.c_b, el.c_c)
    perm = position_order(track)
    iperm = np.empty_like(perm)
    iperm[perm] = np.arange(n)

    def P(a):
        return symmetric_permutation(a, perm, iperm)

    s, q = track.sleeper_dof, el.f_s
    if np.any(np.diff(iperm[s]) <= 0) or (len(q) and np.any(np.diff(iperm[q]) < 0)):
        raise AssertionError("DoF order: sleepers must follow the seats")
    new = el._replace(f_ref=slopes).renumbered(iperm)
    return DynamicArrays(
        perm=perm,
        iperm=iperm,
        K=P(K),
        C=P(C),
        M=P(track.M),
        K_lin=P(track.K),
        C_lin=P(track.C),
        fg=track.f_gravity[perm].copy(),
        elements=new,
        rail_dof=iperm[np.arange(2 * len(track.rail_x))].astype(np.int64),
        sleeper_dof=new.c_s,
        ballast_dof=new.c_b,
        dof_x=dof_positions(track)[0][perm],
    )


def symmetric_permutation(a: sp.spmatrix, perm: np.ndarray, iperm: np.ndarray) -> sp.csr_matrix:
    """``a[perm][:, perm]`` as CSR, without scipy's two fancy indexings.

    Row ``i`` of the result holds the entries of row ``perm[i]`` of ``a`` in their
    stored order, each column ``j`` renumbered ``iperm[j]``: the arrays that the two
    indexings give, so that products with the result sum in the same order.

    Parameters
    ----------
    a : square sparse matrix
    perm : new order of the rows and columns (``perm[new] = old``)
    iperm : its inverse (``iperm[old] = new``)
    """
    a = sp.csr_matrix(a)
    lengths = np.diff(a.indptr)[perm]
    indptr = np.zeros(len(perm) + 1, np.int64)
    np.cumsum(lengths, out=indptr[1:])
    # position of each entry of the result in a: its row's start in a, then its rank
    rank = np.arange(indptr[-1]) - np.repeat(indptr[:-1], lengths)
    take = np.repeat(a.indptr[perm].astype(np.int64), lengths) + rank
    return sp.csr_matrix((a.data[take], iperm[a.indices[take]], indptr), shape=a.shape)


def rail_columns(
    factor: tuple[np.ndarray, np.ndarray], rail_dof: np.ndarray, rel_tol: float = 1e-12
) -> tuple[np.ndarray, np.ndarray]:
    """Columns of A^-1 for every main-rail DoF, kept on the band where they matter.

    The implicit matrix is dominated by mass / dt^2, so its inverse decays within a
    few rail elements; entries below ``rel_tol`` of a column's largest are dropped.
    Returns (cols (n_rail, w), col_lo (n_rail,)): column r lives on DoFs
    col_lo[r] .. col_lo[r] + w - 1. Each column comes from a local solve, so that
    time and memory grow with the track's length, not its square.
    """
    lrow, lcol = factor
    return kern.rail_columns(lrow, lcol, np.asarray(rail_dof, np.int64), rel_tol)


def largest_eigenvalue(arrays: DynamicArrays, extra_k: float = 0.0) -> float:
    """omega_max^2 of the stiffest linearisation of the track [1/s^2].

    Contacts closed, fastenings at their reference slopes, by the Lanczos method from a
    fixed start vector (so that the result, and a time step from it, is repeatable);
    ``extra_k`` adds a wheel-rail contact stiffness to each rail node (a bound, not an
    estimate).
    """
    K = arrays.K.copy()
    if extra_k:
        K = K + sp.diags(
            np.where(np.isin(np.arange(K.shape[0]), arrays.rail_dof[0::2]), extra_k, 0.0)
        )
    return float(
        eigsh(
            K,
            k=1,
            M=arrays.M.tocsc(),
            which="LM",
            return_eigenvectors=False,
            tol=1e-3,
            v0=np.ones(K.shape[0]),
        )[0]
    )


def stable_time_step(lam: float, safety: float) -> float:
    """Zhai's step: ``safety`` times the stability limit 2 / omega_max [s]."""
    return safety * 2.0 / np.sqrt(lam)
