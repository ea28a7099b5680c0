"""Many transitions of a line at once: each calibrated to its own level surveys and
forecast, then ranked by when it first needs tamping and by its risk within a horizon.

A line is a table of transitions (:mod:`tracktransition.io.line_table` reads it, every
row checked before anything runs): each row a design, its level surveys, the line
speed and the traffic rate. Each transition is an assimilation of its own
(:func:`~tracktransition.assimilation.assimilate`, its members one after another),
and the transitions run one after another or on Dask as a study's cases do
(:func:`~.runner.open_cluster`: a local cluster or a scheduler's address), one task per
transition. Each transition's result is handed to a store as it finishes (a folder
per transition, :class:`~tracktransition.io.line_files.FolderStore`), under a key that
hashes every input, so that a line run again, or after it was killed, computes only
the transitions not finished before. A transition whose calibration fails (a
numerical failure of its members, or any other error) is recorded with its message
and the others go on; it is tried again by the next run.

The ranking (:func:`rank`):

- *tamping*: tamping is due when the largest SR value first exceeds SR_A (Table 6-3
  at the line speed). A transition's time is the posterior median (P50) of its first
  exceedance: its date where every transition has an opening date, else the years
  after its last survey (at its traffic rate). Earliest first; a negative time (SR_A
  exceeded before the last survey) is overdue and comes first. A median beyond the
  horizon comes after every one within it, by risk;
- *risk*: P(SR_A exceeded by the horizon), the share of the posterior members whose
  first exceedance lies within it; highest first, ties by the tamping time.

- *cost*: the net present value of tamping alone from the last survey to the horizon
  (:func:`priced`), highest first, ties by the tamping time; a transition without a
  cost (none asked for, or its life failed) comes after those with one.

A failed transition is ranked in none and listed last. :data:`RANKINGS` names the
three; the records come in the order of one of them (:func:`rank`), by tamping unless
asked otherwise.

The cost (:class:`LifeSetup`) is that of ``lifecycle --calibration`` on the transition's
posterior (:func:`~tracktransition.assimilation.decide.calibrated_lifecycle`): the
posterior median track (the mean of the parameters in log space) runs from its state at
the last survey to the horizon, tamped whenever its largest SR exceeds
:data:`TAMPING_LEVEL`; so many posterior members as asked run the same life besides.
The runs give the tampings (their years and lengths); their prices are applied after
(:func:`priced`), from each transition's cost model (its row's, else the line's), so
that a line run again with other prices reuses every finished run. No construction
cost is counted: the track is in service.

The horizon (:class:`Horizon`) is a duration after each transition's last survey
("10 years") or a calendar date; each transition's posterior runs on to it, so that a
median beyond it is reported as beyond, never as the horizon itself.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import logging
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Protocol

import numpy as np

from .._version import __version__
from ..assimilation import Assimilation, Prior, Problem, Settings, Surveys, assimilate
from ..assimilation.calibrated import (
    CalibratedTrack,
    design_sha1,
    pass_options_sha1,
    survey_state,
    vehicle_sha1,
)
from ..assimilation.decide import quantiles
from ..assimilation.forecast import forecast
from ..assimilation.forward import MemberRun, run_member
from ..choices import RANKINGS, TAMPING_LEVEL
from ..digest import canonical
from ..dynamics.setup import PassOptions, options_content, run_irregularity
from ..errors import InputError
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..lcc.costs import CostModel, life_cost
from ..lcc.run import LifecycleOptions, LifecycleResult, run_lifecycle
from ..longterm.loop import LongTermOptions
from ..longterm.maintenance import MaintenancePolicy
from ..model.design import Design, fingerprint
from ..model.vehicle import Vehicle
from ..settlement.contract import make_law
from ..units import AXLE_LOAD_TONNES, SECONDS_PER_YEAR, to_si

__all__ = [
    "LineError",
    "Horizon",
    "Transition",
    "LifeSetup",
    "LineSetup",
    "Outcome",
    "TransitionStore",
    "calibrate_transition",
    "transition_life",
    "transition_key",
    "transition_record",
    "run_line",
    "rank",
    "ranked_by",
    "priced",
    "cost_value",
    "in_order",
    "TAMPING_LEVEL",
    "RANKINGS",
    "COST_FIELDS",
]

log = logging.getLogger(__name__)

#: A record's cost fields (None where there is none): the currency; the NPV of tamping
#: alone to the horizon on the posterior median track [currency] and its P10/P50/P90
#: over the cost members; that track's first tamping (years after the last survey, MGT,
#: date) and its number of tampings; the cost members that ran; why the life failed.
COST_FIELDS = (
    "currency",
    "tamping_npv",
    "tamping_npv_P10",
    "tamping_npv_P50",
    "tamping_npv_P90",
    "first_tamping_years",
    "first_tamping_mgt",
    "first_tamping_date",
    "tampings",
    "cost_members",
    "cost_error",
)
_MGT = AXLE_LOAD_TONNES / 1e6
_DAYS_PER_YEAR = 365.25


class LineError(InputError):
    """A line table (or an option of a line run) that cannot be used; the message
    names the row and the column."""


@dataclass(frozen=True)
class Horizon:
    """The horizon of the risk: a duration after each transition's last survey, or a date.

    Parameters
    ----------
    years : the duration [years]; None with a date
    date : the date (ISO ``YYYY-MM-DD``); None with a duration
    """

    years: float | None = 10.0
    date: str | None = None

    def __post_init__(self):
        if (self.years is None) == (self.date is None):
            raise LineError("horizon: give a duration or a date, one of them")
        if self.years is not None and not (math.isfinite(self.years) and self.years > 0):
            raise LineError(f"horizon: must be a positive duration, not {self.years!r} years")
        if self.date is not None:
            _date(self.date, "horizon")

    @classmethod
    def parse(cls, text: str) -> Horizon:
        """A horizon from text: a duration with its unit ('10 years', '6 months') or a
        date ('2035-12-31').

        Raises
        ------
        LineError
            For text that is neither.
        """
        t = str(text).strip()
        if t[:4].isdigit() and t.count("-") == 2:
            return cls(None, _date(t, "horizon").isoformat())
        try:
            seconds = to_si(t, "s", bare="refused")
        except ValueError as exc:
            raise LineError(
                f"horizon: {t!r} is neither a duration ('10 years') nor a date (YYYY-MM-DD): {exc}"
            ) from None
        return cls(seconds / SECONDS_PER_YEAR)

    def __str__(self) -> str:
        if self.date:
            return self.date
        return f"{self.years:g} year{'' if self.years == 1 else 's'} after the last survey"

    def traffic(self, last: float, rate: float, opened: str | None) -> float:
        """The traffic of the horizon for one transition [axle loads].

        Parameters
        ----------
        last : its last survey's traffic [axle loads]
        rate : its traffic rate [axle loads/year]
        opened : its opening date (ISO), needed for a date
        """
        if self.years is not None:
            return last + self.years * rate
        if opened is None:
            raise LineError("opened: the horizon is a date: the transition needs its opening date")
        days = (_date(str(self.date), "horizon") - _date(opened, "opened")).days
        return days / _DAYS_PER_YEAR * rate


def _date(text: str, column: str) -> dt.date:
    try:
        return dt.date.fromisoformat(str(text).strip())
    except ValueError:
        raise LineError(f"{column}: {text!r} is not a date (YYYY-MM-DD)") from None


@dataclass(frozen=True)
class Transition:
    """One row of a line table, read and checked.

    Attributes
    ----------
    name : the transition's name (unique in the table)
    folder : the name of its folder (unique, safe as a file name)
    where : the table and row, for messages
    design, vehicle : the transition as built (overrides applied) and the train
    speed : the line speed [m/s]
    direction : start side, "B" or "S"
    surveys : its level surveys, placed on the design
    traffic_rate : [axle loads/year]
    opened : the date of traffic zero (ISO), or None
    by : the traffic of the horizon [axle loads]
    source : what the row said (design, overrides, measurements file, costs) as text
    costs : the prices of its tampings (its row's, else the line's); None: no cost
    """

    name: str
    folder: str
    where: str
    design: Design
    vehicle: Vehicle
    speed: float
    direction: str
    surveys: Surveys
    traffic_rate: float
    opened: str | None
    by: float
    source: dict = field(default_factory=dict)
    costs: CostModel | None = None

    @property
    def last(self) -> float:
        """The last survey's traffic [axle loads]."""
        return float(self.surveys.traffic[-1])


@dataclass(frozen=True)
class LifeSetup:
    """The life each calibrated transition runs, from its last survey to its horizon
    (see the module text).

    Parameters
    ----------
    members : posterior members whose lives run besides the median track's, for the
        P10/P50/P90 of the cost [-]; 0: the median track's alone
    maintenance : when and where the track is tamped; tamping alone, whenever the
        largest SR exceeds :data:`TAMPING_LEVEL`, by default
    """

    members: int = 0
    maintenance: MaintenancePolicy = MaintenancePolicy(trigger=TAMPING_LEVEL)

    def __post_init__(self):
        if isinstance(self.members, bool) or not 0 <= self.members <= 1000:
            raise LineError(f"cost_members: from 0 to 1000, not {self.members!r}")


@dataclass(frozen=True)
class LineSetup:
    """What every transition's calibration shares.

    Parameters
    ----------
    prior : the prior of gamma (and of freed law parameters)
    settings : members, iterations, seed, localisation, level (its horizon is each
        transition's own)
    options : the long-term loop's options
    pass_options : the train runs' options
    forward : the forward model of the members (a module-level function, so that Dask
        can send it); the long-term loop by default
    life : the life each calibrated transition runs for its cost; None: none (no
        cost)
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive); None: a smooth rail. One in ``pass_options`` (deprecated there) is
        taken as this
    """

    prior: Prior = Prior()
    settings: Settings = Settings()
    options: LongTermOptions = LongTermOptions(tolerance=0.05e-3)
    pass_options: PassOptions = PassOptions()
    forward: Callable[..., MemberRun] = run_member
    life: LifeSetup | None = LifeSetup()
    irregularity: tuple[np.ndarray, np.ndarray] | None = None

    def __post_init__(self):
        options, profile = run_irregularity(self.pass_options, self.irregularity)
        object.__setattr__(self, "pass_options", options)
        object.__setattr__(self, "irregularity", profile)

    @property
    def pass_content(self) -> PassOptions:
        """The train-run options with the rail irregularity among them, as the
        transitions' keys and provenance describe them (as they did when the options
        held it)."""
        return options_content(self.pass_options, self.irregularity)


@dataclass(frozen=True)
class Outcome:
    """A transition's calibration: the assimilation, or why there is none.

    Attributes
    ----------
    assimilation : the assimilation; None when it failed
    error : the failure ("" when none)
    wall_s : its wall time [s]
    life : the tampings of its life (:func:`transition_life`); None: no life was run
    """

    assimilation: Assimilation | None
    error: str = ""
    wall_s: float = 0.0
    life: dict | None = None


def _problem(t: Transition, setup: LineSetup) -> Problem:
    law = t.design.settlement or make_law()
    return Problem(t.design, t.vehicle, t.speed, t.direction, setup.options, setup.pass_options,
                   law, irregularity=setup.irregularity)  # fmt: skip


def calibrate_transition(t: Transition, setup: LineSetup) -> Outcome:
    """Calibrate one transition and run its posterior to its horizon; never raises.

    Parameters
    ----------
    t : the transition
    setup : what the transitions share

    Returns
    -------
    outcome : the assimilation, or the error that stopped it
    """
    t0 = time.perf_counter()
    try:
        settings = replace(setup.settings, horizon=max(t.by, t.last))
        a = assimilate(_problem(t, setup), t.surveys, setup.prior, settings, forward=setup.forward)
    except Exception as exc:  # a failed transition is a result, not a crash of the line
        return Outcome(None, f"{type(exc).__name__}: {exc}", time.perf_counter() - t0)
    life = None if setup.life is None else transition_life(t, setup, a)
    return Outcome(a, "", time.perf_counter() - t0, life)


def _calibrated(a: Assimilation, origin: str) -> CalibratedTrack:
    """The posterior of ``a`` as the decisions take it: what
    :func:`~tracktransition.io.assimilation_files.read_calibration` reads back from the
    files of the assimilation."""
    p = a.problem
    lay = p.layout
    j = p.settles - int(np.flatnonzero(lay.in_design)[0])
    settlement = np.full((len(a.posterior), a.surveys.traffic.size, p.n_sleepers), np.nan)
    for m, r in enumerate(a.posterior):
        if not r.error:  # a failed member's stays NaN: it is not drawn
            settlement[m] = r.at_surveys[:, j]
    return CalibratedTrack(
        origin=origin,
        key=a.key,
        design=p.design.name,
        design_sha1=design_sha1(p.design),
        law=p.law,
        free=p.free,
        params=a.params[-1],
        gamma=a.gamma(-1),
        seat=lay.number[p.settles],
        x=lay.x[p.settles],
        surveys=np.asarray(a.surveys.traffic, float),
        settlement=settlement,
        vehicle=p.vehicle.name,
        vehicle_sha1=vehicle_sha1(p.vehicle),
        speed=p.speed,
        direction=p.direction,
        options=p.options,
        pass_options_sha1=pass_options_sha1(p.pass_content),
    )


def _life(
    problem: Problem, params: np.ndarray, t: Transition, life: LifecycleOptions, setup: LineSetup
) -> LifecycleResult:
    """A member's life from its state at the last survey, without prices (as
    :func:`~tracktransition.assimilation.decide.calibrated_lifecycle` runs it)."""
    design, law, start = survey_state(problem, params)
    return run_lifecycle(
        design,
        t.vehicle,
        t.speed,
        t.direction,
        replace(life, start=start.traffic),
        None,
        setup.options,
        problem.pass_options,
        law=law,
        start=start,
        irregularity=problem.irregularity,
    )


def _tampings(res: LifecycleResult) -> list[list[float]]:
    """[year of the life, tamped length [m]] of each tamping (the cost's inputs, as
    :func:`~tracktransition.lcc.run.run_lifecycle` prices them)."""
    life = res.options
    return [[(e.axle_loads - life.start) / life.rate, e.length] for e in res.longterm.events]


def transition_life(t: Transition, setup: LineSetup, a: Assimilation) -> dict:
    """The tampings of a calibrated transition's life from its last survey to its
    horizon, on the posterior median track and on ``setup.life.members`` members
    (see the module text); never raises.

    Parameters
    ----------
    t : the transition
    setup : what the transitions share (its ``life`` set)
    a : its assimilation

    Returns
    -------
    life : JSON values: ``years`` (the life's), ``maintenance`` (its policy in words),
        ``start_mgt`` (the state's traffic),
        ``tampings`` ([year, length in m] of each, the median track's),
        ``member_tampings`` (the same per member), ``first_tamping`` (the median
        track's, as MGT, years after the last survey and date; None: none within the
        horizon), ``error`` (None; else the life's failure and nothing else)
    """
    spec = setup.life
    assert spec is not None
    try:
        cal = _calibrated(a, t.folder)
        problem = cal.problem(t.design, t.vehicle, t.speed, t.direction, setup.pass_options,
                              irregularity=setup.irregularity)  # fmt: skip
        life = LifecycleOptions(t.traffic_rate, (t.by - t.last) / t.traffic_rate, spec.maintenance)
        picked = cal.draw(min(spec.members, cal.ran.size))
        runs = [_life(problem, z, t, life, setup) for z in [cal.mean_params, *cal.params[picked]]]
    except Exception as exc:  # the calibration stands without its cost
        return {"error": f"{type(exc).__name__}: {exc}"}
    events = runs[0].longterm.events
    return {
        "years": life.years,
        "maintenance": runs[0].report().maintenance,
        "start_mgt": runs[0].options.start * _MGT,
        "tampings": _tampings(runs[0]),
        "member_tampings": [_tampings(r) for r in runs[1:]],
        "first_tamping": _when(t, events[0].axle_loads) if events else None,
        "error": None,
    }


def transition_key(t: Transition, setup: LineSetup) -> str:
    """The hash of everything a transition's result follows from (a content hash).

    Parameters
    ----------
    t : the transition
    setup : what the transitions share
    """
    fwd = setup.forward
    parts = {
        "design": fingerprint(t.design),
        "vehicle": fingerprint(t.vehicle),
        "run": [t.speed, t.direction, t.traffic_rate, t.opened, t.by],
        # where the surveys were read from (file, lines) is not what they say
        "surveys": canonical(replace(t.surveys, origin="", line=np.zeros(0, np.int64))),
        "prior": asdict(setup.prior),
        "settings": asdict(setup.settings),
        "options": canonical(setup.options),
        "pass": canonical(setup.pass_content),  # the profile among the options, as before
        "forward": f"{fwd.__module__}.{fwd.__qualname__}",
        # the life's runs, not its prices (:func:`priced` applies them to every record)
        "life": None if setup.life is None else canonical(setup.life),
        "version": __version__,
    }
    blob = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def _when(t: Transition, traffic: float) -> dict:
    """A traffic as MGT, years after the last survey and (with an opening date) a date."""
    if not math.isfinite(traffic):
        return {"mgt": None, "years": None, "date": None}
    date = None
    if t.opened:
        days = traffic / t.traffic_rate * _DAYS_PER_YEAR
        date = (_date(t.opened, "opened") + dt.timedelta(days=days)).isoformat()
    return {"mgt": traffic * _MGT, "years": (traffic - t.last) / t.traffic_rate, "date": date}


def _identity(t: Transition, key: str) -> dict:
    return {
        "name": t.name,
        "folder": t.folder,
        "key": key,
        **{k: t.source.get(k) for k in ("design", "overrides", "measurements", "costs")},
        "vehicle": t.vehicle.name,
        "speed_kmh": t.speed * 3.6,
        "direction": t.direction,
        "traffic_rate_mgt_per_year": t.traffic_rate * _MGT,
        "opened": t.opened,
        "surveys": int(t.surveys.traffic.size),
        "last_survey_mgt": t.last * _MGT,
        "last_survey_date": _when(t, t.last)["date"],
        "horizon_mgt": t.by * _MGT,
        "horizon_date": _when(t, t.by)["date"],
    }


def transition_record(t: Transition, key: str, outcome: Outcome) -> dict:
    """A transition's line of the ranking: its inputs and its forecast (display units).

    Parameters
    ----------
    t : the transition
    key : its :func:`transition_key`
    outcome : its calibration

    Returns
    -------
    record : JSON values: what identifies the transition, ``status`` ("done" or
        "failed") and ``error``; per SR level L: ``L_threshold_mm``, ``L_P10_mgt`` ..
        ``L_P90_mgt``, ``L_P50_years`` (after the last survey), ``L_P50_date``,
        ``L_p_by_horizon``; ``members`` that ran, ``not_identified`` and ``wall_s``
        (None where there is no value: beyond the horizon, or failed); with a life,
        ``life`` (:func:`transition_life`) and the fields of :data:`COST_FIELDS` that
        need no prices (the first tamping, the tampings, the cost members, the
        life's error; :func:`priced` adds the rest)
    """
    rec = _identity(t, key) | {"status": "failed", "error": outcome.error or None}
    rec["wall_s"] = outcome.wall_s
    a = outcome.assimilation
    if a is None:
        return rec
    fc = forecast(a, t.by)
    if fc["members"] < 2:  # no forecast to rank by
        bad = next((r.error for r in a.posterior if r.error), "")
        n = len(a.posterior)
        rec["error"] = (
            f"NumericalError: {n - fc['members']} of {n} posterior members failed to the "
            f"horizon ({bad})"
        )
        return rec
    rec |= {"status": "done", "error": None, "members": fc["members"]}
    for name in SR_THRESHOLD_NAMES:
        row = fc[name]
        rec[f"{name}_threshold_mm"] = row["threshold"] * 1e3
        for q in (10, 50, 90):
            w = _when(t, row[f"P{q}"])
            rec[f"{name}_P{q}_mgt"] = w["mgt"]
            rec[f"{name}_P{q}_years"] = w["years"]
            rec[f"{name}_P{q}_date"] = w["date"]
        rec[f"{name}_p_by_horizon"] = row["p_exceeded_by"]
    rec["not_identified"] = list(a.diagnostics()["not_identified"])
    if outcome.life is not None:
        rec |= _life_fields(outcome.life)
    return rec


def _life_fields(life: dict) -> dict:
    """The cost fields of a record that its life gives without prices."""
    if life.get("error"):
        return {"life": life, "cost_error": life["error"]}
    first = life["first_tamping"] or {}
    return {
        "life": life,
        "first_tamping_years": first.get("years"),
        "first_tamping_mgt": first.get("mgt"),
        "first_tamping_date": first.get("date"),
        "tampings": len(life["tampings"]),
        "cost_members": len(life["member_tampings"]),
        "cost_error": None,
    }


def priced(record: dict, costs: CostModel | None) -> dict:
    """A record with its life's tampings priced: the currency and the NPV of tamping
    alone to the horizon, on the median track and P10/P50/P90 over the cost members.

    The NPV is :func:`~tracktransition.lcc.costs.life_cost`'s without construction (the
    track is in service), that of ``lifecycle --calibration`` on the same track.

    Parameters
    ----------
    record : a transition's record (:func:`transition_record`)
    costs : its prices; None: none (the cost fields None)

    Returns
    -------
    record : a copy, with every field of :data:`COST_FIELDS` (None where there is no
        value: no life, no prices, a failed transition or life, no cost members)
    """
    out = dict.fromkeys(COST_FIELDS) | record
    out |= dict.fromkeys(("currency", "tamping_npv", *_NPV_Q))
    life = record.get("life")
    if record.get("status") != "done" or not life or life.get("error") or costs is None:
        return out

    def npv(tampings) -> float:
        return life_cost({}, [(y, length) for y, length in tampings], costs, life["years"]).npv

    out["currency"] = costs.currency
    out["tamping_npv"] = npv(life["tampings"])
    if life["member_tampings"]:
        q = quantiles([npv(m) for m in life["member_tampings"]])
        out |= {f"tamping_npv_{k}": v for k, v in q.items()}
    return out


_NPV_Q = ("tamping_npv_P10", "tamping_npv_P50", "tamping_npv_P90")


class TransitionStore(Protocol):
    """Where the transitions' results are kept (files:
    :class:`~tracktransition.io.line_files.FolderStore`)."""

    def load(self, t: Transition, key: str) -> dict | None:
        """The record of a transition finished under ``key``, else None."""
        ...

    def save(self, t: Transition, record: dict, assimilation: Assimilation | None) -> dict:
        """Keep a transition's result (complete or not at all); returns its record."""
        ...

    def update(self, t: Transition, record: dict) -> None:
        """Keep a finished transition's record priced again (its runs stay as they are)."""
        ...


def _submitted(client, todo, setup, done) -> None:
    """Run the transitions on a Dask client, each handed to ``done`` as it finishes."""
    from distributed import as_completed  # the optional extra of the studies

    futs = {
        client.submit(
            calibrate_transition, t, setup, key=f"transition-{t.folder}-{k}", pure=False
        ): t
        for t, k in todo
    }
    for fut in as_completed(futs):
        t = futs[fut]
        try:
            outcome = fut.result()
        except Exception as exc:  # e.g. KilledWorker after repeated worker deaths
            outcome = Outcome(None, f"{type(exc).__name__}: {exc}")
        done(t, outcome)


def run_line(
    transitions: list[Transition],
    setup: LineSetup,
    store: TransitionStore | None = None,
    *,
    client=None,
    progress: Callable[[dict], None] | None = None,
) -> list[dict]:
    """Every transition's record, in the table's order; finished ones are reused.

    Parameters
    ----------
    transitions : the line's transitions
    setup : what they share
    store : where each result is kept and found again; None: nowhere
    client : a dask.distributed client (:func:`~.runner.open_cluster`); None: one
        after another in this process
    progress : called with each record as it is finished or found

    Returns
    -------
    records : :func:`transition_record` of each, with ``reused`` (found in the store)
    """
    records: dict[str, dict] = {}
    todo = []
    for t in transitions:
        key = transition_key(t, setup)
        rec = store.load(t, key) if store is not None else None
        if rec is not None:  # priced again: the prices may be others now
            now = priced(rec | {"costs": t.source.get("costs")}, t.costs)
            if store is not None and any(now.get(k) != rec.get(k) for k in ("costs", *COST_FIELDS)):
                store.update(t, now)
            records[t.name] = now | {"reused": True}
            if progress:
                progress(records[t.name])
        else:
            todo.append((t, key))
    keys = {t.name: k for t, k in todo}

    def done(t: Transition, outcome: Outcome) -> None:
        rec = priced(transition_record(t, keys[t.name], outcome), t.costs)
        if outcome.error:
            log.warning("%s: failed: %s", t.name, outcome.error)
        elif rec.get("cost_error"):
            log.warning("%s: its life cycle failed: %s", t.name, rec["cost_error"])
        if store is not None:
            rec = store.save(t, rec, outcome.assimilation)
        records[t.name] = rec | {"reused": False}
        if progress:
            progress(records[t.name])

    if client is None:
        for t, _ in todo:
            done(t, calibrate_transition(t, setup))
    elif todo:
        _submitted(client, todo, setup, done)
    return [records[t.name] for t in transitions]


def ranked_by(records: list[dict]) -> str:
    """What the tamping ranking compares: "date" where every transition has an opening
    date, else "years after the last survey".

    Parameters
    ----------
    records : the transitions' records (:func:`transition_record`)
    """
    dated = bool(records) and all(r.get("opened") for r in records)
    return "date" if dated else "years after the last survey"


def _tamping_time(r: dict, by: str) -> float:
    """The P50 time of a record's first SR_A exceedance on the ranking's scale (inf:
    beyond the horizon)."""
    if by == "date":
        d = r.get(f"{TAMPING_LEVEL}_P50_date")
        return math.inf if d is None else float(_date(d, "date").toordinal())
    y = r.get(f"{TAMPING_LEVEL}_P50_years")
    return math.inf if y is None else float(y)


def cost_value(r: dict) -> float | None:
    """What the cost ranking compares: the P50 NPV over the cost members where they
    ran, else the median track's [currency]; None: no cost.

    Parameters
    ----------
    r : a priced record (:func:`priced`)
    """
    v = r.get("tamping_npv_P50")
    return r.get("tamping_npv") if v is None else v


def rank(records: list[dict], by: str = "tamping") -> list[dict]:
    """The records ranked (see the module text), each with its ``tamping_rank``,
    ``risk_rank`` and ``cost_rank`` (1 first; None for a failed one, and the cost's
    for one without a cost).

    Parameters
    ----------
    records : the transitions' records (:func:`transition_record`, priced)
    by : the order they come in, one of :data:`RANKINGS`

    Returns
    -------
    ranked : copies of the records in that order (:func:`in_order`)

    Raises
    ------
    LineError
        For ``by`` not one of :data:`RANKINGS`.
    """
    if by not in RANKINGS:
        raise LineError(f"rank_by: one of {', '.join(RANKINGS)}, not {by!r}")
    ok = [i for i, r in enumerate(records) if r.get("status") == "done"]
    dated = ranked_by([records[i] for i in ok])
    risk_of = {i: float(records[i].get(f"{TAMPING_LEVEL}_p_by_horizon") or 0.0) for i in ok}
    when = {i: _tamping_time(records[i], dated) for i in ok}
    name = {i: str(records[i]["name"]) for i in ok}
    cost = {i: v for i in ok if (v := cost_value(records[i])) is not None}
    orders = {
        "tamping": sorted(ok, key=lambda i: (when[i], -risk_of[i], name[i])),
        "risk": sorted(ok, key=lambda i: (-risk_of[i], when[i], name[i])),
        "cost": sorted(cost, key=lambda i: (-cost[i], when[i], name[i])),
    }
    out = [dict(r, tamping_rank=None, risk_rank=None, cost_rank=None) for r in records]
    for what, order in orders.items():
        for k, i in enumerate(order):
            out[i][f"{what}_rank"] = k + 1
    return in_order(out, by)


def in_order(ranked: list[dict], by: str = "tamping") -> list[dict]:
    """Ranked records in the order of one ranking: by its rank, those without one after
    (by tamping rank), the failed ones last (in the table's order).

    Parameters
    ----------
    ranked : the records (:func:`rank`)
    by : one of :data:`RANKINGS`
    """
    big = len(ranked) + 1

    def key(r: dict) -> tuple[int, int]:
        own, tamping = r.get(f"{by}_rank"), r.get("tamping_rank")
        return (big if own is None else own, big if tamping is None else tamping)

    return sorted(ranked, key=key)  # stable: the failed ones keep the table's order
