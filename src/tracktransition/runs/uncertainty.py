"""The uncertainty kind: how sure, Monte Carlo over the scatter of subgrade, ballast
and rail.

Its spec is the uncertainty file's (:class:`~tracktransition.studies.search_specs.UncertaintyFile`);
the analysis itself is :mod:`tracktransition.studies.uncertainty`. Its samples are
study cases, run in a work folder (see :mod:`~tracktransition.runs.searches`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from .._lazy import lazy
from ..io import names
from ..io.folders import locked
from ..runkind import RunContext, RunKind
from ..studies.search_specs import UncertaintyFile
from ..studies.search_summaries import UncertaintySummary, uncertainty_summary
from .searches import check_calibrated, given_folder, run_cases, search_provenance

if TYPE_CHECKING:
    from ..assimilation.calibrated import CalibratedTrack
    from ..studies.uncertainty import UncertaintySpec

# Imported on first call (see _lazy): a run of another kind does not need them.
run_uncertainty = lazy("tracktransition.studies.uncertainty", "run_uncertainty")
statistics = lazy("tracktransition.studies.uncertainty", "statistics")
uncertainty_spec = lazy("tracktransition.studies.uncertainty", "uncertainty_spec")
uncertainty_dataset = lazy("tracktransition.io.search_files", "uncertainty_dataset")
write_uncertainty = lazy("tracktransition.io.search_files", "write_uncertainty")
plot_uncertainty = lazy("tracktransition.plots.search", "plot_uncertainty")

__all__ = ["UncertaintyKind", "Uncertainty", "UncertaintyFile"]


@dataclass(frozen=True)
class Uncertainty:
    """Per design: its sample records and their statistics."""

    spec: UncertaintySpec
    records: dict  #: design -> its samples' case records, in sample order
    stats: dict  #: design -> :func:`~tracktransition.studies.uncertainty.statistics`
    out: Path | None  #: the work folder (case cache); None: a temporary one
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> UncertaintySummary:
        """Per design: the P90 of the final largest SR value, the P10 of the traffic to
        each threshold and the probability of reaching it within the run."""
        return uncertainty_summary(self.spec, self.stats)

    def to_xarray(self):
        """Percentiles and probabilities of exceedance against traffic (uncertainty.nc)."""
        return uncertainty_dataset(self.spec, self.stats)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write uncertainty.csv, uncertainty.nc, summary.json and the figures (fan
        chart, probability of exceedance, convergence) into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write the figures

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        write_uncertainty(out, self.spec, self.stats, self.provenance)
        files = [out / names.UNCERTAINTY_CSV, out / names.UNCERTAINTY_NC, out / names.SUMMARY_JSON]
        return files + (plot_uncertainty(out, self.stats) if plots else [])


class UncertaintyKind(RunKind):
    """Monte Carlo over the scatter of a design's subgrade, ballast and rail, the samples
    as study cases."""

    name = "uncertainty"
    spec = UncertaintyFile
    result = Uncertainty
    help = "Monte Carlo over the scatter of subgrade, ballast and rail: how sure"

    def run(
        self,
        spec: UncertaintyFile,
        context: RunContext = RunContext(),
        *,
        out: str | Path | None = None,
        scheduler: str | None = None,
        workers: int | None = None,
        serial: bool | None = None,
        on_case: Callable[[dict], None] | None = None,
        calibration: CalibratedTrack | None = None,
    ) -> Uncertainty:
        """The uncertainty analysis of ``spec``.

        Parameters
        ----------
        spec : the uncertainty file's spec
        context : ``progress`` is called with (samples done, samples of every design)
        out : the work folder (case cache); None: ``context.checkpoint``, else a
            temporary one
        scheduler, workers, serial : where the samples run, as for studies; by default
            in this process
        on_case : called with each case's record as it is finished or found
        calibration : the calibrated track whose posterior members the samples are (at
            most as many as ran; the spec read with ``calibrated=True``,
            :mod:`~tracktransition.studies.posterior`)

        Raises
        ------
        StudyError
            A calibration with a spec not read for one (or the other way round), a
            design or train that is not the calibration's.
        """
        check_calibrated(spec, calibration)
        analysis = uncertainty_spec(spec)
        if calibration is not None:
            analysis = replace(analysis, samples=min(analysis.samples, int(calibration.ran.size)))
        records = run_cases(
            run_uncertainty,
            analysis,
            context,
            out=out,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            on_case=on_case,
            total=analysis.samples * len(analysis.designs),
            calibration=calibration,
        )
        stats = {d: statistics(analysis, recs) for d, recs in records.items()}
        prov = search_provenance(self, spec, analysis.name, calibration, samples=analysis.samples)
        return Uncertainty(analysis, records, stats, given_folder(out), prov)
