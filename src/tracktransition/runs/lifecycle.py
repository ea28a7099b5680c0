"""The life-cycle kind: a long-term run over a service life with maintenance, and its cost."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, ClassVar

from pydantic import Field, InstanceOf, PlainSerializer

from .._lazy import lazy
from ..assimilation.calibrated import CalibratedTrack
from ..dynamics.setup import PassOptions, options_content
from ..errors import InputError
from ..io import names
from ..io.folders import locked
from ..io.provenance import described
from ..lcc import CostModel, LifecycleOptions, LifecycleResult, read_costs, run_lifecycle
from ..lcc.run import LifecycleReport
from ..longterm.loop import LongTermOptions
from ..longterm.maintenance import MaintenancePolicy, policy_from_text
from ..model.design import Design
from ..runkind import RunContext, RunKind
from .base import LoopSpec
from .fields import (
    CostsInput,
    GeometryLimitsInput,
    LawInput,
    MixInput,
    PolicyInput,
    Profile,
    RunProfile,
    TrafficRate,
)
from .longterm import LoopOptionsInput, resolved_law, traffic_args
from .provenance import design_items, kind_provenance, run_items
from .train_run import PassOptionsInput

# Imported on first call (see _lazy): a run of another kind does not need them.
NpzCheckpoint = lazy("tracktransition.io.checkpoint", "NpzCheckpoint")
lifecycle_dataset = lazy("tracktransition.io.lifecycle_files", "lifecycle_dataset")
write_lifecycle_results = lazy("tracktransition.io.lifecycle_files", "write_lifecycle_results")
read_calibration = lazy("tracktransition.io.assimilation_files", "read_calibration")
calibrated_lifecycle = lazy("tracktransition.assimilation.decide", "calibrated_lifecycle")
plot_lifecycle = lazy("tracktransition.plots.lifecycle", "plot_lifecycle")

__all__ = ["LifecycleSpec", "Lifecycle", "LifecycleKind"]


def _calibration_json(value) -> str | None:
    # an object read from a folder is recorded by its folder, which rereads to it
    if isinstance(value, CalibratedTrack):
        return value.origin
    return None if value is None else str(value)


#: An assimilation's output folder or the calibrated track read from it, or None.
CalibrationInput = Annotated[
    Path | InstanceOf[CalibratedTrack] | None, PlainSerializer(_calibration_json, when_used="json")
]


class LifecycleSpec(LoopSpec, RunProfile):
    """The inputs of a life-cycle run (design, vehicle, speed, direction: the base's)."""

    #: [axle loads per year] ("25 MGT/year", "3000 / day")
    traffic_rate: TrafficRate = "25 MGT/year"  # type: ignore[assignment]
    #: the horizon [years]
    years: float = 30.0
    #: a policy, or its text (:func:`~tracktransition.longterm.maintenance.policy_from_text`)
    maintenance: PolicyInput = "SR_100"
    #: a cost model, a cost file or a shipped one ("example"); None: no cost
    costs: CostsInput = "example"
    #: loop options (their traffic is the life's); None: defaults
    options: LoopOptionsInput | None = None
    pass_options: PassOptionsInput = PassOptions()
    #: a settlement law or a name; None: the design's, else Varandas
    law: LawInput = None
    #: the traffic the line carries (as the long-term spec's); None: ``vehicle`` alone
    mix: MixInput = None
    #: an assimilation's output folder (or its :class:`~tracktransition.assimilation.
    #: calibrated.CalibratedTrack`): the life starts at its last survey, in the posterior's
    #: state (:mod:`~tracktransition.assimilation.decide`), under the calibration's traffic
    #: (its mix, or its train without one); None: a new track
    calibration: CalibrationInput = None
    #: posterior members whose lives run besides the mean's, for P10/P50/P90 [-]
    calibration_members: Annotated[int, Field(ge=0, le=1000)] = 0
    #: EN 13848-5 limits of isolated D1 defects by speed class, for a D1 trigger of
    #: ``maintenance`` ("D1_intervention"); None: none
    geometry_limits: GeometryLimitsInput = None
    #: the rail irregularity of every train run (x [m], eta [m], downwards positive);
    #: None: a smooth rail. One in ``pass_options`` (a recorded spec of before) is read
    #: as this.
    irregularity: Profile = None

    profile_options: ClassVar[str] = "pass_options"


@dataclass(frozen=True)
class Lifecycle:
    """A long-term run over a service life with maintenance, and its cost."""

    design: Design
    result: LifecycleResult
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> LifecycleReport:
        """Events, intervals, costs and NPV (``to_dict()``: units in the names)."""
        return self.result.report()

    def to_xarray(self):
        """The history with years, the events and the cost by year (SI units)."""
        return lifecycle_dataset(self.result, self.design)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write lifecycle.nc, summary.json and design.toml into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write the SR / settlement and cost figures

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        write_lifecycle_results(out, self.result, self.design, self.provenance)
        files = [out / names.LIFECYCLE_NC, out / names.SUMMARY_JSON, out / names.DESIGN_TOML]
        if plots:
            files += plot_lifecycle(self.result, out)
        return files


def _life(spec: LifecycleSpec, speed: float) -> LifecycleOptions:
    policy = spec.maintenance
    if not isinstance(policy, MaintenancePolicy):
        limits = spec.geometry_limits
        speed_class = None if limits is None else limits.for_speed(speed)
        policy = policy_from_text(policy, spec.traffic_rate, speed_class)
    try:
        return LifecycleOptions(spec.traffic_rate, float(spec.years), policy)
    except ValueError as exc:
        raise InputError(str(exc)) from None


class LifecycleKind(RunKind):
    """A long-term run over a service life, tamping by a policy, and its cost."""

    name = "lifecycle"
    spec = LifecycleSpec
    result = Lifecycle
    help = "a service life with maintenance (tamping) and its cost"

    def run(self, spec: LifecycleSpec, context: RunContext = RunContext()) -> Lifecycle:
        """The life cycle of ``spec``; ``context.progress`` is called with (axle loads
        done, axle loads), a checkpoint written at every re-evaluation and tamping."""
        d = spec.design
        mix, v, sp, di, (loop_v, loop_sp, loop_di) = traffic_args(spec)
        life = _life(spec, sp)
        costs = spec.costs
        cost = costs if isinstance(costs, CostModel) or costs is None else read_costs(costs)
        law = resolved_law(spec.law, d)
        store = NpzCheckpoint(context.checkpoint) if context.checkpoint is not None else None
        opt = spec.options or LongTermOptions()
        if spec.calibration is None:
            res = run_lifecycle(d, loop_v, loop_sp, loop_di, life, cost, opt, spec.pass_options,
                                law=law, store=store, resume=context.resume,
                                progress=context.progress, mix=mix,
                                irregularity=spec.irregularity)  # fmt: skip
        else:
            res = _calibrated(spec, v, sp, di, life, cost, opt, law, store, context)
        ran = res.longterm.mix  # the mix as run: set when a mix was given
        extra: dict = {} if ran is None else {"traffic_mix": ran.describe()}
        if res.calibration is not None:
            extra["calibration"] = {k: res.calibration[k] for k in ("folder", "key")}
        if spec.geometry_limits is not None:
            extra["geometry_limits"] = described(spec.geometry_limits)
        prov = kind_provenance(self, spec, **design_items(d), **run_items(v, sp, di),
                               lifecycle_options=life, costs=cost, longterm_options=opt,
                               pass_options=_options(spec), settlement_law=law,
                               resumed=context.resume, **extra)  # fmt: skip
        return Lifecycle(d, res, prov)


def _options(spec: LifecycleSpec) -> PassOptions:
    """The train-run options with the run's irregularity among them, as provenance
    records them (as it did when the options held it)."""
    return options_content(spec.pass_options, spec.irregularity)


def _calibrated(spec: LifecycleSpec, v, sp, di, life, cost, opt, law, store, context):
    """The life of ``spec``'s calibrated track from its last survey (under the spec's
    traffic mix, which must be the calibration's, or its train)."""
    cal = spec.calibration
    cal = read_calibration(cal) if not isinstance(cal, CalibratedTrack) else cal
    if spec.law is not None:
        cal.check_law(law)
    return calibrated_lifecycle(cal, spec.design, v, sp, di, life, cost, opt, spec.pass_options,
                                spec.calibration_members, store, context.resume,
                                context.progress, spec.mix, spec.irregularity)  # fmt: skip
