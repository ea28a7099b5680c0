"""The public Python API: ``import tracktransition as tt``.

Each entry point takes designs and vehicles as objects or by name (catalogue names or
TOML files), quantities as SI numbers or as strings with units (``"300 km/h"``,
``"95.6 kN"``, ``"80 MGT"``), and returns a result object with ``.summary`` (the typed
key figures), ``.to_xarray()`` and ``.save(folder)`` (the files the command line
writes). For example::

    import tracktransition as tt

    run = tt.train_run("standard", "P", speed="300 km/h", direction="B")
    run.summary.dynamic_factor_percent      # the dynamic factor [%]
    lt = tt.long_term("benchmark", traffic="10 MGT")
    lt.summary.max_settlement_mm

The stages behind them (:mod:`~tracktransition.static`,
:mod:`~tracktransition.dynamics`, :mod:`~tracktransition.longterm`, ...) stay
available for finer control.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from importlib import import_module
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from pydantic import ValidationError

from . import catalog
from ._atomic import atomic_write_text, strict_json
from ._lazy import lazy
from ._version import __version__
from .choices import RANKINGS, REPRODUCIBLE
from .design_rules import PadDesign, design_pads, pad_deflection_curves
from .dynamics.setup import PassOptions
from .errors import InputError
from .evaluation.en13848 import GeometryLimits
from .evaluation.summaries import CalibrationSummary
from .geometry.defects import RailDip, WheelFlat, with_dips
from .geometry.irregularity import MAX_SCALE, track_profile
from .inputs import format_validation_error, load_design, load_vehicle, validate_as_written
from .io import names
from .io.files import design_to_toml
from .io.folders import locked
from .io.provenance import file_sha1, run_provenance
from .io.results import read_profile_csv, write_summary_json
from .lcc import CostModel, read_costs
from .longterm.maintenance import MaintenancePolicy
from .longterm.traffic import TrafficMix
from .model.design import SETTLEMENT_LAWS, Design
from .model.vehicle import Vehicle
from .registry import RegistryError
from .runkind import RunContext
from .runs.provenance import design_items, run_items
from .runs.train_run import TrainRun, TrainRunKind, TrainRunSpec
from .settlement.contract import SettlementLaw, make_law
from .settlement.laws import N0, VarandasParameters, load_path_curves
from .track.layout import resolve_layout
from .units import speed_si, to_si, traffic_axles_from, traffic_rate_from

if TYPE_CHECKING:
    from .assimilation import Assimilation, Prior, Settings, Surveys
    from .assimilation.calibrated import CalibratedTrack
    from .calibration import CalibrationResult
    from .longterm.loop import LongTermOptions
    from .runs import (
        Lifecycle,
        LongTerm,
        Optimisation,
        RailReceptance,
        Sensitivity,
        StaticAnalysis,
        Uncertainty,
    )
    from .settlement.fit import LawFit
    from .settlement.measured import SettlementTest
    from .studies.line import Horizon, Transition
    from .studies.spec import Case

# The functions of the commands that a run of another does not need (see _lazy).
_assimilate = lazy("tracktransition.assimilation", "assimilate")
NpzMemberStore = lazy("tracktransition.io.assimilation_files", "NpzMemberStore")
assimilation_contents = lazy("tracktransition.io.assimilation_files", "assimilation_contents")
assimilation_summary = lazy("tracktransition.io.assimilation_files", "assimilation_summary")
read_calibration = lazy("tracktransition.io.assimilation_files", "read_calibration")
write_assimilation_results = lazy(
    "tracktransition.io.assimilation_files", "write_assimilation_results"
)
to_xarray = lazy("tracktransition.io.netcdf", "to_xarray")
read_survey_csv = lazy("tracktransition.io.surveys", "read_survey_csv")
plot_assimilation = lazy("tracktransition.plots.assimilation", "plot_assimilation")
open_cluster = lazy("tracktransition.studies.runner", "open_cluster")
FolderStore = lazy("tracktransition.io.line_files", "FolderStore")
write_line = lazy("tracktransition.io.line_files", "write_line")
line_summary = lazy("tracktransition.io.line_files", "line_summary")
read_line_table = lazy("tracktransition.io.line_table", "read_line_table")
plot_line = lazy("tracktransition.plots.line", "plot_line")
write_line_report = lazy("tracktransition.report.line", "write_line_report")
write_transition_page = lazy("tracktransition.report.line", "write_transition_page")
rank_line = lazy("tracktransition.studies.line", "rank")
line_in_order = lazy("tracktransition.studies.line", "in_order")
run_line = lazy("tracktransition.studies.line", "run_line")
calibrated_design = lazy("tracktransition.calibration", "calibrated_design")
_calibrate = lazy("tracktransition.calibration", "calibrate")
expand_groups = lazy("tracktransition.settlement.fit", "expand_groups")
_fit_law = lazy("tracktransition.settlement.fit", "fit_law")
fit_dataset = lazy("tracktransition.io.fit_files", "fit_dataset")
fit_summary = lazy("tracktransition.io.fit_files", "fit_summary")
model_cycles = lazy("tracktransition.io.fit_files", "model_cycles")
write_fit_results = lazy("tracktransition.io.fit_files", "write_fit_results")
write_calibration_csv = lazy("tracktransition.io.measurements", "write_calibration_csv")
TestFile = lazy("tracktransition.io.settlement_tests", "TestFile")
phase_from_text = lazy("tracktransition.io.settlement_tests", "phase_from_text")
read_settlement_test = lazy("tracktransition.io.settlement_tests", "read_settlement_test")
gather = lazy("tracktransition.io.study_files", "gather")

policy_from_text = lazy("tracktransition.longterm.maintenance", "policy_from_text")
plot_calibration = lazy("tracktransition.plots.calibration", "plot_calibration")
plot_fit = lazy("tracktransition.plots.fit", "plot_fit")
credible_band = lazy("tracktransition.settlement.posterior", "credible_band")
sample_posterior = lazy("tracktransition.settlement.posterior", "sample_posterior")
compare = lazy("tracktransition.studies.compare", "compare")
run_study = lazy("tracktransition.studies.runner", "run_study")
load_search = lazy("tracktransition.studies.search", "load_search")
expand = lazy("tracktransition.studies.spec", "expand")
load_study = lazy("tracktransition.studies.spec", "load_study")

#: The results of the run kinds other than a train run, imported on first use.
_RUN_RESULTS = {
    "StaticAnalysis": "static",
    "RailReceptance": "receptance",
    "LongTerm": "longterm",
    "Lifecycle": "lifecycle",
    "Optimisation": "optimise",
    "Sensitivity": "sensitivity",
    "Uncertainty": "uncertainty",
}


#: Public names of modules that a train run does not import, imported on first use.
_LAZY_NAMES = {
    "CalibratedTrack": "assimilation.calibrated",
}


def __getattr__(name: str):
    if name in _RUN_RESULTS or name in _LAZY_NAMES:
        module = _LAZY_NAMES.get(name) or f"runs.{_RUN_RESULTS[name]}"
        value = getattr(import_module(f".{module}", __package__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "designs",
    "vehicles",
    "load_design",
    "load_vehicle",
    "static_analysis",
    "train_run",
    "rail_receptance",
    "long_term",
    "lifecycle",
    "maintenance_policy",
    "read_costs",
    "traffic_rate_from",
    "settlement_curves",
    "study",
    "reproduce",
    "calibrate",
    "design_pads",
    "rail_irregularity",
    "pad_deflection_curves",
    "PadDesign",
    "REPRODUCIBLE",
    "StaticAnalysis",
    "TrainRun",
    "RailReceptance",
    "LongTerm",
    "Lifecycle",
    "Study",
    "Calibration",
    "optimise",
    "sensitivity",
    "uncertainty",
    "Optimisation",
    "Sensitivity",
    "Uncertainty",
    "fit_law",
    "SettlementFit",
    "assimilate",
    "read_surveys",
    "AssimilationRun",
    "read_calibration",
    "CalibratedTrack",
    "line",
    "LineRun",
]


def designs() -> list[str]:
    """Names of the built-in designs (chapters 3, 5 and 6)."""
    return catalog.names("designs")


def vehicles() -> list[str]:
    """Names of the built-in vehicles (Appendix 3, Table 3-3)."""
    return catalog.names("vehicles")


def _design(design: Design | str | Path) -> Design:
    return design if isinstance(design, Design) else load_design(design)


def _quantity(value: float | str, unit: str, what: str) -> float:
    try:
        v = to_si(value, unit)
    except ValueError as exc:
        raise InputError(f"{what}: {exc}") from None
    if not v > 0:
        raise InputError(f"{what}: must be positive")
    return v


def rail_irregularity(
    design: Design | str,
    profile: str | Path | None = None,
    spectrum: str | None = None,
    seed: int | None = 1,
    scale: float = 1.0,
    dips: Sequence[RailDip] = (),
) -> tuple[np.ndarray, np.ndarray] | None:
    """The rail irregularity of a run over ``design`` (x [m], eta [m], down +), or None.

    A measured profile (CSV with columns ``x_m``, ``eta_mm``) or one drawn from a PSD
    (:data:`~tracktransition.geometry.irregularity.SPECTRA`, with a seed) over the whole
    modelled track and 60 m beyond each end, where the train's wheels start and end;
    ``scale`` multiplies its amplitude. Dipped joints or welds
    (:class:`~tracktransition.geometry.defects.RailDip`) are added to it, or make the
    profile of an otherwise smooth rail.

    Parameters
    ----------
    design : a design, or its catalogue name or TOML file
    profile : CSV file of a measured profile; excludes ``spectrum``
    spectrum : name of a PSD to draw the profile from; excludes ``profile``
    seed : seed of the random phases of the drawn profile
    scale : factor on the amplitude [-]
    dips : dipped joints or welds on the rail (not scaled)

    Returns
    -------
    x, eta : positions [m] and irregularity [m], downwards positive; None when
        none of ``profile``, ``spectrum`` and ``dips`` is given

    Raises
    ------
    InputError
        For both sources at once, a negative or non-finite ``scale``, or a spectrum
        that :func:`~tracktransition.geometry.irregularity.generate` rejects.
    """
    if profile is not None and spectrum is not None:
        raise InputError("irregularity and spectrum: give one of them")
    if not 0 <= scale <= MAX_SCALE:  # a NaN too
        raise InputError(f"irregularity scale: must lie within 0 and {MAX_SCALE:g}, not {scale!r}")
    base = None
    if profile is not None:
        x, eta = read_profile_csv(Path(profile))
        base = x, scale * eta
    if spectrum is None and not dips:
        return base
    lay = resolve_layout(_design(design))
    if spectrum is not None:
        try:
            base = track_profile(lay.x[0], lay.x[-1], spectrum, seed, scale)
        except ValueError as exc:
            text = str(exc)
            raise InputError(
                text if text.startswith("spectrum:") else f"spectrum: {text}"
            ) from None
    return with_dips(base, dips, lay.x[0], lay.x[-1])


def static_analysis(
    design: Design | str,
    load: float | str = 95.6e3,
    settlement: np.ndarray | None = None,
    rail_beam: str = "euler-bernoulli",
) -> StaticAnalysis:
    """Static track stiffness of every design seat under a point load (§5.3).

    Parameters
    ----------
    design : a design, or its catalogue name or TOML file
    load : point load [N], or a string with a unit
    settlement : ballast settlement per seat, boundary seats included [m]
    rail_beam : the main rail's beam theory: "euler-bernoulli" (the dissertation's) or
        "timoshenko"

    Raises
    ------
    InputError
        For an unknown ``rail_beam``.
    """
    from .runs.static import Static, StaticSpec

    spec = StaticSpec.build(design=design, load=load, settlement=settlement, rail_beam=rail_beam)
    return Static().run(spec)


def train_run(
    design: Design | str,
    vehicle: Vehicle | str = "P",
    speed: float | str = "300 km/h",
    direction: str = "B",
    options: PassOptions = PassOptions(),
    settlement: np.ndarray | None = None,
    progress: Callable[[int, int], None] | None = None,
    notes: dict | None = None,
    wheel_flats: Sequence[WheelFlat] = (),
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> TrainRun:
    """One vehicle over a design at constant speed (Module II, §5.4).

    Parameters
    ----------
    design, vehicle : objects, or catalogue names or TOML files
    speed : [m/s], or a string with a unit ("300 km/h")
    direction : "B" starts on the ballasted side, "S" on the ballastless side
    options : numerical choices (:class:`~tracktransition.dynamics.setup.PassOptions`)
    settlement : ballast settlement per seat, boundary seats included [m]
    progress : called with (steps done, steps)
    notes : added to the run's provenance (say, where the irregularity came from:
        ``{"irregularity_source": {"spectrum": "german-high", "seed": 4}}``)
    wheel_flats : flats on the vehicle's wheels
        (:class:`~tracktransition.geometry.defects.WheelFlat`), added to those of
        ``options``, e.g. ``[tt.WheelFlat(length=0.05, depth=1e-3, wheel=0)]``
    irregularity : the rail irregularity (x [m], eta [m], downwards positive), e.g. of
        :func:`rail_irregularity`; None: a smooth rail
    """
    if wheel_flats:
        options = replace(options, wheel_flats=(*options.wheel_flats, *wheel_flats))
    spec = TrainRunSpec.build(design=design, vehicle=vehicle, speed=speed, direction=direction,
                              options=options, settlement=settlement,
                              irregularity=irregularity)  # fmt: skip
    return TrainRunKind().run(spec, RunContext(progress=progress, notes=notes or {}))


def rail_receptance(
    design: Design | str, seat: int, at: str = "seat", rail_beam: str = "euler-bernoulli"
) -> RailReceptance:
    """The rail's point and transfer receptance, 10 Hz to 3 kHz, at a seat or at the
    mid-span after it (:func:`~tracktransition.dynamics.receptance.receptance`).

    Parameters
    ----------
    design : a design, or its catalogue name or TOML file
    seat : design seat number (1..N)
    at : "seat" (over the seat) or "midspan" (between it and the next)
    rail_beam : the main rail's beam theory: "euler-bernoulli" or "timoshenko"

    Raises
    ------
    InputError
        For an unknown point or rail beam, or a seat outside the design.
    """
    from .runs.receptance import ReceptanceKind, ReceptanceSpec

    spec = ReceptanceSpec.build(design=design, seat=seat, at=at, rail_beam=rail_beam)
    return ReceptanceKind().run(spec)


def long_term(
    design: Design | str,
    vehicle: Vehicle | str = "P",
    speed: float | str = "300 km/h",
    direction: str = "S",
    traffic: float | str = "80 MGT",
    options: LongTermOptions | None = None,
    pass_options: PassOptions = PassOptions(),
    law: SettlementLaw | str | None = None,
    checkpoint: str | Path | None = None,
    resume: bool = False,
    progress: Callable[[float, float], None] | None = None,
    notes: dict | None = None,
    traffic_rate: float | str | None = None,
    mix: TrafficMix | str | Path | None = None,
    geometry_limits: GeometryLimits | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> LongTerm:
    """The long-term loop of Fig. 6-2 to a traffic (Modules I-IV, §6.2).

    Parameters
    ----------
    design, vehicle : objects, or catalogue names or TOML files
    speed : [m/s], or a string with a unit
    direction : start side, "B" or "S"
    traffic : axle loads, or a mass such as "80 MGT" (19.5 t per axle)
    options : loop options; their ``traffic_axles`` is replaced by ``traffic``
    pass_options : numerical options of the train runs
    law : a settlement law object or name; None: the design's, else Varandas
    checkpoint : a checkpoint file written at every re-evaluation
    resume : continue from ``checkpoint``
    progress : called with (axle loads done, axle loads)
    notes : added to the run's provenance (say, where the irregularity came from)
    traffic_rate : axle loads per year, or a rate such as "25 MGT/year", for the
        figures and the summary in years; None: in traffic only
    mix : the traffic the line carries (:mod:`~tracktransition.longterm.traffic`), a
        mix or a mix file (:mod:`~tracktransition.longterm.traffic_files`): every member a
        train run at each state, its axles in the load histories with its share of the
        axle passages; ``vehicle``, ``speed`` and ``direction`` are then not used.
        None: ``vehicle`` alone
    geometry_limits : EN 13848-5 limits of isolated D1 defects by speed class
        (:func:`~tracktransition.evaluation.en13848.geometry_limits`, from a table of
        the user's: the tool ships none); the summary then names the level the
        largest D1 defect reaches at this speed
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive), e.g. of :func:`rail_irregularity`; None: a smooth rail
    """
    from .runs.longterm import LongTermKind, LongTermSpec

    spec = LongTermSpec.build(design=design, vehicle=vehicle, speed=speed, direction=direction,
                              traffic=traffic, options=options, pass_options=pass_options,
                              law=law, traffic_rate=traffic_rate, mix=mix,
                              geometry_limits=geometry_limits,
                              irregularity=irregularity)  # fmt: skip
    context = RunContext(progress, checkpoint, resume, notes or {})
    return LongTermKind().run(spec, context)


#: A maintenance policy from a short text, as on the command line (see
#: :func:`~tracktransition.longterm.maintenance.policy_from_text`).
maintenance_policy = policy_from_text


def lifecycle(
    design: Design | str,
    vehicle: Vehicle | str = "P",
    speed: float | str = "300 km/h",
    direction: str = "S",
    traffic_rate: float | str = "25 MGT/year",
    years: float = 30.0,
    maintenance: MaintenancePolicy | str = "SR_100",
    costs: CostModel | str | Path | None = "example",
    options: LongTermOptions | None = None,
    pass_options: PassOptions = PassOptions(),
    law: SettlementLaw | str | None = None,
    checkpoint: str | Path | None = None,
    resume: bool = False,
    progress: Callable[[float, float], None] | None = None,
    mix: TrafficMix | str | Path | None = None,
    calibration: str | Path | CalibratedTrack | None = None,
    calibration_members: int = 0,
    geometry_limits: GeometryLimits | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> Lifecycle:
    """A long-term run over a service life, tamping by a policy, and its cost.

    Parameters
    ----------
    design, vehicle : objects, or catalogue names or TOML files
    speed : [m/s], or a string with a unit
    direction : start side, "B" or "S"
    traffic_rate : axle loads per year, or a rate such as "25 MGT/year", "3000 / day"
    years : the horizon [years]
    maintenance : a policy, or a text for :func:`maintenance_policy`
    costs : a cost model, a cost file or a shipped one ("example"); None: no cost
    options : loop options (their traffic is the life's)
    pass_options : numerical options of the train runs
    law : a settlement law object or name; None: the design's, else Varandas
    checkpoint : a checkpoint file written at every re-evaluation and tamping
    resume : continue from ``checkpoint``
    progress : called with (axle loads done, axle loads)
    mix : the traffic the line carries, a mix or a mix file (as :func:`long_term`);
        ``vehicle``, ``speed`` and ``direction`` are then not used
    calibration : an assimilation's output folder (or :func:`read_calibration`'s
        result): the life of that measured transition from its last survey, in the
        posterior's state there, its years counted from there and no construction cost
        (:mod:`~tracktransition.assimilation.decide`); the design, vehicle, speed and
        direction must be the calibration's; None: a new track
    calibration_members : posterior members whose lives run besides the posterior
        mean's, for P10/P50/P90 of the first tamping and the cost (summary's
        ``calibration``)
    geometry_limits : EN 13848-5 limits of isolated D1 defects by speed class (as
        :func:`long_term`'s), for a D1 trigger of ``maintenance`` ("D1_intervention":
        tamp when the largest D1 defect reaches that limit at the line speed)
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive), e.g. of :func:`rail_irregularity`; None: a smooth rail (with a
        calibration: the calibration's, checked)
    """
    from .runs.lifecycle import LifecycleKind, LifecycleSpec

    spec = LifecycleSpec.build(design=design, vehicle=vehicle, speed=speed, direction=direction,
                               traffic_rate=traffic_rate, years=years, maintenance=maintenance,
                               costs=costs, options=options, pass_options=pass_options,
                               law=law, mix=mix, calibration=calibration,
                               calibration_members=calibration_members,
                               geometry_limits=geometry_limits,
                               irregularity=irregularity)  # fmt: skip
    return LifecycleKind().run(spec, RunContext(progress, checkpoint, resume))


def settlement_curves(amplitudes, cycles, gamma: float | str = 5e-3, n0: float = N0) -> dict:
    """Settlement against cycles under the laws of §4 for a load path (Fig. 4-1).

    Parameters
    ----------
    amplitudes : load amplitude of each block [N] (or strings with units)
    cycles : cycles of each block [-]
    gamma, n0 : Varandas' gamma [m] and N0 [-] (Table 4-3)
    """
    amps = [_quantity(a, "N", "amplitude") for a in amplitudes]
    try:
        cyc = [float(c) for c in cycles if not isinstance(c, bool)]
    except (TypeError, ValueError):
        cyc = []
    if len(amps) != len(cyc) or not amps or not all(0 < c < math.inf for c in cyc):
        raise InputError(
            "load path: 'amplitude' and 'cycles' need the same, non-zero length and positive values"
        )
    try:
        par = VarandasParameters(gamma=_quantity(gamma, "m", "gamma"), n0=float(n0))
    except (TypeError, ValueError) as exc:
        raise InputError(str(exc)) from None
    return load_path_curves(amps, cyc, par)


@dataclass(frozen=True)
class Study:
    """Many cases at once; ``records`` hold each case's key figures or its error."""

    spec: dict
    cases: list[Case]
    records: list[dict]
    out: Path
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> list[dict]:
        """Per case: its name and key figures (or its error)."""
        return [
            {"case": r["name"], **(r.get("summary") or {}), "error": r.get("error")}
            for r in self.records
        ]

    @property
    def failed(self) -> list[dict]:
        """The records of the cases that ended in an error."""
        return [r for r in self.records if r.get("error")]

    def to_xarray(self):
        """The records as one xarray Dataset along ``case``.

        Writes ``study.nc`` and ``summary.csv`` into ``out`` as well.
        """
        return gather(self.records, self.out, self.spec, self.provenance)


@locked
def study(
    source: str | Path | dict,
    out: str | Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
) -> Study:
    """Run a study (a file, a built-in study's name, or its table) into ``out``.

    Finished cases are kept under ``out/cases``; ``study.nc`` and ``summary.csv`` are
    written when the study ends. See :mod:`tracktransition.studies.spec`.

    Parameters
    ----------
    source : a study file, a built-in study's name, or the study table itself
    out : output folder
    scheduler : address of a running dask.distributed scheduler; None: a local cluster
    workers : number of local worker processes; None: one per CPU
    serial : compute the cases one after another in this process
    progress : called with each case's record as it is finished or found
    """
    spec = source if isinstance(source, dict) else load_study(source)
    cases = expand(spec)
    records = run_study(
        cases, Path(out), scheduler=scheduler, workers=workers, serial=serial, progress=progress
    )
    prov = run_provenance("study", study=spec.get("name"), cases=len(cases),
                          scheduler=scheduler, workers=workers, serial=serial)  # fmt: skip
    s = Study(spec, cases, records, Path(out), prov)
    s.to_xarray()
    return s


@locked
def reproduce(
    name: str,
    out: str | Path,
    docs: str | Path | None = None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
    rule: str | None = None,
) -> Study:
    """Run one of the dissertation's studies and put our numbers beside its numbers.

    Writes, besides the study's files, ``comparison.md`` and ``comparison.json`` (and
    ``minimum_length.csv`` for Table 6-10) into ``out``, and the comparison into
    ``docs/data/reproduce/NAME.json`` when ``docs`` holds the validation document.

    Parameters
    ----------
    name : the study, one of :data:`REPRODUCIBLE`
    out : output folder
    docs : the documentation folder (holding ``validation.md``); None: not updated
    scheduler : address of a running dask.distributed scheduler; None: a local cluster
    workers : number of local worker processes; None: one per CPU
    serial : compute the cases one after another in this process
    progress : called with each case's record as it is finished or found
    rule : the long-term re-evaluation rule ("controlled" or "literal"); None: the
        study's (the default rule unless it names one)

    Raises
    ------
    InputError
        For an unknown study name.
    """
    if name not in REPRODUCIBLE:
        raise InputError(f"reproduce: unknown study '{name}'; known: {', '.join(REPRODUCIBLE)}")
    out = Path(out)
    spec = load_study(name)
    if rule is not None and spec.get("kind") == "longterm":
        spec = {**spec, "settlement": {**spec.get("settlement", {}), "reevaluation": rule}}
    s = study(spec, out, scheduler=scheduler, workers=workers, serial=serial, progress=progress)
    rows, md, files = compare(name, s.records)
    atomic_write_text(out / names.COMPARISON_MD, md)
    for fname, text in files.items():
        atomic_write_text(out / fname, text)
    data = strict_json(
        {
            "name": name,
            "version": __version__,
            "rows": rows,
            "wall_s": sum(r.get("wall_s") or 0.0 for r in s.records),
        },
        indent=1,
    )
    atomic_write_text(out / names.COMPARISON_JSON, data)
    if docs is not None and (Path(docs) / "validation.md").exists():
        atomic_write_text(Path(docs) / "data" / "reproduce" / f"{name}.json", data)
    return s


@dataclass(frozen=True)
class Calibration:
    """§3.4: the subgrade bedding modulus per seat identified from measured deflections."""

    design: Design
    result: CalibrationResult

    @property
    def calibrated_design(self) -> Design:
        """The design with the identified moduli, for every other entry point."""
        return calibrated_design(self.design, self.result)

    @property
    def summary(self) -> CalibrationSummary:
        """The key figures of the calibration."""
        r = self.result
        return CalibrationSummary(
            design=self.design.name,
            method=r.method,
            wheel_load_kN=r.wheel_load / 1e3,
            seats_measured=int(len(r.seats)),
            seats_calibrated=int(r.calibrated.sum()),
            residual_rms_mm=r.residual_rms * 1e3,
            iterations=r.iterations,
            converged=bool(r.converged),
            hanging_suspected_seats=[int(n) for n in r.seats[r.hanging_suspected]],
            regularization=r.regularization,
            message=r.message,
        )

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write calibrated.csv, calibrated.toml and summary.json into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write Figs. 3-16 and 3-17

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        write_calibration_csv(out / names.CALIBRATED_CSV, self.result)
        atomic_write_text(out / names.CALIBRATED_TOML, design_to_toml(self.calibrated_design))
        write_summary_json(out / names.SUMMARY_JSON, self.summary)
        files = [out / names.CALIBRATED_CSV, out / names.CALIBRATED_TOML, out / names.SUMMARY_JSON]
        if plots:
            files += plot_calibration(self.result, out, resolve_layout(self.design))
        return files


def calibrate(
    design: Design | str,
    measured,
    deflection,
    wheel_load: float | str = 95e3,
    method: str = "fixed-point",
    **kwargs,
) -> Calibration:
    """Identify the subgrade bedding modulus of every measured ballasted seat (§3.4).

    Parameters
    ----------
    design : a design, or its catalogue name or TOML file
    measured : seat numbers (integers) or positions [m]
    deflection : rail deflection with the wheel over each measured seat [m]
    wheel_load : static wheel load [N], or a string with a unit
    method : identification scheme, a key of
        :data:`~tracktransition.calibration.schemes.METHODS`
    **kwargs
        Further options as :func:`tracktransition.calibration.calibrate`.
    """
    d = _design(design)
    return Calibration(
        d,
        _calibrate(
            d, measured, deflection, _quantity(wheel_load, "N", "wheel_load"), method, **kwargs
        ),
    )


def _search_table(source, kind: str) -> dict:
    return source if isinstance(source, dict) else load_search(source, kind)


def _searched(kind, spec, out, scheduler, workers, serial, progress, **more):
    """A search of ``kind`` run into ``out`` (its work folder too) and saved there."""
    result = kind.run(
        spec, out=out, scheduler=scheduler, workers=workers, serial=serial, on_case=progress, **more
    )
    result.save(out)
    return result


@locked
def optimise(
    source: str | Path | dict,
    out: str | Path,
    *,
    trials: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
    calibration: str | Path | CalibratedTrack | None = None,
) -> Optimisation:
    """Search the design space (an optimisation file, see :mod:`~tracktransition.studies.optimise`).

    Run again into the same ``out``, it continues: finished trials are kept and only
    the missing ones run. Writes trials.csv, trials.nc, summary.json, the best design
    (best/design.toml), the Pareto designs (pareto/) and the figures into ``out``.

    Parameters
    ----------
    source : an optimisation file, a built-in one's name, or its table
    out : output folder
    trials : the number of trials; None: the file's
    scheduler, workers, serial, progress : as for :func:`study`
    calibration : an assimilation's output folder (or :func:`read_calibration`'s
        result): the candidates are built on the calibrated ground, the nominal case of
        each with the posterior mean's gamma per sleeper, a robust objective's samples
        the posterior members (:mod:`~tracktransition.studies.optimise`); the base's
        design and train must be the calibration's
    """
    from .runs.optimise import OptimisationFile, OptimiseKind

    cal = _calibrated(calibration)
    spec = OptimisationFile.read(
        _search_table(source, "optimise"), {"trials": trials}, calibrated=cal is not None
    )
    return _searched(
        OptimiseKind(), spec, out, scheduler, workers, serial, progress, calibration=cal
    )


@locked
def sensitivity(
    source: str | Path | dict,
    out: str | Path,
    *,
    samples: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
) -> Sensitivity:
    """Global sensitivity (Sobol indices with SALib) of a sensitivity file's outputs.

    Writes indices.csv, sensitivity.nc, summary.json and sobol_indices.png into ``out``.

    Parameters
    ----------
    source : a sensitivity file, a built-in one's name, or its table
    out : output folder
    samples : N of the Sobol' design (N (D + 2) cases); None: the file's
    scheduler, workers, serial, progress : as for :func:`study`
    """
    from .runs.sensitivity import SensitivityFile, SensitivityKind

    spec = SensitivityFile.read(_search_table(source, "sensitivity"), {"samples": samples})
    return _searched(SensitivityKind(), spec, out, scheduler, workers, serial, progress)


@locked
def uncertainty(
    source: str | Path | dict,
    out: str | Path,
    *,
    samples: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
    calibration: str | Path | CalibratedTrack | None = None,
) -> Uncertainty:
    """Monte Carlo over a design's scatter (an uncertainty file, see
    :mod:`~tracktransition.studies.uncertainty`).

    Writes uncertainty.csv, uncertainty.nc, summary.json and the figures (fan chart,
    probability of exceedance, convergence) into ``out``.

    Parameters
    ----------
    source : an uncertainty file, a built-in one's name, or its table
    out : output folder
    samples : samples per design; None: the file's
    scheduler, workers, serial, progress : as for :func:`study`
    calibration : an assimilation's output folder (or :func:`read_calibration`'s
        result): the samples are its posterior members (at most as many as ran), gamma
        and the freed law parameters of each, in place of ``[settlement]`` gamma_cv
        (:mod:`~tracktransition.studies.posterior`); the design and train must be its
    """
    from .runs.uncertainty import UncertaintyFile, UncertaintyKind

    cal = _calibrated(calibration)
    spec = UncertaintyFile.read(
        _search_table(source, "uncertainty"), {"samples": samples}, calibrated=cal is not None
    )
    return _searched(
        UncertaintyKind(), spec, out, scheduler, workers, serial, progress, calibration=cal
    )


def _calibrated(calibration) -> CalibratedTrack | None:
    """The calibrated track of a ``calibration`` argument (read from its folder)."""
    from .assimilation.calibrated import CalibratedTrack

    if calibration is None or isinstance(calibration, CalibratedTrack):
        return calibration
    return read_calibration(calibration)


@dataclass(frozen=True)
class SettlementFit:
    """A settlement law fitted to a settlement test (§4.2), with its uncertainty.

    ``fit`` holds, per curve, the fitted parameters with their covariance and interval
    (and the posterior draws when sampled), and the spread between the curves.
    """

    fit: LawFit
    provenance: dict = field(default_factory=dict)  #: what it was computed from

    @property
    def summary(self) -> dict:
        """The fit as plain data in display units (summary.json without the provenance)."""
        return fit_summary(self.fit)

    @property
    def laws(self) -> dict[str, SettlementLaw]:
        """The fitted law of each curve, by the curve's name (for the long-term runs)."""
        return {c.curve: c.law for c in self.fit.curves}

    @cached_property
    def model(self) -> tuple[np.ndarray, np.ndarray]:
        """The fitted law of every curve on a fine grid: cycles [-], (curves, grid) [m]."""
        from .settlement.measured import law_settlement

        t = self.fit.test
        grid = model_cycles(t)
        runs = [law_settlement(c.law, t.phases, grid, t.bedding) for c in self.fit.curves]
        return grid, np.array(runs)

    @cached_property
    def band(self) -> np.ndarray | None:
        """The posterior credible band of every curve on the grid, (curves, 2, grid) [m]."""
        if not self.fit.posterior:
            return None
        grid = self.model[0]
        return np.array([credible_band(self.fit, k, grid) for k in range(len(self.fit.curves))])

    def to_xarray(self):
        """The fit as an xarray Dataset (:func:`~tracktransition.io.fit_files.fit_dataset`)."""
        return fit_dataset(self.fit, *self.model, self.band)

    @locked
    def save(self, out: str | Path, plots: bool = True) -> list[Path]:
        """Write summary.json, fit.nc, gamma_scatter.toml (a spread of gamma) and fit.png.

        Parameters
        ----------
        out : output folder
        plots : also write the figure of the fit over the data, with the residuals

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        files = write_fit_results(out, self.fit, self.to_xarray(), self.provenance)
        if plots:
            files.append(plot_fit(self.fit, *self.model, out / names.FIT_PNG, self.band))
        return files


def _start_law(law, table: dict, params: dict) -> SettlementLaw:
    """The law a fit starts from: ``law`` (an object or a name), the test file's [law]
    table (values as written), then ``params`` (SI numbers or strings with units)."""
    try:
        if isinstance(law, SettlementLaw):
            base = law
        else:
            name = law or table.get("law") or "varandas"
            cls = SETTLEMENT_LAWS.get(name)
            if table.get("law", name) != name:
                raise InputError(f"law: '{name}', but the test file's [law] is '{table['law']}'")
            data = {k: v for k, v in table.items() if k != "law"}
            base = validate_as_written(cls, expand_groups(cls, data))
        return make_law(base=base, **expand_groups(type(base), params)) if params else base
    except RegistryError as exc:
        raise InputError(f"law: {exc}") from None
    except TypeError as exc:
        raise InputError(f"the settlement law: {exc}") from None
    except ValidationError as exc:
        raise InputError(format_validation_error(exc, "the settlement law")) from None


def fit_law(
    test: SettlementTest | str | Path,
    law: SettlementLaw | str | None = None,
    free=("gamma", "alpha", "beta"),
    shared=(),
    *,
    level: float = 0.95,
    posterior: bool = False,
    walkers: int = 32,
    steps: int = 1000,
    burn: int | None = None,
    seed: int = 0,
    phases=None,
    contact_area: float | str | None = None,
    bedding: float | str | None = None,
    **params,
) -> SettlementFit:
    """Fit a settlement law to a settlement test (§4.2): least squares, optionally a posterior.

    Parameters
    ----------
    test : a test, a TOML test file, a CSV of curves (with ``phases``), or a catalogue
        name (``demharter-synthetic``)
    law : the law to fit: an object, a registered name, or None (the test file's
        ``[law]``, else ``"varandas"``)
    free : the parameters to fit (for Varandas: gamma, alpha, beta, n0, f0)
    shared : those of ``free`` with one value for all curves (a joint fit)
    level : level of the intervals [-]
    posterior : also sample the posterior with emcee (diagnostics by ArviZ)
    walkers, steps, burn, seed : the sampler's settings
        (:func:`~tracktransition.settlement.posterior.sample_posterior`)
    phases : for a CSV, the load sequence: ``"CYCLES:LOAD"`` strings or tables
        ``{cycles, force | pressure}`` with units
    contact_area : for a CSV whose phases give a pressure [m^2] (or with a unit)
    bedding : for a CSV, the support below the ballast [N/m^3] (or with a unit)
    **params
        Start values (free) and fixed values of the law, SI numbers or strings with
        units (``n0=1e5``, ``f0="50 kN"``).

    Raises
    ------
    InputError
        A bad test or file (naming the field, or the line and column), an unknown law
        or parameter, too few points for what is freed.
    """
    from .settlement.measured import SettlementTest

    if isinstance(test, SettlementTest):
        tf = TestFile(test, {}, test.name)
    else:
        rows = [phase_from_text(p) if isinstance(p, str) else p for p in phases or ()]
        tf = read_settlement_test(test, rows or None, contact_area, bedding)
    start = _start_law(law, tf.law, params)
    fit = _fit_law(start, tf.test, free, shared, level)
    if posterior:
        try:
            fit = sample_posterior(fit, walkers, steps, burn, seed)
        except ValueError as exc:
            raise InputError(str(exc)) from None
    sampler = {"walkers": walkers, "steps": steps, "burn": burn, "seed": seed}
    prov = run_provenance(
        "fit-law",
        test=tf.origin,
        test_files={str(f): file_sha1(f) for f in tf.files},
        settlement_law=start,
        free=list(fit.free),
        shared=list(fit.shared),
        level=level,
        posterior=sampler if posterior else None,
    )
    return SettlementFit(fit, prov)


@dataclass(frozen=True)
class AssimilationRun:
    """A transition calibrated to its level surveys (ES-MDA), and its forecast.

    ``assimilation`` holds the ensembles of every stage, the posterior's runs to the
    horizon and the diagnostics (:class:`~tracktransition.assimilation.Assimilation`).
    """

    assimilation: Assimilation
    provenance: dict = field(default_factory=dict)  #: what it was computed from
    by: float | None = None  #: traffic of P(exceeded) [axle loads]; None: the horizon
    traffic_rate: float | None = None  #: [axle loads/year], for years and dates
    opened: str | None = None  #: the date of traffic zero (ISO), for dates

    @property
    def summary(self) -> dict:
        """The key figures: posterior gamma, forecast, fit and diagnostics (display units)."""
        return assimilation_summary(self.assimilation, self.by, self.traffic_rate, self.opened)

    def to_xarray(self):
        """The posterior ensemble as an xarray Dataset (SI units)."""
        return to_xarray(assimilation_contents(self.assimilation, self.provenance))

    def save(self, out: str | Path, plots: bool = True, truth=None) -> list[Path]:
        """Write assimilation.nc, summary.json, predictive.csv and the figures into ``out``.

        Parameters
        ----------
        out : output folder
        plots : also write gamma.png and predictive.png
        truth : the true gamma per settling sleeper of a twin experiment [m] (drawn)

        Returns
        -------
        files : the paths of the files written
        """
        out = Path(out)
        files = write_assimilation_results(out, self.assimilation, self.provenance, self.by,
                                           self.traffic_rate, self.opened)  # fmt: skip
        if plots:
            files += plot_assimilation(self.assimilation, out, truth)
        return files


def read_surveys(
    design: Design | str,
    path: str | Path,
    reference: str = "first-survey",
    noise: float | str = 0.5e-3,
    traffic_rate: float | str | None = None,
    opened: str | None = None,
    free: Sequence[str] = (),
    *,
    level_filter: str | None = None,
) -> Surveys:
    """Level surveys from a CSV file, placed on a design's sleepers and checked.

    Parameters
    ----------
    design : the transition as built (an object, a catalogue name or a TOML file)
    path : the CSV (:mod:`~tracktransition.io.surveys`)
    reference, noise, traffic_rate, opened, free, level_filter : as :func:`assimilate`

    Raises
    ------
    InputError
        Naming the file, line and column of the first problem.
    """
    from .assimilation import surveys_on

    d = _design(design)
    rate = traffic_rate_from(traffic_rate) if isinstance(traffic_rate, str) else traffic_rate
    scalars, subgrade = _free_subgrade(d, free)  # "subgrade": one parameter per section
    t = read_survey_csv(path, rate, opened, level_filter=level_filter)
    return surveys_on(d, t.by, t.position, t.traffic, t.settlement, t.sigma,
                      reference=reference, noise=_quantity(noise, "m", "noise"), line=t.line,
                      dates=t.date, origin=str(t.path), free_scalars=len(scalars) + len(subgrade),
                      level=t.level, level_filter=t.level_filter)  # fmt: skip


def assimilate(
    design: Design | str,
    measurements,
    vehicle: Vehicle | str = "P",
    speed: float | str = "300 km/h",
    direction: str = "S",
    *,
    reference: str = "first-survey",
    noise: float | str = 0.5e-3,
    traffic_rate: float | str | None = None,
    opened: str | None = None,
    free: Sequence[str] = (),
    prior: Prior | None = None,
    settings: Settings | None = None,
    by: float | str | None = None,
    options: LongTermOptions | None = None,
    pass_options: PassOptions = PassOptions(),
    law: SettlementLaw | str | None = None,
    cache: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = True,
    progress: Callable | None = None,
    level_filter: str | None = None,
    mix: TrafficMix | str | Path | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
    prior_fit: str | Path | None = None,
    prior_level: str = "design",
) -> AssimilationRun:
    """Learn gamma per sleeper (and freed law parameters) from level surveys (ES-MDA).

    Parameters
    ----------
    design : the transition as built: an object, or a catalogue name or TOML file
    measurements : a survey CSV (:mod:`~tracktransition.io.surveys`) or
        :class:`~tracktransition.assimilation.Surveys`
    vehicle, speed, direction : the train of the long-term runs (see :func:`long_term`)
    reference : what the settlement is measured from: "first-survey" or "as-built"
    noise : standard deviation of a reading without its own sigma_mm [m] (or "0.5 mm")
    traffic_rate : axle loads per year, or "25 MGT/year": for surveys by date, and for
        years and dates in the forecast
    opened : the date of traffic zero (ISO), for surveys by date and forecast dates
    free : law parameters freed besides gamma (``n0``, ``beta``, ``alpha``), and
        ``subgrade``: the subgrade bedding modulus of every design section that has
        one (the ballasted ones), each its own parameter (log-normal about the design's,
        :data:`~tracktransition.assimilation.run.DEFAULT_SUBGRADE_SD`)
    prior : the prior (:class:`~tracktransition.assimilation.Prior`); None: its defaults
    settings : members, iterations, seed, localisation, horizon, band level; None: the
        defaults of :class:`~tracktransition.assimilation.Settings`
    by : the traffic of P(exceeded) [axle loads], or "60 MGT"; None: the horizon
    options : the long-term loop's options (default: the controlled rule at a
        tolerance of 0.05 mm, a tenth of the default noise)
    pass_options : the train runs' options
    law : the law the prior scales; None: the design's, else Varandas (Table 4-3)
    cache : folder for each member's run (found again when run again); None: none
    scheduler, workers, serial : where the members run (as for :func:`study`)
    progress : called with (stage, member, run) as each member's run is done
    level_filter : the filter of a recording car's ``level_mm`` column ("chord": Ril
        821.2001's, "d1": the EN 13848 D1 band) where the CSV states none
    mix : the traffic the line carries, a mix or a mix file (as :func:`long_term`):
        every long-term run of the forward model under it; ``vehicle``, ``speed`` and
        ``direction`` are then not used (its line member's are recorded). The
        calibration records the mix: a decision on it runs under the same mix
        (:meth:`~tracktransition.assimilation.calibrated.CalibratedTrack.check_train`)
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive), e.g. of :func:`rail_irregularity`; None: a smooth rail. The
        calibration's digest of the train-run options holds it: a decision on it runs
        over the same profile
    prior_fit : a ``fit-law`` result folder (or its summary.json), for ``prior_level``
    prior_level : gamma's median in the prior: "design" (the design's law, Table 4-3)
        or "fit" (the level of gamma fitted to ``prior_fit``'s settlement test, as the
        prior's ``gamma_median``; its law must be ``law``'s kind with its f0 and N0).
        The sleeper scatter stays ``prior``'s (``sleeper_cv``)

    Raises
    ------
    InputError
        Bad measurements (the row and column named) or options.
    """
    from .assimilation import Prior, Problem, Settings, Surveys
    from .longterm.loop import LongTermOptions

    prior = Prior() if prior is None else prior
    settings = Settings() if settings is None else settings
    d = _design(design)
    rate = traffic_rate_from(traffic_rate) if isinstance(traffic_rate, str) else traffic_rate
    sd = _quantity(noise, "m", "noise")
    if mix is not None:  # the line member's train (the kind's one rule picks it)
        from .runs.longterm import LongTermSpec

        traffic = LongTermSpec.build(design=d, mix=mix)
        mix, (v, sp, direction) = traffic.mix, traffic.line()
    else:
        v = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle)
        try:
            sp = speed_si(speed)
        except ValueError as exc:
            raise InputError(f"speed: {exc}") from None
    if isinstance(law, str):
        law = make_law(law, d.settlement)
    law = law or d.settlement or make_law()
    prior = _prior_level(prior, prior_fit, prior_level, law)
    sv = (measurements if isinstance(measurements, Surveys) else
          read_surveys(d, measurements, reference, sd, rate, opened, free,
                       level_filter=level_filter))  # fmt: skip
    if isinstance(by, str):
        try:
            by = traffic_axles_from(by)
        except ValueError as exc:
            raise InputError(f"by: {exc}") from None
    opt = options or LongTermOptions(tolerance=0.05e-3)
    scalars, subgrade = _free_subgrade(d, free)
    problem = Problem(d, v, sp, direction, opt, pass_options, law, scalars, mix=mix,
                      irregularity=irregularity, subgrade=subgrade)  # fmt: skip
    store = NpzMemberStore(Path(cache)) if cache is not None else None
    with open_cluster(scheduler, workers, serial) as client:
        a = _assimilate(problem, sv, prior, settings, store=store, client=client,
                        progress=progress)  # fmt: skip
    prov = run_provenance("assimilate", **design_items(d), **run_items(v, sp, direction),
                          measurements=sv.origin, reference=reference, noise_m=sd,
                          free=list(free), prior=prior, settings=settings,
                          longterm_options=opt, pass_options=problem.pass_content,
                          settlement_law=law, key=a.key)  # fmt: skip
    if sv.has_level:
        prov["level_filter"] = sv.level_filter
    if mix is not None:
        prov["traffic_mix"] = mix.describe()
    return AssimilationRun(a, prov, by, rate, opened)


def _free_subgrade(d: Design, free: Sequence[str]) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """(the freed law parameters, the design sections whose subgrade modulus is freed:
    every one that has one where ``free`` names "subgrade")."""
    from .assimilation.forward import SUBGRADE, subgrade_sections

    names = tuple(free)
    if SUBGRADE not in names:
        return names, ()
    sections = subgrade_sections(d)
    if not sections:
        raise InputError(
            f"free: subgrade: the design '{d.name}' has no section with a subgrade modulus "
            "(only ballasted sections have one)"
        )
    return tuple(n for n in names if n != SUBGRADE), sections


def _prior_level(prior: Prior, fit, level: str, law: SettlementLaw) -> Prior:
    """The prior with gamma's median of ``prior_level`` (see :func:`assimilate`)."""
    if level not in ("design", "fit"):
        raise InputError(f"prior_level: {level!r} is not one of design, fit")
    if level == "design":
        return prior
    if fit is None:
        raise InputError("prior_level: 'fit' takes the level from a fit-law result: give prior_fit")
    from .io.fit_files import fitted_gamma_level, read_fit_summary

    return replace(prior, gamma_median=fitted_gamma_level(read_fit_summary(fit), law))


@dataclass(frozen=True)
class LineRun:
    """The transitions of a line, each calibrated to its surveys and forecast, ranked.

    ``records`` are by tamping rank, the failed ones last
    (:func:`~tracktransition.studies.line.rank`); each transition's files are in
    ``out/transitions/<folder>``.
    """

    records: list[dict]
    horizon: str  #: the horizon of the risk, as text
    out: Path
    provenance: dict = field(default_factory=dict)
    rank_by: str = "tamping"  #: the ranking ``records`` are in the order of

    @property
    def failed(self) -> list[dict]:
        """The records of the transitions whose calibration failed."""
        return [r for r in self.records if r.get("status") != "done"]

    @property
    def summary(self) -> dict:
        """What summary.json holds: the ranking, the horizon, the failed transitions."""
        return line_summary(self.records, self.horizon, self.provenance, self.rank_by)


def _line_writer(provenance: dict, plots: bool):
    """Writes a transition's folder: the assimilation's files, figures and page."""

    def write(folder: Path, t: Transition, record: dict, a: Assimilation | None) -> None:
        if a is not None:
            # what its key leaves out (the prices, the order) is the line's, not the folder's
            own = {k: v for k, v in provenance.items() if k not in ("costs", "rank_by")}
            source = {k: v for k, v in t.source.items() if k != "costs"}
            prov = own | {"transition": t.name, "row": t.where, **source}
            write_assimilation_results(folder, a, prov, t.by, t.traffic_rate, t.opened)
            if plots:
                plot_assimilation(a, folder)
        write_transition_page(folder, record)

    return write


def _line_horizon(horizon: str | Horizon) -> Horizon:
    from .studies.line import Horizon

    return horizon if isinstance(horizon, Horizon) else Horizon.parse(horizon)


def _line_costs(costs: CostModel | str | Path | None) -> CostModel | None:
    """A line's prices: a cost model, a cost file or a shipped one ("example"); None: none.

    Raises
    ------
    LineError
        For a cost file that is missing or bad (named ``costs``).
    """
    from .studies.line import LineError

    if costs is None or isinstance(costs, CostModel):
        return costs
    try:
        return read_costs(costs)
    except InputError as exc:
        raise LineError(f"costs: {exc}") from None


def _line_setup(
    prior,
    settings,
    options,
    pass_options,
    forward,
    costs,
    cost_members,
    rank_by,
    maintenance,
    irregularity=None,
):
    from .longterm.loop import LongTermOptions
    from .studies.line import LifeSetup, LineError, LineSetup

    if rank_by not in RANKINGS:
        raise LineError(f"rank_by: one of {', '.join(RANKINGS)}, not {rank_by!r}")
    if rank_by == "cost" and costs is None:
        raise LineError("rank_by: 'cost' needs costs (the line is run without them)")
    life = None
    if costs is not None:
        life = LifeSetup(cost_members, *([] if maintenance is None else [maintenance]))
    setup = LineSetup(prior, settings, options or LongTermOptions(tolerance=0.05e-3),
                      pass_options, life=life, irregularity=irregularity)  # fmt: skip
    return setup if forward is None else replace(setup, forward=forward)


@locked
def line(
    table: str | Path | Sequence[Transition],
    out: str | Path,
    *,
    horizon: str | Horizon = "10 years",
    prior: Prior | None = None,
    settings: Settings | None = None,
    options: LongTermOptions | None = None,
    pass_options: PassOptions = PassOptions(),
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    plots: bool = True,
    progress: Callable[[dict], None] | None = None,
    forward: Callable | None = None,
    costs: CostModel | str | Path | None = "example",
    cost_members: int = 0,
    rank_by: str = "tamping",
    maintenance: MaintenancePolicy | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> LineRun:
    """Calibrate and forecast every transition of a line table, and rank them.

    Each transition (a row: design, overrides, measurements, speed, traffic rate; see
    :mod:`~tracktransition.io.line_table`) is calibrated to its level surveys as
    :func:`assimilate` does and its posterior run on to the horizon; the transitions
    are ranked by the date SR_A is first exceeded (tamping due) and by P(SR_A
    exceeded by the horizon) (:mod:`~tracktransition.studies.line`). With costs, each
    calibrated transition's life from its last survey to the horizon is run as
    ``lifecycle --calibration`` runs it, tamped at SR_A, and priced: the NPV of tamping
    alone, its first tamping, a ranking by cost. A transition finished before (its
    folder under ``out/transitions`` of the same inputs) is not run again (only priced
    again); one whose calibration fails is recorded with its error and the others go
    on. Writes line.csv, summary.json, ranking.png and report.html into ``out``.

    Parameters
    ----------
    table : the line table (.csv or .toml), or its transitions already read
    out : output folder
    horizon : the risk's horizon: a duration after each last survey ("10 years") or a
        date ("2035-12-31")
    prior : the prior of every transition (:class:`~tracktransition.assimilation.Prior`);
        None: its defaults
    settings : members, iterations, seed, localisation, band level (the horizon is
        each transition's own); None: the defaults
    options : the long-term loop's options (default: the controlled rule at 0.05 mm)
    pass_options : the train runs' options
    scheduler, workers, serial : where the transitions run (as for :func:`study`):
        one task per transition, its members one after another
    plots : write each transition's figures and the ranking figure
    progress : called with each transition's record as it is finished or found
    forward : the members' forward model (twins and tests: the closed form of
        :mod:`~tracktransition.assimilation.reference`); None: the long-term loop
    costs : the prices of the transitions without a ``costs`` cell: a cost model, a
        cost file or a shipped one ("example"); None: no life cycle and no cost
    cost_members : posterior members whose lives run besides the median track's, for
        the NPV's P10/P50/P90 [-]
    rank_by : the order of the records and of line.csv: "tamping", "risk" or "cost"
    maintenance : the policy of the lives; None: tamping whenever the largest SR
        exceeds SR_A (tamping alone)
    irregularity : the rail irregularity of every train run of every transition (x [m],
        eta [m], downwards positive); None: a smooth rail

    Raises
    ------
    LineError
        For a bad table: the row and column named, before anything runs or is
        written; a bad cost file or option, named.
    """
    from .assimilation import Prior, Settings

    prior = Prior() if prior is None else prior
    settings = Settings() if settings is None else settings
    hz = _line_horizon(horizon)
    model = _line_costs(costs)
    setup = _line_setup(prior, settings, options, pass_options, forward, model, cost_members,
                        rank_by, maintenance, irregularity)  # fmt: skip
    if isinstance(table, (list, tuple)):
        transitions = [t if t.costs or model is None else replace(t, costs=model) for t in table]
    else:
        transitions = read_line_table(table, hz, model)
    prov = run_provenance(
        "line",
        table=None if isinstance(table, (list, tuple)) else str(table),
        transitions=len(transitions),
        horizon=str(hz),
        prior=prior,
        settings=settings,
        longterm_options=setup.options,
        pass_options=setup.pass_content,
        costs=None if model is None else model.source or "given",
        life=setup.life,
        rank_by=rank_by,
    )
    out = Path(out)
    store = FolderStore(out, _line_writer(prov, plots))
    store.sweep()
    with open_cluster(scheduler, workers, serial) as client:
        records = run_line(transitions, setup, store, client=client, progress=progress)
    ranked = rank_line(records, rank_by)
    write_line(out, ranked, str(hz), prov, rank_by)
    if plots:
        plot_line(line_in_order(ranked, "tamping"), out)
    write_line_report(out, ranked, str(hz), rank_by)
    return LineRun(ranked, str(hz), out, prov, rank_by)
