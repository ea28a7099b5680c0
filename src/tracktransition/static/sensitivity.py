"""How the sleeper-support forces answer a settlement: the linear map dF / d(settlement).

Settlement lowers the support of a seat by delta (the support offset of eq. 2). With
every contact closed and the fastenings on their slopes, the track is linear and the
change of the contact forces is J delta whatever the load on the rail:

    F_i = k_i (d_i - delta_i),  K_t u = f + sum_j k_j e_j delta_j
    J_ij = dF_i / d delta_j = k_i e_i^T K_t^-1 e_j k_j - k_i [i = j]

(e_j picks the compression of contact j from u). A settling sleeper sheds load to its
neighbours: J_ii < 0, J_ij > 0 nearby, decaying within a few metres. The long-term
loop uses J to carry the loads of a train run forward between runs
(:mod:`tracktransition.longterm.controlled`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..track.assembly import TrackSystem
from ..track.elements import spring_triplets
from .equilibrium import self_weight_equilibrium
from .newton import internal_forces

__all__ = ["settlement_sensitivity"]

#: Entries of J below this fraction of its largest are dropped [-].
DROP = 1e-6
#: Right-hand sides solved at once (memory: n_dof x BLOCK doubles).
BLOCK = 256


def _compression(system: TrackSystem) -> sp.csc_matrix:
    """E (n_dof, seats): column j is the compression operator of contact j."""
    el = system.elements
    n, m = system.n_dof, len(el.c_s)
    seats = np.arange(m)
    has_b = el.c_b >= 0
    rows = np.concatenate([el.c_s, el.c_b[has_b]])
    cols = np.concatenate([seats, seats[has_b]])
    vals = np.concatenate([np.ones(m), -np.ones(int(has_b.sum()))])
    return sp.csc_matrix((vals, (rows, cols)), shape=(n, m))


def settlement_sensitivity(system: TrackSystem) -> sp.csr_matrix:
    """J = dF / d(settlement) over all seats, contacts closed [N/m].

    Parameters
    ----------
    system : assembled track (boundary seats included)

    Returns
    -------
    J : sparse (seats, seats); row i the change of seat i's sleeper-support force for
        a unit settlement of each seat, entries below ``DROP`` of the largest dropped

    Notes
    -----
    The fastening curves enter with their slopes in the self-weight state of the
    unsettled track; the contact law is eq. (2) of the dissertation.
    """
    el = system.elements
    base = self_weight_equilibrium(system)
    slopes = internal_forces(system, base.u, base.gap_input).slopes
    rows, cols, vals = [], [], []
    for a, b, k in ((el.c_s, el.c_b, el.c_k), (el.f_r, el.f_s, slopes)):
        r, c, v = spring_triplets(a, b, k)
        rows += r
        cols += c
        vals += v
    kt = system.K + sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=system.K.shape
    )
    lu = spla.splu(kt.tocsc())
    E = _compression(system)
    k = el.c_k
    m = len(k)
    blocks = []
    for j0 in range(0, m, BLOCK):
        j1 = min(m, j0 + BLOCK)
        X = lu.solve((E[:, j0:j1] @ sp.diags(k[j0:j1])).toarray())
        Jb = k[:, None] * (E.T @ X)
        Jb[np.arange(j0, j1), np.arange(j1 - j0)] -= k[j0:j1]
        blocks.append(Jb)
    scale = max((np.abs(b).max() for b in blocks), default=0.0)
    out = []
    for b in blocks:
        b[np.abs(b) < DROP * scale] = 0.0
        out.append(sp.csr_matrix(b))
    return sp.hstack(out).tocsr() if out else sp.csr_matrix((m, m))
