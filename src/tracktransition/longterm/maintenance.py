"""Maintenance during a long-term run: when to tamp, where, and what tamping does.

A :class:`MaintenancePolicy` says when the ballasted track is tamped: when the largest
SR value reaches a trigger (a threshold of Table 6-3, ``"SR_A"``, ``"SR_100"``,
``"SR_lim"``, or a value in m), when the largest isolated defect of the EN 13848 D1
longitudinal level reaches a limit (a level of the user's EN 13848-5 limits at the line
speed, ``"D1_intervention"``, or a value in m; :mod:`~..evaluation.en13848`), when the
largest standard deviation of that level over 200 m reaches a limit (a level of the
user's standard-deviation limits, ``"D1_SD_intervention"``, or a value in m), at fixed
traffic intervals, or never; the SR, the D1 and the D1 SD trigger may be given together. Tamping
acts on the settling sleepers over the policy's extent (the whole ballasted part of the
design, or a range of x):

- it lifts the track back to its design level: the settlement there becomes zero
  (plus ``extra_settlement``, an optional settlement of the loosened ballast right
  after tamping), so the gaps close;
- it restarts the ballast's load history there (:meth:`SettlementLaw.reset`): the fast
  initial settlement after tamping comes back, as field data show.

The ballastless part, the glued ballast (which does not settle) and every component
stay as they are. Each event is recorded (:class:`MaintenanceEvent`).

The long-term loop sees maintenance through one small contract, :class:`MaintenancePlan`:
at each accepted state it asks whether work is ``due`` and, if so, has the plan
``carry_out`` it; it caps each step at the plan's next scheduled work
(``passes_until_due``), and hands the plan's ``triggers`` to the re-evaluation rule, which
resolves their crossings (:mod:`~.rules`). :class:`TampingPlan` is the built-in plan: a
:class:`MaintenancePolicy` applied to one run (``NEVER`` gives a plan that never tamps).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Annotated, Any, Protocol

import numpy as np
from pydantic import BeforeValidator, Field, model_validator
from pydantic.dataclasses import dataclass as pydantic_dataclass

from ..errors import InputError
from ..evaluation.en13848 import (
    D1_WAVELENGTHS,
    LEVELS,
    MIN_WAVES,
    SpeedClass,
    largest_defect,
    largest_sd,
)
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..messages import describe_problem
from ..model.design import CONFIG
from ..settlement.contract import SettlementLaw
from ..units import SECONDS_PER_YEAR, Quantity, to_si, traffic_axles_from
from .traffic import MixRun

__all__ = [
    "MaintenancePolicy",
    "MaintenanceEvent",
    "MaintenanceError",
    "MaintenancePlan",
    "TampingPlan",
    "Triggers",
    "NEVER",
    "TRIGGERS",
    "D1_TRIGGERS",
    "D1_SD_TRIGGERS",
    "policy_from_text",
]

#: Triggers by name: the SR levels of Table 6-3 (:data:`~..evaluation.limits.SR_LEVELS`).
TRIGGERS = SR_THRESHOLD_NAMES
#: D1 triggers by name: the levels of EN 13848-5 in a user's limits, at the line speed.
D1_TRIGGERS = tuple(f"D1_{level}" for level in LEVELS)
#: D1 standard-deviation triggers by name: the levels of the user's standard-deviation
#: limits (``sd_alert``, ...), at the line speed.
D1_SD_TRIGGERS = tuple(f"D1_SD_{level}" for level in LEVELS)


class MaintenanceError(InputError):
    """A maintenance policy that cannot work on this track (the message says why)."""


def _trigger(value):
    """A trigger: None, a name of :data:`TRIGGERS`, or an SR value (a number in m or a
    length with a unit) that must be positive and finite."""
    if value is None or (isinstance(value, str) and value in TRIGGERS):
        return value
    if isinstance(value, str) and value.startswith("SR"):
        raise ValueError(f"must be one of {', '.join(TRIGGERS)} or an SR value in mm")
    v = to_si(value, "m")
    if not (v > 0 and math.isfinite(v)):
        raise ValueError("an SR value must be positive and finite")
    return v


@pydantic_dataclass(frozen=True, config=CONFIG)
class MaintenancePolicy:
    """When and where the ballasted track is tamped.

    Attributes
    ----------
    trigger : tamp when the largest SR value exceeds this: ``"SR_A"``, ``"SR_100"``,
        ``"SR_lim"`` (Table 6-3, at the run's speed) or a value [m]; None: no trigger
    interval : tamp every so many axle loads after the last tamping (or the start)
        [axle loads]; None: no fixed interval
    start, end : the tamped extent, x in (start, end] [m]; None: the whole design
        (only the settling, ballasted sleepers are tamped)
    extra_settlement : settlement of the tamped sleepers right after tamping
        (loosened ballast) [m]
    d1_trigger : tamp when the largest isolated defect of the loaded level in band D1
        (mean to peak, :func:`~..evaluation.en13848.largest_defect`) reaches this [m];
        None: no D1 trigger. A level of EN 13848-5 is turned into its value at the
        line speed by :func:`policy_from_text`
    d1_sd_trigger : tamp when the largest standard deviation of the D1 level over 200 m
        (or the whole track where shorter, :func:`~..evaluation.en13848.largest_sd`)
        reaches this [m]; None: no such trigger. A level of the user's
        standard-deviation limits is turned into its value by :func:`policy_from_text`
    """

    trigger: Annotated[str | float | None, BeforeValidator(_trigger)] = None
    interval: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    start: Annotated[Quantity("m", "m"), Field(allow_inf_nan=False)] | None = None
    end: Annotated[Quantity("m", "m"), Field(allow_inf_nan=False)] | None = None
    extra_settlement: Annotated[Quantity("m", "mm"), Field(ge=0, lt=0.05)] = 0.0
    d1_trigger: Annotated[Quantity("m", "mm"), Field(gt=0, lt=0.1)] | None = None
    d1_sd_trigger: Annotated[Quantity("m", "mm"), Field(gt=0, lt=0.1)] | None = None

    @model_validator(mode="after")
    def _check(self):
        if self.start is not None and self.end is not None and not self.end > self.start:
            raise ValueError("end: the tamped extent must end after its start")
        return self

    @property
    def active(self) -> bool:
        """Whether the policy ever tamps."""
        triggers = (self.trigger, self.interval, self.d1_trigger, self.d1_sd_trigger)
        return any(t is not None for t in triggers)

    def trigger_value(self, thresholds: dict) -> float:
        """The trigger in m (inf for none).

        Parameters
        ----------
        thresholds : the SR thresholds of the run (Table 6-3) [m]
        """
        if self.trigger is None:
            return math.inf
        if isinstance(self.trigger, str):
            return float(thresholds[self.trigger])
        return float(self.trigger)

    def d1_trigger_value(self) -> float:
        """The D1 trigger in m (inf for none)."""
        return math.inf if self.d1_trigger is None else float(self.d1_trigger)

    def d1_sd_trigger_value(self) -> float:
        """The D1 standard-deviation trigger in m (inf for none)."""
        return math.inf if self.d1_sd_trigger is None else float(self.d1_sd_trigger)

    def tamped(self, x: np.ndarray) -> np.ndarray:
        """Which of the sleepers at ``x`` lie in the tamped extent (boolean).

        Parameters
        ----------
        x : positions of the settling sleepers [m]
        """
        lo = -math.inf if self.start is None else self.start
        hi = math.inf if self.end is None else self.end
        return (x > lo) & (x <= hi)


#: The policy that never tamps.
NEVER = MaintenancePolicy()


@dataclass(frozen=True)
class MaintenanceEvent:
    """One tamping.

    Attributes
    ----------
    axle_loads : traffic at the tamping [axle loads]
    reason : "trigger" (the SR), "D1" (the D1 defect), "D1_SD" (the D1 level's standard
        deviation) or "interval"
    trigger : the value of the trigger reached [m]: the SR's, the D1 defect's or the
        standard deviation's (nan for a fixed interval)
    sr_before, sr_after : largest SR value before and after [m]
    settlement_before : largest settlement before [m]
    start, end : x of the first and last tamped sleeper [m]
    sleepers : number of tamped sleepers [-]
    length : tamped length of track [m] (sleepers times their spacing)
    """

    axle_loads: float
    reason: str
    trigger: float
    sr_before: float
    sr_after: float
    settlement_before: float
    start: float
    end: float
    sleepers: int
    length: float

    def to_dict(self) -> dict:
        """The event with its units in the field names (for summary.json)."""
        return {
            "axle_loads": self.axle_loads,
            "reason": self.reason,
            "trigger_mm": None if math.isnan(self.trigger) else self.trigger * 1e3,
            "sr_before_mm": self.sr_before * 1e3,
            "sr_after_mm": self.sr_after * 1e3,
            "max_settlement_before_mm": self.settlement_before * 1e3,
            "start_m": self.start,
            "end_m": self.end,
            "sleepers": self.sleepers,
            "length_m": self.length,
        }


#: The reasons of an event by their code in a checkpoint.
REASONS = ("interval", "trigger", "D1", "D1_SD")
#: The fields of an event as arrays in a checkpoint (reason: its index in REASONS).
EVENT_FIELDS = ("axle_loads", "reason", "trigger", "sr_before", "sr_after",
                "settlement_before", "start", "end", "sleepers", "length")  # fmt: skip


def events_to_arrays(events: list[MaintenanceEvent]) -> dict[str, np.ndarray]:
    """Events as named float arrays (for the checkpoint).

    Parameters
    ----------
    events : the events so far
    """
    out = {}
    for f in EVENT_FIELDS:
        vals = [getattr(e, f) for e in events]
        if f == "reason":
            vals = [float(REASONS.index(v)) for v in vals]
        out[f] = np.asarray(vals, float)
    return out


def events_from_arrays(arrays: dict[str, np.ndarray]) -> list[MaintenanceEvent]:
    """Events back from :func:`events_to_arrays`.

    Parameters
    ----------
    arrays : named arrays, one entry per event
    """
    if not arrays:
        return []
    n = len(arrays["axle_loads"])
    out = []
    for i in range(n):
        v: dict[str, Any] = {f: float(arrays[f][i]) for f in EVENT_FIELDS}
        v["reason"] = REASONS[int(round(v["reason"]))]
        v["sleepers"] = int(v["sleepers"])
        out.append(MaintenanceEvent(**v))
    return out


def policy_from_text(
    maintenance: str | float = "SR_100",
    rate: float | None = None,
    limits: SpeedClass | None = None,
    **extent,
) -> MaintenancePolicy:
    """A maintenance policy from a short text (command line, study files).

    Parameters
    ----------
    maintenance : "never"; "SR_A", "SR_100", "SR_lim" (tamp when the largest SR exceeds
        it); a length ("3 mm": an SR trigger); "D1_alert", "D1_intervention",
        "D1_immediate_action" (tamp when the largest D1 defect reaches that limit of
        ``limits``); "D1_SD_alert", "D1_SD_intervention", "D1_SD_immediate_action" (tamp
        when the largest standard deviation of the D1 level reaches that
        standard-deviation limit of ``limits``); a traffic interval ("50 MGT") or a
        time interval ("4 years", needs ``rate``); several of these (one of each kind)
        joined by "+" ("SR_100 + D1_intervention")
    rate : traffic rate [axle loads per year], for an interval in time
    limits : the EN 13848-5 limits of the line speed's class, for a D1 or D1 SD trigger
    **extent
        ``start``, ``end`` [m] and ``extra_settlement`` [m] of :class:`MaintenancePolicy`

    Raises
    ------
    InputError
        A text that is none of these, a D1 trigger without limits, a D1 SD trigger
        without that standard-deviation limit, or a policy field out of range.
    """
    from pydantic import ValidationError

    kw: dict = {}
    for part in re.split(r"\s*\+\s*(?=[A-Za-z])", str(maintenance).strip()):
        for k, v in _one_policy(part, rate, limits).items():
            if k in kw:
                raise InputError(
                    f"maintenance: {maintenance!r} gives more than one {k.replace('_', ' ')}"
                )
            kw[k] = v
    try:
        return MaintenancePolicy(**kw, **extent)
    except ValidationError as exc:
        msgs = "; ".join(
            f"maintenance.{describe_problem(e, MaintenancePolicy)}"
            for e in exc.errors(include_url=False)
        )
        raise InputError(msgs) from None


def _one_policy(text: str, rate: float | None, limits: SpeedClass | None) -> dict:
    """The policy fields of one part of a policy's text."""
    if text.lower() == "never":
        return {}
    if text in TRIGGERS:
        return {"trigger": text}
    if text in D1_TRIGGERS:
        if limits is None:
            raise InputError(
                f"maintenance: {text} needs the EN 13848-5 limits (geometry_limits, "
                "--geometry-limits FILE): the tool ships none"
            )
        return {"d1_trigger": getattr(limits, text.removeprefix("D1_"))}
    if text in D1_SD_TRIGGERS:
        name = "sd_" + text.removeprefix("D1_SD_")
        if limits is None:
            raise InputError(
                f"maintenance: {text} needs the limits of the D1 standard deviation "
                f"(geometry_limits, --geometry-limits FILE, its {name}): the tool ships none"
            )
        value = getattr(limits, name)
        if value is None:
            raise InputError(
                f"maintenance: {text} needs {name}, a limit of the D1 level's standard "
                f"deviation, in the limits' speed class up to {limits.max_speed * 3.6:g} km/h"
            )
        return {"d1_sd_trigger": value}
    if text.startswith("D1_SD"):
        raise InputError(
            f"maintenance: {text!r}: a D1 SD trigger is one of {', '.join(D1_SD_TRIGGERS)}"
        )
    if text.startswith("D1"):
        raise InputError(f"maintenance: {text!r}: a D1 trigger is one of {', '.join(D1_TRIGGERS)}")
    return _interval_or_trigger(text, rate)


def _interval_or_trigger(text: str, rate: float | None) -> dict:
    for unit, key in (("m", "trigger"), ("kg", "interval"), ("s", "years")):
        try:
            v = to_si(text, unit)
        except ValueError:
            continue
        if not (v > 0 and math.isfinite(v)):
            raise InputError(f"maintenance: {text!r} must be positive and finite")
        if key == "interval":
            return {"interval": traffic_axles_from(text)}
        if key == "years":
            if rate is None:
                raise InputError("maintenance: an interval in time needs a traffic rate")
            return {"interval": v / SECONDS_PER_YEAR * rate}
        return {"trigger": v}
    raise InputError(
        f"maintenance: cannot read {text!r}: give never, {', '.join(TRIGGERS)}, an SR value "
        f"('3 mm'), {', '.join(D1_TRIGGERS + D1_SD_TRIGGERS)}, a traffic interval ('50 MGT') "
        "or a time interval ('4 years')"
    )


@dataclass(frozen=True)
class Triggers:
    """The states at which a plan maintains the track, for the re-evaluation rule to
    resolve their crossings (:mod:`~.rules`); inf: none of that kind.

    Attributes
    ----------
    sr : largest SR value [m]
    d1 : largest isolated D1 defect [m]
    d1_sd : largest standard deviation of the D1 level [m]
    """

    sr: float = math.inf
    d1: float = math.inf
    d1_sd: float = math.inf


class MaintenancePlan(Protocol):
    """How a long-term run is maintained: what the loop asks after each accepted state.

    After the work of :meth:`carry_out` the loop starts a new maintenance cycle at that
    traffic: the next step starts at delta_s and the rule is told
    (:meth:`~.rules.ReevaluationRule.restart`).
    """

    triggers: Triggers  #: what the rule resolves the crossing of

    def check_start(self, run: Any) -> None:
        """Refuse a plan whose trigger the new track reaches at its first state.

        Parameters
        ----------
        run : the long-term run, its first state recorded

        Raises
        ------
        MaintenanceError
            When a trigger is reached before any settlement.
        """
        ...

    def due(self, run: Any, n_axles: float) -> str | None:
        """Why the track is maintained at the last state (the event's ``reason``); None
        when it is not.

        Parameters
        ----------
        run : the long-term run under way
        n_axles : axle loads of one block of train passes [-]
        """
        ...

    def carry_out(self, run: Any, law: SettlementLaw, reason: str) -> MixRun:
        """Maintain the track now: change its state, record the state after and the
        event, and return the train run at that state.

        Parameters
        ----------
        run : the long-term run under way
        law : the settlement law (its state is the run's ``loop.law_state``)
        reason : what :meth:`due` gave
        """
        ...

    def passes_until_due(self, run: Any, n_axles: float, remaining: int) -> int:
        """The passes to run before the next scheduled work (at least 1; all
        ``remaining`` when none is scheduled before).

        Parameters
        ----------
        run : the long-term run under way
        n_axles : axle loads of one block of train passes [-]
        remaining : passes of the traffic left [-]
        """
        ...


@dataclass(frozen=True)
class TampingPlan:
    """The built-in plan: tamping by a :class:`MaintenancePolicy` (its SR, D1 and D1 SD
    triggers and its interval) on one run.

    Build it with :meth:`for_run`, which checks that the policy can work on the track.

    Attributes
    ----------
    policy : the policy
    triggers : its triggers on this run (the SR trigger at the run's speed) [m]
    """

    policy: MaintenancePolicy
    triggers: Triggers

    @classmethod
    def for_run(cls, policy: MaintenancePolicy, run: Any) -> TampingPlan:
        """The plan of ``policy`` on ``run``, after checking it can tamp there.

        Parameters
        ----------
        policy : the policy
        run : the long-term run (its layout, settling seats and SR thresholds)

        Raises
        ------
        MaintenanceError
            No settling sleeper in the tamped extent, or a D1 or D1 SD trigger on a
            design too short for the D1 band's filter.
        """
        if not policy.active:
            return cls(policy, Triggers())
        if not policy.tamped(run.layout.x[run.settles]).any():
            raise MaintenanceError(
                "maintenance: no settling (ballasted, not glued) sleeper in the tamped extent"
            )
        x = run.res.seat_x
        for name in ("d1_trigger", "d1_sd_trigger"):
            if getattr(policy, name) is not None and x[-1] - x[0] < MIN_WAVES * D1_WAVELENGTHS[1]:
                raise MaintenanceError(
                    f"maintenance.{name}: the design's {x[-1] - x[0]:.1f} m are too short "
                    f"for the D1 band's filter (at least {MIN_WAVES * D1_WAVELENGTHS[1]:g} m)"
                )
        triggers = Triggers(policy.trigger_value(run.res.thresholds),
                            policy.d1_trigger_value(), policy.d1_sd_trigger_value())  # fmt: skip
        return cls(policy, triggers)

    def check_start(self, run: Any) -> None:
        """Refuse a policy whose trigger the track reaches at its start (see
        :meth:`MaintenancePlan.check_start`)."""
        res, trigger = run.res, self.triggers.sr
        if res.max_sr[0] >= trigger:
            raise MaintenanceError(
                f"maintenance.trigger: the track starts at an SR of {res.max_sr[0] * 1e3:.3f} "
                f"mm, at or above the trigger ({trigger * 1e3:.3f} mm)"
            )
        if self._d1_reached(run):
            raise MaintenanceError(
                f"maintenance.d1_trigger: the track starts with a D1 defect of "
                f"{_d1_defect(run) * 1e3:.3f} mm, at or above the trigger "
                f"({self.triggers.d1 * 1e3:.3f} mm)"
            )
        if self._d1_sd_reached(run):
            raise MaintenanceError(
                f"maintenance.d1_sd_trigger: the track starts with a D1 standard deviation "
                f"of {_d1_sd(run) * 1e3:.3f} mm, at or above the trigger "
                f"({self.triggers.d1_sd * 1e3:.3f} mm)"
            )

    def _d1_sd_reached(self, run: Any) -> bool:
        """Whether the last state's D1 standard deviation reaches the policy's D1 SD
        trigger (a limit is reached at equality)."""
        pol = self.policy
        return pol.d1_sd_trigger is not None and _d1_sd(run) >= pol.d1_sd_trigger

    def _d1_reached(self, run: Any) -> bool:
        """Whether the last state's largest D1 defect reaches the policy's D1 trigger
        (a limit of EN 13848-5 is reached at equality)."""
        pol = self.policy
        return pol.d1_trigger is not None and _d1_defect(run) >= pol.d1_trigger

    def due(self, run: Any, n_axles: float) -> str | None:
        """Why the track is tamped now ("trigger", "D1", "D1_SD", "interval"), None when
        it is not (see :meth:`MaintenancePlan.due`)."""
        res, pol = run.res, self.policy
        if res.events and res.events[-1].axle_loads == res.traffic[-1]:
            return None  # just tamped
        if res.max_sr[-1] > self.triggers.sr:
            return "trigger"
        if self._d1_reached(run):
            return "D1"
        if self._d1_sd_reached(run):
            return "D1_SD"
        due_at = run.loop.cycle_start + (pol.interval or math.inf)
        if res.traffic[-1] >= due_at - 0.5 * n_axles:
            return "interval"
        return None

    def passes_until_due(self, run: Any, n_axles: float, remaining: int) -> int:
        """The passes before the next tamping of the interval (see
        :meth:`MaintenancePlan.passes_until_due`)."""
        if self.policy.interval is None:
            return remaining
        due_at = run.loop.cycle_start + self.policy.interval
        return max(1, min(remaining, int(round((due_at - run.res.traffic[-1]) / n_axles))))

    def carry_out(self, run: Any, law: SettlementLaw, reason: str) -> MixRun:
        """Tamp the extent: settlement back to the design level (plus the policy's
        extra settlement), load histories restarted; a train run at the new state.

        Raises
        ------
        MaintenanceError
            When a trigger is still reached right after tamping.
        """
        res, loop, pol, lay, trig = run.res, run.loop, self.policy, run.layout, self.triggers
        traffic = res.traffic[-1]
        x = lay.x[run.settles]
        rows = np.flatnonzero(pol.tamped(x))
        s = loop.settlement[run.settles].copy()
        s[rows] = pol.extra_settlement
        before = (res.max_sr[-1], res.max_settlement[-1])
        loop.settlement = run.spread(s)
        law.reset(loop.law_state, rows)
        r = run.train_run(loop.settlement, traffic)
        run.record(run.values(r, loop.settlement), traffic)
        spacing = np.gradient(lay.x)[run.settles][rows]
        reached = {"trigger": trig.sr, "D1": trig.d1, "D1_SD": trig.d1_sd}
        res.events.append(MaintenanceEvent(
            axle_loads=traffic, reason=reason, trigger=reached.get(reason, math.nan),
            sr_before=before[0], sr_after=res.max_sr[-1], settlement_before=before[1],
            start=float(x[rows].min()), end=float(x[rows].max()), sleepers=len(rows),
            length=float(spacing.sum()),
        ))  # fmt: skip
        self._check_after(run, traffic)
        return r

    def _check_after(self, run: Any, traffic: float) -> None:
        """Refuse a tamping after which a trigger is still reached."""
        res, trig = run.res, self.triggers
        if res.max_sr[-1] >= trig.sr:
            raise MaintenanceError(
                f"maintenance: right after tamping at {traffic:.0f} axle loads the SR is "
                f"{res.max_sr[-1] * 1e3:.3f} mm, still at or above the trigger "
                f"({trig.sr * 1e3:.3f} mm): widen the tamped extent or raise the trigger"
            )
        if self._d1_reached(run):
            raise MaintenanceError(
                f"maintenance: right after tamping at {traffic:.0f} axle loads the largest D1 "
                f"defect is {_d1_defect(run) * 1e3:.3f} mm, still at or above the D1 trigger "
                f"({trig.d1 * 1e3:.3f} mm): widen the tamped extent or take a higher level"
            )
        if self._d1_sd_reached(run):
            raise MaintenanceError(
                f"maintenance: right after tamping at {traffic:.0f} axle loads the D1 standard "
                f"deviation is {_d1_sd(run) * 1e3:.3f} mm, still at or above the D1 SD "
                f"trigger ({trig.d1_sd * 1e3:.3f} mm): widen the tamped extent or take a "
                "higher level"
            )


def _d1_sd(run: Any) -> float:
    """The largest standard deviation of the D1 level of the last state's loaded level
    over 200 m (or the whole track where shorter) [m]."""
    d = largest_sd(run.res.seat_x, run.res.level[-1])
    return math.nan if d is None else d


def _d1_defect(run: Any) -> float:
    """The largest isolated D1 defect of the last state's loaded level [m]."""
    d = largest_defect(run.res.seat_x, run.res.level[-1])
    return math.nan if d is None else d
