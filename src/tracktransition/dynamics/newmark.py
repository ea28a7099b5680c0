"""Algorithm 2: Newmark-beta (average acceleration), iterated within each step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..track.elements import update_element_forces
from ._newmark_kernel import (
    Implicit,
    NewmarkState,
    Tolerances,
    VehicleImplicit,
    element_compliances,
    newmark_run,
)
from .algorithms import takes
from .contract import Histories, deck_nodes, monitor, motion, run_in_chunks
from .contract import wheels as wheel_records
from .setup import PassSetup, check_number, flat_time_step, moving_window
from .system import DynamicArrays, band_factor, prepare, rail_columns, shared_pattern

__all__ = ["Newmark", "NewmarkOptions", "SOLVE_EPS", "TOL_G"]

#: Relative size below which the local band solve treats the increment as zero [-].
SOLVE_EPS = 1e-10
#: Pseudo-force change accepted within a Newmark step, relative to the wheel load [-].
TOL_G = 1e-4
#: Iterations on the non-linear elements within one step [-].
MAX_ITER = 60
#: Largest rest tolerance in a design with a bridge deck or approach slab [-]: the
#: wheel-rail forces then stay as close to a solve over the whole track as on plain
#: earthworks at the default (tests/dynamics/test_bridge_moving_load.py).
DECK_REST_TOLERANCE = 1e-4


@dataclass(frozen=True)
class NewmarkOptions:
    """The options of the Newmark method (its factory's, :meth:`Newmark.from_options`).

    rest_tolerance : track DoFs whose increment in a step is below this fraction of the
        step's largest are taken to be at rest, so that each step works only on the
        stretch of track that moves (0: the whole track every step); at most
        :data:`DECK_REST_TOLERANCE` in a design with a bridge deck or approach slab [-]
    wake_length : the track farther than this from the outermost wheels is held at rest
        [m]; without it an undamped auxiliary rail keeps the wake moving and the stretch
        that is solved grows behind the vehicle. Lengthened to
        :data:`~tracktransition.dynamics.setup.WAKE_DECAY_LENGTHS` decay lengths of the
        track's moving-load response where that is longer
        (:func:`~tracktransition.dynamics.setup.moving_window`: a lightly damped track
        near or above its critical speed). Not used in a design with a bridge deck or
        approach slab, whose vibration outlasts the train's passage
    """

    rest_tolerance: float = 1e-3
    wake_length: float = 20.0

    def __post_init__(self):
        check_number(self, "rest_tolerance", 0.0, 0.5, lo_open=False)
        check_number(self, "wake_length", 0.0, 1e4)


@dataclass(frozen=True)
class Newmark:
    """Newmark average acceleration (eqs. 4-5, beta = 1/4, gamma = 1/2).

    Unconditionally stable; the non-linear elements enter as pseudo-forces against
    their reference linearisation, iterated within each step until they settle.

    rest_tolerance, wake_length : see :class:`NewmarkOptions`
    """

    rest_tolerance: float = 1e-3
    wake_length: float = 20.0
    name = "newmark"
    lumped_mass = False

    @classmethod
    @takes(NewmarkOptions)
    def from_options(cls, options: NewmarkOptions) -> Newmark:
        """The integrator of ``options`` (the registered factory of "newmark")."""
        return cls(rest_tolerance=float(options.rest_tolerance),
                   wake_length=float(options.wake_length))  # fmt: skip

    def prepare(self, setup: PassSetup) -> DynamicArrays:
        return prepare(setup.track, setup.u0, setup.gap)

    def default_dt(self, setup: PassSetup, plan: DynamicArrays) -> float:
        """Accuracy, not stability (the method is unconditionally stable): 0.4 ms, and
        at least 15 steps per seat bay (convergence study in docs/validation.md); with a
        wheel flat at most :func:`~tracktransition.dynamics.setup.flat_time_step`."""
        return min(4e-4, setup.seat_spacing / setup.speed / 15.0, flat_time_step(setup))

    def check_dt(self, setup: PassSetup, plan: DynamicArrays, dt: float) -> None:
        return None

    def _implicit(self, arrays: DynamicArrays, dt: float, cache: dict | None) -> Implicit:
        """The factorised implicit matrix; kept in ``cache`` for the next run.

        The matrix holds the fastening curves' slopes at the static state, which
        settlement can move onto another branch of a curve: they are part of the key.
        """
        c0, c1 = 4.0 / dt**2, 2.0 / dt
        key = (dt, arrays.elements.f_ref.tobytes())
        kept = cache.get("newmark") if cache is not None else None
        hit = kept[1] if kept is not None and kept[0] == key else None
        if hit is None:
            khat = (arrays.K + c1 * arrays.C + c0 * arrays.M).tocsr()
            factor = band_factor(khat)
            el = arrays.elements
            hit = (
                factor,
                *rail_columns(factor, arrays.rail_dof),
                shared_pattern(arrays.K, arrays.M, arrays.C),
                element_compliances(*factor, el.c_s, el.c_b, SOLVE_EPS),
                element_compliances(*factor, el.f_r, el.f_s, SOLVE_EPS),
            )
            if cache is not None:
                cache["newmark"] = (key, hit)  # the latest only
        (lrow, lcol), cols, col_lo, (ip, ix, k, m, c), comp_c, comp_f = hit
        return Implicit(lrow, lcol, cols, col_lo, ip, ix, k, m, c, arrays.fg, arrays.dof_x,
                        comp_c, comp_f)  # fmt: skip

    def run(
        self,
        setup: PassSetup,
        plan: DynamicArrays,
        dt: float,
        n_steps: int,
        progress,
        cache: dict | None = None,
    ) -> Histories:
        arrays, track, veh = plan, setup.track, setup.vehicle
        mat = self._implicit(arrays, dt, cache)
        c0, c1 = 4.0 / dt**2, 2.0 / dt
        kvi = np.linalg.inv(veh.K + c1 * veh.C + c0 * veh.M)
        vmat = VehicleImplicit(kvi, veh.M, veh.C, veh.f, veh.B, veh.B @ kvi @ veh.B.T)
        el = arrays.elements
        n, nc, nq = arrays.K.shape[0], len(el.c_s), len(el.f_r)
        st = NewmarkState(
            u=setup.u0[arrays.perm].copy(),
            v=np.zeros(n),
            a=np.zeros(n),
            uv=setup.uv0.copy(),
            vv=np.zeros(len(setup.uv0)),
            av=np.zeros(len(setup.uv0)),
            P=np.full(veh.n_wheels, veh.static_wheel_load),
            g=np.zeros(n),
            gc=np.zeros(nc),
            gf=np.zeros(nq),
            fc=np.zeros(nc),
            ff=np.zeros(nq),
            cstate=np.zeros(nc, np.int8),
            active=np.zeros(2, np.int64),
            gc_last=np.zeros(nc),
            gf_last=np.zeros(nq),
            c_step=np.full(nc, -2, np.int64),
            f_step=np.full(nq, -2, np.int64),
            gc_prev=np.zeros(nc),
            gf_prev=np.zeros(nq),
        )
        update_element_forces(
            st.u, st.v, el, 0, nc, 0, nq, False, st.cstate, st.gc, st.gf, st.g, st.fc, st.ff
        )
        st.active[:] = arrays.rail_dof[2 * track.rail_element(setup.wheel_x0[0])[0]]
        idx = setup.monitor_index
        mon = monitor(
            setup,
            arrays.sleeper_dof,
            arrays.ballast_dof,
            np.minimum(track.seat_rail_node[idx], len(track.rail_x) - 2),
            arrays.iperm[deck_nodes(track)[1]],
            arrays.rail_dof[2 * track.seat_rail_node],
        )
        wheels = wheel_records(setup, arrays.rail_dof, track.rail_shear)
        # a bridge deck rings on for seconds after the train has left it, and swings as a
        # whole under it in steps far smaller than the rail's under the wheels: over a
        # deck no wake is held at rest and the rest tolerance is at most DECK_REST_TOLERANCE;
        # elsewhere the window follows the decay of the track's response (moving_window)
        deck = bool(track.deck_x)
        wake = np.inf if deck else moving_window(setup, self.wake_length)
        rest = min(self.rest_tolerance, DECK_REST_TOLERANCE) if deck else self.rest_tolerance
        tol = Tolerances(TOL_G * veh.static_wheel_load, SOLVE_EPS, rest, MAX_ITER, wake)
        mo = motion(setup)
        return run_in_chunks(
            setup,
            dt,
            n_steps,
            mon,
            lambda i0, i1, out: newmark_run(
                i0, i1, dt, mo, mat, el, wheels, vmat, tol, st, mon, out
            ),
            progress,
        )
