"""What a train run is asked to do, and the frozen set-up every integrator reads.

Before the run, Module I brings track and vehicle to static equilibrium under
self-weight and the static wheel loads at the start position, so that no start-up
transient appears (:func:`build_setup`). The set-up is then fixed: the integrators
read it and never change it (its arrays are read-only).
"""

from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass, fields, is_dataclass, replace
from typing import Any

import numpy as np

from ..errors import InputError, NumericalError
from ..geometry.defects import WheelFlat, wheel_flat_profile
from ..model.design import Design
from ..model.limits import LIMITS, limit
from ..model.vehicle import Vehicle
from ..registry import RegistryError
from ..static.equilibrium import StaticState, loaded_equilibrium, self_weight_equilibrium
from ..static.newton import Factorisations
from ..track.assembly import (
    ELEMENTS_PER_BAY_RULE,
    RAIL_BEAMS,
    ModelOptions,
    TrackSystem,
    build_track,
    valid_elements_per_bay,
)
from ..track.critical_speed import decay_length
from ..track.layout import travel_sign
from ..vehicle.contact import hertz_deflection
from ..vehicle.model import VehicleModel, build_vehicle, vehicle_static_state
from .algorithms import INTEGRATORS, options_type, owners

__all__ = [
    "PassOptions",
    "PassScenario",
    "PassSetup",
    "FLAT_DEFAULTS",
    "check_number",
    "with_irregularity",
    "run_irregularity",
    "options_content",
    "DynamicsError",
    "PassInputError",
    "build_setup",
    "case_name",
    "boundary_seats_for_full_passage",
    "DEFAULT_MARGIN",
    "moving_window",
    "WAKE_DECAY_LENGTHS",
    "FLAT_STEPS",
    "FLAT_TIME_STEP",
    "flat_time_step",
]

log = logging.getLogger(__name__)

#: Default distance of the vehicle from the design track at start and end (§5.4) [m].
DEFAULT_MARGIN = 3.6


class DynamicsError(NumericalError):
    """A run that diverged or failed in contact; the message says when and where."""


#: Lowest cut-off of the modal rail [Hz]: the rail-on-pad resonance, a few hundred Hz,
#: must be among the modes (the dissertation takes 1000 Hz).
MIN_RAIL_MODES_HZ = 500.0


class PassInputError(InputError):
    """A run that cannot be set up as asked (the message names the field)."""


def check_number(
    obj, name: str, lo: float, hi: float, lo_open: bool = True, allow_none: bool = False
) -> None:
    """Refuse a field of ``obj`` that is not a number in ``(lo, hi]`` (``[lo, hi]``
    with ``lo_open=False``), naming the field.

    Raises
    ------
    PassInputError
        ``"name: must lie in (lo, hi] (got value)"``, or ``must be a number``.
    """
    v = getattr(obj, name)
    if v is None and allow_none:
        return
    if isinstance(v, bool) or not isinstance(v, (int, float, np.number)):
        raise PassInputError(f"{name}: must be a number (got {v!r})")
    if not (math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi):
        raise PassInputError(
            f"{name}: must lie in {'(' if lo_open else '['}{lo:g}, {hi:g}] (got {v!r})"
        )


#: The built-in integrators' options with their defaults, as :class:`PassOptions` held
#: them flat before each integrator owned its own (Newmark's: ``rest_tolerance``,
#: ``wake_length``; Zhai's: ``safety``, ``rail_modes_hz``). Tables, recorded specs,
#: provenance and the cache and checkpoint keys still describe the options with them.
FLAT_DEFAULTS = {"safety": 0.7, "rest_tolerance": 1e-3, "wake_length": 20.0, "rail_modes_hz": None}
#: The options' names in the order the description of :meth:`PassOptions.__content__`
#: gives them (the order of the fields when they were all flat).
FLAT_ORDER = (
    "algorithm",
    "time_step",
    "elements_per_bay",
    "lumped_mass",
    "margin",
    "monitor_seats",
    "irregularity",
    "safety",
    "chunk",
    "rest_tolerance",
    "wake_length",
    "rail_modes_hz",
    "full_passage",
    "rail_beam",
    "wheel_flats",
)


def _changed(options) -> dict:
    """The fields of an options dataclass that differ from their defaults."""
    default = type(options)()
    return {
        f.name: getattr(options, f.name)
        for f in fields(options)
        if not _same(getattr(options, f.name), getattr(default, f.name))
    }


def _same(a, b) -> bool:
    return type(a) is type(b) and a == b


def _method_options(algorithm: str, method, given: dict):
    """The integrator's own options of :class:`PassOptions` (None: its defaults)."""
    if method is None and not given:
        return None
    try:
        cls = options_type(algorithm)
    except RegistryError:
        raise PassInputError(
            f"algorithm: unknown '{algorithm}'; known: {', '.join(INTEGRATORS)}"
        ) from None
    if method is not None and not (is_dataclass(method) and not isinstance(method, type)):
        raise PassInputError(f"method: must be the integrator's options (got {method!r})")
    if method is not None and (cls is None or not isinstance(method, cls)):
        given = _changed(method) | given  # another algorithm's (replace(..., algorithm=))
        method = None
    names = set() if cls is None else {f.name for f in fields(cls)}
    for name in sorted(set(given) - names):
        v = given[name]
        if name in FLAT_DEFAULTS and not isinstance(v, bool) and v == FLAT_DEFAULTS[name]:
            continue  # a built-in's option at its default: what a table of before holds
        owner = [a for a in owners(name) if a != algorithm]
        where = (
            f"an option of algorithm '{owner[0]}', not of"
            if owner
            else "not an option of algorithm"
        )
        own = f"its options: {', '.join(sorted(names))}" if names else "it has none of its own"
        raise PassInputError(f"{name}: {where} '{algorithm}' ({own}) (got {given[name]!r})")
    given = {k: v for k, v in given.items() if k in names}
    if cls is None or (method is None and not given):
        return None
    try:
        out = replace(method if method is not None else cls(), **given)
    except InputError:
        raise  # the plug-in named the field itself
    except (TypeError, ValueError) as exc:  # a value its class cannot take, e.g. a text
        shown = ", ".join(f"{k} = {v!r}" for k, v in sorted(given.items()))
        raise PassInputError(
            f"{', '.join(sorted(given))}: not taken by the options of algorithm "
            f"'{algorithm}' ({cls.__name__}; given {shown}): {exc}"
        ) from None
    return out if _changed(out) else None


@dataclass(frozen=True, init=False)
class PassOptions:
    """Numerical choices of a run.

    algorithm : a key of :data:`~tracktransition.dynamics.contract.INTEGRATORS`:
        "newmark" (algorithm 2) or "zhai" (algorithm 1)
    time_step : [s]; None: the integrator's default (Newmark 0.4 ms or 1/15 of the
        seat-passing period, whichever is smaller, for accuracy; Zhai ``safety`` times
        its stability limit)
    elements_per_bay : rail elements between two seats; with the default 1 the rail's
        pinned-pinned frequency comes out 11 % high (one cubic element with consistent
        mass gives 10.95 against pi^2 = 9.87 for the bay's first mode), 2 brings it within
        1 %; below about 500 Hz the choice does not matter
    lumped_mass : HRZ-lumped rail mass; None: the integrator's choice (lumped for
        Zhai, whose stability limit it raises about sixfold; consistent, eq. 26, for
        Newmark)
    margin : distance of the rear wheel before the first design seat at the start and
        of the leading wheel beyond the last at the end [m]
    monitor_seats : seat numbers with sleeper, ballast and rail-moment histories;
        None: the middle seat of every section
    irregularity : deprecated (a :class:`DeprecationWarning`): the rail irregularity
        is an input of the run (:attr:`PassScenario.irregularity`, the specs'
        ``irregularity``); given here, :func:`~tracktransition.dynamics.run.run_pass`
        takes it as the scenario's
    chunk : steps per kernel call (progress granularity)
    rail_beam : the main rail's beam theory, one of
        :data:`~tracktransition.track.assembly.RAIL_BEAMS`: the dissertation's
        "euler-bernoulli", or "timoshenko" (shear and rotary inertia; Newmark with the
        consistent mass only)
    wheel_flats : flats on the vehicle's wheels
        (:class:`~tracktransition.geometry.defects.WheelFlat`); with any, the default
        time step is at most :func:`flat_time_step`
    full_passage : every wheel passes every design seat: the run starts with the
        leading wheel ``margin`` before the first seat and ends with the rear wheel
        ``margin`` beyond the last (the long-term loop needs this, so that each seat
        takes one load cycle per axle); False: the rear wheel starts and the leading
        wheel ends ``margin`` outside the design (§5.4)
    method : the integrator's own options, an instance of the class its factory
        declares (:func:`~tracktransition.dynamics.algorithms.takes`:
        :class:`~tracktransition.dynamics.newmark.NewmarkOptions`,
        :class:`~tracktransition.dynamics.zhai.ZhaiOptions`); None: its defaults
        (:attr:`integrator_options`)
    **flat : the integrator's options by name, as before they were its own
        (``PassOptions(rest_tolerance=1e-4)``, ``PassOptions(algorithm="zhai",
        safety=0.5)``): they update ``method``. One of another algorithm's is refused,
        naming it; a built-in's at its default is taken as not given (tables written
        before carry every built-in's). ``options.rest_tolerance`` and the like read
        them back (the default where the algorithm has no such option).
    """

    algorithm: str = "newmark"
    time_step: float | None = None
    elements_per_bay: int = 1
    lumped_mass: bool | None = None
    margin: float = DEFAULT_MARGIN
    monitor_seats: tuple[int, ...] | None = None
    irregularity: tuple[np.ndarray, np.ndarray] | None = None
    chunk: int = 2000
    full_passage: bool = False
    rail_beam: str = "euler-bernoulli"
    wheel_flats: tuple[WheelFlat, ...] = ()
    method: Any = None

    def __init__(
        self,
        algorithm: str = "newmark",
        time_step: float | None = None,
        elements_per_bay: int = 1,
        lumped_mass: bool | None = None,
        margin: float = DEFAULT_MARGIN,
        monitor_seats: tuple[int, ...] | None = None,
        irregularity: tuple[np.ndarray, np.ndarray] | None = None,
        chunk: int = 2000,
        full_passage: bool = False,
        rail_beam: str = "euler-bernoulli",
        wheel_flats: tuple[WheelFlat, ...] = (),
        method: Any = None,
        **flat: Any,
    ):
        if irregularity is not None:
            warnings.warn(
                "PassOptions(irregularity=...) is deprecated: give the rail irregularity to "
                "the run (PassScenario.irregularity, a spec's or a run function's "
                "irregularity)",
                DeprecationWarning,
                stacklevel=2,
            )
        values = dict(
            algorithm=algorithm,
            time_step=time_step,
            elements_per_bay=elements_per_bay,
            lumped_mass=lumped_mass,
            margin=margin,
            monitor_seats=monitor_seats,
            irregularity=irregularity,
            chunk=chunk,
            full_passage=full_passage,
            rail_beam=rail_beam,
            wheel_flats=wheel_flats,
        )
        for name, value in values.items():
            object.__setattr__(self, name, value)
        object.__setattr__(self, "method", _method_options(algorithm, method, flat))
        self._check()

    @classmethod
    def _with(cls, options: PassOptions, **changes: Any) -> PassOptions:
        """A copy of checked ``options`` with ``changes`` to its fields, made without the
        constructor: no check again and no warning (the description of a run's
        irregularity, :func:`options_content`)."""
        out = object.__new__(cls)
        out.__dict__.update(options.__dict__, **changes)
        return out

    def __getattr__(self, name: str):
        # the flat names of before (options.rest_tolerance): only reached for a name
        # that is not a field
        if name in FLAT_DEFAULTS:
            method = self.__dict__.get("method")
            return getattr(method, name, FLAT_DEFAULTS[name])
        raise AttributeError(f"'PassOptions' object has no attribute {name!r}")

    @property
    def integrator_options(self):
        """The integrator's own options: :attr:`method`, or the defaults of the class its
        factory declares; None for a factory that declares none."""
        if self.method is not None:
            return self.method
        cls = options_type(self.algorithm)
        return None if cls is None else cls()

    @classmethod
    def table_names(cls, table: dict) -> tuple[str, ...]:
        """The names a table of the options may give: :data:`FLAT_ORDER` and the fields
        of the options class of its ``algorithm`` (none for an unknown one)."""
        try:
            own = options_type(table.get("algorithm", "newmark"))
        except (RegistryError, TypeError):
            own = None
        return (
            FLAT_ORDER + tuple(f.name for f in fields(own) if f.name not in FLAT_ORDER)
            if own
            else FLAT_ORDER
        )

    def __content__(self) -> dict:
        """The options as one flat table, in the order of :data:`FLAT_ORDER` (then a
        plug-in integrator's own options): what tables, recorded specs, provenance and
        the cache and checkpoint keys describe, so that they read as before."""
        own = (
            {}
            if self.method is None
            else {f.name: getattr(self.method, f.name) for f in fields(self.method)}
        )
        merged = {
            n: own.get(n, FLAT_DEFAULTS[n]) if n in FLAT_DEFAULTS else getattr(self, n)
            for n in FLAT_ORDER
        }
        return merged | {k: v for k, v in own.items() if k not in merged}

    def _check(self) -> None:
        def bad(name, what):
            raise PassInputError(f"{name}: {what} (got {getattr(self, name)!r})")

        check_number(self, "time_step", 0.0, 0.01, allow_none=True)
        check_number(self, "margin", 0.0, 1e3, lo_open=False)
        if self.rail_beam not in RAIL_BEAMS:
            bad("rail_beam", f"must be one of {', '.join(RAIL_BEAMS)}")
        if self.rail_beam == "timoshenko" and (self.algorithm != "newmark" or self.lumped_mass):
            bad("rail_beam", "the Timoshenko rail runs with the Newmark method and its "
                "consistent mass only")  # fmt: skip
        if not isinstance(self.wheel_flats, tuple) or not all(
            isinstance(f, WheelFlat) for f in self.wheel_flats
        ):
            bad("wheel_flats", "must be a tuple of WheelFlat")
        if not valid_elements_per_bay(self.elements_per_bay):
            bad("elements_per_bay", ELEMENTS_PER_BAY_RULE)
        v = self.chunk
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= 10**7:
            bad("chunk", "must be a whole number from 1 to 10000000")


@dataclass(frozen=True)
class PassScenario:
    """A design, a vehicle, a speed [m/s] and a direction ('B' or 'S'), and optionally
    the ballast settlement per seat (boundary seats included) [m] and the rail
    irregularity profile (x [m], eta [m], downwards positive), which must cover the
    run."""

    design: Design
    vehicle: Vehicle
    speed: float
    direction: str = "B"
    settlement: np.ndarray | None = None
    irregularity: tuple[np.ndarray, np.ndarray] | None = None

    def __post_init__(self):
        if not (
            isinstance(self.speed, (int, float)) and math.isfinite(self.speed) and self.speed > 0
        ):
            raise PassInputError("speed: must be positive")
        if self.direction not in ("B", "S"):
            raise PassInputError(
                "direction: must be 'B' (start on the ballasted side) or 'S' "
                "(start on the ballastless side)"
            )


def run_irregularity(options: PassOptions, irregularity=None) -> tuple[PassOptions, Any]:
    """The options without the deprecated ``options.irregularity`` and the run's
    profile: ``irregularity``, else the options' (both unchanged when the options hold
    none).

    Parameters
    ----------
    options : the options
    irregularity : the run's profile (x [m], eta [m]); None: none

    Raises
    ------
    PassInputError
        When both hold one.
    """
    if options.irregularity is None:
        return options, irregularity
    if irregularity is not None:
        raise PassInputError(
            "irregularity: given twice, to the run and in its options; give it to the run "
            "only (the options' irregularity is deprecated)"
        )
    return replace(options, irregularity=None), options.irregularity


def with_irregularity(sc: PassScenario, options: PassOptions) -> tuple[PassScenario, PassOptions]:
    """The scenario with the irregularity of the deprecated ``options.irregularity``,
    and the options without it (both unchanged when the options hold none;
    :func:`run_irregularity`)."""
    if options.irregularity is None:
        return sc, options
    options, irr = run_irregularity(options, sc.irregularity)
    return replace(sc, irregularity=irr), options


def options_content(options: PassOptions, irregularity=None) -> PassOptions:
    """The options with the run's irregularity folded back in, as they were described
    (tables, provenance, cache and checkpoint keys) when the options held it; made
    without the options' constructor, so that the description of a run given its
    profile as it should be warns of nothing.

    Parameters
    ----------
    options : the options
    irregularity : the run's profile (x [m], eta [m]); None: the options' own
    """
    if irregularity is None:
        return options
    if options.irregularity is not None:
        raise PassInputError("irregularity: given twice, to the run and in its options")
    return PassOptions._with(options, irregularity=irregularity)


def case_name(design: Design, vehicle: Vehicle, speed: float, direction: str) -> str:
    """Table 5-1: vehicle - speed [km/h] - start side - intervention."""
    tag = {"standard": "S", "no-intervention": "N"}.get(design.name, design.name)
    return f"{vehicle.name}-{speed * 3.6:.0f}-{direction}-{tag}"


@dataclass(frozen=True)
class PassSetup:
    """Everything a train run needs, fixed before time stepping (SI units).

    Arrays per seat have the layout's length (boundary seats included); ``u0`` is the
    loaded static state of the track DoFs, ``base`` the self-weight state.
    """

    scenario: PassScenario
    options: PassOptions
    track: TrackSystem
    vehicle: VehicleModel
    sgn: int  #: +1 when the vehicle travels towards +x
    x_lead0: float  #: leading wheel at t = 0 [m]
    distance: float  #: travel of the leading wheel [m]
    wheel_x0: np.ndarray  #: wheel positions at t = 0 [m]
    base: StaticState  #: self-weight equilibrium (Module I)
    u0: np.ndarray  #: static equilibrium with the wheels at wheel_x0 [m, rad]
    uv0: np.ndarray  #: vehicle in that equilibrium [m, rad]
    gap: np.ndarray  #: support offset per seat (eq. 2) [m]
    irregularity: tuple[np.ndarray, np.ndarray]  #: (x [m], eta [m]); empty: none
    #: the wheels' own profiles (flats): rolled distance over one revolution [m] and
    #: each wheel's profile there (n_wheels, n) [m], down +; empty: none
    wheel_profile: tuple[np.ndarray, np.ndarray]
    monitor_seats: np.ndarray  #: seat numbers with histories
    monitor_index: np.ndarray  #: their array indices
    k_hertz: float  #: linearised Hertz stiffness at the static load [N/m]

    @property
    def speed(self) -> float:
        """[m/s]"""
        return float(self.scenario.speed)

    @property
    def n_wheels(self) -> int:
        return self.vehicle.n_wheels

    @property
    def seat_spacing(self) -> float:
        """Smallest seat spacing [m]."""
        return float(np.min(np.diff(self.track.layout.x)))

    def lead_x(self, step: int, dt: float) -> float:
        """Leading wheel after ``step`` steps of ``dt`` [m]."""
        return self.x_lead0 + self.sgn * self.speed * step * dt


def _geometry(
    track: TrackSystem, veh: VehicleModel, sc: PassScenario, margin: float, full: bool = False
):
    lay = track.layout
    x_first, x_last = lay.x[lay.in_design][[0, -1]]
    length = veh.length
    if length >= x_last - x_first:
        raise PassInputError(
            f"vehicle: '{sc.vehicle.name}' ({length:.1f} m between its outer "
            f"wheels) is longer than the track ({x_last - x_first:.1f} m)"
        )
    sgn = travel_sign(track.layout, sc.direction)
    extra = length if full else 0.0
    if sgn > 0:
        x_lead0, x_lead1 = x_first - margin + length - extra, x_last + margin + extra
    else:
        x_lead0, x_lead1 = x_last + margin - length + extra, x_first - margin - extra
    rear0 = x_lead0 - sgn * length
    for x, what in ((rear0, "start"), (x_lead1, "end")):
        if not (track.rail_x[0] + 0.5 <= x <= track.rail_x[-1] - 0.5):
            raise PassInputError(
                f"margin: a wheel at x = {x:.2f} m at the {what} lies off the modelled rail "
                f"[{track.rail_x[0]:.2f}, {track.rail_x[-1]:.2f}] m; add boundary_seats or "
                "reduce the margin"
            )
    return sgn, x_lead0, abs(x_lead1 - x_lead0)


def boundary_seats_for_full_passage(
    design: Design, vehicle: Vehicle, margin: float = DEFAULT_MARGIN
) -> int:
    """Boundary seats on each side that a ``full_passage`` run of this vehicle needs."""
    length = build_vehicle(vehicle).length
    spacing = min(design.sections[0].seat_spacing, design.sections[-1].seat_spacing)
    return max(design.boundary_seats, int(math.ceil((margin + length + 0.6) / spacing)) + 1)


def _irr(irr, x):
    if irr is None or len(irr[0]) == 0:
        return 0.0
    return float(np.interp(x, irr[0], irr[1]))


def _static_start(
    track: TrackSystem,
    veh: VehicleModel,
    sc: PassScenario,
    wheel_x,
    irr,
    factors=None,
    wheel_eta: np.ndarray | None = None,
):
    if factors is None:  # the loaded state starts with the self-weight state's tangent
        factors = Factorisations()
    base = self_weight_equilibrium(track, sc.settlement, cache=factors)
    w = veh.static_wheel_load
    st = loaded_equilibrium(track, base, [(x, w) for x in wheel_x], cache=factors)
    eta = np.array([_irr(irr, x) for x in wheel_x])
    if wheel_eta is not None:  # each wheel's own profile where it stands (rolled 0)
        eta = eta + wheel_eta
    uw = (
        np.array([track.rail_deflection(st.u, x, w) for x in wheel_x])
        + eta
        + hertz_deflection(w, veh.hertz_g)
    )
    uv, p = vehicle_static_state(veh, uw)
    if not np.allclose(p, w, rtol=1e-6):
        raise DynamicsError(f"vehicle: static wheel loads {p} differ from {w:.1f} N")
    return st, uv, base


def _check_irregularity(
    irregularity, veh: VehicleModel, sgn: int, x_lead0: float, distance: float
) -> tuple[np.ndarray, np.ndarray]:
    if irregularity is None:
        return np.zeros(0), np.zeros(0)
    ends = [x_lead0, x_lead0 + sgn * distance]
    need = (min(ends) - veh.length * (sgn > 0), max(ends) + veh.length * (sgn < 0))
    xi = np.asarray(irregularity[0])
    if xi.size < 2 or xi[0] > need[0] + 1e-9 or xi[-1] < need[1] - 1e-9:
        have = f"{xi[0]:.2f} to {xi[-1]:.2f} m" if xi.size else "nothing"
        raise PassInputError(
            f"irregularity: the profile covers {have}, shorter than the "
            f"run, whose wheels travel from {need[0]:.2f} to {need[1]:.2f} m"
        )
    return np.array(irregularity[0], float), np.array(irregularity[1], float)


def _wheel_profile(
    options: PassOptions, track: TrackSystem, sc: PassScenario, sgn: int, wheel_x0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The wheels' profiles over one revolution in the rolled distance from the start
    (:func:`~tracktransition.geometry.defects.wheel_flat_profile`); empty without flats."""
    flats = options.wheel_flats
    if not flats:
        return np.zeros(0), np.zeros((0, 0))
    lay = track.layout
    xs = lay.x[lay.in_design]
    centre = 0.5 * (xs[0] + xs[-1])
    circumference = 2.0 * math.pi * sc.vehicle.wheel_radius
    n = len(wheel_x0)
    middle = []
    for f in flats:
        x = centre if f.position is None else f.position
        middle.append(sgn * (x - wheel_x0[f.wheel]) if f.wheel < n else 0.0)
    try:
        return wheel_flat_profile(flats, n, circumference, middle)
    except InputError as exc:
        raise PassInputError(str(exc)) from None


def _monitors(track: TrackSystem, design: Design, seats) -> tuple[np.ndarray, np.ndarray]:
    """Monitored seat numbers (default: the middle seat of every section), indices."""
    lay = track.layout
    design_idx = np.flatnonzero(lay.in_design)
    if seats is not None:
        numbers = np.asarray(seats, int)
        design_numbers = lay.number[design_idx]
        outside = [int(m) for m in numbers if m not in design_numbers]
        if outside:
            raise PassInputError(
                f"monitor_seats: seat {outside[0]} is not a seat of the design (its seats are "
                f"numbered {int(design_numbers.min())} to {int(design_numbers.max())})"
            )
    else:
        numbers = np.array(
            [
                lay.number[design_idx[lay.section[design_idx] == s]][
                    (lay.section[design_idx] == s).sum() // 2
                ]
                for s in range(len(design.sections))
            ]
        )
    return numbers, np.array([lay.seat_index(int(m)) for m in numbers], int)


def _frozen(*arrays: np.ndarray) -> None:
    for a in arrays:
        a.flags.writeable = False


#: Largest number of degrees of freedom of a dynamic track model
#: (``TRACKTRANSITION_MAX_DOF``) [-]; the standard design has about 1 100.
DEFAULT_MAX_DOF = int(LIMITS["dof"].default)


def max_dof() -> int:
    """The DoF limit: ``TRACKTRANSITION_MAX_DOF`` if set, else :data:`DEFAULT_MAX_DOF`."""
    return int(limit("dof"))


def _check_dof(design: Design, elements_per_bay: int) -> None:
    """Refuse a model whose DoF estimate exceeds the limit, before it is assembled.

    Per rail seat: two per node of the rail and of an auxiliary rail (``elements_per_bay``
    nodes per bay each), the sleeper and the ballast mass: an upper estimate of the
    assembled count (the standard design: 1 446 against 1 106).
    """
    from ..track.layout import resolve_layout

    seats = resolve_layout(design).n
    estimate = seats * (4 * elements_per_bay + 2)
    if estimate > max_dof():
        raise PassInputError(
            f"elements_per_bay: the model would have about {estimate:,} degrees of freedom "
            f"({seats:,} rail seats, {elements_per_bay} elements per bay), more than the limit "
            f"of {max_dof():,} (TRACKTRANSITION_MAX_DOF); fewer elements per bay or a "
            "shorter design"
        )


def _models(sc: PassScenario, options: PassOptions, lumped_mass: bool, cache: dict | None):
    """The assembled track and the vehicle model, from ``cache`` when it holds them for
    this design, vehicle and discretisation (the train runs of a long-term run)."""
    key = (sc.design, sc.vehicle, options.elements_per_bay, lumped_mass, options.rail_beam)
    kept = cache.get("models") if cache is not None else None
    if (
        kept is not None
        and kept[0][0] is key[0]
        and kept[0][1] is key[1]
        and kept[0][2:] == key[2:]
    ):
        return kept[1]
    _check_dof(sc.design, options.elements_per_bay)
    track = build_track(
        sc.design, ModelOptions(options.elements_per_bay, lumped_mass, options.rail_beam)
    )
    models = track, build_vehicle(sc.vehicle, sc.design.gravity)
    if cache is not None:
        cache["models"] = (key, models)
        cache["static"] = Factorisations()  # tangents of this track only
    return models


def build_setup(
    sc: PassScenario, options: PassOptions, lumped_mass: bool, cache: dict | None = None
) -> PassSetup:
    """Track and vehicle in static equilibrium at the start position (Module I).

    Parameters
    ----------
    sc : design, vehicle, speed, direction, settlement and irregularity
    options : numerical choices (a deprecated ``irregularity`` of theirs is taken as
        the scenario's: :func:`with_irregularity`)
    lumped_mass : lumped (True) or consistent rail mass
    cache : a dict kept between runs over the same design and vehicle (see
        :func:`~tracktransition.dynamics.run.run_pass`): the assembled track, the
        vehicle model and the static tangents' factorisations by contact state

    Raises
    ------
    PassInputError
        A vehicle longer than the track, wheels off the modelled rail, a profile
        shorter than the run, an unknown monitored seat.
    """
    track, veh = _models(sc, options, lumped_mass, cache)
    sgn, x_lead0, distance = _geometry(track, veh, sc, options.margin, options.full_passage)
    sc, options = with_irregularity(sc, options)
    irr = _check_irregularity(sc.irregularity, veh, sgn, x_lead0, distance)
    wheel_x0 = x_lead0 - sgn * veh.wheel_offset
    roll = _wheel_profile(options, track, sc, sgn, wheel_x0)
    factors = cache.get("static") if cache is not None else None
    start_eta = roll[1][:, 0] if roll[0].size else None  # each wheel's own, rolled 0
    st, uv0, base = _static_start(track, veh, sc, wheel_x0, sc.irregularity, factors, start_eta)
    w = veh.static_wheel_load
    numbers, index = _monitors(track, sc.design, options.monitor_seats)
    setup = PassSetup(
        scenario=sc,
        options=options,
        track=track,
        vehicle=veh,
        sgn=sgn,
        x_lead0=x_lead0,
        distance=distance,
        wheel_x0=wheel_x0,
        base=base,
        u0=st.u,
        uv0=uv0,
        gap=st.gap_input.astype(float),
        irregularity=irr,
        wheel_profile=roll,
        monitor_seats=numbers,
        monitor_index=index,
        k_hertz=1.5 * w / hertz_deflection(w, veh.hertz_g),
    )
    _frozen(
        setup.wheel_x0,
        setup.u0,
        setup.uv0,
        setup.gap,
        *setup.irregularity,
        *setup.wheel_profile,
        setup.monitor_seats,
        setup.monitor_index,
    )
    return setup


#: The moving window of the Newmark solver holds at least this many decay lengths of the
#: track's moving-load response on each side of the wheels [-]: exp(-7) < 1e-3.
WAKE_DECAY_LENGTHS = 7.0


def moving_window(setup: PassSetup, wake_length: float) -> float:
    """The window of the Newmark solver: ``wake_length``, lengthened where the track's
    response to the moving train decays more slowly [m].

    The decay length (:func:`~tracktransition.track.critical_speed.decay_length`, the
    slowest design seat) is a fraction of a seat bay's metres below the critical speed,
    so the default 20 m holds it many times over; near and above the critical speed a
    lightly damped track carries waves far behind the train, which a short window
    would cut off. The window then reaches :data:`WAKE_DECAY_LENGTHS` decay lengths
    (at most the whole track: an undamped wave train does not decay).

    Parameters
    ----------
    setup : the run
    wake_length : the window asked for [m]
    """
    lay = setup.track.layout
    seats = np.flatnonzero(lay.in_design)
    rail = setup.scenario.design.rail
    need = WAKE_DECAY_LENGTHS * decay_length(
        lay, seats, setup.track.rail_ei, rail.mass_per_length, setup.speed
    )
    if need <= wake_length:
        return wake_length
    whole = float(lay.x[-1] - lay.x[0])
    log.info("moving window lengthened from %.1f m to %.1f m (decay length %.1f m)",
             wake_length, min(need, whole), need / WAKE_DECAY_LENGTHS)  # fmt: skip
    return min(need, whole)


#: Time steps over the shortest wheel flat that the default step gives at least [-].
FLAT_STEPS = 40
#: Largest default time step of a run with a wheel flat [s]: the impact where the wheel
#: lands on the flat's far edge rings at the wheel-on-rail (P1) frequency, a kilohertz
#: or more, which the dipped joint's closed-form test resolves with this step.
FLAT_TIME_STEP = 0.05e-3


def flat_time_step(setup: PassSetup) -> float:
    """The largest default time step of a run with wheel flats, inf without [s]:
    :data:`FLAT_TIME_STEP`, and :data:`FLAT_STEPS` steps over the shortest flat."""
    flats = setup.options.wheel_flats
    if not flats:
        return math.inf
    return min(FLAT_TIME_STEP, min(f.length for f in flats) / setup.speed / FLAT_STEPS)
