"""The minimum-length kind (§6.8, Table 6-10): the shortest settlement ramp at which the
dynamic factor stays within a limit."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from pydantic import field_validator

from .._atomic import atomic_write_text
from ..dynamics.setup import PassOptions, options_content
from ..errors import InputError
from ..evaluation.limits import din_minimum_transition_length
from ..evaluation.summaries import MinimumLengthSummary
from ..io.files import design_to_toml
from ..io.folders import locked
from ..io.names import DESIGN_TOML, MINIMUM_LENGTH_RUNS_CSV, SUMMARY_JSON
from ..io.results import write_csv, write_summary_json
from ..model.design import Design
from ..runkind import RunContext, RunKind
from ..studies.minimum_length import RAMPS, SHAPES, MinimumLength, minimum_length
from .base import VehicleSpec
from .fields import DesignInput, Profile, RunProfile, positive_quantity
from .provenance import design_items, kind_provenance, run_items
from .train_run import PassOptionsInput

__all__ = ["MinimumLengthSpec", "MinimumLengthRun", "MinimumLengthKind"]


_Depth = positive_quantity("m", "mm", "settlement_difference")


class MinimumLengthSpec(VehicleSpec, RunProfile):
    """The inputs of a minimum-length search (design, vehicle, speed: the base's)."""

    design: DesignInput = "ideal-transition"  # type: ignore[assignment]
    #: the settlement difference dH the ramp takes up [m]
    settlement_difference: _Depth = 10e-3  # type: ignore[valid-type]
    #: limit of the dynamic factor [%] (25: a factor of 1.25)
    limit_percent: float = 25.0
    #: the ramp's shape, one of :data:`~tracktransition.studies.minimum_length.SHAPES`
    shape: str = "linear"
    #: where the ramp lies, one of :data:`~tracktransition.studies.minimum_length.RAMPS`
    ramp: str = "ballast"
    options: PassOptionsInput = PassOptions()
    #: the rail irregularity of the runs over settled sleepers (x [m], eta [m], downwards
    #: positive); None: a smooth rail. One in ``options`` (a recorded spec of before) is
    #: read as this.
    irregularity: Profile = None

    profile_options: ClassVar[str] = "options"

    @field_validator("limit_percent")
    @classmethod
    def _limit(cls, v: float) -> float:
        if not 0 < v < 1e4:
            raise InputError(f"limit_percent: expected a positive number of percent, not {v!r}")
        return v

    @field_validator("shape")
    @classmethod
    def _shape(cls, v: str) -> str:
        if v not in SHAPES:
            raise InputError(f"shape: must be {' or '.join(repr(s) for s in SHAPES)}, not {v!r}")
        return v

    @field_validator("ramp")
    @classmethod
    def _ramp(cls, v: str) -> str:
        if v not in RAMPS:
            raise InputError(f"ramp: '{v}' is not one of {', '.join(RAMPS)}")
        return v


@dataclass(frozen=True)
class MinimumLengthRun:
    """A minimum-length search: the length found and the runs it took."""

    design: Design
    result: MinimumLength
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> MinimumLengthSummary:
        """The minimum length beside DIN EN 16432-2's, and the runs it took."""
        m = self.result
        return MinimumLengthSummary(
            minimum_length_m=m.length,
            settlement_difference_mm=m.depth * 1e3,
            limit_percent=m.limit_percent,
            din_en_16432_2_m=din_minimum_transition_length(m.speed),
            evaluations=len(m.evaluations),
        )

    def to_xarray(self):
        """The runs of the search (dynamic factor per ramp length) as an xarray Dataset."""
        import xarray as xr  # heavy: only when asked for

        lengths = [x for x, _ in self.result.evaluations]
        dfs = [df for _, df in self.result.evaluations]
        found = self.result.length
        return xr.Dataset(
            {"dynamic_factor_percent": ("run", dfs),
             "ramp_length": ("run", lengths, {"units": "m"})},
            attrs={"minimum_length_m": "" if found is None else found,
                   "note": self.result.note or ""},
        )  # fmt: skip

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write summary.json, minimum_length_runs.csv and design.toml into ``out``.

        Parameters
        ----------
        out : output folder
        plots : no figures of its own (accepted for the protocol)

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        write_summary_json(out / SUMMARY_JSON, self.summary, self.provenance)
        write_csv(out / MINIMUM_LENGTH_RUNS_CSV, ("ramp_length_m", "dynamic_factor_percent"),
                  self.result.evaluations)  # fmt: skip
        atomic_write_text(out / DESIGN_TOML, design_to_toml(self.design))
        return [out / SUMMARY_JSON, out / MINIMUM_LENGTH_RUNS_CSV, out / DESIGN_TOML]


class MinimumLengthKind(RunKind):
    """The shortest ramp over a settlement difference at which the dynamic factor stays
    within a limit (Brent on the ramp length, §6.8)."""

    name = "minimum-length"
    spec = MinimumLengthSpec
    result = MinimumLengthRun
    help = "the shortest settlement ramp within a dynamic-factor limit (§6.8)"

    def run(self, spec: MinimumLengthSpec, context: RunContext = RunContext()) -> MinimumLengthRun:
        """The minimum-length search of ``spec``."""
        d, v = spec.design, spec.vehicle
        m = minimum_length(d, v, spec.speed, spec.settlement_difference, spec.limit_percent,
                           spec.shape, options=spec.options, ramp=spec.ramp,
                           irregularity=spec.irregularity)  # fmt: skip
        shown = options_content(spec.options, spec.irregularity)  # as recorded before
        prov = kind_provenance(self, spec, **design_items(d), **run_items(v, spec.speed, ""),
                               pass_options=shown)  # fmt: skip
        return MinimumLengthRun(d, m, prov)
