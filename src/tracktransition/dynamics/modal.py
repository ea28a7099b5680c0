"""The main rail by its modes up to a cut-off frequency, as in §3.3 (algorithm 1).

The rail beam alone (free ends) is solved for its eigenmodes; those up to the cut-off
replace the rail's nodal DoFs, u_rail = Phi q with Phi mass-normalised. Sleepers,
ballast and the auxiliary rail keep their physical DoFs. The rail mass becomes the
identity, so with lumped other masses Zhai's explicit method needs no solve; the
stability limit is set by the cut-off instead of the shortest rail element.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..errors import InputError
from ..track.assembly import TrackSystem
from ..track.beam import assemble_beam
from ..track.elements import NonlinearElements, spring_triplets

__all__ = ["RailModes", "rail_modes", "ModalSystem", "reduce", "with_reference", "modal_eigenvalue"]


@dataclass(frozen=True)
class RailModes:
    """Mass-normalised modes of the free main rail."""

    phi: np.ndarray  #: (n_rail_dof, n_modes)
    omega: np.ndarray  #: circular frequencies [rad/s]

    @property
    def cutoff_hz(self) -> float:
        return float(self.omega.max() / (2 * np.pi))


def rail_modes(track: TrackSystem, cutoff_hz: float = 1000.0) -> RailModes:
    """Eigenmodes of the free main-rail beam up to ``cutoff_hz`` [Hz].

    Notes
    -----
    §3.3 keeps the first 133 modes of its rail, up to 1000 Hz; the count follows
    from the rail's length.
    """
    if not cutoff_hz > 0:
        raise InputError("cutoff: must be positive")
    n = 2 * len(track.rail_x)
    m = track.M[:n, :n].toarray()  # the rail's own mass: nothing else sits on its DoFs
    r, c, kv, _, _ = assemble_beam(track.rail_x, 0, track.rail_ei, 1.0, False, 0.0)
    k = sp.csr_matrix((kv, (r, c)), shape=(n, n)).toarray()
    w2, phi = sla.eigh(k, m, subset_by_value=(-np.inf, (2 * np.pi * cutoff_hz) ** 2))
    return RailModes(phi=phi, omega=np.sqrt(np.maximum(w2, 0.0)))


@dataclass(frozen=True)
class ModalSystem:
    """Track with a modal main rail: coordinates q (rail modes) then the other DoFs."""

    modes: RailModes
    other: np.ndarray  #: original indices of the non-rail DoFs
    K: np.ndarray  #: dense reduced stiffness (n_m + n_o)^2 [N/m]
    C: np.ndarray  #: dense reduced damping
    m_diag: np.ndarray  #: diagonal reduced mass
    f: np.ndarray  #: reduced gravity load


def reduce(track: TrackSystem, modes: RailModes) -> ModalSystem:
    """Project the linear track matrices onto the rail modes (T^T A T)."""
    n_r = 2 * len(track.rail_x)
    other = np.arange(n_r, track.n_dof)
    no = len(other)
    T = sp.bmat([[sp.csr_matrix(modes.phi), None], [None, sp.identity(no)]]).tocsr()

    def red(a):
        return np.asarray((T.T @ (a @ T)).todense()) if sp.issparse(a @ T) else T.T @ (a @ T)

    K, C, M = red(track.K), red(track.C), red(track.M)
    off = M - np.diag(np.diag(M))
    if np.abs(off).max() > 1e-9 * np.abs(np.diag(M)).max():
        raise InputError("modal rail: the other masses must be lumped (use lumped_mass)")
    return ModalSystem(
        modes=modes, other=other, K=K, C=C, m_diag=np.diag(M).copy(), f=T.T @ track.f_gravity
    )


def with_reference(k: np.ndarray, el: NonlinearElements) -> np.ndarray:
    """Dense stiffness plus closed contacts and fastenings at their reference slopes."""
    k = k.copy()
    for a, b, kk in ((el.c_s, el.c_b, el.c_k), (el.f_r, el.f_s, el.f_ref)):
        rows, cols, vals = spring_triplets(a, b, kk)
        np.add.at(k, (np.concatenate(rows), np.concatenate(cols)), np.concatenate(vals))
    return k


def modal_eigenvalue(
    K: sp.csr_matrix, m_diag: np.ndarray, el: NonlinearElements, phi: np.ndarray, k_hertz: float
) -> float:
    """omega_max^2 of the modal system [1/s^2]: contacts closed, fastenings at their
    reference slopes, a Hertz spring on every rail node (a bound)."""
    k = with_reference(K.toarray(), el)
    nm = phi.shape[1]
    pw = phi[0::2]
    k[:nm, :nm] += k_hertz * (pw.T @ pw)
    d = 1.0 / np.sqrt(m_diag)
    return float(
        sla.eigvalsh(d[:, None] * k * d[None, :], subset_by_index=(len(d) - 1, len(d) - 1))[0]
    )
