"""The long-term loop of Fig. 2-2 / Fig. 6-2 (§6.2.1).

Module I with the current settlement (gaps, unloaded geometry), Module II (one train
run over the whole design; one load cycle per axle, its load the axle's peak
sleeper-ballast force), Module III (a settlement law, :mod:`tracktransition.settlement`),
Module IV (the evaluation of each state: gaps, dynamic factor, SR values and when each
SR level is first exceeded). The loop itself has no branch on how it steps or
maintains; after the first train run it repeats, to the traffic:

1. ask the maintenance plan (:class:`~.maintenance.MaintenancePlan`) whether work is
   due at the last state, and if so have it carried out (tamping, by the built-in
   :class:`~.maintenance.TampingPlan` of a :class:`~.maintenance.MaintenancePolicy`);
   a new maintenance cycle starts there, and the rule is told (``restart``);
2. cap the step at the plan's next scheduled work and at the next survey (``stops``);
3. have the re-evaluation rule (:class:`~.rules.ReevaluationRule`, chosen by
   ``LongTermOptions.reevaluation`` from :data:`~.rules.REEVALUATION_RULES`) make one
   accepted step: the settlement grows under the loads of the last train run, and a
   train run at the state reached is recorded. The built-in rules are "controlled"
   (the default, :mod:`~.controlled`: the loads carried forward with the track's
   linear response to settlement, the step following an estimate of its error, as an
   ODE solver chooses its step) and "literal" (§6.2.1 as written: the loads held
   until the largest settlement increment since the last run reaches delta_s). The
   rule is built with the plan's triggers, whose crossings it may resolve.

A traffic mix (:mod:`~.traffic`) runs one train run per member at each state, every
member's axles entering the load histories with its share; the line member's run is
the state recorded. Every re-evaluation can be handed to a checkpoint store, whose key
hashes the inputs' content, and ``resume`` continues from it with the same result as an
uninterrupted run (the rule's learnt state travels in it); the loop itself writes no
file. A run may also start from a settled state (:class:`LoopStart`: a
measured track's settlement and load history at its last survey) instead of a new track.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Protocol

import numpy as np

from .._version import __version__
from ..digest import canonical
from ..dynamics.run import PassResult, run_pass
from ..dynamics.setup import (
    DynamicsError,
    PassOptions,
    PassScenario,
    boundary_seats_for_full_passage,
    case_name,
    options_content,
    run_irregularity,
)
from ..errors import InputError, TrackTransitionError
from ..evaluation.components import ComponentLoads, component_loads
from ..evaluation.en13848 import d1_figures
from ..evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds
from ..evaluation.quality import (
    chord_versine,
    first_exceedance,
    sr_profile,
    unsupported_sleepers,
)
from ..evaluation.summaries import LongTermSummary, MemberSummary, MixLongTermSummary
from ..evaluation.transition import layer_figures, transition_figures
from ..evaluation.wheel_rail import pass_summary
from ..model.design import Design, fingerprint
from ..model.limits import LIMITS
from ..model.vehicle import Vehicle
from ..plausibility import check_longterm
from ..settlement.contract import SettlementLaw, default_law
from ..static.newton import StaticConvergenceError
from ..track.layout import SeatLayout, continue_into_boundary, resolve_layout
from ..track.load_spread import bedding_column
from ..units import AXLE_LOAD_TONNES
from .maintenance import (
    NEVER,
    MaintenanceError,
    MaintenancePolicy,
    TampingPlan,
    Triggers,
    events_from_arrays,
    events_to_arrays,
)
from .rules import REEVALUATION_RULES, ReevaluationRule
from .traffic import MixRun, TrafficMix, axles_of

__all__ = [
    "LongTermOptions",
    "LongTermResult",
    "Checkpoint",
    "CheckpointStore",
    "CheckpointError",
    "check_checkpoint",
    "LoopStart",
    "LastCheckpoint",
    "MaintenanceError",
    "run_longterm",
    "settling_seats",
    "require_settling_seats",
    "module_iv",
    "HISTORY",
    "MEMBER_HISTORY",
    "RULES",
]

log = logging.getLogger(__name__)

#: What the result records per re-evaluation: scalars, then profiles along the design.
HISTORY = (
    "traffic",
    "max_settlement",
    "max_gap",
    "unsupported",
    "dynamic_factor",
    "cv",
    "max_sr",
    "settlement",
    "gap",
    "force",
    "level",
    "versine",
)

#: What a run with a traffic mix records per re-evaluation for every member (one value
#: per member): the dynamic factor [%], the CV [%] and the largest SR [m] of its run.
MEMBER_HISTORY = ("member_dynamic_factor", "member_cv", "member_max_sr")


class CheckpointError(TrackTransitionError, ValueError):
    """A checkpoint that cannot be read or belongs to other inputs."""


#: The smallest settlement steps and tolerances of the loop [m]: below them the train
#: runs (one per step or more) grow without bound; 0.01 mm is a twentieth of §6.2.1's
#: 0.2 mm, 0.001 mm a twentieth of the default tolerance.
SMALLEST_STEPS = {"delta_s": 1e-5, "tolerance": 1e-6, "substep": 1e-6, "max_step": 1e-5}

#: The built-in re-evaluation rules (:data:`~.rules.REEVALUATION_RULES` holds every
#: rule); "settlement" is the older name of "literal".
RULES = ("controlled", "literal")


@dataclass(frozen=True)
class LongTermOptions:
    """Loop parameters (§6.2.1).

    Parameters
    ----------
    traffic_axles : traffic to run [axle loads]
    delta_s : "literal": the settlement step between train runs; "controlled": the
        first step [m]
    max_reevaluations : limit of train runs after the first [-]
    stop_at : end the run early once the largest SR value exceeds this threshold of
        Table 6-3 ("SR_A", "SR_100" or "SR_lim"): the maintenance point (§6.5.1)
    reevaluation : "controlled" (default): the loads of each train run are carried
        forward with the track's linear response to settlement, the step between
        runs follows an estimate of its error (:mod:`~.controlled`); "literal": a new
        train run whenever the largest settlement increment since the last reaches
        delta_s (§6.2.1 read literally; "settlement" is accepted for it); or another
        rule registered in :data:`~.rules.REEVALUATION_RULES`
    tolerance : "controlled": local error of the settlement accepted per step [m]
    substep : "controlled": settlement step of the integration between train runs [m]
    max_step : "controlled": largest settlement step between train runs [m]

    Raises
    ------
    ValueError
        For a value out of its range, naming the field.
    """

    traffic_axles: float = 4.1e6
    delta_s: float = 0.2e-3
    max_reevaluations: int = int(LIMITS["reevaluations"].default)
    stop_at: str | None = None
    reevaluation: str = "controlled"
    tolerance: float = 0.02e-3
    substep: float = 0.02e-3
    max_step: float = 2e-3

    def __post_init__(self):
        if self.reevaluation == "settlement":
            object.__setattr__(self, "reevaluation", "literal")
        if not (self.traffic_axles > 0 and math.isfinite(self.traffic_axles)):
            raise ValueError("traffic: must be positive and finite")
        for name in ("delta_s", "tolerance", "substep", "max_step"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name}: must be finite")
        for name in ("delta_s", "tolerance", "substep", "max_step"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be positive")
        for name, low in SMALLEST_STEPS.items():
            if getattr(self, name) < low:
                raise ValueError(
                    f"{name}: {getattr(self, name) * 1e3:.3g} mm is below {low * 1e3:g} mm, the "
                    "smallest step this tool takes (each step costs a train run or more; "
                    "§6.2.1 uses 0.2 mm)"
                )
        if self.stop_at is not None and self.stop_at not in SR_THRESHOLD_NAMES:
            *rest, last = SR_THRESHOLD_NAMES
            raise ValueError(f"stop_at: must be {', '.join(rest)} or {last}")
        if self.reevaluation not in REEVALUATION_RULES:
            *rest, last = (repr(n) for n in REEVALUATION_RULES)
            raise ValueError(f"reevaluation: must be {', '.join(rest)} or {last}")
        top = int(LIMITS["reevaluations"].default)
        if not (isinstance(self.max_reevaluations, int) and 1 <= self.max_reevaluations <= top):
            raise ValueError(f"max_reevaluations: must be a whole number from 1 to {top}")


@dataclass
class LongTermResult:
    """History (one entry per re-evaluation, plus the final state) and profiles."""

    case: str
    seat_number: np.ndarray
    seat_x: np.ndarray
    law: str = ""  # the law, as canonical JSON
    direction: str = ""  # the start side: 'B' (ballasted) or 'S' (ballastless)
    traffic: list = field(default_factory=list)  # axle loads
    max_settlement: list = field(default_factory=list)  # [m]
    max_gap: list = field(default_factory=list)  # [m]
    unsupported: list = field(default_factory=list)
    dynamic_factor: list = field(default_factory=list)  # [%]
    cv: list = field(default_factory=list)  # [%]
    max_sr: list = field(default_factory=list)  # [m]
    settlement: list = field(default_factory=list)  # profiles [m]
    gap: list = field(default_factory=list)
    force: list = field(default_factory=list)  # max wheel-rail force near seat [N]
    level: list = field(default_factory=list)  # loaded level [m]
    versine: list = field(default_factory=list)  # [m]
    thresholds: dict = field(default_factory=dict)  # [m]
    completed: bool = False
    rejected: int = 0  # train runs the re-evaluation rule discarded
    events: list = field(default_factory=list)  # MaintenanceEvent, in order
    settles: np.ndarray | None = None  # per design seat: True where the ballast settles
    # a run given a traffic mix (empty without one): the members and their histories
    mix: TrafficMix | None = None  # as run (members of the same train run merged)
    member_thresholds: list = field(default_factory=list)  # per member, at its speed [m]
    member_dynamic_factor: list = field(default_factory=list)  # per entry, per member [%]
    member_cv: list = field(default_factory=list)  # [%]
    member_max_sr: list = field(default_factory=list)  # [m]
    #: profiles of each layer of a law that settles several in series (SettlementLaw.parts),
    #: one per entry of the history, per design seat [m]; empty for a law of one layer
    parts: dict = field(default_factory=dict)
    #: the component loads of the last train run (evaluation.components); None: not known
    components: ComponentLoads | None = None

    def member_summaries(self) -> tuple[MemberSummary, ...]:
        """Each member's share, speed and last dynamic factor, CV and SR, and when its
        SR first exceeded each threshold of Table 6-3 at its speed (a run with a mix)."""
        mix = self.mix
        if mix is None:
            return ()
        out = []
        shares = mix.axle_shares()
        sr = np.asarray(self.member_max_sr, float)
        for i, m in enumerate(mix.members):
            figures = {}
            for name, thr in self.member_thresholds[i].items():
                t = first_exceedance(self.traffic, list(sr[:, i]), thr)
                figures[f"{name}_exceeded_at_mgt"] = (
                    None if t is None else t * AXLE_LOAD_TONNES / 1e6
                )
                figures[f"{name}_mm"] = float(thr * 1e3)
            out.append(MemberSummary(
                member=m.label, vehicle=m.vehicle.name, speed_kmh=m.speed * 3.6,
                direction=m.direction, axle_share=shares[i], line=i == mix.line_index,
                dynamic_factor_percent=float(self.member_dynamic_factor[-1][i]),
                cv_percent=float(self.member_cv[-1][i]),
                max_sr_mm=float(sr[-1, i] * 1e3), **figures,
            ))  # fmt: skip
        return tuple(out)

    @property
    def reevaluations(self) -> int:
        """Number of train runs after the first [-]."""
        return max(0, len(self.traffic) - 1)

    def summary(self, traffic_rate: float | None = None) -> LongTermSummary:
        """The state after the traffic, the SR thresholds and when each was first
        exceeded, the transition's figures (:mod:`~tracktransition.evaluation.transition`).

        Parameters
        ----------
        traffic_rate : traffic per year [axle loads/year], for the traffic and the
            figuress in years; None: not in years
        """
        figures: dict[str, Any] = {}
        for name, thr in self.thresholds.items():
            t = first_exceedance(self.traffic, self.max_sr, thr)
            figures[f"{name}_exceeded_at_axle_loads"] = t
            figures[f"{name}_exceeded_at_mgt"] = None if t is None else t * AXLE_LOAD_TONNES / 1e6
            figures[f"{name}_mm"] = float(thr * 1e3)
            if traffic_rate:
                figures[f"{name}_exceeded_at_years"] = None if t is None else t / traffic_rate
        if traffic_rate:
            figures["traffic_rate_mgt_per_year"] = traffic_rate * AXLE_LOAD_TONNES / 1e6
            figures["years"] = float(self.traffic[-1] / traffic_rate)
        if self.settlement:
            last = (self.settlement[-1], self.settles, self.gap[-1], self.versine[-1])
            figures |= transition_figures(self.seat_x, *last, self.force[-1])
        if self.level:
            figures |= d1_figures(self.seat_x, self.level[-1])
        if self.parts:
            figures |= layer_figures(self.seat_x, self.parts)
        cls = LongTermSummary
        if self.mix is not None:
            cls, figures["members"] = MixLongTermSummary, self.member_summaries()
        return cls(
            case=self.case,
            axle_loads=float(self.traffic[-1]),
            mgt=float(self.traffic[-1] * AXLE_LOAD_TONNES / 1e6),
            max_settlement_mm=float(self.max_settlement[-1] * 1e3),
            max_gap_mm=float(self.max_gap[-1] * 1e3),
            unsupported_sleepers=int(self.unsupported[-1]),
            dynamic_factor_percent=float(self.dynamic_factor[-1]),
            cv_percent=float(self.cv[-1]),
            max_sr_mm=float(self.max_sr[-1] * 1e3),
            reevaluations=self.reevaluations,
            completed=self.completed,
            **figures,
        )


@dataclass(frozen=True)
class Checkpoint:
    """The state of a long-term run after a re-evaluation: enough to resume it."""

    key: str  #: hash of the inputs (design, vehicle, options, law)
    law: str  #: the law as canonical JSON
    settlement: np.ndarray  #: per seat, boundary seats included [m]
    law_state: dict  #: the law's state as named arrays
    passes_done: int  #: train passes of the traffic so far [-]
    step: float  #: the current settlement step [m]
    history: dict  #: the result's histories (HISTORY) as arrays
    next_stop: float = math.inf  #: traffic the next step must not pass [axle loads]
    rule_state: dict = field(default_factory=dict)  #: the rule's learnt arrays
    events: dict = field(default_factory=dict)  #: the maintenance events as arrays
    cycle_start: float = 0.0  #: traffic of the last tamping (0: none yet) [axle loads]
    completed: bool = False  #: the run reached its traffic (nothing left to resume)


@dataclass(frozen=True)
class LoopStart:
    """A settled state a long-term run starts from instead of a new track.

    A measured track at its last survey (:mod:`tracktransition.assimilation`): the
    settlement of the design seats and the law's state (the load history the future
    settlement grows from), after ``traffic``. The run's first state is a train run over
    it at that traffic; the track counts as untamped since traffic zero.

    Attributes
    ----------
    traffic : traffic of the state [axle loads]
    settlement : per design seat [m]
    law_state : the law's state as named arrays (:meth:`SettlementLaw.to_arrays`)
    passes_done : train passes of the traffic so far [-]
    """

    traffic: float
    settlement: np.ndarray
    law_state: dict
    passes_done: int = 0

    @classmethod
    def of_checkpoint(cls, cp: Checkpoint) -> LoopStart:
        """The state of a run's last re-evaluation, from its checkpoint."""
        h = cp.history
        return cls(float(np.asarray(h["traffic"])[-1]), np.asarray(h["settlement"])[-1].copy(),
                   {k: np.asarray(v).copy() for k, v in cp.law_state.items()},
                   int(cp.passes_done))  # fmt: skip

    def digest(self) -> str:
        """A hash of the state's content (a part of the checkpoint key)."""
        h = hashlib.sha256(np.float64(self.traffic).tobytes())
        h.update(np.ascontiguousarray(self.settlement, float).tobytes())
        for k in sorted(self.law_state):
            h.update(k.encode())
            h.update(np.ascontiguousarray(self.law_state[k]).tobytes())
        return h.hexdigest()


class LastCheckpoint:
    """A checkpoint store that keeps the last checkpoint in memory (nothing to load)."""

    def __init__(self):
        self.checkpoint: Checkpoint | None = None

    def load(self) -> Checkpoint | None:
        """Nothing: a run kept here is never resumed."""
        return None

    def save(self, checkpoint: Checkpoint) -> None:
        """Keep the checkpoint.

        Parameters
        ----------
        checkpoint : the state after the latest re-evaluation
        """
        self.checkpoint = checkpoint


class CheckpointStore(Protocol):
    """Where a long-term run keeps its checkpoint (a file: :mod:`tracktransition.io`)."""

    def load(self) -> Checkpoint | None:
        """The stored checkpoint, None when there is none; CheckpointError if unreadable."""
        ...

    def save(self, checkpoint: Checkpoint) -> None:
        """Store a checkpoint so that it is either complete or absent.

        Parameters
        ----------
        checkpoint : the state after the latest re-evaluation
        """
        ...


#: History entries that may hold NaN: the force of a seat no wheel was evaluated over,
#: the versine of a seat beyond the chord's reach, the dynamic factor and CV of a run
#: without an evaluated wheel.
_MAY_BE_NAN = ("dynamic_factor", "cv", "force", "versine")


def _damaged(field_: str, problem: str) -> CheckpointError:
    return CheckpointError(f"the checkpoint is damaged: '{field_}' {problem}")


def _check_array(name: str, a, ndim: int, allow_nan: bool = False) -> np.ndarray:
    a = np.asarray(a)
    if a.ndim != ndim or not np.issubdtype(a.dtype, np.number):
        raise _damaged(name, f"has shape {a.shape} ({a.dtype}); expected {ndim} dimension(s)")
    bad = np.isinf(a) if allow_nan else ~np.isfinite(a)
    if bad.any():
        raise _damaged(name, f"holds {float(a[bad][0])} at {np.argwhere(bad)[0].tolist()}")
    return a


def _check_scalars(cp: Checkpoint) -> None:
    step, nxt, start = float(cp.step), float(cp.next_stop), float(cp.cycle_start)
    if not (math.isfinite(step) and step > 0):
        raise _damaged("step", f"is {step!r}; it must be a finite positive settlement step")
    if not (isinstance(cp.passes_done, (int, np.integer)) and cp.passes_done >= 0):
        raise _damaged("passes_done", f"is {cp.passes_done!r}; it must be a count >= 0")
    if math.isnan(nxt) or nxt <= 0:
        raise _damaged("next_stop", f"is {nxt!r}; it must be positive (or inf)")
    if not (math.isfinite(start) and start >= 0):
        raise _damaged("cycle_start", f"is {start!r}; it must be finite and >= 0")


def _check_history(history: dict, n_design: int | None) -> int:
    """The history's length after checking its entries agree; see check_checkpoint."""
    missing = [k for k in HISTORY if k not in history]
    if missing:
        raise _damaged(f"history_{missing[0]}", "is missing")
    lengths = {}
    for k in HISTORY:
        profile = k in ("settlement", "gap", "force", "level", "versine")
        a = _check_array(f"history_{k}", history[k], 2 if profile else 1, k in _MAY_BE_NAN)
        lengths[k] = a.shape[0]
        if profile and n_design is not None and a.shape[1] != n_design:
            raise _damaged(f"history_{k}", f"has {a.shape[1]} seats; this track has {n_design}")
    if len(set(lengths.values())) != 1 or lengths["traffic"] < 1:
        text = ", ".join(f"{k} {n}" for k, n in lengths.items())
        raise _damaged("history", f"entries have different lengths ({text})")
    t = np.asarray(history["traffic"], float)
    if t[0] < 0 or np.any(np.diff(t) < 0):
        raise _damaged("history_traffic", "does not grow from zero or more")
    s, g = np.asarray(history["settlement"], float), np.asarray(history["gap"], float)
    derived = {"max_settlement": s.max(axis=1, initial=-np.inf),
               "max_gap": g.max(axis=1, initial=-np.inf),
               "unsupported": [unsupported_sleepers(row) for row in g]}  # fmt: skip
    for k, v in derived.items():
        if s.shape[1] and not np.array_equal(np.asarray(history[k], float), v):
            raise _damaged(f"history_{k}", "does not agree with the profiles it is taken from")
    return lengths["traffic"]


def check_checkpoint(cp: Checkpoint, in_design: np.ndarray | None = None) -> None:
    """Check every field of a checkpoint before a run continues from it.

    The scalars are finite and in range (the step positive), every array has its
    dimensions and holds finite numbers (NaN only where a history may hold it), the
    histories have one length, and the settlement is that of the last re-evaluation.
    With ``in_design``, the settlement and the profiles also fit the track.

    Parameters
    ----------
    cp : the checkpoint
    in_design : which of the track's seats are design seats (boolean, one per seat);
        None: sizes are not checked against a track

    Raises
    ------
    CheckpointError
        Naming the first field that is damaged and how.
    """
    _check_scalars(cp)
    s = _check_array("settlement", cp.settlement, 1)
    n_design = None if in_design is None else int(np.count_nonzero(in_design))
    if in_design is not None and len(s) != len(in_design):
        raise _damaged("settlement", f"has {len(s)} seats; this track has {len(in_design)}")
    length = _check_history(cp.history, n_design)
    for k in MEMBER_HISTORY:
        if k in cp.history:
            a = _check_array(f"history_{k}", cp.history[k], 2, k != "member_max_sr")
            if a.shape[0] != length:
                raise _damaged(f"history_{k}", f"has {a.shape[0]} entries; the history {length}")
    last = np.asarray(cp.history["settlement"], float)[-1]
    own = s[in_design] if in_design is not None else None
    if own is not None and not np.array_equal(own, last):
        raise _damaged("settlement", "differs from the last re-evaluation's (history_settlement)")
    for group, arrays in (("law", cp.law_state), ("rule", cp.rule_state),
                          ("event", cp.events)):  # fmt: skip
        for k, v in arrays.items():
            a = np.asarray(v)
            _check_array(f"{group}_{k}", a, a.ndim, allow_nan=group == "event")
    if cp.events and len({len(np.asarray(v)) for v in cp.events.values()}) != 1:
        raise _damaged("event", "entries have different lengths")


def settling_seats(layout: SeatLayout) -> np.ndarray:
    """Indices of the design seats whose ballast settles (ballast, factor > 0).

    Parameters
    ----------
    layout : the per-seat properties of the track

    Returns
    -------
    index : array indices into the layout's seats [-]
    """
    return np.flatnonzero(layout.has_ballast & layout.in_design & (layout.settlement_factor > 0))


def require_settling_seats(design: Design) -> np.ndarray:
    """The design seats whose ballast settles; refuse a design without any.

    The long-term loop settles ballast only (§4): a design with no ballasted seat (a
    slab or spring support throughout, such as ``step-20-200``) or with all its
    ballast glued has nothing that settles, and its long-term result would be its first
    train run repeated. It is refused before any work, rather than run to a settlement
    of zero everywhere that a reader could take for a result.

    Parameters
    ----------
    design : the design

    Returns
    -------
    index : array indices of the settling seats into the layout's seats [-]

    Raises
    ------
    InputError
        When no seat of the design settles.
    """
    settles = settling_seats(resolve_layout(design))
    if settles.size == 0:
        raise InputError(
            f"design '{design.name}': no rail seat has ballast that settles (no ballasted "
            "section, or all its ballast glued), so there is no long-term behaviour to "
            "compute: the long-term analysis settles ballast only (§4); use `static` or "
            "`pass` for this design"
        )
    return settles


def module_iv(r: PassResult, settlement: np.ndarray, gap: np.ndarray, layout: SeatLayout) -> dict:
    """Module IV on one state: loaded level, chord versine, SR, forces, gaps.

    Parameters
    ----------
    r : the train run over the state
    settlement : per seat, boundary seats included [m]
    gap : open gap per seat, boundary seats included [m]
    layout : the per-seat properties of the track

    Returns
    -------
    values : one value of each :data:`HISTORY` entry but the traffic
    """
    d = layout.in_design
    xs = layout.x[d]
    lead = r.evaluated[:, 0]
    order = np.argsort(r.wheel_x[lead, 0])
    xw = r.wheel_x[lead, 0][order]
    lvl = np.interp(xs, xw, r.wheel_displacement[lead, 0][order])
    xv, m = chord_versine(xs, lvl)
    sr = sr_profile(xv, m)
    f = np.full(len(xs), np.nan)
    bins = np.searchsorted(xs, r.wheel_x[r.evaluated], side="left").clip(0, len(xs) - 1)
    np.fmax.at(f, bins, r.force[r.evaluated])
    s = pass_summary(r)
    return {
        "max_settlement": float(settlement[d].max()),
        "max_gap": float(gap[d].max()),
        "unsupported": unsupported_sleepers(gap[d]),
        "dynamic_factor": s.dynamic_factor_percent,
        "cv": s.cv_percent,
        "max_sr": float(sr.max()) if sr.size else 0.0,
        "settlement": settlement[d].copy(),
        "gap": gap[d].copy(),
        "force": f,
        "level": lvl,
        "versine": np.interp(xs, xv, m, left=np.nan, right=np.nan),
    }


def _input_key(
    design: Design,
    vehicle: Vehicle,
    speed: float,
    direction: str,
    pass_opt: PassOptions,
    opt: LongTermOptions,
    law: SettlementLaw,
    maintenance: MaintenancePolicy = NEVER,
    mix: TrafficMix | None = None,
    stops: tuple[float, ...] = (),
    start: LoopStart | None = None,
) -> str:
    """The checkpoint key: a hash of each input, ``design=1f3a...;vehicle=...``, so that
    a checkpoint of other inputs can say which input differs (:func:`_differing`).
    With a traffic mix, the vehicle, speed and side are its line member's, and the mix
    (:meth:`~.traffic.TrafficMix.describe`) is a part of its own.

    Options are hashed by their content (:func:`~tracktransition.digest.canonical`),
    never their repr: numpy shortens the repr of a long irregularity profile.
    """
    extra: dict[str, Any] = {}
    if maintenance != NEVER:
        extra["maintenance"] = _policy_key(maintenance)
    if mix is not None:
        extra["mix"] = mix.describe()
    if stops:  # a run with stops records other states: its checkpoint is another's
        extra["stops"] = sorted(map(float, stops))
    if start is not None:  # a run from a settled state is another's
        extra["start"] = start.digest()
    parts = extra | {
        "design": fingerprint(design),
        "vehicle": fingerprint(vehicle),
        "speed": speed,
        "direction": direction,
        "pass": canonical(pass_opt),
        "options": {k: v for k, v in asdict(opt).items() if k != "max_reevaluations"},
        "law": fingerprint(law),
        "version": __version__,
    }
    return ";".join(
        f"{k}={hashlib.sha256(json.dumps(v, sort_keys=True).encode()).hexdigest()[:16]}"
        for k, v in sorted(parts.items())
    )


def _policy_key(policy: MaintenancePolicy) -> dict:
    """The policy's content for the checkpoint key, without a D1 or D1 SD trigger it
    does not have (so that a policy of before those triggers keeps its key)."""
    out = canonical(policy)
    for name in ("d1_trigger", "d1_sd_trigger"):
        if getattr(policy, name) is None:
            out.pop(name)
    return out


#: What each part of the checkpoint key is, in the words of the command line.
_KEY_PARTS = {
    "design": "the design",
    "vehicle": "the vehicle (--vehicle)",
    "speed": "the speed (--speed)",
    "direction": "the start side (--direction)",
    "pass": "the train-run options (irregularity, time step)",
    "options": "the long-term options (--traffic, --rule, --delta-s, --tolerance)",
    "law": "the settlement law (--law, --n0, the design's settlement table)",
    "version": "the version of tracktransition",
    "maintenance": "the maintenance policy (--maintenance, --traffic-rate, the tamped extent)",
    "mix": "the traffic mix (--mix)",
    "stops": "the traffics of the surveys (assimilate)",
    "start": "the state the run starts from (--calibration)",
}


def _differing(old: str, new: str) -> str:
    """Which inputs of two checkpoint keys differ, in words ("" if it cannot tell)."""
    a, b = (dict(p.split("=", 1) for p in k.split(";") if "=" in p) for k in (old, new))
    if not a:  # a key of an older version: one hash of everything
        return ""
    names = [_KEY_PARTS.get(k, k) for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
    if len(names) == 1:
        return f"{names[0]} differs"
    return "; ".join(names[:-1]) + f" and {names[-1]} differ"


def _design_gap(r: PassResult, layout: SeatLayout) -> np.ndarray:
    """Open under-sleeper gap of every seat (boundary seats included) [m]."""
    gap = np.zeros(layout.n)
    gap[layout.in_design] = r.static_gap
    return gap


@dataclass
class _Loop:
    """The state the loop carries from one re-evaluation to the next."""

    settlement: np.ndarray
    law_state: object
    passes_done: int
    step: float
    next_stop: float = math.inf  #: traffic the next step must not pass [axle loads]
    rule_state: dict = field(default_factory=dict)  #: what the rule has learnt
    cycle_start: float = 0.0  #: traffic of the last tamping [axle loads]


def _restore(
    store: CheckpointStore,
    key: str,
    law: SettlementLaw,
    res: LongTermResult,
    bedding: np.ndarray,
    factor: np.ndarray,
    in_design: np.ndarray,
) -> _Loop | None:
    cp = store.load()
    if cp is None:
        return None
    if cp.key != key:
        which = _differing(str(cp.key), key)
        raise CheckpointError(
            f"{store}: the checkpoint belongs to other inputs: "
            + (
                f"{which} from the run that wrote it"
                if which
                else "the design, vehicle, speed, options, settlement law or version differ"
            )
            + "; give the inputs of that run, or --restart to start afresh"
        )
    try:
        check_checkpoint(cp, in_design)
    except CheckpointError as exc:
        raise CheckpointError(f"{store}: {exc}") from None
    try:
        state = law.from_arrays(cp.law_state, bedding, factor)
    except (ValueError, KeyError, IndexError, TypeError) as exc:
        raise CheckpointError(
            f"{store}: the checkpoint does not match this track ({exc})"
        ) from None
    if res.mix is not None:
        for k in MEMBER_HISTORY:
            a = cp.history.get(k)
            if a is None or a.shape != (len(cp.history["traffic"]), len(res.mix.members)):
                shape = None if a is None else a.shape
                raise CheckpointError(f"{store}: the checkpoint is damaged: 'history_{k}' "
                                      f"has shape {shape}")  # fmt: skip
            setattr(res, k, [row.copy() for row in a])
    for k in HISTORY:
        a = cp.history[k]
        setattr(
            res,
            k,
            [int(x) for x in a]
            if k == "unsupported"
            else [float(x) for x in a]
            if a.ndim == 1
            else [row.copy() for row in a],
        )
    parts = {k: a for k, a in cp.history.items() if k.startswith("part_")}
    res.parts = {k[5:]: [row.copy() for row in a] for k, a in parts.items()}
    try:
        res.events = events_from_arrays(cp.events)
    except (ValueError, KeyError, IndexError, TypeError) as exc:
        raise CheckpointError(f"{store}: the checkpoint's maintenance events are damaged "
                              f"({exc})") from None  # fmt: skip
    log.info("resumed at %.0f axle loads", res.traffic[-1])
    return _Loop(cp.settlement.copy(), state, cp.passes_done, cp.step, cp.next_stop,
                 cp.rule_state, cp.cycle_start)  # fmt: skip


def _recorded(res: LongTermResult) -> tuple[str, ...]:
    """The histories a result records: HISTORY, and MEMBER_HISTORY under a mix."""
    return HISTORY + (MEMBER_HISTORY if res.mix is not None else ())


def _checkpoint(
    key: str, law: SettlementLaw, res: LongTermResult, loop: _Loop, completed: bool = False
) -> Checkpoint:
    return Checkpoint(
        key=key,
        law=fingerprint(law),
        settlement=loop.settlement.copy(),
        law_state=law.to_arrays(loop.law_state),
        passes_done=loop.passes_done,
        step=loop.step,
        history={k: np.asarray(getattr(res, k), float) for k in _recorded(res)}
        | {f"part_{k}": np.asarray(v, float) for k, v in res.parts.items()},
        next_stop=loop.next_stop,
        rule_state=loop.rule_state,
        events=events_to_arrays(res.events) if res.events else {},
        cycle_start=loop.cycle_start,
        completed=completed,
    )


def run_longterm(
    design: Design,
    vehicle: Vehicle | None,
    speed: float | None,
    direction: str | None,
    opt: LongTermOptions = LongTermOptions(),
    pass_options: PassOptions = PassOptions(),
    law: SettlementLaw | None = None,
    store: CheckpointStore | None = None,
    resume: bool = False,
    progress: Callable[[float, float], None] | None = None,
    maintenance: MaintenancePolicy = NEVER,
    mix: TrafficMix | None = None,
    stops: tuple[float, ...] = (),
    start: LoopStart | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> LongTermResult:
    """Settlement, gaps and track quality after ``opt.traffic_axles`` axle loads.

    Each history entry is the state at its traffic, evaluated by a pass over the
    settled track; the loads of that pass drive the settlement until the next one.

    Parameters
    ----------
    design, vehicle : the track and the train (vehicle None with a mix)
    speed : train speed [m/s] (None with a mix)
    direction : "B" or "S" (start side; None with a mix)
    opt : loop parameters
    pass_options : numerical options of the train runs (``full_passage`` is set)
    law : the settlement law; None: the design's (``design.settlement``), else the
        default law (Varandas with its defaults)
    store : where each re-evaluation's checkpoint goes (None: nowhere)
    resume : continue from the checkpoint in ``store`` if there is one
    progress : called with (traffic done, traffic) [axle loads] at every re-evaluation
    maintenance : when and where the track is tamped (:mod:`~.maintenance`); the run
        carries on through every tamping to the traffic (default: never)
    mix : the traffic (:mod:`~.traffic`): one train run per member at every state,
        each member's axles in the load histories with its share, the line member's
        run recorded and every member's dynamic factor, CV and SR beside it
        (``member_*``); None: ``vehicle`` at ``speed`` from ``direction`` alone
    stops : traffics at which a re-evaluation is made whatever the rule, to the
        nearest train pass (the surveys of a measured track, :mod:`~tracktransition.
        assimilation`) [axle loads]; none by default
    start : the settled state to start from (:class:`LoopStart`), its traffic the
        history's first; a trigger it exceeds tamps it at once; None: a new track
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive); None: ``pass_options``' (deprecated there), else a smooth rail

    Raises
    ------
    CheckpointError
        A checkpoint of other inputs, or one that does not fit the track.
    MaintenanceError
        A policy that cannot work here: no settling sleeper in its extent, a trigger
        the track exceeds from the start or right after tamping, or ``stop_at``
        together with a policy.
    DynamicsError, StaticConvergenceError
        A train run or a static solve that failed; the message says at which traffic,
        and that the checkpoint of the last re-evaluation is intact.
    """
    require_settling_seats(design)  # before any work
    law = law or design.settlement or default_law()
    traffic = _traffic(vehicle, speed, direction, mix)
    line = traffic.line_member
    vehicle, speed, direction = line.vehicle, line.speed, line.direction
    pass_options, irregularity = run_irregularity(pass_options, irregularity)
    # the profile is hashed among the options, as it was when they held it
    key = _input_key(design, vehicle, speed, direction,
                     options_content(pass_options, irregularity), opt, law, maintenance,
                     traffic if mix is not None else None, stops, start)  # fmt: skip
    if maintenance.active and opt.stop_at is not None:
        raise MaintenanceError("stop_at: a run with a maintenance policy does not stop at SR")
    for m in traffic.members:  # boundary seats enough for the longest vehicle
        design, pass_options = _for_full_passage(design, m.vehicle, pass_options)
    layout = resolve_layout(design)
    settles = settling_seats(layout)
    bedding, factor = layout.support_bedding[settles], layout.settlement_factor[settles]
    res = _new_result(design, layout, settles, law, traffic, mix is not None)
    law = law.on_track(bedding_column(design, layout, settles))
    restored = None
    if resume and store:
        restored = _restore(store, key, law, res, bedding, factor, layout.in_design)
    loop = restored or _first_loop(start, layout, law, bedding, factor, opt)
    run = _Run.of_traffic(traffic, design, pass_options, layout, settles, store, res, loop,
                          law, irregularity)  # fmt: skip
    plan = TampingPlan.for_run(maintenance, run)
    rule = _rule(run, law, opt, plan.triggers)
    r = run.evaluate(res.traffic[-1] if res.traffic else start.traffic if start else 0.0)
    if start is None and not res.events and len(res.traffic) == 1:
        plan.check_start(run)
    n_axles = r.axles
    while True:
        if progress:
            progress(res.traffic[-1], opt.traffic_axles)
        remaining = int(round((opt.traffic_axles - res.traffic[-1]) / n_axles))
        if opt.stop_at is not None and res.max_sr[-1] > res.thresholds[opt.stop_at]:
            remaining = 0  # the maintenance point is reached: the run is complete
        if remaining <= 0 or res.reevaluations >= opt.max_reevaluations:
            res.completed = remaining <= 0
            break
        reason = plan.due(run, n_axles)  # never at the end: the life is over
        if reason is not None:
            r = plan.carry_out(run, law, reason)
            _new_cycle(loop, rule, res.traffic[-1], opt)
            if store is not None:
                store.save(_checkpoint(key, law, res, loop))
        remaining = plan.passes_until_due(run, n_axles, remaining)
        remaining = _until_stop(stops, res.traffic[-1], n_axles, remaining)
        r = rule.advance(run, r, remaining)
        loop.rule_state = rule.state()
        if store is not None:
            store.save(_checkpoint(key, law, res, loop))
    res.rejected = rule.rejected
    res.components = component_loads(r.line_run if isinstance(r, MixRun) else r, design)
    check_longterm(res.settlement[-1], res.gap[-1], res.seat_x)  # before it is kept
    if store is not None and res.completed:
        store.save(_checkpoint(key, law, res, loop, completed=True))
    return res


def _first_loop(
    start: LoopStart | None,
    layout: SeatLayout,
    law: SettlementLaw,
    bedding: np.ndarray,
    factor: np.ndarray,
    opt: LongTermOptions,
) -> _Loop:
    """The loop's state at the start: a new track, or the settled state ``start``."""
    if start is None:
        return _Loop(np.zeros(layout.n), law.start(bedding, factor), 0, opt.delta_s)
    s = np.asarray(start.settlement, float)
    if s.shape != (int(layout.in_design.sum()),):
        raise InputError(f"start: {s.size} settlements for {int(layout.in_design.sum())} "
                         "design seats")  # fmt: skip
    settlement = np.zeros(layout.n)
    settlement[layout.in_design] = s
    continue_into_boundary(settlement, layout)
    try:
        state = law.from_arrays(start.law_state, bedding, factor)
    except (ValueError, KeyError, IndexError, TypeError) as exc:
        raise InputError(f"start: the law's state does not fit this track ({exc})") from None
    return _Loop(settlement, state, start.passes_done, opt.delta_s)


def _new_result(
    design: Design,
    layout: SeatLayout,
    settles: np.ndarray,
    law: SettlementLaw,
    traffic: TrafficMix,
    explicit: bool,
) -> LongTermResult:
    """An empty result of a run of ``traffic`` (its members' entries when ``explicit``:
    a mix was given)."""
    m = traffic.line_member
    several = len(traffic.members) > 1
    res = LongTermResult(
        case=_case(design, traffic) if several else case_name(design, m.vehicle, m.speed,
                                                              m.direction),
        seat_number=layout.number[layout.in_design],
        seat_x=layout.x[layout.in_design],
        law=fingerprint(law),
        direction=m.direction,
        thresholds=sr_thresholds(m.speed),
        settles=np.isin(np.flatnonzero(layout.in_design), settles),
    )  # fmt: skip
    if explicit:
        res.mix = traffic
        res.member_thresholds = [sr_thresholds(x.speed) for x in traffic.members]
    return res


def _case(design: Design, traffic: TrafficMix) -> str:
    """The case name of a run under a mix of several members: the mix's name, then the
    design's tag as in :func:`~tracktransition.dynamics.setup.case_name`."""
    m = traffic.line_member
    one = case_name(design, m.vehicle, m.speed, m.direction)
    return f"{traffic.name}-{one.split('-', 3)[3]}"


def _traffic(vehicle, speed, direction, mix: TrafficMix | None) -> TrafficMix:
    """The mix to run (members of the same train run merged): ``mix``, else the one
    member of ``vehicle`` at ``speed`` from ``direction``."""
    if mix is None:
        if vehicle is None or speed is None or direction is None:
            raise ValueError("vehicle, speed, direction: needed without a traffic mix")
        return TrafficMix.single(vehicle, speed, direction)
    if not (vehicle is None and speed is None and direction is None):
        raise ValueError("vehicle, speed, direction: give None with a traffic mix (its "
                         "members have their own)")  # fmt: skip
    return mix.merged()


def _until_stop(stops, traffic: float, n_axles: float, remaining: int) -> int:
    """The passes to run before the next of ``stops`` (all ``remaining`` after the last)."""
    later = [t for t in stops if t > traffic + 0.5 * n_axles]
    if not later:
        return remaining
    return max(1, min(remaining, int(round((min(later) - traffic) / n_axles))))


def _for_full_passage(
    design: Design, vehicle: Vehicle, pass_options: PassOptions
) -> tuple[Design, PassOptions]:
    """The design and options of the loop's train runs: every axle passes every design
    seat (one load cycle per axle and seat), so the whole vehicle starts and ends off
    the design, on a longer boundary track where needed."""
    pass_options = replace(pass_options, full_passage=True)
    nb = boundary_seats_for_full_passage(design, vehicle, pass_options.margin)
    if nb != design.boundary_seats:
        design = replace(design, boundary_seats=nb)
    return design, pass_options


def _rule(
    run: _Run, law: SettlementLaw, opt: LongTermOptions, triggers: Triggers
) -> ReevaluationRule:
    """The run's re-evaluation rule (``opt.reevaluation``), built with the maintenance
    plan's triggers and restored from the checkpoint's state where there is one."""
    rule = REEVALUATION_RULES.get(opt.reevaluation).for_run(run, law, opt, triggers)
    if run.loop.rule_state:
        try:
            rule.restore(run.loop.rule_state)
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            raise CheckpointError(
                f"{run.store}: the checkpoint does not match this track ({exc})"
            ) from None
    return rule


def _new_cycle(loop: _Loop, rule: ReevaluationRule, traffic: float, opt: LongTermOptions):
    """A maintenance cycle starts at ``traffic`` [axle loads]: the step back to delta_s,
    no stop pending, and the rule told."""
    loop.cycle_start, loop.step, loop.next_stop = traffic, opt.delta_s, math.inf
    rule.restart(traffic)


@dataclass
class _Run:
    """A long-term run under way: its fixed inputs, its result so far and its state."""

    scenario: PassScenario  #: design, vehicle, speed, direction (no settlement)
    pass_options: PassOptions
    layout: SeatLayout
    settles: np.ndarray  #: the settling seats
    store: CheckpointStore | None
    res: LongTermResult
    loop: _Loop
    cache: dict = field(default_factory=dict)  # the implicit matrix: unchanged by settlement
    #: one scenario per member of the traffic (none given: ``scenario`` alone)
    scenarios: tuple[PassScenario, ...] = ()
    weights: tuple[float, ...] = (1.0,)  #: vehicle passes of each member per block [-]
    line: int = 0  #: the line member (whose run is recorded)
    caches: list = field(default_factory=list)  #: one per scenario, as ``cache``
    law: SettlementLaw | None = None  #: for the settlement of each layer (its parts)

    @classmethod
    def of_traffic(cls, traffic: TrafficMix, design: Design, pass_options: PassOptions,
                   layout: SeatLayout, settles: np.ndarray, store, res: LongTermResult,
                   loop: _Loop, law: SettlementLaw | None = None,
                   irregularity=None) -> _Run:  # fmt: skip
        """The run of a traffic: one scenario per member (``scenario`` the line's), each
        over the rail ``irregularity`` (x [m], eta [m]; None: none)."""
        scenarios = tuple(PassScenario(design, m.vehicle, m.speed, m.direction,
                                       irregularity=irregularity)
                          for m in traffic.members)  # fmt: skip
        weights = traffic.weights([axles_of(m.vehicle) for m in traffic.members])
        line = traffic.line_index
        return cls(scenarios[line], pass_options, layout, settles, store, res, loop,
                   scenarios=scenarios, weights=weights, line=line, law=law)  # fmt: skip

    def __post_init__(self):
        if not self.scenarios:
            self.scenarios = (self.scenario,)
        self.caches = [self.cache if i == self.line else {} for i in range(len(self.scenarios))]

    @property
    def column_weights(self) -> np.ndarray | None:
        """Cycles per block of each column of :meth:`loads` (None: one member, one each)."""
        if len(self.scenarios) == 1:
            return None
        axles = [axles_of(sc.vehicle) for sc in self.scenarios]
        return np.repeat(np.asarray(self.weights, float), axles)

    def mean_load(self, loads: np.ndarray) -> np.ndarray:
        """The mean of loads (or load changes) over a block's axles, weighted by their
        cycles [N] (sleepers): each member's mean, weighted by its share of the block's
        axles (so that members of one run with halves give that run's mean, to the bit)."""
        if len(self.scenarios) == 1:
            return loads.mean(axis=1)
        axles = [axles_of(sc.vehicle) for sc in self.scenarios]
        cycles = [w * a for w, a in zip(self.weights, axles, strict=True)]
        total = sum(cycles)
        ends = np.cumsum([0, *axles])
        out = np.zeros(loads.shape[0])
        for c, a, b in zip(cycles, ends[:-1], ends[1:], strict=True):
            out += (c / total) * loads[:, a:b].mean(axis=1)
        return out

    def train_run(self, settlement: np.ndarray, traffic: float) -> MixRun:
        """The train runs of every member over the track with this settlement (boundary
        seats included)."""
        res = self.res
        try:
            runs = tuple(
                run_pass(replace(sc, settlement=settlement.copy()), self.pass_options, cache=c)
                for sc, c in zip(self.scenarios, self.caches, strict=True)
            )
            return MixRun(runs, self.weights, self.line)
        except (DynamicsError, StaticConvergenceError) as exc:
            kept = (
                f"; the checkpoint {self.store} of {res.traffic[-1]:.0f} axle loads is intact"
                if self.store is not None and res.traffic
                else ""
            )
            raise type(exc)(f"long-term run at {traffic:.0f} axle loads: {exc}{kept}") from exc

    def values(self, r: MixRun, settlement: np.ndarray) -> dict:
        """Module IV on the state of the line member's run (see :func:`module_iv`); under
        a mix (``res.mix``), also every member's dynamic factor, CV and SR."""
        gap = _design_gap(r.line_run, self.layout)
        out = module_iv(r.line_run, settlement, gap, self.layout)
        if self.res.mix is not None:
            each = [out if i == r.line else module_iv(run, settlement, gap, self.layout)
                    for i, run in enumerate(r.runs)]  # fmt: skip
            for k in MEMBER_HISTORY:
                out[k] = np.array([v[k.removeprefix("member_")] for v in each], float)
        return out

    def record(self, values: dict, traffic: float) -> None:
        """Append a state to the result's histories."""
        self.res.traffic.append(float(traffic))
        for k, v in values.items():
            getattr(self.res, k).append(v)
        parts = self.law.parts(self.loop.law_state) if self.law is not None else {}
        for k, v in parts.items():
            profile = np.zeros(self.layout.n)
            profile[self.settles] = v
            self.res.parts.setdefault(k, []).append(profile[self.layout.in_design])

    def evaluate(self, traffic: float) -> MixRun:
        """A train run over the settled track; Module IV on it when it is a new state."""
        r = self.train_run(self.loop.settlement, traffic)
        if not self.res.traffic or traffic > self.res.traffic[-1]:
            self.record(self.values(r, self.loop.settlement), traffic)
        return r

    def loads(self, r: MixRun) -> np.ndarray:
        """The load cycles of the runs ``r`` on the settling sleepers, load factors in
        [N] (sleepers, axles of every member in turn): each axle's peak sleeper-support
        force; each column's cycles per block are :attr:`column_weights`."""
        lay = self.layout
        blocks = []
        for run in r.runs:
            peaks = np.zeros((lay.n, run.force.shape[1]))
            peaks[lay.in_design] = run.peak_contact_force
            blocks.append(peaks[self.settles] * lay.settlement_load_factor[self.settles][:, None])
        return blocks[0] if len(blocks) == 1 else np.hstack(blocks)

    def spread(self, settling: np.ndarray) -> np.ndarray:
        """The settlement of every seat from that of the settling sleepers [m]."""
        out = self.loop.settlement.copy()
        out[self.settles] = settling
        continue_into_boundary(out, self.layout)
        return out
