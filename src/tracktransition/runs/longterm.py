"""The long-term kind (Modules I-IV, §6.2): the loop of Fig. 6-2 to a traffic."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

from .._lazy import lazy
from ..dynamics.setup import PassOptions, options_content
from ..evaluation.components import ComponentLoads
from ..evaluation.en13848 import SpeedClass, judge
from ..evaluation.summaries import LongTermSummary
from ..io.folders import locked
from ..io.names import DESIGN_TOML, LONGTERM_NC, SETTLEMENT_CSV, SUMMARY_JSON, VEHICLE_TOML
from ..io.provenance import described
from ..longterm.loop import LongTermOptions, LongTermResult, run_longterm
from ..longterm.traffic import TrafficMix
from ..model.design import Design
from ..model.vehicle import Vehicle
from ..runkind import RunContext, RunKind
from ..settlement.contract import SettlementLaw, make_law
from ..track.layout import resolve_layout
from .base import LoopSpec
from .fields import (
    GeometryLimitsInput,
    LawInput,
    MixInput,
    Profile,
    RunProfile,
    Traffic,
    TrafficRate,
    options_field,
)
from .provenance import design_items, kind_provenance, run_items
from .train_run import PassOptionsInput

# Imported on first call (see _lazy): a run of another kind does not need them.
NpzCheckpoint = lazy("tracktransition.io.checkpoint", "NpzCheckpoint")
longterm_dataset = lazy("tracktransition.io.longterm_files", "longterm_dataset")
write_longterm_results = lazy("tracktransition.io.longterm_files", "write_longterm_results")
plot_longterm = lazy("tracktransition.plots.longterm", "plot_longterm")

__all__ = ["LongTermSpec", "LongTerm", "LongTermKind", "LOOP_UNITS", "LoopOptionsInput"]

#: SI unit of the loop options that carry one (others are numbers or words).
LOOP_UNITS = {"delta_s": "m", "tolerance": "m", "substep": "m", "max_step": "m"}
#: The loop's options: the object, or a table of its fields.
LoopOptionsInput = options_field(LongTermOptions, LOOP_UNITS)


class LongTermSpec(LoopSpec, RunProfile):
    """The inputs of a long-term run (design, vehicle, speed, direction: the base's)."""

    #: [axle loads] (a mass such as "80 MGT" at 19.5 t per axle)
    traffic: Traffic = "80 MGT"  # type: ignore[assignment]
    #: loop options; their ``traffic_axles`` is replaced by ``traffic``; None: defaults
    options: LoopOptionsInput | None = None  # type: ignore[valid-type]
    pass_options: PassOptionsInput = PassOptions()
    #: a settlement law or a name; None: the design's, else Varandas
    law: LawInput = None
    #: [axle loads per year] for the figures and the summary in years; None: none
    traffic_rate: TrafficRate | None = None
    #: the traffic the line carries (every member a train run at each state); None:
    #: ``vehicle`` alone, else ``vehicle``, ``speed`` and ``direction`` are not used
    mix: MixInput = None
    #: EN 13848-5 limits of isolated D1 defects by speed class; None: the D1 figures alone
    geometry_limits: GeometryLimitsInput = None
    #: the rail irregularity of every train run (x [m], eta [m], downwards positive);
    #: None: a smooth rail. One in ``pass_options`` (a recorded spec of before) is read
    #: as this.
    irregularity: Profile = None

    profile_options: ClassVar[str] = "pass_options"


@dataclass(frozen=True)
class LongTerm:
    """Modules I-IV: settlement, gaps and SR values under traffic."""

    design: Design
    result: LongTermResult
    provenance: dict = field(default_factory=dict)  #: what it was computed from
    traffic_rate: float | None = None  #: axle loads per year, for years; None: none
    #: EN 13848-5 limits of the line speed's class; None: the D1 figures alone
    geometry_limits: SpeedClass | None = None

    @property
    def summary(self) -> LongTermSummary:
        """The key figures at the end of the long-term loop (in years too, at a rate;
        with the EN 13848-5 level the largest D1 defect reaches, given limits, and the
        level its largest standard deviation reaches, given limits of it)."""
        s = self.result.summary(self.traffic_rate)
        lim = self.geometry_limits
        if lim is None or s.d1_max_mm is None:
            return s
        s = replace(
            s,
            en13848_level=judge(s.d1_max_mm * 1e-3, lim),
            en13848_alert_mm=lim.alert * 1e3,
            en13848_intervention_mm=lim.intervention * 1e3,
            en13848_immediate_action_mm=lim.immediate_action * 1e3,
        )
        sd = lim.sd_limits()
        if not sd or s.d1_sd_mm is None:
            return s
        mm = {k: v * 1e3 for k, v in sd.items()}
        return replace(
            s,
            en13848_sd_level=judge(s.d1_sd_mm * 1e-3, sd),
            en13848_sd_alert_mm=mm.get("alert"),
            en13848_sd_intervention_mm=mm.get("intervention"),
            en13848_sd_immediate_action_mm=mm.get("immediate_action"),
        )

    @property
    def component_loads(self) -> ComponentLoads | None:
        """The component loads of the last train run, against their limits
        (:mod:`~tracktransition.evaluation.components`); None for a result read back."""
        return self.result.components

    def to_xarray(self):
        """The long-term histories as an xarray Dataset (SI units)."""
        return longterm_dataset(self.result, self.design, self.traffic_rate)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write longterm.nc, summary.json (the last train run's component loads as its
        table ``component_loads``), design.toml and settlement.csv into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write Figs. 6-3 to 6-9

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        res, rate = self.result, self.traffic_rate
        write_longterm_results(
            out, res, self.design, self.provenance, rate, self.summary, self.component_loads
        )
        files = [out / LONGTERM_NC, out / SUMMARY_JSON, out / DESIGN_TOML,
                 out / SETTLEMENT_CSV]  # fmt: skip
        files += [out / VEHICLE_TOML] if self.provenance else []
        if plots:
            layout = resolve_layout(self.design)
            files += plot_longterm(res, out, layout, rate)
        return files


def resolved_law(law: SettlementLaw | str | None, design: Design) -> SettlementLaw | None:
    """A law given by name made from the design's law (its parameters where the kind is
    the same); an object or None as it is."""
    return make_law(law, design.settlement) if isinstance(law, str) else law


class LongTermKind(RunKind):
    """The long-term loop of Fig. 6-2 to a traffic (Modules I-IV, §6.2)."""

    name = "longterm"
    spec = LongTermSpec
    result = LongTerm
    help = "long-term analysis (Modules I-IV): settlement, gaps and SR values under traffic"

    def run(self, spec: LongTermSpec, context: RunContext = RunContext()) -> LongTerm:
        """The long-term run of ``spec``; ``context.progress`` is called with (axle loads
        done, axle loads), a checkpoint written at every re-evaluation."""
        d = spec.design
        opt = replace(spec.options or LongTermOptions(), traffic_axles=spec.traffic)
        law = resolved_law(spec.law, d)
        store = NpzCheckpoint(context.checkpoint) if context.checkpoint is not None else None
        mix, v, sp, di, (loop_v, loop_sp, loop_di) = traffic_args(spec)
        limits = spec.geometry_limits
        speed_class = None if limits is None else limits.for_speed(sp)
        res = run_longterm(d, loop_v, loop_sp, loop_di, opt, spec.pass_options, law=law,
                           store=store,
                           resume=context.resume, progress=context.progress,
                           mix=mix, irregularity=spec.irregularity)  # fmt: skip
        extra: dict = {} if res.mix is None else {"traffic_mix": res.mix.describe()}
        if limits is not None:
            extra["geometry_limits"] = described(limits)
        prov = kind_provenance(self, spec, **design_items(d), **run_items(v, sp, di),
                               longterm_options=opt,
                               pass_options=options_content(spec.pass_options, spec.irregularity),
                               settlement_law=res.law if law is None else law,
                               resumed=context.resume, **extra, **context.notes)  # fmt: skip
        rate = spec.traffic_rate
        return LongTerm(d, res, prov, None if rate is None else float(rate), speed_class)


def traffic_args(
    spec: LoopSpec,
) -> tuple[TrafficMix | None, Vehicle, float, str, tuple[Vehicle | None, float | None, str | None]]:
    """(mix, vehicle, speed, side, the loop's vehicle, speed and side) of a spec (a
    long-term or a life-cycle spec): the line's (:meth:`~.base.LoopSpec.line`), and for
    the loop None with a mix, else the spec's vehicle."""
    mix: TrafficMix | None = getattr(spec, "mix", None)
    v, sp, di = spec.line()
    return mix, v, sp, di, ((v, sp, di) if mix is None else (None, None, None))
