"""Module II: one train run over a design (§3.2, §5.4).

The driver is the same for every integrator: the frozen set-up of Module I
(:func:`~tracktransition.dynamics.setup.build_setup`), the integrator's plan, its time
step, its step loop, and the result. Integrators are chosen by name from
:data:`~tracktransition.dynamics.contract.INTEGRATORS` (Newmark-beta, algorithm 2;
Zhai's explicit method, algorithm 1).
"""

from __future__ import annotations

import logging
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import TrackTransitionWarning
from ..model.limits import LIMITS, limit
from ..plausibility import check_pass
from ..registry import RegistryError
from ..track.critical_speed import CRITICAL_FRACTION, critical_speeds
from .contract import INTEGRATORS, Histories, deck_nodes
from .newmark import Newmark
from .setup import (
    PassInputError,
    PassOptions,
    PassScenario,
    PassSetup,
    build_setup,
    case_name,
    with_irregularity,
)
from .zhai import Zhai

__all__ = ["PassResult", "run_pass", "BUILT_IN"]

log = logging.getLogger(__name__)

#: The built-in integrators (in INTEGRATORS through their entry points:
#: :data:`~.contract.BUILT_IN_INTEGRATORS`).
BUILT_IN = (Newmark, Zhai)


@dataclass(frozen=True)
class PassResult:
    """Histories of one run (SI units; arrays (n_steps, n_wheels) unless stated)."""

    case: str
    algorithm: str
    time_step: float
    static_wheel_load: float  #: [N]
    time: np.ndarray  #: [s]
    wheel_x: np.ndarray  #: wheel positions along the track [m]
    wheel_seat: np.ndarray  #: position as a (fractional) seat number [-]
    force: np.ndarray  #: wheel-rail force [N]
    wheel_displacement: np.ndarray  #: vertical wheel position, the loaded level [m]
    wheel_acceleration: np.ndarray  #: [m/s^2]
    evaluated: np.ndarray  #: True where the wheel is on the design track
    monitor_seats: np.ndarray  #: seat numbers
    sleeper_displacement: np.ndarray  #: from the self-weight state (n_steps, n_monitor) [m]
    ballast_displacement: np.ndarray  #: from the self-weight state [m]
    monitor_gap: np.ndarray  #: open under-sleeper gap in the self-weight state [m]
    rail_moment: np.ndarray  #: rail bending moment over the seat [N m]
    seat_number: np.ndarray  #: design seats [-]
    seat_x: np.ndarray  #: [m]
    peak_contact_force: (
        np.ndarray
    )  #: sleeper-ballast peak force under each wheel (n_seats, n_w) [N]
    static_contact_force: np.ndarray  #: sleeper-ballast force under self-weight [N]
    static_gap: np.ndarray  #: open under-sleeper gap under self-weight [m]
    iterations: np.ndarray  #: per step (Newmark) [-]
    #: nodes of the beams under the track (bridge decks, approach slabs) [m]; empty: none
    deck_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: largest deflection of each of them in the run, from the self-weight state [m]
    deck_deflection: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: rail-seat (rail pad) peak force under each wheel, compression positive
    #: (n_seats, n_w) [N]; NaN where not recorded (a modal rail); empty: not known
    peak_seat_force: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    def elastic_sleeper_deflection(self) -> np.ndarray:
        """Largest sleeper deflection beyond its gap at each monitored seat [m] (§3.3)."""
        return self.sleeper_displacement.max(axis=0) - self.monitor_gap


def _integrator(options: PassOptions):
    """The integrator of ``options.algorithm``, built from its own options (the whole
    options for a factory that declares none: :mod:`.algorithms`)."""
    try:
        factory = INTEGRATORS.get(options.algorithm)
    except RegistryError:
        raise PassInputError(
            f"algorithm: unknown '{options.algorithm}'; known: {', '.join(INTEGRATORS)}"
        ) from None
    own = options.integrator_options
    return factory(options if own is None else own)


#: Largest number of time steps of one run (``TRACKTRANSITION_MAX_STEPS``) [-].
DEFAULT_MAX_STEPS = int(LIMITS["steps"].default)
#: Largest memory the histories of one run may take (``TRACKTRANSITION_MAX_MEMORY_GB``).
DEFAULT_MAX_MEMORY_GB = LIMITS["memory_gb"].default


def _check_size(setup: PassSetup, n_steps: int, dt: float) -> None:
    """Refuse a run whose step count or history memory exceeds the limits, before any
    history is allocated."""
    max_steps, max_gb = limit("steps"), limit("memory_gb")
    per_step = 8 * (8 * setup.n_wheels + 4 * len(setup.monitor_seats) + 4)
    gb = n_steps * per_step / 1e9
    if n_steps > max_steps or gb > max_gb:
        raise PassInputError(
            f"time_step: {n_steps:,} steps of {dt * 1e3:.3g} ms over {setup.distance:,.0f} m "
            f"(histories about {gb:.2g} GB) exceed the limits of {max_steps:,.0f} steps and "
            f"{max_gb:g} GB "
            "(TRACKTRANSITION_MAX_STEPS, TRACKTRANSITION_MAX_MEMORY_GB): a longer step, a "
            "shorter design or a higher speed"
        )


class ResolutionWarning(TrackTransitionWarning):
    """A time step too coarse for a mode of the track: the result may depend on it."""


class CriticalSpeedWarning(TrackTransitionWarning):
    """A run faster than :data:`~tracktransition.track.critical_speed.CRITICAL_FRACTION` of
    the track's critical speed: the moving-load response grows steeply there."""


def _check_critical_speed(setup: PassSetup) -> None:
    lay = setup.track.layout
    rail = setup.scenario.design.rail
    seats = np.flatnonzero(lay.in_design)
    v = float(np.min(critical_speeds(lay, setup.track.rail_ei, rail.mass_per_length)[seats]))
    speed = setup.scenario.speed
    if speed > CRITICAL_FRACTION * v:
        warnings.warn(
            f"the speed {speed * 3.6:.0f} km/h is {speed / v:.0%} of the track's critical "
            f"speed ({v * 3.6:.0f} km/h, the softest seat; track structure only, no soil "
            f"waves): above {CRITICAL_FRACTION:.0%} the deflection under the moving load "
            "grows steeply",
            CriticalSpeedWarning,
            stacklevel=3,
        )


#: Steps per period of the stiffest rail-on-pad mode below which a run warns [-].
STEPS_PER_PAD_PERIOD = 8.0


def pad_mode_hz(setup: PassSetup) -> float:
    """Highest rail-on-pad frequency of the track: sqrt(k (1/m_rail + 1/m_sleeper)) / 2 pi,
    the rail over one seat spacing on the pad against its half sleeper [Hz]."""
    lay = setup.track.layout
    m_rail = setup.scenario.design.rail.mass_per_length * np.gradient(lay.x)
    m_s = lay.sleeper_mass
    inv = 1.0 / m_rail + np.where(m_s > 0, 1.0 / np.where(m_s > 0, m_s, 1.0), 0.0)
    return float(np.sqrt(np.max(lay.pad_k * inv)) / (2 * np.pi))


def _time_step(integ, setup: PassSetup, plan, options: PassOptions) -> float:
    if options.time_step is None:
        dt = integ.default_dt(setup, plan)
    else:
        dt = float(options.time_step)
        if not dt > 0:
            raise PassInputError("time_step: must be positive")
        integ.check_dt(setup, plan, dt)
    f = pad_mode_hz(setup)
    if dt * f > 1.0 / STEPS_PER_PAD_PERIOD:
        warnings.warn(
            f"the time step {dt * 1e3:.3g} ms resolves the stiffest rail-on-pad mode "
            f"({f:.0f} Hz) with {1 / (dt * f):.1f} steps per period, fewer than "
            f"{STEPS_PER_PAD_PERIOD:g}: the result may depend on the step; compare with half "
            f"the step (time_step <= {1e3 / (STEPS_PER_PAD_PERIOD * f):.3g} ms resolves it)",
            ResolutionWarning,
            stacklevel=3,
        )
    return dt


def _result(setup: PassSetup, hist: Histories, name: str, dt: float, n_steps: int) -> PassResult:
    sc, lay, base = setup.scenario, setup.track.layout, setup.base
    design_idx = np.flatnonzero(lay.in_design)
    idx = setup.monitor_index
    t = dt * np.arange(1, n_steps + 1)
    xw = hist.wheel_x
    x_first, x_last = lay.x[design_idx[[0, -1]]]
    travelled = sc.speed * t >= setup.options.margin
    deck_x, deck_dof = deck_nodes(setup.track)
    evaluated = (xw >= x_first - 1e-9) & (xw <= x_last + 1e-9) & travelled[:, None]
    return PassResult(
        case=case_name(sc.design, sc.vehicle, sc.speed, sc.direction),
        algorithm=name,
        time_step=dt,
        static_wheel_load=setup.vehicle.static_wheel_load,
        time=t,
        wheel_x=xw,
        wheel_seat=np.interp(xw, lay.x, lay.number),
        force=hist.force,
        wheel_displacement=hist.wheel_displacement,
        wheel_acceleration=hist.wheel_acceleration,
        evaluated=evaluated,
        monitor_seats=np.array(setup.monitor_seats),
        sleeper_displacement=hist.sleeper - base.sleeper[idx],
        ballast_displacement=hist.ballast - base.ballast[idx],
        monitor_gap=base.gap[idx],
        rail_moment=hist.rail_moment,
        seat_number=lay.number[design_idx],
        seat_x=lay.x[design_idx],
        peak_contact_force=hist.peak_contact_force[design_idx],
        static_contact_force=base.contact_force[design_idx],
        static_gap=base.gap[design_idx],
        iterations=hist.iterations,
        deck_x=deck_x,
        deck_deflection=hist.deck_peak - base.u[deck_dof] if len(deck_dof) else np.zeros(0),
        peak_seat_force=hist.peak_seat_force[design_idx]
        if hist.peak_seat_force.size
        else np.zeros((0, 0)),
    )


def run_pass(
    sc: PassScenario,
    options: PassOptions = PassOptions(),
    progress: Callable[[int, int], None] | None = None,
    cache: dict | None = None,
) -> PassResult:
    """One train run: static start (Module I), integration, histories.

    Parameters
    ----------
    sc : design, vehicle, speed [m/s], direction, settlement and rail irregularity
    options : numerical choices (a deprecated ``irregularity`` of theirs is taken as the
        scenario's; given to both, the run is refused)
    progress : called with (steps done, steps) after every chunk of steps
    cache : a dict kept by the caller between runs over the same design with the same
        options; it holds the assembled track and vehicle, the static tangents'
        factorisations and the factorised implicit matrix. Settlement changes the gaps
        and, where it moves a fastening onto another branch of its curve, the reference
        slopes in that matrix; the matrix is then factorised afresh.

    Raises
    ------
    PassInputError
        Options or a scenario the run cannot take (the message names the field).
    DynamicsError
        A run that diverged or whose contact iteration failed (says when and where).
    ImplausibleResult
        A wheel-rail force that is not finite or above 20 static wheel loads.
    """
    sc, options = with_irregularity(sc, options)
    integ = _integrator(options)
    lumped = integ.lumped_mass if options.lumped_mass is None else bool(options.lumped_mass)
    setup = build_setup(sc, options, lumped, cache)
    plan = integ.prepare(setup)
    dt = _time_step(integ, setup, plan, options)
    n_steps = int(math.ceil(setup.distance / (sc.speed * dt)))
    _check_size(setup, n_steps, dt)
    if cache is None or cache.get("critical_speed_checked") != sc.speed:
        _check_critical_speed(setup)  # the track's structure, not its settlement
        if cache is not None:
            cache["critical_speed_checked"] = sc.speed
    log.info("%s: %d steps of %.3g s, %d DoFs", integ.name, n_steps, dt, setup.track.n_dof)
    hist = integ.run(
        setup,
        plan,
        dt,
        n_steps,
        (lambda i: progress(i, n_steps)) if progress else (lambda i: None),
        cache,
    )
    result = _result(setup, hist, integ.name, dt, n_steps)
    check_pass(result.force, result.static_wheel_load, result.time)
    return result
