"""Study files: cases as the product of designs x vehicles x speeds x directions x
parameter values, each a train run ("pass"), a long-term run ("longterm"), a
minimum-length search ("minimum-length"), a life cycle ("lifecycle") or a static
analysis ("static").

A study file is read by typed specs (:class:`StudyFile`, its tables pydantic
dataclasses: :class:`PassTable`, :class:`SettlementTable`, :class:`IrregularityTable`,
:class:`LifecycleTable`), so that a bad file is refused as a design file is:
``invalid input in study 'NAME':`` then one line per problem naming the field, an
unknown key with the closest field. A dimensional value carries its unit
(:data:`~tracktransition.units.UNITS_RULE`: a bare length is refused, a bare speed is
km/h). A design or a vehicle is a catalogue name or a TOML file, by the rule of
:data:`~tracktransition.runs.fields.DesignInput` (:func:`~tracktransition.inputs.read_source`).

A study of any other registered run kind (:data:`~tracktransition.runkind.RUN_KINDS`,
a plug-in's say) names the kind and its spec (:class:`KindStudyFile`): ``kind =
"NAME"``, a ``[spec]`` table of the spec's fields as written, and ``[parameters]`` of
``spec.FIELD`` (or ``spec.TABLE.FIELD``) paths with lists of values; each case is the
kind's spec read from the text (:meth:`~tracktransition.runkind.Spec.from_text`),
refused with the messages of a design file.

A long-term or life-cycle study may run under a traffic mix (``mix``: a catalogue
mix's name or a mix file, by the rule of the designs, or the mix's tables inline, as
:mod:`~tracktransition.longterm.traffic_files` reads them): every case then carries the mix
instead of a vehicle at a speed, ``vehicles``, ``speeds`` and ``directions`` are left
out, and ``mix.<...>`` paths vary the mix's tables (``mix.member.freight.share``, by
index or by name as in the design).

A parameter is addressed by a dotted path: ``design.<...>`` into the design (sections
and components by index or by name, e.g. ``design.sections.subsection 1.length``),
``vehicle.<field>``, ``settlement.<field>`` (a loop option of
:class:`~tracktransition.longterm.LongTermOptions`, ``law`` for the settlement law's
name, or a parameter of the law), ``pass.<field>``
(:class:`~tracktransition.dynamics.setup.PassOptions`), ``irregularity.seed`` or
``irregularity.scale``, ``layout.subsection_length``, or ``mix.<...>`` into the mix's
tables. Values take units as in
design files. Every case is expanded up front and validated (its tables read again
with its parameter values, by the same specs), so that a wrong path or value stops
the study before anything runs. A case carries its design, vehicle, options and law
as objects.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import tomllib
from collections.abc import Iterable
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, cast

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    StrictFloat,
    StrictInt,
    ValidationError,
    create_model,
    model_validator,
)
from pydantic.dataclasses import dataclass as pydantic_dataclass

from .. import catalog
from .._version import __version__
from ..digest import canonical, content_fields
from ..dynamics.algorithms import INTEGRATORS, options_type
from ..dynamics.setup import PassOptions, options_content, run_irregularity
from ..errors import InputError
from ..geometry.irregularity import MAX_SCALE, SPECTRA
from ..inputs import (
    design_from_dict,
    design_to_dict,
    format_validation_error,
    load_design,
    read_source,
    read_toml,
    validate_or_refuse,
    vehicle_from_dict,
)
from ..longterm.loop import LongTermOptions, require_settling_seats
from ..longterm.traffic import TrafficMix
from ..longterm.traffic_files import mix_from_dict
from ..model.design import Design, fingerprint
from ..model.limits import check_limit
from ..model.vehicle import Vehicle
from ..registry import RegistryError
from ..runkind import RUN_KINDS, RunKind, Spec
from ..settlement.contract import SETTLEMENT_LAWS, SettlementLaw, default_law, make_law
from ..units import (
    Quantity,
    point_load_from,
    quantity_spec,
    speed_from,
    to_si,
    traffic_axles_from,
    traffic_rate_from,
)

__all__ = [
    "Case",
    "RampCase",
    "StudyError",
    "StudyFile",
    "KindStudyFile",
    "PassTable",
    "SettlementTable",
    "IrregularityTable",
    "LifecycleTable",
    "read_study",
    "load_study",
    "expand",
    "single_case",
    "set_path",
    "split_path",
    "check_path",
    "KINDS",
    "HEADS",
]

KINDS = ("pass", "longterm", "minimum-length", "lifecycle", "static")
#: SI unit of the loop and pass options that carry one (others are plain numbers or words)
_LOOP_UNITS = {"delta_s": "m", "tolerance": "m", "substep": "m", "max_step": "m"}
_PASS_UNITS = {"time_step": "s", "margin": "m", "rail_modes_hz": "Hz"}
#: Heads of the parameter paths.
HEADS = ("design", "vehicle", "settlement", "pass", "layout", "irregularity", "mix")


class StudyError(InputError):
    """A study that cannot be expanded as written (the message names the field)."""


@dataclass(frozen=True)
class RampCase:
    """What a minimum-length case searches: the ramp over a settlement difference."""

    depth: float  #: the settlement difference dH [m]
    ramp: str  #: where the ramp lies (:data:`~.minimum_length.RAMPS`)
    limit_percent: float  #: limit of the dynamic factor [%]
    shape: str  #: the ramp's shape (:data:`~.minimum_length.SHAPES`)


@dataclass(frozen=True)
class Case:
    """One fully specified case; everything it needs travels with it (picklable)."""

    name: str
    kind: str
    design_name: str
    design: Design
    vehicle_name: str
    vehicle: Vehicle
    speed: float  #: [m/s]
    direction: str
    pass_options: PassOptions
    options: LongTermOptions | None  #: longterm: the loop
    law: SettlementLaw | None  #: longterm: the settlement law
    params: tuple  #: ((path, value as written), ...)
    irregularity: tuple | None = None  #: the drawn profile's (spectrum, seed, scale)
    #: the drawn rail irregularity (x [m], eta [m], downwards positive); None: none
    profile: tuple | None = None
    life: Any = None  #: lifecycle: the service life (LifecycleOptions)
    costs: Any = None  #: lifecycle: the cost model (CostModel)
    load: float | None = None  #: static: the point load [N]
    ramp: RampCase | None = None  #: minimum-length: the ramp searched
    spec: Spec | None = None  #: a registered kind's case: its spec
    run_kind: type[RunKind] | None = None  #: a registered kind's case: the kind
    #: longterm, lifecycle: the traffic mix (``vehicle``, ``speed`` and ``direction``
    #: are its line member's); None: the vehicle alone
    mix: TrafficMix | None = None

    @property
    def loop_train(self) -> tuple[Vehicle | None, float | None, str | None]:
        """The long-term loop's vehicle, speed [m/s] and side: None each under a mix
        (whose members run instead), else the case's."""
        if self.mix is not None:
            return None, None, None
        return self.vehicle, self.speed, self.direction

    @property
    def extra(self) -> tuple:
        """The kind's own inputs as (name, value) pairs, in the order the cache key
        hashes them (kept so that the keys of cases computed before stay theirs)."""
        out: tuple = () if self.irregularity is None else (("irregularity", self.irregularity),)
        if self.life is not None:
            out += (("life", self.life), ("costs", self.costs))
        if self.load is not None:
            out += (("load", self.load),)
        if self.ramp is not None:
            r = self.ramp
            out += (
                ("depth", r.depth),
                ("limit_percent", r.limit_percent),
                ("shape", r.shape),
                ("ramp", r.ramp),
            )
        if self.mix is not None:  # by content: its members' vehicles, speeds, sides, shares
            out += (("mix", self.mix.describe()),)
        return out

    @property
    def key(self) -> str:
        """Hash of the full input and the package version: the cache key (arrays, such
        as an irregularity profile, by their content)."""
        if self.spec is not None:
            text = json.dumps(
                {"kind": self.kind, "spec": self.spec.to_json(), "version": __version__},
                sort_keys=True,
            )
            return hashlib.sha256(text.encode()).hexdigest()[:20]
        blob = json.dumps(
            {
                "kind": self.kind,
                "design": fingerprint(self.design),
                "vehicle": fingerprint(self.vehicle),
                "speed": self.speed,
                "direction": self.direction,
                # the profile among the options, as the key hashed it when they held it
                "pass": canonical(options_content(self.pass_options, self.profile)),
                "options": None if self.options is None else asdict(self.options),
                "law": None if self.law is None else fingerprint(self.law),
                "extra": canonical(self.extra),
                "version": __version__,
            },
            sort_keys=True,
        )
        return hashlib.sha256(blob.encode()).hexdigest()[:20]


# --- The typed spec of a study file -------------------------------------------------


class _Unset:
    """The default of an option a table leaves out (the options' own default applies)."""

    def __repr__(self) -> str:
        return "<not given>"


_UNSET: Any = _Unset()
#: Tables whose left-out options are not given (their defaults are the options' own).
_OPTIONS = ConfigDict(extra="forbid", allow_inf_nan=False, arbitrary_types_allowed=True)
#: Tables with defaults as a file writes them (read like the values given).
_FILLED = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


def _shown(value: Any) -> str:
    return "true or false" if isinstance(value, bool) else repr(value)[:60]


def _as_list(value: Any) -> Any:
    """A single value where a list of them may be written: a list of one."""
    return value if isinstance(value, list) else [value]


def _filled(values: list) -> list:
    if not values:
        raise ValueError("empty, so the study has no cases")
    return values


def _source_name(entry: str) -> Any:
    """A catalogue entry's name or a TOML file, read later by the rule of
    :data:`~tracktransition.runs.fields.DesignInput`
    (:func:`~tracktransition.inputs.read_source`)."""

    def check(value: Any) -> str:
        if not isinstance(value, str) or not value.strip() or len(value) > 1000:
            raise ValueError(
                f"expected a catalogue {entry}'s name or a TOML file, not {_shown(value)}"
            )
        return value

    return Annotated[
        list[Annotated[str, PlainValidator(check)]],
        BeforeValidator(_as_list),
        AfterValidator(_filled),
    ]


def _mix_source(value: Any) -> str | dict:
    """A mix's catalogue name or file (read later, by the rule of the designs), or its
    tables (read later too: every problem of the mix is named where it is read)."""
    if isinstance(value, dict):
        return value
    if not isinstance(value, str) or not value.strip() or len(value) > 1000:
        raise ValueError(
            f"expected a catalogue mix's name, a mix file or its tables, not {_shown(value)}"
        )
    return value


def _read_by(parse) -> Any:
    """A field read by ``parse`` (text as written, to SI); its ValueError is the problem."""

    def read(value: Any) -> Any:  # of one argument: pydantic passes it no info
        return parse(value)

    return Annotated[float, PlainValidator(read)]


def _text(value: Any) -> Any:
    """A default as a file writes it, read (to SI) like a value given."""
    return value


def _positive(values: list) -> list:
    if min(values) <= 0:
        raise ValueError("must be positive")
    return values


def _parameter_paths(values: dict) -> dict:
    for path, vals in values.items():
        if not isinstance(vals, list) or not vals:
            raise ValueError(f"'{path}': expected a non-empty list of values")
        problem = _path_problem(path)
        if problem:
            raise ValueError(f"'{path}': {problem}")
    return values


def _spec_paths(values: dict) -> dict:
    for path, vals in values.items():
        if not isinstance(vals, list) or not vals:
            raise ValueError(f"'{path}': expected a non-empty list of values")
        segs = split_path(path)
        if segs[0] != "spec" or len(segs) not in (2, 3):
            raise ValueError(
                f"'{path}': a path of a run kind's study is spec.FIELD or spec.TABLE.FIELD"
            )
    return values


def _table(
    name: str, doc: str, noun: str, entries: list, config: ConfigDict, methods: dict | None = None
) -> Any:
    """A frozen pydantic dataclass of ``entries`` (name, annotation, default), with
    ``methods`` (validators among them) in its namespace."""
    ns: dict[str, Any] = {
        "__module__": __name__,
        "__doc__": doc,
        "__qualname__": name,
        "table_noun": noun,
        **(methods or {}),
    }
    ns["__annotations__"] = {n: tp for n, tp, _ in entries}
    ns.update({n: d for n, _, d in entries})
    return pydantic_dataclass(type(name, (), ns), frozen=True, config=config)


def _option_entries(cls: type, units: dict[str, str]) -> list:
    """One entry per field of an options dataclass (of its flat table, for one that
    describes itself so: :func:`~tracktransition.digest.content_fields`): a quantity
    with its unit where the field has one, else the value as written (the dataclass
    checks it)."""
    names = content_fields(cls()) if hasattr(cls, "__content__") else [f.name for f in fields(cls)]
    return [(n, Quantity(units[n]) | None if n in units else Any, _UNSET) for n in names]


def _plugin_options(declared: Iterable[str]) -> list[str]:
    """The options of the registered integrators (declared by
    :func:`~tracktransition.dynamics.algorithms.takes`) that are not in ``declared``: a
    plug-in's, in registration order."""
    out: list[str] = []
    for algorithm in INTEGRATORS.names():
        cls = options_type(algorithm)
        out += [n for n in getattr(cls, "__dataclass_fields__", {}) if n not in (*declared, *out)]
    return out


def _with_plugin_options(cls: Any, data: Any, handler: Any) -> Any:
    """Validate a ``[pass]`` table, a plug-in integrator's options taken as written.

    The table declares the built-in options; a plug-in's are set aside, the rest
    validated as the table says (an unknown key refused, as an unknown field), and the
    plug-in's kept on the table as written (``PassOptions`` checks them against the
    algorithm and the plug-in's own options class)."""
    if not isinstance(data, dict):
        return handler(data)
    extra = set(cls.extra_fields())
    table = handler({k: v for k, v in data.items() if k not in extra})
    for k in data.keys() & extra:
        object.__setattr__(table, k, data[k])
    return table


def _extra_fields(cls: Any) -> list[str]:
    """The keys the table takes beyond its fields: the plug-in integrators' options."""
    return _plugin_options(cls.__pydantic_fields__)


#: The ``[pass]`` table: options of every train run (:class:`~.PassOptions`): the
#: built-in integrators' as fields, a plug-in integrator's as written.
PassTable = _table(
    "PassTable",
    "The ``[pass]`` table: the options of each train run.",
    "pass options",
    _option_entries(PassOptions, _PASS_UNITS),
    _OPTIONS,
    {
        "extra_fields": classmethod(_extra_fields),
        # a classmethod, as the decorator's form makes it (its stubs take no classmethod)
        "_plugin_options": model_validator(mode="wrap")(
            cast(Any, classmethod(_with_plugin_options))
        ),
    },
)
#: The ``[settlement]`` table: loop options, the law's name and the law's parameters
#: (which depend on the law, the design's by default: checked against it per case).
SettlementTable = _table(
    "SettlementTable",
    "The ``[settlement]`` table: loop options, ``law`` and the law's parameters.",
    "settlement options",
    [*_option_entries(LongTermOptions, _LOOP_UNITS), ("law", str | None, _UNSET)],
    ConfigDict(extra="allow", allow_inf_nan=False, arbitrary_types_allowed=True),
)


def _given(table: Any) -> dict:
    """The options a table of :class:`PassTable` or :class:`SettlementTable` gives
    (quantities in SI), the law's parameters of a settlement table included.

    Parameters
    ----------
    table : the validated table
    """
    names = {f.name for f in fields(table)}
    out = {f.name: getattr(table, f.name) for f in fields(table)}
    out |= {k: v for k, v in vars(table).items() if k not in names}
    return {k: v for k, v in out.items() if v is not _UNSET}


if TYPE_CHECKING:  # a type checker reads no call as a type: to it, these are plain types
    _Length = float
    _Spectrum = str
    _TrafficRate = float
    _Traffic = float
    _Load = float
    _Speeds = list[float]
    _Depths = list[float]
    _Directions = list[str]
    _Designs = list[str]
    _Vehicles = list[str]
    _MixSource = str | dict[str, Any]
else:
    _Length = Quantity("m", "mm")
    _Spectrum = Literal[tuple(SPECTRA)]  # the PSDs by name
    _TrafficRate = _read_by(traffic_rate_from)
    _Traffic = _read_by(traffic_axles_from)  # a bare number is axle loads, else "80 MGT"
    _Load = _read_by(point_load_from)
    #: [m/s]: a bare speed is km/h, else it carries its unit ('83.3 m/s')
    _Speeds = Annotated[
        list[_read_by(speed_from)], BeforeValidator(_as_list), AfterValidator(_filled)
    ]
    #: settlement differences dH [m], each with its unit
    _Depths = Annotated[list[_Length], AfterValidator(_filled), AfterValidator(_positive)]
    _Directions = Annotated[
        list[Literal["B", "S"]], BeforeValidator(_as_list), AfterValidator(_filled)
    ]
    _Designs = _source_name("design")
    _Vehicles = _source_name("vehicle")
    _MixSource = Annotated[str | dict[str, Any], PlainValidator(_mix_source)]


@pydantic_dataclass(frozen=True, config=_FILLED)
class IrregularityTable:
    """The ``[irregularity]`` table: a rail profile drawn from a PSD for every case."""

    table_noun: ClassVar[str] = "irregularity"
    spectrum: _Spectrum  #: the PSD's name, e.g. 'german-low'
    seed: Annotated[StrictInt, Field(ge=0)] = 1
    scale: Annotated[StrictFloat, Field(ge=0, le=MAX_SCALE)] = 1.0


@pydantic_dataclass(frozen=True, config=_FILLED)
class LifecycleTable:
    """The ``[lifecycle]`` table of a lifecycle study: the service life and the costs."""

    table_noun: ClassVar[str] = "lifecycle"
    traffic_rate: _TrafficRate = _text("25 MGT/year")
    years: Annotated[StrictFloat, Field(gt=0, lt=1e3)] = 30.0
    maintenance: str = "SR_100"  #: a text of :func:`~.policy_from_text`
    costs: str = "example"  #: a cost file or a shipped one's name
    tamp_start: _Length | None = None
    tamp_end: _Length | None = None
    extra_settlement: _Length = _text("0 mm")


_Kind = Literal["pass", "longterm", "minimum-length", "lifecycle", "static"]
_Ramp = Literal["ballast", "rail", "rigid"]
_Shape = Literal["linear", "cosine"]


class _StudyFields(BaseModel):
    """The fields of a study of a built-in kind (``pass`` is added below: a keyword)."""

    model_config = ConfigDict(
        frozen=True,
        extra="forbid",
        arbitrary_types_allowed=True,
        validate_default=True,
        allow_inf_nan=False,
    )
    table_noun: ClassVar[str] = "study"

    name: str = ""
    description: str = ""
    kind: _Kind = "pass"
    designs: _Designs
    vehicles: _Vehicles = Field(default=["P"])
    speeds: _Speeds = Field(default=[300])
    directions: _Directions = Field(default=["S"])
    #: longterm: the traffic [axle loads] (a bare number is axle loads, else "80 MGT")
    traffic: _Traffic = 4.1e6
    #: static: the point load [N]
    load: _Load = _text("95.6 kN")
    parameters: Annotated[dict[str, Any], AfterValidator(_parameter_paths)] = Field(
        default_factory=dict
    )
    settlement: SettlementTable = Field(default_factory=dict)  # type: ignore[valid-type]
    irregularity: IrregularityTable | None = None
    lifecycle: LifecycleTable = Field(default_factory=LifecycleTable)
    #: minimum-length: the settlement differences, the limit of the dynamic factor [%],
    #: the ramp's shape and where it lies
    settlement_differences: _Depths = Field(default=_text(["10 mm"]))
    limit_percent: Annotated[StrictFloat, Field(gt=0, lt=1e4)] = 25.0
    shape: _Shape = "linear"
    ramps: Annotated[list[_Ramp], AfterValidator(_filled)] = Field(default=["ballast"])
    reference: Any = None  #: accepted and not read (older study files name one)
    #: longterm, lifecycle: the traffic mix, a catalogue mix's name or a mix file (by the
    #: rule of ``designs``) or its tables; None: each vehicle at each speed
    mix: _MixSource | None = None


#: A study file of a built-in kind: the lists, the parameters and the kind's tables.
StudyFile = create_model(
    "StudyFile",
    __base__=_StudyFields,
    __module__=__name__,
    __doc__="A study file of a built-in kind: the lists of designs, vehicles, speeds and "
    "directions, the parameters, the kind's fields and the [pass], [settlement], "
    "[irregularity] and [lifecycle] tables.",
    **{"pass": (PassTable, Field(default_factory=dict))},  # type: ignore[call-overload]
)


class KindStudyFile(BaseModel):
    """A study of a registered run kind: its spec as written and spec.FIELD parameters."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    table_noun: ClassVar[str] = "study"

    name: str = ""
    description: str = ""
    kind: str
    spec: dict[str, Any] = Field(default_factory=dict)
    parameters: Annotated[dict[str, Any], AfterValidator(_spec_paths)] = Field(default_factory=dict)


#: What a case reads again with its parameter values: the study's tables.
_CaseTables = create_model(
    "CaseTables",
    __config__=ConfigDict(extra="forbid", arbitrary_types_allowed=True),
    __module__=__name__,
    settlement=(SettlementTable, ...),
    irregularity=(IrregularityTable | None, None),
    **{"pass": (PassTable, ...)},  # type: ignore[call-overload]
)


def _origin(study: dict) -> str:
    name = study.get("name")
    return f"study '{name}'" if isinstance(name, str) and name else "the study"


def read_study(study: dict) -> Any:
    """A study table read by its typed spec: :class:`StudyFile` for a built-in kind,
    :class:`KindStudyFile` for a registered run kind.

    Parameters
    ----------
    study : the study table as read from the file

    Raises
    ------
    StudyError
        Naming each field that is wrong: an unknown key (with the closest field), a
        value of the wrong kind or unit, an unknown kind.
    """
    if not isinstance(study, dict):
        raise StudyError("study: expected a table of the study's fields")
    kind = study.get("kind", "pass")
    spec: type[BaseModel] = StudyFile
    if kind not in KINDS:
        if not (isinstance(kind, str) and kind in RUN_KINDS):
            known = [*KINDS, *(n for n in RUN_KINDS.names() if n not in KINDS)]
            hint = catalog.did_you_mean(kind, known) if isinstance(kind, str) else ""
            raise StudyError(f"kind: must be one of {', '.join(known)}, not '{kind}'{hint}")
        spec = KindStudyFile
    return validate_or_refuse(spec, study, _origin(study), error=StudyError)


def _resolve_segment(node, seg: str, path: str):
    if isinstance(node, list):
        if seg.lstrip("-").isdigit():
            i = int(seg)
            if not -len(node) <= i < len(node):
                raise StudyError(f"parameters: '{path}': index {i} outside 0..{len(node) - 1}")
            return i
        hits = [i for i, x in enumerate(node) if isinstance(x, dict) and x.get("name") == seg]
        if len(hits) != 1:
            known = [x.get("name") for x in node if isinstance(x, dict)]
            raise StudyError(
                f"parameters: '{path}': no single entry named '{seg}'; known: "
                f"{', '.join(map(str, known))}"
            )
        return hits[0]
    if isinstance(node, dict):
        if seg not in node:
            raise StudyError(
                f"parameters: '{path}': unknown field '{seg}'; known: {', '.join(sorted(node))}"
            )
        return seg
    raise StudyError(f"parameters: '{path}': '{seg}' goes below a value")


def split_path(path: str) -> list[str]:
    """The segments of a dotted path; a segment in brackets may hold dots.

    ``design.components.[USP 0.2 N/mm^3].present`` gives ``design``, ``components``,
    ``USP 0.2 N/mm^3``, ``present``.

    Parameters
    ----------
    path : the path as written

    Raises
    ------
    StudyError
        For an unclosed bracket.
    """
    out, i = [], 0
    while i <= len(path):
        if path.startswith("[", i):
            j = path.find("]", i)
            if j < 0:
                raise StudyError(f"'{path}': a '[' without its ']'")
            out.append(path[i + 1 : j])
            i = j + 2  # past "]."
        else:
            j = path.find(".", i)
            j = len(path) if j < 0 else j
            out.append(path[i:j])
            i = j + 1
    return out


def set_path(data: dict, path: str, segments: list[str], value) -> dict:
    """A copy of ``data`` with the entry at ``segments`` replaced by ``value``.

    Parameters
    ----------
    data : nested tables (dicts and lists)
    path : the dotted path as written, for messages
    segments : the path's segments: field names, list indices or entry names
    value : the new value

    Raises
    ------
    StudyError
        For a segment that names no entry.
    """
    out = copy.deepcopy(data)
    node = out
    for seg in segments[:-1]:
        node = node[_resolve_segment(node, seg, path)]
    node[_resolve_segment(node, segments[-1], path)] = value
    return out


def stretch_subsections(ddict: dict, value, path: str) -> dict:
    """A copy of the design table with every 'subsection ...' at the length ``value``.

    The components move with the track: positions map piecewise linearly from the old
    section boundaries to the new ones (§6.8, Fig. 6-39).

    Parameters
    ----------
    ddict : the complete design table (:func:`~tracktransition.inputs.design_to_dict`)
    value : the new length [m], or a string with a unit
    path : the parameter's path as written, for messages

    Raises
    ------
    StudyError
        For a value that is not a length, or a design without a 'subsection ...'.
    """
    data = copy.deepcopy(ddict)
    try:
        x = to_si(value, "m", bare="refused")
    except ValueError as exc:
        raise StudyError(f"parameters: '{path}': {exc}") from None
    secs = data["sections"]
    hits = [i for i, sec in enumerate(secs) if str(sec.get("name", "")).startswith("subsection")]
    if not hits:
        raise StudyError(f"parameters: '{path}': the design has no section named 'subsection ...'")
    old = np.array([to_si(sec["length"], "m") for sec in secs])
    new = old.copy()
    new[hits] = x
    b_old = np.concatenate([[0.0], np.cumsum(old)])
    b_new = np.concatenate([[0.0], np.cumsum(new)])
    for i in hits:
        secs[i]["length"] = f"{x} m"
    for comp in data.get("components", []):
        for k in ("start", "end"):
            if k in comp:
                p = to_si(comp[k], "m")
                moved = np.interp(p, b_old, b_new, left=p, right=p + b_new[-1] - b_old[-1])
                comp[k] = f"{float(moved):.6g} m"
    return data


def load_study(source: str | Path) -> dict:
    """A study file's table: a path, or a built-in study by name.

    Parameters
    ----------
    source : a path to a TOML file, or a built-in study's name

    Raises
    ------
    StudyError
        For a missing or malformed file, or an unknown name.
    """
    p = Path(source)
    if p.suffix == ".toml" or p.exists():
        try:
            return read_toml(p)
        except InputError as exc:
            raise StudyError(str(exc)) from None
    try:
        return tomllib.loads(catalog.text("studies", str(source)))
    except KeyError as exc:
        raise StudyError(str(exc.args[0])) from None


def _law_values(cls, values: dict) -> dict:
    """A study's values of a law's parameters, each quantity in SI (read with its unit)."""
    known = getattr(cls, "__pydantic_fields__", {})
    out = dict(values)
    for k, v in values.items():
        spec = quantity_spec(known[k].metadata) if k in known else None
        if spec is not None:
            out[k] = _parsed(
                lambda x, u=spec.si_unit: to_si(x, u, bare="refused"), v, f"settlement.{k}"
            )
    return out


def _parsed(parse, value, what: str):
    try:
        return parse(value)
    except ValueError as exc:
        raise StudyError(f"{what}: {exc}") from None


def check_path(path, where: str) -> None:
    """Refuse a parameter path that starts with no known head.

    Parameters
    ----------
    path : the dotted path as written
    where : the field it was given in, for messages

    Raises
    ------
    StudyError
        For a path that is not a string, has no head, or an unknown one.
    """
    problem = _path_problem(path)
    if problem:
        raise StudyError(f"{where}: '{path}': {problem}")


def _path_problem(path) -> str:
    """What is wrong with a parameter path ("" where nothing is)."""
    if not isinstance(path, str) or path.split(".", 1)[0] not in HEADS or "." not in path:
        return f"a path starts with {', '.join(h + '.' for h in HEADS)}"
    if path.startswith("layout.") and path != "layout.subsection_length":
        return "the only layout parameter is layout.subsection_length"
    if path.startswith("irregularity.") and path.split(".", 1)[1] not in ("seed", "scale"):
        return "irregularity parameters are seed and scale"
    return ""


def _irregularity(design: Design, table: IrregularityTable | None):
    """(x, eta) drawn over the design's track, and its source for the cache key."""
    if table is None:
        return None, None
    from ..geometry.irregularity import track_profile
    from ..track.layout import resolve_layout

    lay = resolve_layout(design)
    try:
        profile = track_profile(lay.x[0], lay.x[-1], table.spectrum, table.seed, table.scale)
    except ValueError as exc:
        raise StudyError(f"irregularity: {exc}") from None
    return profile, (table.spectrum, table.seed, table.scale)


def _ramp_cases(spec: Any) -> list:
    """minimum-length: the ramp of each case; [None] otherwise."""
    if spec.kind != "minimum-length":
        return [None]
    return [
        RampCase(dh, r, spec.limit_percent, spec.shape)
        for r in spec.ramps
        for dh in spec.settlement_differences
    ]


def _life(table: LifecycleTable):
    """lifecycle: the service life and the costs from the study's [lifecycle] table."""
    from ..lcc import LifecycleOptions, read_costs
    from ..longterm.maintenance import policy_from_text

    extent = {"extra_settlement": table.extra_settlement}
    for k in ("start", "end"):
        if getattr(table, f"tamp_{k}") is not None:
            extent[k] = getattr(table, f"tamp_{k}")
    try:
        policy = policy_from_text(table.maintenance, table.traffic_rate, None, **extent)
        life = LifecycleOptions(table.traffic_rate, table.years, policy)
        return life, read_costs(table.costs)
    except InputError as exc:
        raise StudyError(f"lifecycle: {exc}") from None


def _sources(spec: Any):
    """The designs (objects) and the vehicles (tables as read, for vehicle.* paths), each
    a catalogue name or a TOML file (:func:`~tracktransition.inputs.read_source`)."""
    designs, vehicles = {}, {}
    for name in spec.designs:
        try:
            designs[name] = load_design(name)
        except (InputError, KeyError) as exc:
            raise StudyError(f"designs: {exc.args[0] if exc.args else exc}") from None
    for name in spec.vehicles:
        try:
            vehicles[name] = read_source("vehicles", name)[0]
        except (InputError, KeyError) as exc:
            raise StudyError(f"vehicles: {exc.args[0] if exc.args else exc}") from None
    return designs, vehicles


def _settlement(design: Design, table: Any, origin: str):
    """Loop options and the law from the case's settlement table (law fields by name)."""
    values = _given(table)
    loop_names = {f.name for f in fields(LongTermOptions)}
    loop = {k: v for k, v in values.items() if k in loop_names}
    rest = {k: v for k, v in values.items() if k not in loop_names}
    name = rest.pop("law", None)
    try:
        cls = SETTLEMENT_LAWS.get(name) if name else type(design.settlement or default_law())
    except RegistryError as exc:
        raise StudyError(f"settlement.law: {exc}") from None
    law_names = {f.name for f in fields(cls)} - {"law"}
    known = sorted(loop_names | law_names | {"law"})
    for k in rest:
        if k not in law_names:
            raise StudyError(
                f"'settlement.{k}': unknown settlement option '{k}'"
                f"{catalog.did_you_mean(k, known)}; known: {', '.join(known)}"
            )
    try:
        law = make_law(name, design.settlement, **_law_values(cls, rest))
    except ValidationError as exc:
        raise StudyError(format_validation_error(exc, f"{origin}: settlement law", cls)) from None
    return loop, law


@dataclass(frozen=True)
class _Common:
    """What every case of a study shares: its kind and the study-wide values."""

    kind: str
    tables: dict  #: the study's [pass], [settlement] and [irregularity] as written
    traffic: float | None
    life: tuple | None
    load: float
    #: the traffic mix's tables as read, the folder of its vehicle files and the mix
    #: they make (None each without a mix)
    mix_tables: dict | None = None
    mix_folder: Path | None = None
    mix: TrafficMix | None = None


def _common(spec: Any, study: dict) -> _Common:
    traffic = spec.traffic if spec.kind == "longterm" else None
    life = _life(spec.lifecycle) if spec.kind == "lifecycle" else None
    if life is not None:
        traffic = life[0].traffic_axles
    tables = {k: study.get(k, {}) for k in ("pass", "settlement")}
    tables["irregularity"] = study.get("irregularity")
    mix_tables, folder = _mix_tables(spec)
    mix = None if mix_tables is None else _read_mix(mix_tables, folder)
    return _Common(spec.kind, tables, traffic, life, spec.load, mix_tables, folder, mix)


def _mix_tables(spec: Any) -> tuple[dict | None, Path | None]:
    """The study's traffic mix as tables, and the folder its vehicle files are relative
    to: (None, None) without a mix. A mix is refused in a study of another kind than
    longterm or lifecycle, and beside ``vehicles``, ``speeds`` or ``directions``."""
    if spec.mix is None:
        return None, None
    if spec.kind not in ("longterm", "lifecycle"):
        raise StudyError(
            f"mix: a traffic mix is for a longterm or lifecycle study, not kind '{spec.kind}'"
        )
    given = [k for k in ("vehicles", "speeds", "directions") if k in spec.model_fields_set]
    if given:
        raise StudyError(
            f"{given[0]}: not with a mix (its members have their vehicles, speeds and start "
            "sides): leave it out"
        )
    if isinstance(spec.mix, dict):
        return spec.mix, None
    try:
        data, _ = read_source("traffic", spec.mix)
    except InputError as exc:
        raise StudyError(f"mix: {exc}") from None
    p = Path(spec.mix)
    return data, (p.parent if p.exists() else None)


def _read_mix(tables: dict, folder: Path | None, label: str = "") -> TrafficMix:
    """The traffic mix of a study's tables (a problem named as the field ``mix``, then
    the mix's own: ``mix: member[0].speed: ...``)."""
    origin = "mix" + (f" with {label}" if label else "")
    try:
        return mix_from_dict(tables, origin, folder)
    except InputError as exc:
        text = str(exc)
        head = f"invalid input in {origin}:"
        if text.startswith(head):  # one problem per line: each named as mix's field
            text = "\n".join(f"{origin}: {line.strip()}" for line in text[len(head) :].splitlines()
                             if line.strip())  # fmt: skip
        raise StudyError(text if text.startswith("mix") else f"{origin}: {text}") from None


def _case_tables(common: _Common, values: dict, origin: str):
    """The study's tables with a case's parameter values, read by the same specs."""
    t = common.tables
    if t["irregularity"] is None and values["irregularity"]:
        raise StudyError(
            f"{origin}: irregularity.{next(iter(values['irregularity']))} needs "
            "an [irregularity] table naming the spectrum"
        )
    data: dict[str, Any] = {k: {**t[k], **values[k]} for k in ("pass", "settlement")}
    data["irregularity"] = (
        None if t["irregularity"] is None else (t["irregularity"] | values["irregularity"])
    )
    return validate_or_refuse(_CaseTables, data, origin, error=StudyError)


def _case(
    common: _Common, dn, ddict, design, vn, vdict, speed, direction, ramp, pnames, pv
) -> Case:
    kind = common.kind
    values: dict[str, dict] = {"settlement": {}, "pass": {}, "irregularity": {}}
    mix_tables = common.mix_tables
    for path, value in zip(pnames, pv):
        head, rest = path.split(".", 1)
        if head in ("vehicle", "mix"):
            _check_mix_path(path, head, common)
        if head == "layout":
            ddict = stretch_subsections(ddict, value, path)
        elif head == "design":
            ddict = set_path(ddict, path, split_path(rest), value)
        elif head == "vehicle":
            vdict = set_path(vdict, path, split_path(rest), value)
        elif head == "mix":
            assert mix_tables is not None  # checked: the study has a mix
            mix_tables = set_path(mix_tables, path, split_path(rest), value)
        else:
            values[head][rest] = value
    label = ", ".join(f"{p}={v}" for p, v in zip(pnames, pv))
    origin = f"design '{dn}'" + (f" with {label}" if label else "")
    tables = _case_tables(common, values, origin)
    popt = _given(getattr(tables, "pass"))
    if ddict is not None:
        design = design_from_dict(ddict, origin)
    profile, source = _irregularity(design, tables.irregularity)
    if profile is not None and popt.get("irregularity") is not None:
        raise StudyError(f"{origin}: irregularity: given twice, by [pass] and [irregularity]")
    vehicle = vehicle_from_dict(vdict, f"vehicle '{vn}'")
    options = law = None
    loop, settlement_law = _settlement(design, tables.settlement, origin)  # whatever the kind
    if kind in ("longterm", "lifecycle"):
        require_settling_seats(design)
        options = _built(LongTermOptions, dict(loop, traffic_axles=common.traffic), origin)
        law = settlement_law
    # a profile in [pass] (deprecated there) is the case's as one drawn by [irregularity]
    pass_options, profile = run_irregularity(_built(PassOptions, popt, origin), profile)
    mix = common.mix
    if mix_tables is not common.mix_tables:  # a case of its own mix parameters
        assert mix_tables is not None
        mix = _read_mix(mix_tables, common.mix_folder, label)
    train = f"{vn}-{speed * 3.6:.0f}-{direction}"
    if mix is not None:  # the line member's train (its SR thresholds), the mix's name
        line = mix.line_member
        vehicle, speed, direction, vn, train = (line.vehicle, line.speed, line.direction,
                                                line.vehicle.name, mix.name)  # fmt: skip
    name = f"{train}-{dn}" + (f" [{label}]" if label else "")
    if ramp is not None:
        name += f" [dH={ramp.depth * 1e3:g} mm]"
        name += "" if ramp.ramp == "ballast" else f" [{ramp.ramp} ramp]"
    life, costs = common.life if common.life is not None else (None, None)
    return Case(
        name=name,
        kind=kind,
        design_name=dn,
        design=design,
        vehicle_name=vn,
        vehicle=vehicle,
        speed=speed,
        direction=direction,
        pass_options=pass_options,
        options=options,
        law=law,
        params=tuple((p, str(v)) for p, v in zip(pnames, pv)),
        irregularity=source,
        profile=profile,
        life=life,
        costs=costs,
        load=common.load if kind == "static" else None,
        ramp=ramp,
        mix=mix,
    )


def _check_mix_path(path: str, head: str, common: _Common) -> None:
    """Refuse a vehicle.* path under a mix (its members name their vehicles) and a
    mix.* path without one."""
    if head == "vehicle" and common.mix is not None:
        raise StudyError(
            f"parameters: '{path}': not with a mix (its members name their vehicles); "
            "vary the mix's tables by mix.<...> paths"
        )
    if head == "mix" and common.mix is None:
        raise StudyError(f"parameters: '{path}': the study has no mix")


def _built(cls, values: dict, origin: str):
    try:
        return cls(**values)
    except (ValueError, TypeError) as exc:
        raise StudyError(f"{origin}: {exc}") from None


def expand(study: dict) -> list[Case]:
    """All cases of a study, validated.

    Parameters
    ----------
    study : the study table

    Returns
    -------
    cases : the product of designs, vehicles, speeds, directions (ramps) and
        parameter values, each fully specified

    Raises
    ------
    StudyError
        Naming the field, for anything that cannot be expanded as written.
    """
    spec = read_study(study)
    if isinstance(spec, KindStudyFile):
        return kind_cases(spec)
    params = spec.parameters
    ramps = _ramp_cases(spec)
    lists = (spec.designs, spec.vehicles, spec.speeds, spec.directions)
    n = len(ramps) * math.prod(len(v) for v in [*lists, *params.values()])
    try:  # before any design is read
        check_limit("study_cases", n, "study", "fewer values in its lists, or several studies")
    except InputError as exc:
        raise StudyError(str(exc)) from None
    common = _common(spec, study)
    designs, vehicles = _sources(spec)
    # only a case that varies the design needs it as editable data
    edits = any(p.split(".", 1)[0] in ("design", "layout") for p in params)
    tables = {n: design_to_dict(d) for n, d in designs.items()} if edits else {}
    pnames = list(params)
    cases = []
    for dn, vn, speed, di, ramp, *pv in itertools.product(
        *lists, ramps, *[params[p] for p in pnames]
    ):
        try:
            cases.append(
                _case(
                    common,
                    dn,
                    tables.get(dn),
                    designs[dn],
                    vn,
                    vehicles[vn],
                    speed,
                    di,
                    ramp,
                    pnames,
                    pv,
                )
            )
        except InputError as exc:
            raise StudyError(str(exc)) from None
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise StudyError("study: two cases have the same name (a list repeats a value)")
    return cases


def _spec_value(values: dict, path: str, value) -> dict:
    """``values`` with the field at ``path`` (``spec.FIELD`` or ``spec.TABLE.FIELD``) set."""
    segs = split_path(path)
    out = dict(values)
    if len(segs) == 2:
        out[segs[1]] = value
        return out
    table = out.get(segs[1], {})
    if not isinstance(table, dict):
        raise StudyError(f"parameters: '{path}': spec.{segs[1]} is not a table")
    out[segs[1]] = {**table, segs[2]: value}
    return out


def kind_cases(study: KindStudyFile) -> list[Case]:
    """The cases of a study of a registered run kind: its ``[spec]`` with every
    combination of the ``[parameters]`` values, each read by the kind's spec.

    Parameters
    ----------
    study : the study read by its spec (:func:`read_study`)

    Raises
    ------
    StudyError
        Naming the case and the field, for a value the spec refuses.
    """
    kind = RUN_KINDS.get(study.kind)
    params = study.parameters
    n = math.prod(len(v) for v in params.values())
    try:
        check_limit("study_cases", n, "study", "fewer values in its lists, or several studies")
    except InputError as exc:
        raise StudyError(str(exc)) from None
    cases = []
    for values in itertools.product(*params.values()):
        data, label = dict(study.spec), ", ".join(f"{p}={v}" for p, v in zip(params, values))
        for path, v in zip(params, values):
            data = _spec_value(data, path, v)
        name = kind.name + (f" [{label}]" if label else "")
        try:
            spec = kind.spec.from_text(data, f"study case '{name}'")
        except InputError as exc:
            raise StudyError(
                str(exc) if "invalid input" in str(exc) else f"study case '{name}': {exc}"
            ) from None
        cases.append(
            _kind_case(kind, spec, name, tuple((p, str(v)) for p, v in zip(params, values)))
        )
    return cases


def _kind_case(kind: type[RunKind], spec: Spec, name: str, params: tuple) -> Case:
    design, vehicle = getattr(spec, "design", None), getattr(spec, "vehicle", None)
    return Case(
        name=name,
        kind=kind.name,
        design_name=getattr(design, "name", ""),
        design=design,  # type: ignore[arg-type]  # a kind without a design has none
        vehicle_name=getattr(vehicle, "name", ""),
        vehicle=vehicle,  # type: ignore[arg-type]
        speed=getattr(spec, "speed", math.nan),
        direction=getattr(spec, "direction", ""),
        pass_options=getattr(spec, "options", None) or PassOptions(),
        options=None,
        law=None,
        params=params,
        spec=spec,
        run_kind=kind,
    )


def single_case(base: dict, values: dict, components: tuple = (), name: str | None = None) -> Case:
    """One case: the base study's single design, vehicle, speed and direction, with values.

    The shared step of optimisation, sensitivity and uncertainty, which make their
    cases one at a time rather than as a product of lists.

    Parameters
    ----------
    base : a study table with one design, vehicle, speed and direction
    values : parameter path -> value as written (the paths of study files; ``speed``
        for the speed; ``design.components.<name>.present = false`` leaves a component out)
    components : component tables added to the design's (after its own)
    name : the case's name; None: from the values

    Raises
    ------
    StudyError
        Naming the field, for anything that cannot be built as written.
    """
    spec = read_study(base)
    if isinstance(spec, KindStudyFile):
        raise StudyError(
            f"kind: a case of one design is a study of {', '.join(KINDS)}, not '{spec.kind}'"
        )
    for key in ("designs", "vehicles", "speeds", "directions"):
        if len(getattr(spec, key)) != 1:
            raise StudyError(f"{key}: give exactly one, not {len(getattr(spec, key))}")
    common = _common(spec, base)
    designs, vehicles = _sources(spec)
    (dn, design), (vn, vdict) = next(iter(designs.items())), next(iter(vehicles.items()))
    values = dict(values)
    if "speed" in values and common.mix is not None:
        raise StudyError("speed: not with a mix (its members have their speeds)")
    speed = (
        _parsed(speed_from, values.pop("speed"), "speed") if "speed" in values else (spec.speeds[0])
    )
    edits = components or any(p.split(".", 1)[0] in ("design", "layout") for p in values)
    ddict = design_to_dict(design) if edits else None  # as written only when it changes
    if ddict is not None:
        ddict["components"] = list(ddict.get("components", [])) + [dict(c) for c in components]
    for path in [p for p in values if p.endswith(".present")]:
        if path not in values:
            continue
        keep = values.pop(path)
        if not isinstance(keep, bool):
            raise StudyError(f"'{path}': expected true or false")
        segs = split_path(path)
        if segs[:2] != ["design", "components"] or len(segs) != 4:
            raise StudyError(f"'{path}': .present is a field of design.components.<name>")
        assert ddict is not None  # a .present path is a design edit
        i = _resolve_segment(ddict["components"], segs[2], path)
        if not keep:  # the component's other values go with it
            del ddict["components"][i]
            values = {p: v for p, v in values.items() if split_path(p)[:3] != segs[:3]}
    for path in values:
        check_path(path, "values")
    try:
        case = _case(
            common,
            dn,
            ddict,
            design,
            vn,
            vdict,
            speed,
            spec.directions[0],
            None,
            list(values),
            list(values.values()),
        )
    except InputError as exc:
        raise StudyError(str(exc)) from None
    return case if name is None else replace(case, name=name)
