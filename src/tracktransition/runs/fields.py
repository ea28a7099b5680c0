"""The field types of run specs: one reader per kind of input, for every edge.

Each annotation validates a value as the API, the command line, a study file and a
recorded spec give it, and writes it back as JSON that reads back to the same value
(:meth:`~tracktransition.runkind.Spec.to_json`), written as a file would be: every
dimensional value with its unit, so that it reads back the same from Python and as text:

- :data:`DesignInput`, :data:`VehicleInput`: an object, a catalogue name or a TOML file
  (one rule for "a catalogue name or a file"), or the table as written;
- :data:`Speed`: :func:`~tracktransition.units.speed_si` (a bare speed is km/h in text,
  m/s from Python);
- :func:`positive_quantity`: a dimensional value by
  :data:`~tracktransition.units.UNITS_RULE`, > 0;
- :data:`Traffic`: axle loads, or a mass ("80 MGT");
- :data:`TrafficRate`: a rate ("25 MGT/year"), or from Python axle loads per year;
- :func:`options_field`: a frozen options dataclass, or its fields as a table (with
  units where a field has one);
- :data:`LawInput`, :data:`PolicyInput`, :data:`CostsInput`, :data:`SeatArray`;
- :data:`Profile`: a rail irregularity (x, eta), the run's; in JSON it is written among
  the train-run options, as before it was the options' (:func:`written_irregularity`),
  and :func:`moved_irregularity` reads it back from there; :class:`RunProfile` does both
  for a spec (its ``irregularity`` and the name of its options field).
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass, replace
from pathlib import Path
from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import (
    BaseModel,
    PlainSerializer,
    PlainValidator,
    TypeAdapter,
    ValidationError,
    WrapSerializer,
    model_serializer,
    model_validator,
)

from ..digest import content_fields
from ..dynamics.setup import PassOptions
from ..errors import InputError
from ..evaluation.en13848 import GeometryLimits, geometry_limits
from ..inputs import design_from_dict, design_to_dict, load_design, load_vehicle, vehicle_from_dict
from ..lcc import CostModel
from ..longterm.maintenance import MaintenancePolicy
from ..longterm.traffic import TrafficMix
from ..messages import format_validation_error
from ..model.design import Design
from ..model.vehicle import Vehicle
from ..settlement.contract import SETTLEMENT_LAWS, SettlementLaw, law_fields, make_law
from ..units import (
    FROM_FILE,
    QuantitySpec,
    format_quantity,
    speed_si,
    to_si,
    traffic_axles_from,
    traffic_rate_from,
)

__all__ = [
    "DesignInput",
    "VehicleInput",
    "Speed",
    "Traffic",
    "TrafficRate",
    "SeatArray",
    "Profile",
    "moved_irregularity",
    "written_irregularity",
    "RunProfile",
    "LawInput",
    "PolicyInput",
    "CostsInput",
    "MixInput",
    "GeometryLimitsInput",
    "positive_quantity",
    "options_field",
    "from_text",
]


def from_text(info) -> bool:
    """Whether a value is validated as text read from a file or the command line.

    Parameters
    ----------
    info : pydantic's validation info (its context)
    """
    context = info.context
    return isinstance(context, dict) and all(context.get(k) == v for k, v in FROM_FILE.items())


def _design(value: Any) -> Design:
    if isinstance(value, Design):
        return value
    if isinstance(value, dict):
        return design_from_dict(value, "design")
    if isinstance(value, (str, Path)):
        return load_design(value)
    raise InputError(f"design: expected a design, its catalogue name or a TOML file, not {value!r}")


def _vehicle(value: Any) -> Vehicle:
    if isinstance(value, Vehicle):
        return value
    if isinstance(value, dict):
        return vehicle_from_dict(value, "vehicle")
    if isinstance(value, (str, Path)):
        return load_vehicle(value)
    raise InputError(
        f"vehicle: expected a vehicle, its catalogue name or a TOML file, not {value!r}"
    )


def _vehicle_json(v: Vehicle) -> dict:
    data = TypeAdapter(Vehicle).dump_python(v, mode="json")
    return {k: x for k, x in data.items() if x is not None}


#: A design: the object, a catalogue name, a TOML file or the table as written.
DesignInput = Annotated[
    Design, PlainValidator(_design), PlainSerializer(design_to_dict, when_used="json")
]
#: A vehicle: the object, a catalogue name, a TOML file or the table as written.
VehicleInput = Annotated[
    Vehicle, PlainValidator(_vehicle), PlainSerializer(_vehicle_json, when_used="json")
]
#: A train speed [m/s] (:func:`~tracktransition.units.speed_si`); JSON: "... m/s", which
#: reads back to the same float.
Speed = Annotated[
    float,
    PlainValidator(lambda v, info: speed_si(v, "refused" if from_text(info) else "si")),
    PlainSerializer(lambda v: f"{v!r} m/s", when_used="json"),
]


def positive_quantity(si_unit: str, display_unit: str, what: str):
    """A positive dimensional value [``si_unit``] by :data:`~tracktransition.units.UNITS_RULE`.

    Parameters
    ----------
    si_unit, display_unit : its SI unit and the unit it is written in (JSON)
    what : the field's name in messages
    """
    spec = QuantitySpec(si_unit, display_unit)

    def read(value, info) -> float:
        try:
            v = to_si(value, si_unit, "refused" if from_text(info) else "si")
        except ValueError as exc:
            raise InputError(f"{what}: {exc}") from None
        if not v > 0:
            raise InputError(f"{what}: must be positive")
        return v

    return Annotated[
        float,
        PlainValidator(read),
        PlainSerializer(lambda v: format_quantity(v, spec), when_used="json"),
    ]


def _traffic(value) -> float:
    try:
        return traffic_axles_from(value)
    except ValueError as exc:
        raise InputError(f"traffic: {exc}") from None


def _rate(value) -> float:
    try:
        return traffic_rate_from(value) if isinstance(value, str) else float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"traffic_rate: {exc}") from None


#: Traffic [axle loads]: a bare number is axle loads, else a mass ("80 MGT").
Traffic = Annotated[float, PlainValidator(_traffic)]
#: A traffic rate [axle loads per year]: "25 MGT/year", "3000 / day", or from Python a
#: number of axle loads per year.
TrafficRate = Annotated[float, PlainValidator(_rate)]


def _seat_array(value) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.ndim != 1 or not np.isfinite(a).all():
        raise InputError("settlement: expected one finite value per seat [m]")
    return a


#: Per seat (boundary seats included) [m]; JSON: a list.
SeatArray = Annotated[
    np.ndarray, PlainValidator(_seat_array), PlainSerializer(np.ndarray.tolist, when_used="json")
]


def _profile(value) -> tuple[np.ndarray, np.ndarray] | None:
    if value is None:
        return None
    try:
        x, eta = (np.asarray(a, dtype=float) for a in value)
    except (TypeError, ValueError):
        raise InputError("irregularity: expected (x [m], eta [m]), two lists of numbers") from None
    if x.ndim != 1 or x.shape != eta.shape:
        raise InputError("irregularity: x and eta must be two lists of the same length")
    return x, eta


def _profile_json(value) -> list | None:
    return None if value is None else [value[0].tolist(), value[1].tolist()]


#: A rail irregularity profile (x [m], eta [m], downwards positive); JSON: two lists.
Profile = Annotated[
    tuple | None, PlainValidator(_profile), PlainSerializer(_profile_json, when_used="json")
]


def moved_irregularity(values: Any, options: str) -> Any:
    """Spec values with the rail irregularity of their options ``options`` (deprecated
    there: a recorded spec, a table or options of before) moved to the spec's own field
    ``irregularity``; other values as they are.

    Parameters
    ----------
    values : the values a spec is validated from
    options : the name of the spec's train-run options field

    Raises
    ------
    InputError
        When the options and the spec both give a profile.
    """
    if not isinstance(values, dict):
        return values
    opts = values.get(options)
    rest: dict | PassOptions
    if isinstance(opts, dict):
        held, rest = (
            opts.get("irregularity"),
            {k: v for k, v in opts.items() if k != "irregularity"},
        )
    elif isinstance(opts, PassOptions):
        held, rest = opts.irregularity, replace(opts, irregularity=None)
    else:
        return values
    if held is None:
        return values
    if values.get("irregularity") is not None:
        raise InputError(
            f"irregularity: given twice, as the run's and in {options}; give it to the run only"
        )
    return {**values, options: rest, "irregularity": held}


def written_irregularity(out: dict, options: str) -> dict:
    """A spec's JSON with its rail irregularity written among its options ``options``,
    where the JSON of before held it (so that a recorded spec stays as it was, and a
    cache key made of it too); :func:`moved_irregularity` reads it back as the spec's.

    Parameters
    ----------
    out : the spec's JSON, with ``irregularity`` and ``options`` (a table)
    options : the name of the spec's train-run options field
    """
    out = dict(out)
    profile = out.pop("irregularity", None)
    if profile is not None:
        out[options] = dict(out[options], irregularity=profile)
    return out


class RunProfile(BaseModel):
    """What a spec with a rail irregularity of its own (a :data:`Profile` field
    ``irregularity``, declared by the spec where its field order puts it) does with it:
    one held by its train-run options ``profile_options`` (deprecated there: a
    recorded spec, a table or options of before) is read as the spec's
    (:func:`moved_irregularity`), and its JSON holds the profile among those options
    (:func:`written_irregularity`), as the JSON recorded before did."""

    #: the name of the spec's train-run options field
    profile_options: ClassVar[str] = "options"

    @model_validator(mode="before")
    @classmethod
    def _read_irregularity(cls, values):
        return moved_irregularity(values, cls.profile_options)

    @model_serializer(mode="wrap")
    def _write_irregularity(self, handler, info):
        out = handler(self)
        return written_irregularity(out, self.profile_options) if info.mode == "json" else out


def _law(value) -> SettlementLaw | str | None:
    if value is None or isinstance(value, (SettlementLaw, str)):
        return value  # a name is made from the design's law by the kind
    if isinstance(value, dict) and isinstance(value.get("law"), str):
        params = {k: v for k, v in value.items() if k != "law"}
        try:
            return make_law(value["law"], None, **params)
        except TypeError as exc:
            raise InputError(f"law: {exc}") from None
        except ValidationError as exc:
            raise InputError(format_validation_error(exc, "the settlement law")) from None
    raise InputError(f"law: expected a settlement law or its name, not {value!r}")


def _law_json(value) -> Any:
    if isinstance(value, SettlementLaw):
        name = next(n for n, cls in SETTLEMENT_LAWS.items() if cls is type(value))
        return {"law": name, **law_fields(value)}
    return value


#: A settlement law, its registered name (made from the design's law), or None.
LawInput = Annotated[
    SettlementLaw | str | None, PlainValidator(_law), PlainSerializer(_law_json, when_used="json")
]


def _policy(value) -> MaintenancePolicy | str:
    if isinstance(value, (MaintenancePolicy, str)):
        return value  # a text is read by the kind, at the traffic rate
    try:
        return TypeAdapter(MaintenancePolicy).validate_python(value)
    except ValidationError as exc:
        raise InputError(format_validation_error(exc, "maintenance")) from None


def _policy_json(value) -> Any:
    if isinstance(value, MaintenancePolicy):
        return TypeAdapter(MaintenancePolicy).dump_python(value, mode="json")
    return value


#: A maintenance policy, or its text (``"SR_100"``, ``"every 5 years"``).
PolicyInput = Annotated[
    MaintenancePolicy | str,
    PlainValidator(_policy),
    PlainSerializer(_policy_json, when_used="json"),
]


def _costs(value) -> CostModel | str | None:
    if value is None or isinstance(value, (CostModel, str)):
        return value
    if isinstance(value, Path):
        return str(value)
    raise InputError(
        f"costs: expected a cost model, a cost file or a shipped one's name, not {value!r}"
    )


def _costs_json(value) -> Any:
    # a model read from a file is recorded by its source, which rereads to it
    return value.source or repr(value) if isinstance(value, CostModel) else value


#: A cost model, a cost file or a shipped one's name ("example"), or None (no cost).
CostsInput = Annotated[
    CostModel | str | None, PlainValidator(_costs), PlainSerializer(_costs_json, when_used="json")
]


def _mix(value) -> TrafficMix | None:
    from ..longterm.traffic_files import mix_from_dict, read_mix

    if value is None or isinstance(value, TrafficMix):
        return value
    if isinstance(value, (str, Path)):
        return read_mix(value)
    if isinstance(value, dict):
        return mix_from_dict(value, "mix")
    raise InputError(
        f"mix: expected a traffic mix, its catalogue name or a TOML file, not {value!r}"
    )


def _mix_json(mix: TrafficMix | None) -> Any:
    """A mix as its file's tables (every member, its vehicle as a table), which reread to it:
    ``line`` only where the mix names its line member (else the fastest is, read back too)."""
    if mix is None:
        return None
    out: dict[str, Any] = {"name": mix.name}
    if mix.line is not None:
        out["line"] = mix.line_member.label
    out["member"] = [
        {"vehicle": _vehicle_json(m.vehicle), "speed": f"{m.speed!r} m/s",
         "direction": m.direction, "share": m.share, "name": m.label}
        for m in mix.members
    ]  # fmt: skip
    return out


#: A traffic mix (:mod:`~tracktransition.longterm.traffic`): the object, a catalogue
#: name or a TOML file, or its tables; None: the spec's vehicle alone.
MixInput = Annotated[
    TrafficMix | None, PlainValidator(_mix), PlainSerializer(_mix_json, when_used="json")
]


def _limits(value) -> GeometryLimits | None:
    if value is None or isinstance(value, GeometryLimits):
        return value
    if isinstance(value, dict):
        return geometry_limits(value)
    raise InputError(f"geometry_limits: expected limits or a table of them, not {value!r}")


def _limits_json(value: GeometryLimits | None) -> Any:
    if value is None:
        return None
    return {
        "source": value.source,
        "speed_class": [
            {"max_speed": f"{c.max_speed!r} m/s", "alert": f"{c.alert!r} m",
             "intervention": f"{c.intervention!r} m",
             "immediate_action": f"{c.immediate_action!r} m"}
            for c in value.classes
        ],
    }  # fmt: skip


#: EN 13848-5 limits of isolated D1 defects by speed class, or their table; None: none.
GeometryLimitsInput = Annotated[
    GeometryLimits | None,
    PlainValidator(_limits),
    PlainSerializer(_limits_json, when_used="json"),
]


def _json_value(v, unit: str | None = None):
    if unit and isinstance(v, (int, float)) and not isinstance(v, bool):
        return format_quantity(float(v), QuantitySpec(unit, unit))  # reads back exactly
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (tuple, list)):
        return [_json_value(x) for x in v]
    if is_dataclass(v) and not isinstance(v, type):  # e.g. a wheel flat: its fields
        return {f.name: _json_value(getattr(v, f.name)) for f in fields(v)}
    if isinstance(v, (np.integer, np.floating, np.bool_)):
        return v.item()
    return v


def _table_value(name: str, v):
    if name == "irregularity" and v is not None:
        x, eta = v
        return np.asarray(x, dtype=float), np.asarray(eta, dtype=float)
    if name == "wheel_flats" and v is not None:
        from ..geometry.defects import WheelFlat

        return tuple(f if isinstance(f, WheelFlat) else WheelFlat(**f) for f in v)
    if isinstance(v, list):
        return tuple(v)
    return v


def options_field(cls: type, units: dict[str, str]):
    """A frozen options dataclass: the object, or its fields as a table.

    Parameters
    ----------
    cls : the dataclass (it validates itself, naming the field); one with a
        ``table_names(table)`` class method takes those names in a table, and is written
        as :func:`~tracktransition.digest.content_fields` describes it
    units : SI unit of each field that has one; in text, such a field carries its unit
    """
    table_names = getattr(cls, "table_names", None)  # the names a table may give
    own = {f.name for f in fields(cls)}

    def read(value, info):
        if isinstance(value, cls):
            return value
        if not isinstance(value, dict):
            raise InputError(f"expected {cls.__name__} or a table of its fields, not {value!r}")
        names = own if table_names is None else set(table_names(value))
        unknown = set(value) - names
        if unknown:
            raise InputError(f"unknown option(s) {', '.join(sorted(unknown))}; known: "
                             f"{', '.join(sorted(names))}")  # fmt: skip
        bare = "refused" if from_text(info) else "si"
        data = {}
        for k, v in value.items():
            if k in units and v is not None:
                try:
                    v = to_si(v, units[k], bare)
                except ValueError as exc:
                    raise InputError(f"{k}: {exc}") from None
            data[k] = _table_value(k, v)
        try:
            return cls(**data)
        except InputError:
            raise
        except (TypeError, ValueError) as exc:
            raise InputError(str(exc)) from None

    def write(value, handler):
        if not (is_dataclass(value) and not isinstance(value, type)):
            return handler(value)
        return {k: _json_value(v, units.get(k)) for k, v in content_fields(value).items()}

    return Annotated[cls, PlainValidator(read), WrapSerializer(write, when_used="json")]
