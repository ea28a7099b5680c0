"""The contract of a time integrator, the histories it returns, and the registry.

An integrator is an object with a ``name``, its default rail mass (``lumped_mass``)
and four methods, called in this order by :func:`~tracktransition.dynamics.run.run_pass`:

``prepare(setup)``
    its own arrays from the frozen :class:`~tracktransition.dynamics.setup.PassSetup`
    (reordered matrices, a modal rail, ...): the *plan*;
``default_dt(setup, plan)``
    the time step when the user gives none [s];
``check_dt(setup, plan, dt)``
    raise :class:`~tracktransition.dynamics.setup.PassInputError` for a step it cannot
    take (an explicit method beyond its stability limit);
``run(setup, plan, dt, n_steps, progress, cache)``
    the step loop, returning :class:`Histories`.

The registry :data:`INTEGRATORS` (:mod:`.algorithms`) maps an ``algorithm`` name to a
factory that builds the integrator from its own options: a frozen dataclass that the
factory declares with :func:`~.algorithms.takes` and that validates itself
(:class:`~tracktransition.dynamics.newmark.NewmarkOptions`,
:class:`~tracktransition.dynamics.zhai.ZhaiOptions`), held by
:attr:`PassOptions.method <tracktransition.dynamics.setup.PassOptions>`. A factory
that declares none is called with the whole
:class:`~tracktransition.dynamics.setup.PassOptions`. The built-ins
(:data:`BUILT_IN_INTEGRATORS`) and a plug-in's come in through entry points of the
group ``tracktransition.integrators``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from . import _kernels as kern
from .algorithms import BUILT_IN_INTEGRATORS, INTEGRATORS, takes
from .setup import DynamicsError, PassSetup

__all__ = [
    "Integrator",
    "takes",
    "Histories",
    "BUILT_IN_INTEGRATORS",
    "INTEGRATORS",
    "run_in_chunks",
    "monitor",
    "wheels",
    "deck_nodes",
]


@dataclass(frozen=True)
class Histories:
    """What a run records (SI units): per step and wheel, per step and monitored seat,
    and the peak sleeper-support and rail-seat forces of every seat under each wheel."""

    force: np.ndarray  #: wheel-rail force (n_steps, n_w) [N]
    wheel_displacement: np.ndarray  #: (n_steps, n_w) [m]
    wheel_acceleration: np.ndarray  #: (n_steps, n_w) [m/s^2]
    wheel_x: np.ndarray  #: (n_steps, n_w) [m]
    sleeper: np.ndarray  #: sleeper displacement (n_steps, n_mon) [m]
    ballast: np.ndarray  #: ballast displacement (n_steps, n_mon) [m]
    rail_moment: np.ndarray  #: (n_steps, n_mon) [N m]; NaN where not available
    iterations: np.ndarray  #: per step (n_steps,) [-]
    peak_contact_force: np.ndarray  #: (n_seats, n_w) [N]
    #: largest deflection of each deck node (:func:`deck_nodes`), (n_deck_nodes,) [m]
    deck_peak: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: peak rail-seat (pad) force (n_seats, n_w) [N]; NaN where not recorded; empty: none
    peak_seat_force: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


class Integrator(Protocol):
    """A time integrator of the coupled vehicle-track system (see the module text)."""

    name: str
    lumped_mass: bool

    def prepare(self, setup: PassSetup) -> Any: ...

    def default_dt(self, setup: PassSetup, plan: Any) -> float: ...

    def check_dt(self, setup: PassSetup, plan: Any, dt: float) -> None: ...

    def run(
        self,
        setup: PassSetup,
        plan: Any,
        dt: float,
        n_steps: int,
        progress: Callable[[int], None],
        cache: dict | None,
    ) -> Histories: ...


def deck_nodes(track) -> tuple[np.ndarray, np.ndarray]:
    """(positions [m], deflection DoFs) of the nodes of every beam under the track
    (bridge decks, approach slabs), one after the other; empty without one."""
    xs = [np.asarray(x, float) for x in track.deck_x]
    dofs = [d0 + 2 * np.arange(len(x)) for d0, x in zip(track.deck_dof0, xs)]
    if not xs:
        return np.zeros(0), np.zeros(0, np.int64)
    return np.concatenate(xs), np.concatenate(dofs).astype(np.int64)


def monitor(
    setup: PassSetup,
    sleeper_dof: np.ndarray,
    ballast_dof: np.ndarray,
    element: np.ndarray,
    deck_dof: np.ndarray,
    seat_rail: np.ndarray,
) -> kern.Monitor:
    """What the kernels record besides the wheels, in an integrator's own unknowns
    (``deck_dof``: the deck nodes' of :func:`deck_nodes`; ``seat_rail``: the main
    rail's deflection over every seat, -1 where the rail-seat force is not recorded)."""
    idx = setup.monitor_index
    lay = setup.track.layout
    deck_dof = np.asarray(deck_dof, np.int64)
    seat_rail = np.asarray(seat_rail, np.int64)
    pad_peak = np.zeros((lay.n, setup.n_wheels))
    pad_peak[seat_rail < 0] = np.nan
    return kern.Monitor(
        np.asarray(sleeper_dof[idx], np.int64),
        np.asarray(ballast_dof[idx], np.int64),
        np.asarray(element, np.int64),
        lay.x.copy(),
        np.zeros((lay.n, setup.n_wheels)),
        deck_dof,
        np.full(len(deck_dof), -np.inf),
        seat_rail,
        np.asarray(sleeper_dof, np.int64),
        np.asarray(lay.pad_k, float),
        np.asarray(lay.pad_c, float),
        pad_peak,
    )


_WHAT = {
    kern.DIVERGED: "the solution diverged (non-finite or huge displacements)",
    kern.CONTACT_FAILED: "the wheel-rail contact iteration did not converge",
    kern.NONLINEAR_FAILED: "the iteration on the track's non-linear elements (gaps, "
    "fastenings) did not converge",
}


def _check(code: int, step: int, dt: float, setup: PassSetup) -> None:
    if code == kern.OK:
        return
    lay = setup.track.layout
    xs = setup.lead_x(step, dt)
    seat = np.interp(xs, lay.x, lay.number)
    raise DynamicsError(
        f"{_WHAT[code]} at t = {step * dt:.5f} s (step {step}), leading wheel "
        f"at x = {xs:.2f} m (seat {seat:.0f}); try a smaller time step"
    )


def run_in_chunks(
    setup: PassSetup,
    dt: float,
    n_steps: int,
    mon: kern.Monitor,
    step: Callable[[int, int, kern.Outputs], tuple[int, int]],
    progress: Callable[[int], None],
) -> Histories:
    """Call a kernel ``step(i0, i1, outputs)`` over chunks of steps, check its status."""
    nw, nm = setup.n_wheels, len(setup.monitor_index)
    out = kern.Outputs._make(
        [
            *(np.zeros((n_steps, nw)) for _ in range(4)),
            *(np.zeros((n_steps, nm)) for _ in range(3)),
            np.zeros(n_steps, np.int64),
        ]
    )
    chunk = setup.options.chunk
    for i0 in range(0, n_steps, chunk):
        i1 = min(n_steps, i0 + chunk)
        code, at = step(i0, i1, kern.Outputs(*(a[i0:i1] for a in out)))
        _check(code, at, dt, setup)
        progress(i1)
    return Histories(
        force=out.P,
        wheel_displacement=out.uw,
        wheel_acceleration=out.aw,
        wheel_x=out.xw,
        sleeper=out.us,
        ballast=out.ub,
        rail_moment=out.M,
        iterations=out.it,
        peak_contact_force=mon.peak,
        deck_peak=mon.deck_peak,
        peak_seat_force=mon.pad_peak,
    )


def motion(setup: PassSetup) -> kern.Motion:
    """The vehicle's path for the kernels."""
    veh = setup.vehicle
    return kern.Motion(
        setup.speed,
        float(setup.sgn),
        setup.x_lead0,
        veh.wheel_offset,
        np.full(veh.n_wheels, veh.hertz_g),
    )


def wheels(setup: PassSetup, rail_dof: np.ndarray, shear: float = 0.0) -> kern.Wheels:
    """The main rail as the wheels meet it, with the rail irregularity and the wheels'
    own profiles (flats), in an integrator's own rail unknowns ``rail_dof``."""
    track = setup.track
    roll_s, roll_y = setup.wheel_profile
    return kern.Wheels(
        track.rail_x,
        rail_dof,
        track.rail_ei,
        *setup.irregularity,
        shear,
        roll_s,
        roll_y,
        setup.wheel_x0,
        float(setup.sgn),
    )
