"""The sensitivity kind: which input matters, Sobol indices (first order and total).

Its spec is the sensitivity file's (:class:`~tracktransition.studies.search_specs.SensitivityFile`);
the analysis itself is :mod:`tracktransition.studies.sensitivity`. Its points are
study cases, run in a work folder (see :mod:`~tracktransition.runs.searches`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._lazy import lazy
from ..io import names
from ..io.folders import locked
from ..runkind import RunContext, RunKind
from ..studies.search_specs import SensitivityFile
from ..studies.search_summaries import SensitivitySummary, sensitivity_summary
from .searches import given_folder, run_cases, search_provenance

if TYPE_CHECKING:
    from ..studies.sensitivity import SensitivitySpec

# Imported on first call (see _lazy): a run of another kind does not need them.
point_count = lazy("tracktransition.studies.sensitivity", "point_count")
run_sensitivity = lazy("tracktransition.studies.sensitivity", "run_sensitivity")
sensitivity_spec = lazy("tracktransition.studies.sensitivity", "sensitivity_spec")
sensitivity_dataset = lazy("tracktransition.io.search_files", "sensitivity_dataset")
write_sensitivity = lazy("tracktransition.io.search_files", "write_sensitivity")
plot_sensitivity = lazy("tracktransition.plots.search", "plot_sensitivity")

__all__ = ["SensitivityKind", "Sensitivity", "SensitivityFile"]


@dataclass(frozen=True)
class Sensitivity:
    """Sobol indices per output, with the points and the outputs' values at them."""

    spec: SensitivitySpec
    points: np.ndarray  #: the Sobol' design, one row per point (in the inputs' units)
    values: dict  #: output name -> its value at each point (NaN: failed)
    indices: list  #: per output (:class:`~tracktransition.studies.sensitivity.Indices`)
    out: Path | None  #: the work folder (case cache); None: a temporary one
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> SensitivitySummary:
        """The size of the design and each output's most influential input."""
        return sensitivity_summary(self.spec, self.points, self.indices)

    def to_xarray(self):
        """The points, the outputs at them and the indices (sensitivity.nc)."""
        return sensitivity_dataset(self.spec, self.points, self.values, self.indices)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write indices.csv, sensitivity.nc, summary.json and sobol_indices.png into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write the figure of the indices

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        write_sensitivity(out, self.spec, self.points, self.values, self.indices, self.provenance)
        files = [out / names.INDICES_CSV, out / names.SENSITIVITY_NC, out / names.SUMMARY_JSON]
        return files + (plot_sensitivity(out, self.indices) if plots else [])


class SensitivityKind(RunKind):
    """Sobol indices (SALib) of outputs to inputs with ranges, the points as study cases."""

    name = "sensitivity"
    spec = SensitivityFile
    result = Sensitivity
    help = "Sobol indices of outputs to inputs with ranges: which input matters"

    def run(
        self,
        spec: SensitivityFile,
        context: RunContext = RunContext(),
        *,
        out: str | Path | None = None,
        scheduler: str | None = None,
        workers: int | None = None,
        serial: bool | None = None,
        on_case: Callable[[dict], None] | None = None,
    ) -> Sensitivity:
        """The sensitivity analysis of ``spec``.

        Parameters
        ----------
        spec : the sensitivity file's spec
        context : ``progress`` is called with (points done, points)
        out : the work folder (case cache); None: ``context.checkpoint``, else a
            temporary one
        scheduler, workers, serial : where the points run, as for studies; by default
            in this process
        on_case : called with each case's record as it is finished or found
        """
        analysis = sensitivity_spec(spec)
        x, values, indices, _ = run_cases(
            run_sensitivity,
            analysis,
            context,
            out=out,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            on_case=on_case,
            total=point_count(analysis),
        )
        prov = search_provenance(self, spec, analysis.name, None, samples=analysis.samples)
        return Sensitivity(analysis, x, values, indices, given_folder(out), prov)
