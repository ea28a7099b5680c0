"""Typed key figures of every kind of result, each field's name and unit defined once.

Summaries are what a user reads and what files carry: ``summary.json``, the
attributes of the NetCDF results, the columns of a study's ``summary.csv``, the
comparison with the dissertation, reports and plot labels all take their names and
units from the fields here (:func:`describe`, :meth:`Summary.to_dict`). A field's
name ends with its unit (``dynamic_factor_percent``, ``max_gap_mm``,
``track_stiffness_kN_per_mm``); the value is in that unit, rounded by nothing.
Inside the model everything stays SI; these are the figures as reported.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from typing import Any

__all__ = [
    "Summary",
    "figure",
    "describe",
    "label",
    "UNIT_SUFFIX",
    "PassSummary",
    "SectionFigures",
    "StaticSummary",
    "LongTermSummary",
    "MinimumLengthSummary",
    "CalibrationSummary",
    "select",
    "LifecycleSummary",
    "STUDY_COLUMNS",
    "PASS_COMPARED",
    "LONG_TERM_COMPARED",
]

#: How a field name ends for each unit.
UNIT_SUFFIX = {
    "kN": "_kN",
    "mm": "_mm",
    "%": "_percent",
    "s": "_s",
    "ms": "_ms",
    "m": "_m",
    "kN/mm": "_kN_per_mm",
    "N/mm^3": "_N_per_mm3",
    "MGT": "mgt",
    "axle loads": "axle_loads",
}


def figure(unit: str = "", description: str = "", default: Any = MISSING, label: str = ""):
    """A summary field with its unit ("" for none) and a one-line description.

    Parameters
    ----------
    unit : the unit the value is reported in, e.g. "mm" or "%" ("" for none)
    description : one line saying what the figure is
    default : the field's default; none by default (a required field)
    label : a short name for table headers and reports, read on its own; "": the
        description

    Returns
    -------
    field : a dataclass field carrying ``unit``, ``description`` and ``label`` in its
        metadata
    """
    meta = {"unit": unit, "description": description, "label": label or description}
    if default is MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class Summary:
    """Base of the summaries: the key figures of one result."""

    def to_dict(self) -> dict:
        """Field name to value, nested summaries as dicts, in field order (for JSON)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, (list, tuple)):
                v = [x.to_dict() if isinstance(x, Summary) else x for x in v]
            out[f.name] = v
        return out

    @classmethod
    def units(cls) -> dict[str, str]:
        """Field name to unit."""
        return {f.name: f.metadata.get("unit", "") for f in fields(cls)}


def describe(cls: type[Summary], name: str) -> tuple[str, str]:
    """(unit, description) of a field of a summary.

    Parameters
    ----------
    cls : the summary class
    name : the field's name

    Raises
    ------
    KeyError
        When the summary has no such field.
    """
    for f in fields(cls):
        if f.name == name:
            return f.metadata.get("unit", ""), f.metadata.get("description", "")
    raise KeyError(f"{cls.__name__} has no field '{name}'")


def label(cls: type[Summary], name: str) -> str:
    """The name a reader sees for a field: its label, capitalised, with the unit in
    brackets ("Largest SR value [mm]").

    Parameters
    ----------
    cls : the summary class
    name : the field's name

    Raises
    ------
    KeyError
        When the summary has no such field.
    """
    for f in fields(cls):
        if f.name == name:
            text = f.metadata.get("label") or f.metadata.get("description") or name
            unit = f.metadata.get("unit", "")
            text = text[:1].upper() + text[1:]
            return f"{text} [{unit}]" if unit else text
    raise KeyError(f"{cls.__name__} has no field '{name}'")


def select(classes: tuple[type[Summary], ...], *names: str) -> tuple[str, ...]:
    """The given field names, each checked to exist in one of ``classes``.

    Parameters
    ----------
    classes : the summary classes
    *names
        Field names.

    Raises
    ------
    KeyError
        Naming the fields that none of ``classes`` has.
    """
    known = {f.name for c in classes for f in fields(c)}
    bad = [n for n in names if n not in known]
    if bad:
        raise KeyError(f"no summary field {', '.join(bad)}")
    return names


@dataclass(frozen=True)
class PassSummary(Summary):
    """One train run (Module II, §5.4): the wheel-rail force on the design track."""

    case: str = figure("", "case name, Table 5-1: vehicle-speed-start side-design", label="case")
    algorithm: str = figure("", "time integrator")
    time_step_s: float = figure("s", "time step")
    static_wheel_load_kN: float = figure("kN", "static wheel load")
    max_wrc_force_kN: float = figure("kN", "largest wheel-rail contact force")
    min_wrc_force_kN: float = figure("kN", "smallest wheel-rail contact force")
    dynamic_factor_percent: float = figure(
        "%",
        "largest wheel-rail force above the static wheel load (dynamic factor - 1)",
        label="dynamic factor (largest force above the static wheel load)",
    )
    dynamic_loss_factor_percent: float = figure(
        "%",
        "smallest wheel-rail force below the static wheel load",
        label="dynamic loss factor (smallest force below the static wheel load)",
    )
    cv_percent: float = figure("%", "coefficient of variation of the wheel-rail force")
    mean_wrc_force_kN: float = figure("kN", "mean wheel-rail force")
    max_at_seat: float = figure("", "rail seat where the largest force occurs")
    max_wheelset: int = figure("", "wheelset with the largest force (1 = leading)")
    min_at_seat: float = figure("", "rail seat where the smallest force occurs")
    min_wheelset: int = figure("", "wheelset with the smallest force")
    contact_lost_ms: float = figure(
        "ms", "time during which a wheel was off the rail (contact force 0)", 0.0
    )
    contact_lost_from_m: float | None = figure("m", "first x of a wheel off the rail", None)
    contact_lost_to_m: float | None = figure("m", "last x of a wheel off the rail", None)


@dataclass(frozen=True)
class SectionFigures(Summary):
    """The static figures of one section at its middle seat (§5.3)."""

    name: str = figure("", "section")
    middle_seat: int = figure("", "rail seat in the middle of the section")
    deflection_mm: float = figure("mm", "static rail deflection under the point load")
    track_stiffness_kN_per_mm: float = figure("kN/mm", "track stiffness, eq. (15)")
    critical_speed_kmh: float | None = figure(
        "km/h", "moving-load critical speed of the track on its foundation", None
    )


@dataclass(frozen=True)
class StaticSummary(Summary):
    """Static analysis (Module I, §5.3): stiffness per section, DIN EN 16432-2, gaps."""

    design: str = figure("", "design")
    load_kN: float = figure("kN", "point load over each seat in turn")
    sections: list[SectionFigures] = figure("", "per section, at its middle seat")
    max_adjacent_deflection_difference_mm: float = figure(
        "mm", "largest deflection difference of adjacent sections"
    )
    max_difference_between: list[str] = figure(
        "", "the two sections with that difference", label="sections with that difference"
    )
    din_en_16432_2_limit_mm: float = figure(
        "mm", "DIN EN 16432-2 limit of the adjacent-section deflection difference"
    )
    din_en_16432_2_met: bool = figure(
        "",
        "whether every adjacent difference is within it",
        label="every adjacent difference within DIN EN 16432-2",
    )
    max_gap_mm: float = figure("mm", "largest under-sleeper gap under self-weight")
    unsupported_sleepers: int = figure("", "sleepers hanging in a gap under self-weight")
    max_newton_iterations: int = figure("", "most Newton iterations of one load case")
    min_critical_speed_kmh: float | None = figure(
        "km/h", "lowest critical speed of the sections (track structure, no soil waves)", None
    )
    deck_self_weight_deflection_mm: float | None = figure(
        "mm",
        "largest deflection of a bridge deck or approach slab under self-weight (none: no deck)",
        None,
        label="deck deflection under self-weight",
    )
    deck_load_deflection_mm: float | None = figure(
        "mm",
        "largest deflection of a bridge deck or approach slab under the point load, over any "
        "seat (none: no deck)",
        None,
        label="deck deflection under the load",
    )


@dataclass(frozen=True)
class LongTermSummary(Summary):
    """Long-term run (Modules I-IV, §6.2): the state after the traffic."""

    case: str = figure("", "case name", label="case")
    axle_loads: float = figure("axle loads", "traffic", label="traffic")
    mgt: float = figure(
        "MGT", "traffic in million gross tonnes at 19.5 t per axle", label="traffic"
    )
    max_settlement_mm: float = figure("mm", "largest ballast settlement")
    max_gap_mm: float = figure("mm", "largest under-sleeper gap")
    unsupported_sleepers: int = figure("", "sleepers with a gap above 1 micrometre")
    dynamic_factor_percent: float = figure("%", "dynamic factor of the last train run")
    cv_percent: float = figure("%", "coefficient of variation of the wheel-rail force")
    max_sr_mm: float = figure(
        "mm", "largest SR value (peak-to-peak of the chord versine)", label="largest SR value"
    )
    reevaluations: int = figure("", "train runs after the first")
    completed: bool = figure(
        "", "whether the run reached its traffic (or its stop)", label="run completed"
    )
    SR_A_exceeded_at_axle_loads: float | None = figure(
        "axle loads",
        "traffic at which the largest SR value first exceeds SR_A (Table 6-3)",
        label="SR_A first exceeded at",
    )
    SR_A_exceeded_at_mgt: float | None = figure(
        "MGT", "the same in MGT", label="SR_A first exceeded at"
    )
    SR_100_exceeded_at_axle_loads: float | None = figure(
        "axle loads",
        "traffic at which it first exceeds SR_100",
        label="SR_100 first exceeded at",
    )
    SR_100_exceeded_at_mgt: float | None = figure(
        "MGT",
        "the same in MGT",
        label="SR_100 first exceeded at",
    )
    SR_lim_exceeded_at_axle_loads: float | None = figure(
        "axle loads",
        "traffic at which it first exceeds SR_lim",
        label="SR_lim first exceeded at",
    )
    SR_lim_exceeded_at_mgt: float | None = figure(
        "MGT",
        "the same in MGT",
        label="SR_lim first exceeded at",
    )
    SR_A_mm: float | None = figure(
        "mm",
        "SR_A at the line speed (Table 6-3, Ril 821.2001)",
        None,
        label="threshold SR_A (Table 6-3)",
    )
    SR_100_mm: float | None = figure(
        "mm", "SR_100 at the line speed (Table 6-3)", None, label="threshold SR_100 (Table 6-3)"
    )
    SR_lim_mm: float | None = figure(
        "mm", "SR_lim at the line speed (Table 6-3)", None, label="threshold SR_lim (Table 6-3)"
    )


@dataclass(frozen=True)
class LifecycleSummary(Summary):
    """A service life with maintenance: interventions and the life-cycle cost."""

    years: float = figure("years", "service life")
    traffic_rate_mgt_per_year: float = figure("MGT/year", "traffic rate")
    interventions: int = figure("", "tampings in the life")
    mean_interval_years: float | None = figure("years", "mean interval between tampings")
    mean_interval_mgt: float | None = figure(
        "MGT", "the same in MGT", label="mean interval between tampings"
    )
    first_intervention_years: float | None = figure("years", "year of the first tamping")
    currency: str = figure("", "currency of the costs")
    construction_cost: float | None = figure("currency", "construction of the components")
    maintenance_cost_discounted: float | None = figure("currency", "tampings, discounted")
    npv: float | None = figure("currency", "net present value of the life-cycle cost")


@dataclass(frozen=True)
class MinimumLengthSummary(Summary):
    """Minimum length of an ideal transition (§6.8, Table 6-10)."""

    minimum_length_m: float | None = figure(
        "m", "length at which the dynamic factor meets the limit (None: not bracketed)"
    )
    settlement_difference_mm: float = figure("mm", "settlement difference dH of the ramp")
    limit_percent: float = figure("%", "limit of the dynamic factor")
    din_en_16432_2_m: float = figure("m", "DIN EN 16432-2, eq. (1): L = 0.5 V")
    evaluations: int = figure("", "train runs of the root search")


@dataclass(frozen=True)
class CalibrationSummary(Summary):
    """Calibration of the subgrade from measured deflections (§3.4)."""

    design: str = figure("", "design")
    method: str = figure("", "identification scheme")
    wheel_load_kN: float = figure("kN", "static wheel load of the measurement")
    seats_measured: int = figure("", "measured seats")
    seats_calibrated: int = figure("", "ballasted seats whose modulus was identified")
    residual_rms_mm: float = figure("mm", "RMS of computed minus measured deflection")
    iterations: int = figure("", "model evaluations")
    converged: bool = figure("", "whether the scheme converged")
    hanging_suspected_seats: list[int] = figure("", "seats flagged as probable hanging sleepers")
    regularization: float = figure("", "weight of the neighbour term")
    message: str = figure("", "how the scheme ended")


#: Columns of a study's summary.csv and study.nc (those a case kind has), in order.
STUDY_COLUMNS = select(
    (PassSummary, LongTermSummary, MinimumLengthSummary, LifecycleSummary, StaticSummary),
    "dynamic_factor_percent",
    "cv_percent",
    "dynamic_loss_factor_percent",
    "max_wrc_force_kN",
    "min_wrc_force_kN",
    "axle_loads",
    "max_settlement_mm",
    "max_gap_mm",
    "unsupported_sleepers",
    "max_sr_mm",
    "reevaluations",
    "SR_A_exceeded_at_axle_loads",
    "SR_100_exceeded_at_axle_loads",
    "SR_lim_exceeded_at_axle_loads",
    "settlement_difference_mm",
    "minimum_length_m",
    "din_en_16432_2_m",
    "evaluations",
    "interventions",
    "mean_interval_years",
    "construction_cost",
    "maintenance_cost_discounted",
    "npv",
    "max_adjacent_deflection_difference_mm",
)

#: Quantities compared with the dissertation where it gives none for a case.
PASS_COMPARED = select(
    (PassSummary,),
    "dynamic_factor_percent",
    "dynamic_loss_factor_percent",
    "max_wrc_force_kN",
    "min_wrc_force_kN",
    "cv_percent",
)
LONG_TERM_COMPARED = select(
    (LongTermSummary, PassSummary),
    "dynamic_factor_percent",
    "cv_percent",
    "max_sr_mm",
    "max_gap_mm",
    "max_settlement_mm",
    "unsupported_sleepers",
    "max_wrc_force_kN",
)
