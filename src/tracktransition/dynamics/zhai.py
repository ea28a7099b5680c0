"""Algorithm 1: Zhai's explicit two-step method (eqs. 6-7), psi = phi = 1/2, with the
main rail by its nodal DoFs or by its modes up to a cut-off (§3.3).

An explicit method is stable below 2 / omega_max; the default step is ``safety``
times that limit, from the stiffest linearisation of the track with a linearised
Hertz spring under every rail node (a bound). With the modal rail the limit is set by
the cut-off instead of the shortest rail element.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..track.beam import hermite
from ..track.elements import NonlinearElements, element_forces
from ._zhai_kernel import Explicit, VehicleExplicit, ZhaiState, zhai_run
from .algorithms import takes
from .contract import Histories, deck_nodes, monitor, motion, run_in_chunks
from .contract import wheels as wheel_records
from .modal import modal_eigenvalue, rail_modes, reduce, with_reference
from .setup import (
    MIN_RAIL_MODES_HZ,
    DynamicsError,
    PassInputError,
    PassSetup,
    check_number,
    flat_time_step,
)
from .system import (
    band_factor,
    largest_eigenvalue,
    prepare,
    reference_slopes,
    shared_pattern,
    stable_time_step,
)

__all__ = ["Zhai", "ZhaiModal", "ZhaiOptions", "ZhaiPlan"]


@dataclass(frozen=True)
class ZhaiPlan:
    """The track for Zhai's method in the kernel's unknowns."""

    mat: Explicit
    elements: NonlinearElements
    u0: np.ndarray  #: start state in these unknowns
    rail_dof: np.ndarray  #: unknown of main-rail DoF 2k, 2k+1 (modal: the DoF itself)
    #: (sleeper, ballast, rail element) unknowns of the monitored seats, the deck nodes',
    #: the rail's over every seat (:func:`~.contract.monitor`)
    mon: tuple
    lam: float  #: omega_max^2 of the stiffest linearisation [1/s^2]


def _check(plan: ZhaiPlan, dt: float, what: str) -> None:
    limit = stable_time_step(plan.lam, 1.0)
    if dt > limit:
        raise PassInputError(
            f"time_step: {dt:.3g} s exceeds the stability limit of {what}, {limit:.3g} s"
        )


@dataclass(frozen=True)
class ZhaiOptions:
    """The options of Zhai's method (its factory's, :meth:`Zhai.from_options`).

    safety : fraction of the stability limit for the default step [-]
    rail_modes_hz : represent the main rail by its modes up to this frequency (the
        dissertation: 1000 Hz; at least
        :data:`~tracktransition.dynamics.setup.MIN_RAIL_MODES_HZ`) instead of its
        nodal DoFs [Hz]; None: the nodal rail
    """

    safety: float = 0.7
    rail_modes_hz: float | None = None

    def __post_init__(self):
        check_number(self, "safety", 0.0, 1.0)
        check_number(self, "rail_modes_hz", MIN_RAIL_MODES_HZ, 1e5, lo_open=False, allow_none=True)


@dataclass(frozen=True)
class Zhai:
    """Zhai's explicit method with the nodal rail.

    safety : fraction of the stability limit for the default step [-]
    """

    safety: float = 0.7
    name = "zhai"
    lumped_mass = True
    psi = phi = 0.5

    @classmethod
    @takes(ZhaiOptions)
    def from_options(cls, options: ZhaiOptions) -> Zhai:
        """The integrator of ``options`` (the registered factory of "zhai"): the modal
        rail (:class:`ZhaiModal`) with ``rail_modes_hz``."""
        if options.rail_modes_hz:
            return ZhaiModal(safety=options.safety, cutoff_hz=float(options.rail_modes_hz))
        return cls(safety=options.safety)

    def prepare(self, setup: PassSetup) -> ZhaiPlan:
        track = setup.track
        arrays = prepare(track, setup.u0, setup.gap)
        idx = setup.monitor_index
        ip, ix, k, c = shared_pattern(arrays.K_lin, arrays.C_lin)
        mrow, mcol = band_factor(arrays.M)
        mat = Explicit(mrow, mcol, ip, ix, k, c, arrays.fg, np.zeros((len(arrays.rail_dof), 0)))
        return ZhaiPlan(
            mat=mat,
            elements=arrays.elements,
            u0=setup.u0[arrays.perm].copy(),
            rail_dof=arrays.rail_dof,
            mon=(
                arrays.sleeper_dof,
                arrays.ballast_dof,
                np.minimum(track.seat_rail_node[idx], len(track.rail_x) - 2),
                arrays.iperm[deck_nodes(track)[1]],
                arrays.rail_dof[2 * track.seat_rail_node],
            ),
            lam=largest_eigenvalue(arrays, setup.k_hertz),
        )

    def default_dt(self, setup: PassSetup, plan: ZhaiPlan) -> float:
        return min(stable_time_step(plan.lam, self.safety), flat_time_step(setup))

    def check_dt(self, setup: PassSetup, plan: ZhaiPlan, dt: float) -> None:
        _check(plan, dt, "Zhai's method for this model")

    def run(
        self,
        setup: PassSetup,
        plan: ZhaiPlan,
        dt: float,
        n_steps: int,
        progress,
        cache: dict | None = None,
    ) -> Histories:
        veh = setup.vehicle
        el = plan.elements
        n, nc, nq, nv = len(plan.mat.fg), len(el.c_s), len(el.f_r), len(setup.uv0)
        st = ZhaiState(
            u=plan.u0.copy(),
            v=np.zeros(n),
            a=np.zeros(n),
            a_prev=np.zeros(n),
            uv=setup.uv0.copy(),
            vv=np.zeros(nv),
            av=np.zeros(nv),
            av_prev=np.zeros(nv),
            P=np.full(veh.n_wheels, veh.static_wheel_load),
            g=np.zeros(n),
            fc=np.zeros(nc),
            ff=np.zeros(nq),
            cstate=np.zeros(nc, np.int8),
            fslope=np.zeros(nq),
            fseg=np.zeros(nq, np.int64),
        )
        vmat = VehicleExplicit(np.linalg.inv(veh.M), veh.K, veh.C, veh.f, veh.B)
        mon = monitor(setup, *plan.mon)
        wheels = wheel_records(setup, plan.rail_dof)
        mo = motion(setup)
        return run_in_chunks(
            setup,
            dt,
            n_steps,
            mon,
            lambda i0, i1, out: zhai_run(
                i0, i1, dt, self.psi, self.phi, mo, plan.mat, el, wheels, vmat, st, mon, out
            ),
            progress,
        )


@dataclass(frozen=True)
class ZhaiModal(Zhai):
    """Zhai's explicit method with the main rail by its modes up to ``cutoff_hz`` (§3.3).

    The rail's nodal DoFs are replaced by modal coordinates (mass-normalised modes of
    the free rail, :mod:`.modal`); sleepers, ballast and the auxiliary rail keep their
    physical DoFs. The start state is the static equilibrium in these coordinates, so
    that the truncated rail starts without a transient. No rail moment and no rail-seat
    force are recorded.
    """

    cutoff_hz: float = 1000.0

    def prepare(self, setup: PassSetup) -> ZhaiPlan:
        track = setup.track
        modes = rail_modes(track, self.cutoff_hz)
        red = reduce(track, modes)
        nm, n_r = modes.phi.shape[1], 2 * len(track.rail_x)
        mp = np.full(track.n_dof, -1, np.int64)
        mp[red.other] = nm + np.arange(len(red.other))
        el = (
            track.with_gap(setup.gap)
            ._replace(f_ref=reference_slopes(track, setup.u0))
            .renumbered(mp)
        )
        K, C = sp.csr_matrix(red.K), sp.csr_matrix(red.C)
        sq = np.sqrt(red.m_diag)[:, None]
        ip, ix, k, c = shared_pattern(K, C)
        mat = Explicit(sq.copy(), sq.copy(), ip, ix, k, c, red.f, modes.phi)
        u0 = np.concatenate([modes.phi.T @ (track.M[:n_r, :n_r] @ setup.u0[:n_r]), setup.u0[n_r:]])
        idx = setup.monitor_index
        return ZhaiPlan(
            mat=mat,
            elements=el,
            u0=_modal_static(setup, mat, el, K, u0),
            rail_dof=np.arange(n_r, dtype=np.int64),
            mon=(
                mp[track.sleeper_dof],
                np.where(track.ballast_dof >= 0, mp[np.maximum(track.ballast_dof, 0)], -1),
                np.full(len(idx), -1, np.int64),
                mp[deck_nodes(track)[1]],
                np.full(track.layout.n, -1, np.int64),  # no rail-seat force either
            ),
            lam=modal_eigenvalue(K, red.m_diag, el, modes.phi, setup.k_hertz),
        )

    def default_dt(self, setup: PassSetup, plan: ZhaiPlan) -> float:
        return min(self.safety * stable_time_step(plan.lam, 1.0), flat_time_step(setup))

    def check_dt(self, setup: PassSetup, plan: ZhaiPlan, dt: float) -> None:
        _check(plan, dt, "Zhai's method with the modal rail")


def _modal_static(
    setup: PassSetup, mat: Explicit, el: NonlinearElements, K: sp.csr_matrix, u: np.ndarray
) -> np.ndarray:
    """Static equilibrium in the modal coordinates under self-weight and the static
    wheel loads, from ``u``, by fixed-point iteration on the element pseudo-forces."""
    track = setup.track
    n = K.shape[0]
    nm = mat.phi.shape[1]
    f = mat.fg.copy()
    for x in setup.wheel_x0:
        e, xi, l = track.rail_element(x)
        f[:nm] += setup.vehicle.static_wheel_load * (mat.phi[2 * e : 2 * e + 4].T @ hermite(xi, l))
    lu = sla.lu_factor(with_reference(K.toarray(), el))
    u = u.copy()
    nc, nq = len(el.c_s), len(el.f_r)
    g, fc, ff = np.zeros(n), np.zeros(nc), np.zeros(nq)
    slope, seg = np.zeros(nq), np.zeros(nq, np.int64)
    state = np.zeros(nc, np.int8)
    for _ in range(100):
        element_forces(u, np.zeros(n), el, True, False, state, g, fc, ff, slope, seg)
        un = sla.lu_solve(lu, f - g)
        if np.abs(un - u).max() < 1e-12:
            return un
        u = un
    raise DynamicsError("modal rail: the static start did not converge")
