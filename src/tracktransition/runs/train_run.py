"""The train-run kind (Module II, §5.4): one vehicle over a design at constant speed."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .._lazy import lazy
from ..dynamics.run import PassResult, run_pass
from ..dynamics.setup import PassOptions, PassScenario, options_content
from ..evaluation.components import ComponentLoads, component_loads
from ..evaluation.deck import DeckFigures, deck_figures
from ..evaluation.summaries import PassSummary
from ..evaluation.wheel_rail import pass_summary
from ..io.folders import locked
from ..io.names import DESIGN_TOML, PASS_CSV, PASS_NC, SUMMARY_JSON, VEHICLE_TOML
from ..io.pass_files import pass_dataset, write_pass_results
from ..model.design import Design
from ..runkind import RunContext, RunKind
from ..track.layout import resolve_layout
from .base import DirectionSpec
from .fields import Profile, RunProfile, SeatArray, options_field
from .provenance import design_items, kind_provenance, run_items

# Imported on first call (see _lazy): a run of another kind does not need them.
plot_pass = lazy("tracktransition.plots.dynamics", "plot_pass")

__all__ = ["TrainRunSpec", "TrainRun", "TrainRunKind", "PASS_UNITS"]

#: SI unit of the train-run options that carry one (others are numbers or words).
PASS_UNITS = {"time_step": "s", "margin": "m", "rail_modes_hz": "Hz", "wake_length": "m"}
#: The numerical options of a train run: the object, or a table of its fields.
PassOptionsInput = options_field(PassOptions, PASS_UNITS)


class TrainRunSpec(DirectionSpec, RunProfile):
    """The inputs of one train run (design, vehicle, speed, direction: the base's)."""

    options: PassOptionsInput = PassOptions()  # type: ignore[valid-type]
    #: ballast settlement per seat, boundary seats included [m]; None: none
    settlement: SeatArray | None = None
    #: the rail irregularity (x [m], eta [m], downwards positive); None: a smooth rail.
    #: One in ``options`` (a recorded spec of before) is read as this.
    irregularity: Profile = None


@dataclass(frozen=True)
class TrainRun:
    """Module II: one train run; ``result`` holds the histories (SI units)."""

    design: Design
    result: PassResult
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> PassSummary:
        """The key figures of the run (dynamic factor, CV, extremes)."""
        return pass_summary(self.result)

    @property
    def component_loads(self) -> ComponentLoads:
        """The largest loads on the ballast and the subgrade and the rail's largest moment,
        against their limits (:mod:`~tracktransition.evaluation.components`)."""
        return component_loads(self.result, self.design)

    @property
    def deck(self) -> DeckFigures | None:
        """The largest deflection of a bridge deck or approach slab under the train
        (:mod:`~tracktransition.evaluation.deck`); None without one."""
        return deck_figures(self.result)

    def to_xarray(self):
        """The histories of the run as an xarray Dataset (SI units in the attributes)."""
        return pass_dataset(self.result, self.design, self.summary)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write pass.nc (and its histories as CSV), summary.json (the component loads
        as its table ``component_loads``, a deck's deflection as ``deck``) and
        design.toml into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write Figs. 5-5 to 5-10

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        r, d = self.result, self.design
        write_pass_results(
            out, r, d, self.summary, self.provenance, self.component_loads, self.deck
        )
        files = [
            out / PASS_NC,
            *(out / n for n in PASS_CSV),
            out / SUMMARY_JSON,
            out / DESIGN_TOML,
        ]
        files += [out / VEHICLE_TOML] if self.provenance else []
        if plots:
            files += plot_pass(self.result, out, resolve_layout(self.design))
        return files


class TrainRunKind(RunKind):
    """One vehicle over a design at constant speed (Module II, §5.4)."""

    name = "pass"
    spec = TrainRunSpec
    result = TrainRun
    help = "one train run (Module II): wheel-rail forces, wheel level, sleeper forces"

    def run(self, spec: TrainRunSpec, context: RunContext = RunContext()) -> TrainRun:
        """The train run of ``spec``; ``context.progress`` is called with (steps done,
        steps)."""
        d, v = spec.design, spec.vehicle
        sc = PassScenario(d, v, spec.speed, spec.direction, spec.settlement, spec.irregularity)
        run = run_pass(sc, spec.options, context.progress)
        # the profile among the options, as the provenance has always recorded it
        shown = options_content(spec.options, spec.irregularity)
        prov = kind_provenance(self, spec, **design_items(d),
                               **run_items(v, sc.speed, spec.direction),
                               pass_options=shown, settlement=spec.settlement,
                               **context.notes)  # fmt: skip
        return TrainRun(d, run, prov)
