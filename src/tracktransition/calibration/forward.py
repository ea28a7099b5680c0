"""The measurement model of §3.4: rail deflection seat by seat under a moving wheel.

A wagon rolling slowly over the track loads each rail seat in turn; the deflection
recorded at a seat is the one with the wheel over it, s_F - s_0 of eq. (15) (the
diagonal of the influence lines), not one deflection line under a load standing
still. This module computes that quantity for a set of seats together with its
derivative with respect to the logarithm of the subgrade bedding modulus of a set of
ballasted seats, which the calibration schemes need.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from ..static.equilibrium import loaded_equilibrium, self_weight_equilibrium
from ..static.newton import internal_forces, tangent_stiffness
from ..track.assembly import TrackSystem
from ..track.elements import element_states

__all__ = ["MovingLoadDeflection", "moving_load_deflection"]


@dataclass(frozen=True)
class MovingLoadDeflection:
    """Deflection with the load over each seat in turn and its sensitivities.

    Shapes: m loaded seats, q parameter seats.
    """

    load: float  #: wheel load [N]
    index: np.ndarray  #: loaded seats, array indices (m,)
    params: np.ndarray  #: parameter seats, array indices (q,)
    deflection: np.ndarray  #: s_F - s_0 at the loaded seat (m,) [m]
    jacobian: np.ndarray  #: d deflection_i / d ln E_f,j (m, q) [m]
    newton_cases: int  #: load cases that changed a contact state and needed Newton [-]

    @property
    def sensitivity(self) -> np.ndarray:
        """S_ij = -d ln s_i / d ln E_f,j (m, q) [-]: relative change of the deflection per
        relative change of a modulus."""
        return -self.jacobian / self.deflection[:, None]


def _states(system: TrackSystem, U: np.ndarray, gap: np.ndarray):
    """Contact closure (n, c) and fastening segments (nf, c) of displacement columns."""
    el = system.with_gap(gap)
    closed = np.zeros((len(el.c_s), U.shape[1]), np.bool_)
    segs = np.zeros((len(el.f_r), U.shape[1]), np.int64)
    element_states(np.ascontiguousarray(U), el, closed, segs)
    return closed, segs


def moving_load_deflection(
    system: TrackSystem, index: np.ndarray, load: float, params: np.ndarray | None = None
) -> MovingLoadDeflection:
    """Rail deflection s_F - s_0 at each seat of ``index`` with ``load`` over it.

    Parameters
    ----------
    system : assembled track
    index : array indices of the loaded seats
    load : wheel load F [N]
    params : array indices of ballasted seats whose subgrade bedding modulus the
        Jacobian is taken against; none by default

    Returns
    -------
    MovingLoadDeflection

    Notes
    -----
    The track is piecewise linear (eq. 2 contacts, fastening curves). All load cases
    are solved at once with the tangent of the self-weight state; a case whose
    solution leaves every element in that state is the exact solution (the argument
    of the Newton solver's exact-step test), the others are solved by Newton-Raphson
    with line search from the self-weight state.

    With the tangent K fixed, s_i = F e_i^T K^-1 e_i, so by reciprocity
    d s_i / d k_j = -(du_bj)^2 / F for the subgrade spring k_j of eq. (34) at ballast
    DoF b_j, du the displacement change of load case i; with mats in series,
    d k_j / d ln E_f,j = k_j^2 / (A_j E_f,j). Exact where no contact changes state;
    a linearisation at the loaded state elsewhere.
    """
    index = np.asarray(index, int)
    params = np.zeros(0, int) if params is None else np.asarray(params, int)
    cache: dict = {}
    base = self_weight_equilibrium(system, cache=cache)
    st0 = internal_forces(system, base.u, base.gap_input)
    active0, segs0 = st0.closed == 1, st0.segments
    lu = spla.splu(tangent_stiffness(system, base.u, base.gap_input))
    F = np.zeros((system.n_dof, len(index)))
    for c, i in enumerate(index):
        F[:, c] = system.rail_load(system.layout.x[i], load)
    dU = lu.solve(F)
    active, segs = _states(system, base.u[:, None] + dU, base.gap_input)
    changed = np.flatnonzero(
        ~((active == active0[:, None]).all(0) & (segs == segs0[:, None]).all(0))
    )
    for j in changed:
        st = loaded_equilibrium(system, base, [(system.layout.x[index[j]], load)], cache=cache)
        dU[:, j] = st.u - base.u
    w = dU[system.seat_rail_dof[index], np.arange(len(index))]
    lay = system.layout
    k = lay.subgrade_k[params]
    dk = k**2 / (lay.subgrade_area[params] * lay.support_bedding[params])
    du_b = dU[system.ballast_dof[params]].T  # (m, q)
    jac = -(du_b**2) / load * dk[None, :]
    return MovingLoadDeflection(
        load=float(load),
        index=index,
        params=params,
        deflection=w,
        jacobian=jac,
        newton_cases=len(changed),
    )
