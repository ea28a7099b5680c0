"""The optimisation kind: which design, a search of the design space with Optuna.

Its spec is the optimisation file's
(:class:`~tracktransition.studies.search_specs.OptimisationFile`); the search itself is
:mod:`tracktransition.studies.optimise`. Its trials are study cases, run in a work
folder (the journal and the case cache; see :mod:`~tracktransition.runs.searches`):
run again in the same folder, an optimisation continues.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from .._lazy import lazy
from ..io import names
from ..io.folders import locked
from ..model.design import Design
from ..runkind import RunContext, RunKind
from ..studies.search import trial_case
from ..studies.search_specs import OptimisationFile
from ..studies.search_summaries import OptimisationSummary, optimisation_summary
from .searches import check_calibrated, given_folder, run_cases, search_provenance

if TYPE_CHECKING:
    from ..assimilation.calibrated import CalibratedTrack
    from ..studies.optimise import OptimisationSpec, Trial

# Imported on first call (see _lazy): a run of another kind does not need them.
achievement = lazy("tracktransition.studies.optimise", "achievement")
optimisation_spec = lazy("tracktransition.studies.optimise", "optimisation_spec")
pareto = lazy("tracktransition.studies.optimise", "pareto")
run_optimisation = lazy("tracktransition.studies.optimise", "run_optimisation")
with_posterior = lazy("tracktransition.studies.optimise", "with_posterior")
optimisation_dataset = lazy("tracktransition.io.search_files", "optimisation_dataset")
write_optimisation = lazy("tracktransition.io.search_files", "write_optimisation")
plot_optimisation = lazy("tracktransition.plots.search", "plot_optimisation")

__all__ = ["OptimiseKind", "Optimisation", "OptimisationFile"]


@dataclass(frozen=True)
class Optimisation:
    """An optimisation's trials, its Pareto front (the best trial for one objective), and
    the reference designs' outputs."""

    spec: OptimisationSpec
    trials: list
    front: list
    references: dict
    out: Path | None  #: the work folder (journal, case cache); None: a temporary one
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def best(self) -> Trial | None:
        """The best feasible trial (for several objectives, the first of the front)."""
        return self.front[0] if self.front else None

    def design(self, trial: Trial) -> Design:
        """The complete design of a trial (a :class:`~tracktransition.studies.optimise.Trial`)."""
        return trial_case(
            self.spec.base,
            self.spec.components,
            self.spec.variables,
            trial.values,
            f"trial {trial.number}",
        ).design

    @property
    def summary(self) -> OptimisationSummary:
        """Trials, feasibility, the best trial's figures, the references'."""
        return optimisation_summary(self.spec, self.trials, self.front, self.references)

    def to_xarray(self):
        """Every trial's variables, objectives and feasibility (trials.nc) along ``trial``."""
        return optimisation_dataset(self.spec, self.trials, self.front)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write trials.csv, trials.nc, summary.json, best/design.toml, the Pareto
        designs (pareto/trial-N.toml) and the figures into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write the convergence, Pareto-front and parallel-coordinates figures

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        designs = {t.number: self.design(t) for t in self.front}
        write_optimisation(
            out, self.spec, self.trials, self.front, designs, self.references, self.provenance
        )
        files = [out / names.TRIALS_CSV, out / names.TRIALS_NC, out / names.SUMMARY_JSON]
        if self.front:
            first = self.front[0].number
            files += [out / names.BEST_DIR / names.DESIGN_TOML]
            files += [out / names.PARETO_DIR / f"trial-{n}.toml" for n in designs if n != first]
        if plots:
            files += plot_optimisation(out, self.spec, self.trials, self.front, self.references)
        return files


def best_first(spec: OptimisationSpec, trials: list, references: dict) -> list:
    """The Pareto front, the best trial first: by the achievement against the first
    reference (``scalarise``), or the one best trial of a single objective.

    Parameters
    ----------
    spec : the optimisation
    trials : its finished trials
    references : each reference design's outputs
    """
    front = pareto(trials, spec.objectives)
    if spec.scalarise:
        ref = references[spec.references[0]]
        return sorted(front, key=lambda t: achievement(t.outputs, ref, spec.objectives))
    if len(spec.objectives) == 1:
        sign = 1.0 if spec.objectives[0].direction == "minimize" else -1.0
        return sorted(front, key=lambda t: sign * t.outputs[spec.objectives[0].key])[:1]
    return front


def _is_trial(rec: dict) -> bool:
    name = str(rec.get("name", ""))
    return name.startswith("trial ") and not name.endswith("(static)")


class OptimiseKind(RunKind):
    """A search of the design space with Optuna, its trials run as study cases."""

    name = "optimise"
    spec = OptimisationFile
    result = Optimisation
    help = "a search of the design space (Optuna): which design"

    def run(
        self,
        spec: OptimisationFile,
        context: RunContext = RunContext(),
        *,
        out: str | Path | None = None,
        scheduler: str | None = None,
        workers: int | None = None,
        serial: bool | None = None,
        on_case: Callable[[dict], None] | None = None,
        calibration: CalibratedTrack | None = None,
    ) -> Optimisation:
        """The optimisation of ``spec``, continued from what ``out`` holds.

        Parameters
        ----------
        spec : the optimisation file's spec
        context : ``progress`` is called with (trials finished, trials)
        out : the work folder (journal, case cache); None: ``context.checkpoint``, else
            a temporary one
        scheduler, workers, serial : where the trials run, as for studies; by default
            in this process
        on_case : called with each case's record as it is finished or found
        calibration : the calibrated track the candidates are built on (the spec read
            with ``calibrated=True``; :func:`~tracktransition.studies.optimise.with_posterior`)

        Raises
        ------
        StudyError
            A calibration with a spec not read for one (or the other way round), a
            base whose design, train or law is not the calibration's.
        """
        check_calibrated(spec, calibration)
        search = optimisation_spec(spec)
        if calibration is not None:
            search = with_posterior(search, calibration)
        done, refs = run_cases(
            run_optimisation,
            search,
            context,
            out=out,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            on_case=on_case,
            total=search.trials,
            counts=_is_trial,
        )
        front = best_first(search, done, refs)
        prov = search_provenance(self, spec, search.name, calibration, trials=search.trials)
        return Optimisation(search, done, front, refs, given_folder(out), prov)
