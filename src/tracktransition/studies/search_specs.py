"""The typed specs of search files: optimisation, sensitivity and uncertainty.

Each file is read by a frozen pydantic spec (:class:`OptimisationFile`,
:class:`SensitivityFile`, :class:`UncertaintyFile`, run-kind specs of
:mod:`tracktransition.runkind`), so that a bad file is refused as a design file is:
``invalid input in ...:`` then one line per problem naming the field, an unknown key
with the fields there are and the closest one, a dimensional value with its unit by
:data:`~tracktransition.units.UNITS_RULE` (a bare number is refused). The same spec is
what ``tracktransition kind optimise --set ...``, a study's ``kind = "optimise"`` and
``rerun`` read. What a file's values mean is told in
:mod:`~tracktransition.studies.optimise`, :mod:`~tracktransition.studies.sensitivity`
and :mod:`~tracktransition.studies.uncertainty`, which turn a spec into the search they
run (its cases built once, to check them).

The ``[base]`` table is a study table (design, vehicle, speed, direction, ...), read
by the study machinery when the cases are built; here it is only checked to be a table
whose ``[[base.components]]`` are tables.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from copy import deepcopy
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, Self, get_args

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    PrivateAttr,
    ValidationInfo,
    WrapSerializer,
    WrapValidator,
    field_validator,
    model_validator,
)

from ..errors import InputError
from ..evaluation.summaries import StaticSummary
from ..model.limits import limit
from ..registry import RegistryError
from ..runkind import Spec
from ..units import FROM_FILE, Quantity, split_quantity, traffic_rate_from
from .search import OUTPUTS, Variable
from .spec import StudyError, check_path

__all__ = [
    "OptimisationFile",
    "SensitivityFile",
    "UncertaintyFile",
    "VariableTable",
    "SAMPLERS",
    "MODELS",
    "STATIC_ONLY",
]

Sampler = Literal["tpe", "nsga2", "gp", "random"]
Model = Literal["exponential", "gaussian"]
#: The samplers of an optimisation (see :mod:`~tracktransition.studies.optimise`).
SAMPLERS: tuple[str, ...] = get_args(Sampler)
#: The correlation models of the subgrade's random field.
MODELS: tuple[str, ...] = get_args(Model)
#: The outputs that only a static case has (a static companion computes them).
STATIC_ONLY = frozenset(StaticSummary.__dataclass_fields__) - {"max_gap_mm", "unsupported_sleepers"}

_TABLE = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

#: The key of the validation context that says the search runs on a calibrated track
#: (:meth:`SearchFile.read` with ``calibrated=True``): the posterior scatters gamma.
CALIBRATED = "calibrated"


def _for_calibration(info: ValidationInfo) -> bool:
    """Whether a file is validated for a calibrated track (its validation context)."""
    return isinstance(info.context, dict) and bool(info.context.get(CALIBRATED))


def _count(low: int, high: int | Callable[[], int], none: bool = False):
    """A whole number in [low, high] (``high`` may be a function: a limit read when
    the file is), not a truth value.

    Parameters
    ----------
    low, high : the range
    none : None is a value too (a field that the check between fields decides on)
    """

    def read(value) -> int | None:
        if none and value is None:
            return None
        top = high() if callable(high) else high
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= top:
            raise ValueError(f"expected a whole number from {low} to {top}, not {value!r}")
        return value

    return Annotated[int, PlainValidator(read)]


def _output(name: str) -> str:
    try:
        OUTPUTS.get(name)
    except (RegistryError, TypeError):
        raise ValueError(f"unknown output {name!r}; known: {', '.join(OUTPUTS.names())}") from None
    return name


def _listed(value):
    """A single value where a list is expected, as a list of one."""
    return [value] if isinstance(value, (str, dict)) else value


def _filled(value: tuple) -> tuple:
    """A list that must hold something (after its entries are read: an entry's error
    alone is reported)."""
    if not value:
        raise ValueError("needs at least 1 entry")
    return value


def _base(value) -> dict:
    if not isinstance(value, dict):
        raise ValueError("expected a table with design, vehicle, speed, direction")
    comps = value.get("components", [])
    if not isinstance(comps, list) or not all(isinstance(c, dict) for c in comps):
        raise ValueError("components: expected [[base.components]] tables")
    return deepcopy(value)


def _magnitude(value):
    """A range's end as written: a number, or a quantity such as '40 kN/mm'."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError("expected a number or a quantity such as '40 kN/mm'")
    if isinstance(value, str):
        split_quantity(value)  # a ValueError names the problem
    elif not math.isfinite(value):
        raise ValueError("must be a finite number")
    return value


def _rate(value):
    """A traffic rate as written ('25 MGT/year'), checked; from Python also a number of
    axle loads per year."""
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
        return float(value)
    traffic_rate_from(value)  # a ValueError names the problem
    return value


def rate_si(value: str | float | None) -> float | None:
    """A traffic rate field's value [axle loads per year] (None: none)."""
    return None if value is None or isinstance(value, float) else traffic_rate_from(value)


def _split(value) -> tuple[float, str]:
    return split_quantity(value) if isinstance(value, str) else (float(value), "")


if TYPE_CHECKING:  # a type checker reads no call as a type: to it, these are plain types
    OutputName = str
    Magnitude = float | str
    Finite = float
    Base = dict
    Length = float
    Modulus = float
    Percent = float
    FileCV = float
    PositiveCV = float
    Weight = float
    Level = float
    Rate = str | float
else:
    #: The name of an output (:data:`~tracktransition.studies.search.OUTPUTS`).
    OutputName = Annotated[str, AfterValidator(_output)]
    Magnitude = Annotated[int | float | str, PlainValidator(_magnitude)]
    Finite = Annotated[float, Field(strict=True)]
    Base = Annotated[dict, PlainValidator(_base)]
    Length = Annotated[Quantity("m", "m"), Field(gt=0)]
    Modulus = Annotated[Quantity("N/m^3", "N/mm^3"), Field(gt=0)]
    Percent = Annotated[float, Field(strict=True, ge=0, le=100)]
    FileCV = Annotated[float, Field(strict=True, ge=0, lt=10)]
    PositiveCV = Annotated[float, Field(strict=True, gt=0)]
    Weight = Annotated[float, Field(strict=True, gt=0)]
    Level = Annotated[float, Field(strict=True, gt=0, lt=1)]
    Rate = Annotated[str | float, PlainValidator(_rate)]


class VariableTable(BaseModel):
    """An input of a search: its parameter paths and its range (or choices).

    A range's ``low`` and ``high`` are written in one unit ('20 kN/mm'), or as bare
    numbers for a dimensionless path; ``paths`` defaults to the input's label.
    """

    model_config = _TABLE

    low: Magnitude | None = None
    high: Magnitude | None = None
    log: Annotated[bool, Field(strict=True)] = False
    integer: Annotated[bool, Field(strict=True)] = False
    choices: Annotated[list, Field(min_length=1)] | None = None
    paths: Annotated[list[str], Field(min_length=1), BeforeValidator(_listed)]

    @field_validator("paths")
    @classmethod
    def _paths(cls, paths: list[str]) -> list[str]:
        for p in paths:
            if p != "speed":
                try:
                    check_path(p, "")
                except StudyError as exc:
                    raise ValueError(str(exc).removeprefix(": ")) from None
        return paths

    @model_validator(mode="after")
    def _range(self) -> Self:
        if self.choices is not None:
            if self.model_fields_set - {"choices", "paths"}:
                raise ValueError("give either choices or low and high, not both")
            return self
        if self.low is None or self.high is None:
            raise ValueError("needs low and high (or choices)")
        (lo, u1), (hi, u2) = _split(self.low), _split(self.high)
        if u1 != u2:
            raise ValueError(f"write low and high in the same unit ('{u1}' and '{u2}')")
        if not lo < hi:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if self.log and lo <= 0:
            raise ValueError("a log range needs low > 0")
        return self

    def variable(self, label: str) -> Variable:
        """The input called ``label`` (a range in the unit its ends are written in)."""
        paths = tuple(self.paths)
        if self.choices is not None:
            return Variable(label, paths, choices=tuple(self.choices))
        (lo, unit), (hi, _) = _split(self.low), _split(self.high)
        return Variable(label, paths, lo, hi, unit, self.log, self.integer)


class RangeTable(VariableTable):
    """An input with a range (no choices: the Sobol indices need one)."""

    @field_validator("choices")
    @classmethod
    def _no_choices(cls, v):
        if v is not None:
            raise ValueError("needs a range (low, high), not choices")
        return v


def _variable_table(v: Variable) -> dict:
    """An input as its table is written, which reads back to an equal input."""
    if v.choices is not None:
        return {"paths": list(v.paths), "choices": list(v.choices)}
    end = (lambda x: f"{x!r} {v.unit}") if v.unit else (lambda x: x)
    return {
        "paths": list(v.paths),
        "low": end(v.low),
        "high": end(v.high),
        "log": v.log,
        "integer": v.integer,
    }


def _inputs(table: type[VariableTable]):
    """The ``[variables]`` (or ``[inputs]``) table: label -> its table, read as a tuple
    of :class:`~tracktransition.studies.search.Variable` in the file's order."""

    def read(value, handler):
        if isinstance(value, tuple) and all(isinstance(v, Variable) for v in value):
            return value  # from Python: the inputs themselves
        if not isinstance(value, dict) or not value:
            raise ValueError("expected a table of inputs (path = { low, high })")
        given = {k: {"paths": [k], **e} if isinstance(e, dict) else e for k, e in value.items()}
        return tuple(t.variable(label) for label, t in handler(given).items())

    def write(variables, handler, info):
        if info.mode != "json":  # in Python: the inputs themselves
            return variables
        return {v.label: _variable_table(v) for v in variables}

    entries: Any = dict[str, table]  # type: ignore[valid-type]
    return Annotated[entries, WrapValidator(read), WrapSerializer(write)]


if TYPE_CHECKING:
    Variables = tuple[Variable, ...]
    Ranges = tuple[Variable, ...]
else:
    Variables = _inputs(VariableTable)
    Ranges = _inputs(RangeTable)


class ObjectiveTable(BaseModel):
    """An ``[[objectives]]`` table: an output, its direction (by default the output's
    better one) and, for a robust objective, a percentile over the scatter [%]."""

    model_config = _TABLE

    output: OutputName
    direction: Literal["minimize", "maximize"] | None = None
    percentile: Percent | None = None

    @property
    def key(self) -> str:
        """Its name in a trial's outputs (as :attr:`~.optimise.Objective.key`)."""
        return self.output if self.percentile is None else f"P{self.percentile:g} of {self.output}"


class ConstraintTable(BaseModel):
    """A ``[[constraints]]`` table: an output kept within ``min`` and ``max`` (in the
    output's unit)."""

    model_config = _TABLE

    output: OutputName
    max: Finite | None = None
    min: Finite | None = None

    @model_validator(mode="after")
    def _bounds(self) -> Self:
        if self.max is None and self.min is None:
            raise ValueError("give max, min or both")
        if self.max is not None and self.min is not None and self.min > self.max:
            raise ValueError("min is above max")
        return self


class _RandomField(BaseModel):
    """A random field of the subgrade's bedding modulus: its coefficient of variation
    (the subclass's bounds), correlation length [m], model and mean [N/m^3]; the cv
    and the correlation length go together."""

    model_config = _TABLE

    cv: float | None = None
    correlation_length: Length | None = None
    model: Model = "exponential"
    mean: Modulus | None = None

    @model_validator(mode="after")
    def _both(self) -> Self:
        if (self.cv is None) != (self.correlation_length is None):
            raise ValueError("give both cv and correlation_length")
        return self


class SubgradeScatter(_RandomField):
    """The random field of the subgrade's bedding modulus of a robust objective: its
    coefficient of variation, correlation length [m], model and mean [N/m^3]."""

    cv: FileCV | None = None


class SettlementScatter(BaseModel):
    """The sleeper-to-sleeper scatter of Varandas's gamma of a robust objective."""

    model_config = _TABLE

    gamma_cv: FileCV | None = None


class ScatterTable(BaseModel):
    """The ``[scatter]`` table of a robust objective.

    On a calibrated track (:meth:`SearchFile.read` with ``calibrated=True``) the
    posterior scatters gamma: ``samples`` may be left out (None: every member that
    ran), the subgrade's field is all that the table may add, and
    ``[scatter.settlement]`` is refused.
    """

    model_config = _TABLE

    #: required (None only on a calibrated track: every posterior member that ran)
    samples: _count(1, 1000, none=True)  # type: ignore[valid-type]
    seed: _count(0, 2**31) = 1  # type: ignore[valid-type]
    subgrade: SubgradeScatter = SubgradeScatter()
    settlement: SettlementScatter = SettlementScatter()

    @model_validator(mode="before")
    @classmethod
    def _every_member(cls, data: Any, info: ValidationInfo) -> Any:
        if _for_calibration(info) and isinstance(data, dict) and "samples" not in data:
            return {**data, "samples": None}
        return data

    @model_validator(mode="after")
    def _something(self, info: ValidationInfo) -> Self:
        if _for_calibration(info):
            if "settlement" in self.model_fields_set:
                raise ValueError(
                    "with a calibration, a table of samples, seed and subgrade (the "
                    "posterior scatters gamma: no [scatter.settlement])"
                )
            return self
        if self.samples is None:
            raise ValueError("samples: missing (None only with a calibration)")
        if self.subgrade.cv is None and self.settlement.gamma_cv is None:
            raise ValueError(
                "nothing scatters (give [scatter.subgrade] cv and correlation_length, "
                "or [scatter.settlement] gamma_cv)"
            )
        return self


def _cases_limit() -> int:
    return int(limit("study_cases"))


class SearchFile(Spec):
    """What every search file has: its kind, a name, a description and the base case."""

    search: str
    name: str
    description: str = ""
    base: Base

    #: what the file is called in messages
    what: ClassVar[str] = "search"
    _table: dict | None = PrivateAttr(default=None)
    _calibrated: bool = PrivateAttr(default=False)

    @property
    def table(self) -> dict:
        """The table as it was read (a spec built otherwise: its JSON)."""
        return self._table if self._table is not None else self.to_json()

    @classmethod
    def read(cls, table: dict, override: dict | None = None, *, calibrated: bool = False) -> Self:
        """The spec of a search file's table, ``override`` (a count given on the
        command line) set over it.

        Parameters
        ----------
        table : the file's table
        override : field -> value set over the file's (None values left out)
        calibrated : the search runs on a calibrated track (``--calibration``), whose
            posterior scatters gamma: the checks between fields are those of
            :mod:`~.posterior`'s searches (see :class:`OptimisationFile`,
            :class:`UncertaintyFile`)

        Raises
        ------
        StudyError
            Naming each field that is wrong.
        """
        if not isinstance(table, dict):
            raise StudyError(f"{cls.what}: expected a table")
        values = {**table, **{k: v for k, v in (override or {}).items() if v is not None}}
        context = {**FROM_FILE, CALIBRATED: True} if calibrated else FROM_FILE
        try:
            spec = cls._validated(values, context, f"the {cls.what} file")
        except InputError as exc:
            raise StudyError(str(exc)) from None
        spec._table = table
        spec._calibrated = calibrated
        return spec

    @property
    def calibrated(self) -> bool:
        """Whether the spec was read for a calibrated track (:meth:`read`)."""
        return self._calibrated


class OptimisationFile(SearchFile):
    """An optimisation file (``search = "optimise"``, see :mod:`~.optimise`).

    Read for a calibrated track, a robust objective needs no ``[scatter]`` table (its
    samples are the posterior's members) and a ``[scatter]`` table needs no robust
    objective (see :class:`ScatterTable`).
    """

    what: ClassVar[str] = "optimisation"
    search: Literal["optimise"] = "optimise"
    name: str = "optimisation"
    trials: _count(1, _cases_limit) = 50  # type: ignore[valid-type]
    sampler: Sampler = "tpe"
    seed: _count(0, 2**31) = 1  # type: ignore[valid-type]
    batch: _count(1, 64) | None = None  # type: ignore[valid-type]
    start_from_base: Annotated[bool, Field(strict=True)] = True
    startup_trials: _count(0, 1000) = 10  # type: ignore[valid-type]
    variables: Variables
    objectives: Annotated[tuple[ObjectiveTable, ...], Field(min_length=1), BeforeValidator(_listed)]
    constraints: tuple[ConstraintTable, ...] = ()
    references: tuple[str, ...] = ()
    scalarise: Literal["reference"] | None = None
    startup: Literal["random", "qmc"] = "random"
    scatter: ScatterTable | None = None
    screen: Annotated[bool, Field(strict=True)] = False
    penalty: Weight | None = None
    restart_after: _count(2, _cases_limit) | None = None  # type: ignore[valid-type]

    @model_validator(mode="after")
    def _together(self, info: ValidationInfo) -> Self:
        """The checks between fields, each message naming the field it is about."""
        keys = [o.key for o in self.objectives]
        if len(set(keys)) < len(keys):
            raise ValueError("objectives: the same output (and percentile) is named twice")
        if self.scalarise and not self.references:
            raise ValueError("scalarise: 'reference' needs a design in references")
        if not _for_calibration(info):  # else the posterior scatters (ScatterTable)
            self._check_scatter()
        self._check_screen()
        self._check_penalty()
        if self.restart_after is not None and self.restart_after <= self.startup_trials:
            raise ValueError(
                f"restart_after: {self.restart_after} trials per search leave the sampler "
                f"none after the {self.startup_trials} start trials (startup_trials); "
                "give more than that"
            )
        return self

    def _check_scatter(self) -> None:
        robust = [o for o in self.objectives if o.percentile is not None]
        if self.scatter is None and robust:
            raise ValueError(
                f"objectives: {robust[0].key} needs a [scatter] table to take the percentile "
                "over (samples, [scatter.subgrade] cv and correlation_length, "
                "[scatter.settlement] gamma_cv)"
            )
        if self.scatter is not None and not robust:
            raise ValueError(
                "scatter: no objective takes a percentile over it; give one "
                "(percentile = 90 in its [[objectives]] table) or leave [scatter] out"
            )

    def _check_screen(self) -> None:
        if not self.screen:
            return
        outs = [c.output for c in self.constraints]
        if not outs or any(o not in STATIC_ONLY for o in outs):
            raise ValueError(
                "screen: needs constraints on static outputs only (such as "
                "max_adjacent_deflection_difference_mm), decided by the static companion"
            )
        if self.base.get("kind", "longterm") == "static":
            raise ValueError("screen: the base is a static case already; leave screen out")
        if self.sampler == "gp":
            raise ValueError("screen: not with sampler 'gp' (it models infeasible trials' values)")

    def _check_penalty(self) -> None:
        if self.penalty is None:
            return
        if self.scalarise != "reference":
            raise ValueError("penalty: needs scalarise = 'reference' (it is added to the ratio)")
        if not self.constraints:
            raise ValueError("penalty: there are no [[constraints]] to penalise")
        if self.screen:
            raise ValueError("penalty: not with screen = true (a screened trial has no objectives)")


class SensitivityFile(SearchFile):
    """A sensitivity file (``search = "sensitivity"``, see :mod:`~.sensitivity`)."""

    what: ClassVar[str] = "sensitivity"
    search: Literal["sensitivity"] = "sensitivity"
    name: str = "sensitivity"
    samples: _count(2, 2**16) = 32  # type: ignore[valid-type]
    seed: _count(0, 2**31) = 1  # type: ignore[valid-type]
    outputs: Annotated[
        tuple[OutputName, ...], BeforeValidator(_listed), AfterValidator(_filled)
    ] = ("max_sr_mm",)
    confidence: Level = 0.95
    inputs: Ranges

    @field_validator("samples")
    @classmethod
    def _power_of_2(cls, n: int) -> int:
        if n & (n - 1):
            raise ValueError(f"a power of 2 (the Sobol' sequence's balance), not {n}")
        return n


class UncertaintySubgrade(_RandomField):
    """The ``[subgrade]`` table: the log-normal random field of the bedding modulus."""

    cv: PositiveCV | None = None


class UncertaintySettlement(BaseModel):
    """The ``[settlement]`` table: the sleeper-to-sleeper scatter of gamma."""

    model_config = _TABLE

    gamma_cv: PositiveCV | None = None


class IrregularityTable(BaseModel):
    """The ``[irregularity]`` table: the PSD each sample draws its own profile from."""

    model_config = _TABLE

    spectrum: str = "german-low"
    scale: Annotated[float, Field(strict=True, gt=0)] = 1.0


class UncertaintyFile(SearchFile):
    """An uncertainty file (``search = "uncertainty"``, see :mod:`~.uncertainty`).

    Read for a calibrated track, the file may scatter nothing (the posterior scatters
    gamma and the freed law parameters), and ``[settlement]`` gamma_cv is refused.
    """

    what: ClassVar[str] = "uncertainty"
    search: Literal["uncertainty"] = "uncertainty"
    name: str = "uncertainty"
    samples: _count(1, 100_000) = 32  # type: ignore[valid-type]
    seed: _count(0, 2**31) = 1  # type: ignore[valid-type]
    #: the designs compared; None: the base's
    designs: (
        Annotated[tuple[str, ...], BeforeValidator(_listed), AfterValidator(_filled)] | None
    ) = None
    subgrade: UncertaintySubgrade = UncertaintySubgrade()
    settlement: UncertaintySettlement = UncertaintySettlement()
    irregularity: IrregularityTable | None = None
    #: '25 MGT/year', '3000 / day' (from Python also axle loads per year); None: no
    #: years in the statistics
    traffic_rate: Rate | None = None

    @model_validator(mode="after")
    def _something(self, info: ValidationInfo) -> Self:
        if _for_calibration(info):
            if self.settlement.gamma_cv is not None:
                raise ValueError(
                    "settlement.gamma_cv: not with a calibration (its posterior scatters gamma)"
                )
            return self
        if self.subgrade.cv is None and self.settlement.gamma_cv is None and not self.irregular:
            raise ValueError(
                "uncertainty: nothing scatters (give [subgrade], [settlement] "
                "gamma_cv or [irregularity])"
            )
        return self

    @property
    def irregular(self) -> dict | None:
        """The ``[irregularity]`` table as written (None: none, or an empty one)."""
        if self.irregularity is None:
            return None
        return self.irregularity.model_dump(exclude_unset=True) or None
