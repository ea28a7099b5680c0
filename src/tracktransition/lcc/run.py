"""A long-term run over a service life with a maintenance policy, and its cost.

The traffic of the life is the rate times the horizon; the long-term loop carries on
through every tamping the policy calls for (:mod:`~tracktransition.longterm.maintenance`);
the tamping events, with the year at which each falls, and the prices of a
:class:`~.costs.CostModel` give the discounted life-cycle cost.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..dynamics.setup import PassOptions
from ..errors import InputError
from ..evaluation.summaries import LifecycleSummary, LongTermSummary
from ..longterm.loop import (
    CheckpointStore,
    LongTermOptions,
    LongTermResult,
    LoopStart,
    run_longterm,
)
from ..longterm.maintenance import MaintenancePolicy
from ..longterm.traffic import TrafficMix
from ..model.design import Design
from ..model.limits import check_limit
from ..model.vehicle import Vehicle
from ..settlement.contract import SettlementLaw
from ..units import AXLE_LOAD_TONNES
from .costs import CostBreakdown, CostModel, construction_cost, life_cost

__all__ = ["LifecycleOptions", "LifecycleResult", "LifecycleReport", "run_lifecycle"]


@dataclass(frozen=True)
class LifecycleOptions:
    """The service life.

    Attributes
    ----------
    rate : traffic rate [axle loads per year]
    years : horizon [years]
    maintenance : when and where to tamp
    start : traffic at which the life starts [axle loads]: 0 for a new track, the last
        survey's for a measured one (its years count from there)
    """

    rate: float
    years: float
    maintenance: MaintenancePolicy
    start: float = 0.0

    def __post_init__(self):
        if not (self.rate > 0 and math.isfinite(self.rate)):
            raise InputError("traffic_rate: must be positive and finite")
        if not (self.years > 0 and math.isfinite(self.years)):
            raise InputError("years: the horizon must be positive and finite")
        if not (self.start >= 0 and math.isfinite(self.start)):
            raise InputError("start: the traffic the life starts at must be >= 0 and finite")
        check_limit(
            "traffic_axles",
            self.traffic_axles,
            "traffic_rate x years",
            "a lower traffic rate or fewer years",
        )
        if self.maintenance.interval is not None:
            check_limit(
                "tampings",
                self.traffic_axles / self.maintenance.interval,
                "maintenance",
                "a longer interval between tampings",
            )

    @property
    def traffic_axles(self) -> float:
        """The traffic at the end of the life [axle loads]."""
        return self.start + self.rate * self.years


@dataclass
class LifecycleResult:
    """The long-term history through the maintenance, the events and the cost."""

    longterm: LongTermResult
    options: LifecycleOptions
    cost: CostBreakdown | None
    #: a life from a calibrated track's last survey: where it starts from and the spread
    #: over the posterior (display units; :mod:`tracktransition.assimilation.decide`)
    calibration: dict | None = None

    def years(self, axle_loads) -> np.ndarray:
        """Traffic as years of the life (from its start) [years].

        Parameters
        ----------
        axle_loads : traffic [axle loads]
        """
        return (np.asarray(axle_loads, float) - self.options.start) / self.options.rate

    def figures(self) -> LifecycleSummary:
        """The key figures: interventions, intervals and costs."""
        res, opt = self.longterm, self.options
        t = [e.axle_loads - opt.start for e in res.events]
        mean = float(np.diff([0.0, *t]).mean()) if t else None
        c = self.cost
        return LifecycleSummary(
            years=opt.years,
            traffic_rate_mgt_per_year=opt.rate * AXLE_LOAD_TONNES / 1e6,
            interventions=len(t),
            mean_interval_years=None if mean is None else mean / opt.rate,
            mean_interval_mgt=None if mean is None else mean * AXLE_LOAD_TONNES / 1e6,
            first_intervention_years=t[0] / opt.rate if t else None,
            currency=c.currency if c else "",
            construction_cost=float(sum(c.construction.values())) if c else None,
            maintenance_cost_discounted=float(sum(c.maintenance.values())) if c else None,
            npv=c.npv if c else None,
        )

    def report(self) -> LifecycleReport:
        """The typed summary: the key figures, the events, the end state and the costs."""
        res, opt = self.longterm, self.options
        return LifecycleReport(
            case=res.case,
            figures=self.figures(),
            axle_loads=float(res.traffic[-1]),
            completed=res.completed,
            maintenance=_policy_text(opt.maintenance),
            events=tuple(
                e.to_dict() | {"year": float(self.years(e.axle_loads))} for e in res.events
            ),
            final=res.summary(),
            cost=self.cost,
            calibration=self.calibration,
        )

    def summary(self) -> dict:
        """Events, intervals, costs and NPV, units in the names (summary.json)."""
        return self.report().to_dict()


@dataclass(frozen=True)
class LifecycleReport:
    """The summary of a life cycle (summary.json): its key figures, the tampings, the
    state at the end of the life and the cost items.

    Attributes
    ----------
    case : the run's name
    figures : interventions, intervals and costs
    axle_loads : the traffic run [axle loads]
    completed : whether the life was run to its end
    maintenance : the policy, in words
    events : per tamping: its fields and the year
    final : the key figures at the end of the life
    cost : the cost items; None: no cost model
    calibration : a life on a calibrated track: its start and its spread; None: a new
        track
    """

    case: str
    figures: LifecycleSummary
    axle_loads: float
    completed: bool
    maintenance: str
    events: tuple[dict, ...]
    final: LongTermSummary
    cost: CostBreakdown | None
    calibration: dict | None = None

    def to_dict(self) -> dict:
        """The summary as summary.json holds it (units in the names)."""
        out = {
            "case": self.case,
            **self.figures.to_dict(),
            "axle_loads": self.axle_loads,
            "completed": self.completed,
            "maintenance": self.maintenance,
            "events": list(self.events),
            "final": self.final.to_dict(),
        }
        c = self.cost
        if c is not None:
            out |= {
                "construction_items": c.construction,
                "maintenance_items_discounted": c.maintenance,
                "cost_by_year_discounted": [float(v) for v in c.by_year],
            }
        if self.calibration is not None:
            out["calibration"] = self.calibration
        return out


def _policy_text(p: MaintenancePolicy) -> str:
    parts = []
    if p.trigger is not None:
        trig = p.trigger if isinstance(p.trigger, str) else f"{p.trigger * 1e3:g} mm"
        parts.append(f"tamping when the largest SR exceeds {trig}")
    if p.d1_trigger is not None:
        parts.append(f"tamping when the largest D1 defect reaches {p.d1_trigger * 1e3:g} mm")
    if p.d1_sd_trigger is not None:
        parts.append(
            "tamping when the largest standard deviation of the D1 level reaches "
            f"{p.d1_sd_trigger * 1e3:g} mm"
        )
    if p.interval is not None:
        parts.append(f"tamping every {p.interval * AXLE_LOAD_TONNES / 1e6:g} MGT")
    return "; ".join(parts) or "never"


def run_lifecycle(
    design: Design,
    vehicle: Vehicle | None,
    speed: float | None,
    direction: str | None,
    life: LifecycleOptions,
    costs: CostModel | None = None,
    opt: LongTermOptions = LongTermOptions(),
    pass_options: PassOptions = PassOptions(),
    law: SettlementLaw | None = None,
    store: CheckpointStore | None = None,
    resume: bool = False,
    progress: Callable[[float, float], None] | None = None,
    mix: TrafficMix | None = None,
    start: LoopStart | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> LifecycleResult:
    """The long term of a design over its life, with maintenance, and what it costs.

    Parameters
    ----------
    design, vehicle : the track and the train (vehicle None with a mix)
    speed : train speed [m/s] (None with a mix)
    direction : "B" or "S" (start side; None with a mix)
    life : traffic rate, horizon and maintenance policy
    costs : the prices; None: no cost
    opt : loop parameters (their traffic is the life's)
    pass_options : numerical options of the train runs
    law : the settlement law (None: the design's, else the default)
    store : where each re-evaluation's checkpoint goes
    resume : continue from the checkpoint in ``store``
    progress : called with (traffic done, traffic) [axle loads]
    mix : the traffic the line carries (:mod:`~tracktransition.longterm.traffic`);
        ``vehicle``, ``speed`` and ``direction`` None with it; None: ``vehicle`` alone
    start : the settled state the life starts from (a measured track's at its last
        survey, :class:`~tracktransition.longterm.loop.LoopStart`), at ``life.start``;
        None: a new track
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive); None: ``pass_options``' (deprecated there), else a smooth rail
    """
    if start is not None and start.traffic != life.start:
        raise InputError(f"start: the state is at {start.traffic:.0f} axle loads, the life "
                         f"starts at {life.start:.0f}")  # fmt: skip
    res = run_longterm(design, vehicle, speed, direction,
                       replace(opt, traffic_axles=life.traffic_axles), pass_options, law=law,
                       store=store, resume=resume, progress=progress,
                       maintenance=life.maintenance, mix=mix, start=start,
                       irregularity=irregularity)  # fmt: skip
    return LifecycleResult(res, life, _cost(design, res, life, costs))


def _cost(design: Design, res: LongTermResult, life: LifecycleOptions,
          costs: CostModel | None) -> CostBreakdown | None:  # fmt: skip
    """The life's cost; a life that starts on a track in service (``life.start`` > 0)
    has no construction cost (it was paid before)."""
    if costs is None:
        return None
    events = [((e.axle_loads - life.start) / life.rate, e.length) for e in res.events]
    built = construction_cost(design, costs) if life.start == 0 else {}
    return life_cost(built, events, costs, life.years)
