"""Inputs from plain data: designs and vehicles by catalogue name, TOML file or dict.

A design or vehicle is named from the built-in catalogue or given as a path to a TOML
file. References inside a file (``rail = "60E1"``, ``fastening = "SKL24-stiff"``) are
resolved from the catalogue. A design is validated field by field (the model's
dataclasses) and then laid out (the track), so that a design that cannot be built is
refused before any work starts. Every problem is an :class:`~tracktransition.errors.InputError`
whose message names the field (:mod:`tracktransition.messages`).

Plain data here is data as read from a file: a dimensional value carries its unit and a
bare number other than 0 is refused (:data:`~tracktransition.units.UNITS_RULE`);
``Design(...)`` and ``Vehicle(...)`` built in Python take SI floats.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter, ValidationError

from . import catalog
from .errors import InputError
from .messages import format_validation_error, format_with_hints
from .model.bounds import check_bounds, check_fields
from .model.design import Design
from .model.limits import check_limit
from .model.vehicle import Vehicle
from .track.layout import LayoutError, resolve_layout
from .units import FROM_FILE

__all__ = [
    "InputError",
    "load_design",
    "load_vehicle",
    "design_from_dict",
    "design_to_dict",
    "vehicle_from_dict",
    "read_toml",
    "read_source",
    "format_validation_error",
    "validate_as_written",
    "validate_or_refuse",
]


def validate_as_written(cls: type, data: dict):
    """An input dataclass from plain data as read from a file: bare numbers refused.

    A dimensional field given as a bare number (other than 0) is an error
    (:data:`~tracktransition.units.UNITS_RULE`); ``cls(**data)`` in Python takes SI.

    Parameters
    ----------
    cls : a pydantic dataclass (:class:`~tracktransition.model.design.Design`,
        :class:`~tracktransition.model.vehicle.Vehicle`, a settlement law)
    data : its fields as read (catalogue references resolved)

    Raises
    ------
    pydantic.ValidationError
        For an invalid value (format it with :func:`format_validation_error`).
    """
    return cls.__pydantic_validator__.validate_python(data, context=FROM_FILE)  # type: ignore[attr-defined]


def validate_or_refuse(
    cls: type,
    data: dict,
    origin: str,
    *,
    context: dict | None = None,
    error: type[InputError] = InputError,
) -> Any:
    """An input class from plain data as read from a file, or ``error`` naming the field.

    The one way a reader validates a table: each problem becomes one line
    ``field.path: what is wrong; what is expected``, an unknown key followed by
    " (did you mean 'x'?)" where a field is close to it
    (:func:`~tracktransition.messages.format_with_hints`).

    Parameters
    ----------
    cls : a pydantic dataclass or model (a vehicle, a traffic-mix file, a cost file)
    data : its fields as read (catalogue references resolved)
    origin : where the input came from, for the first line of the message (a file, a
        catalogue entry)
    context : the validation context; None: :data:`~tracktransition.units.FROM_FILE`
        (a dimensional value needs its unit)
    error : the error raised (:class:`~tracktransition.errors.InputError` or a subclass)

    Returns
    -------
    value : the validated instance of ``cls``

    Raises
    ------
    InputError
        (``error``) For an invalid value, one line per problem, naming the field.
    """
    validator = cls.__pydantic_validator__  # type: ignore[attr-defined]
    try:
        return validator.validate_python(data, context=FROM_FILE if context is None else context)
    except ValidationError as exc:
        raise error(format_with_hints(exc, origin, cls, data)) from None


def read_toml(path: str | Path) -> dict:
    """Read a TOML file.

    Parameters
    ----------
    path : the file

    Returns
    -------
    table : the file's content as a plain dict

    Raises
    ------
    InputError
        For a missing or malformed file.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file")
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: not a valid TOML file ({exc})") from None
    except RecursionError:
        raise InputError(f"{p}: not a valid TOML file (nested too deeply)") from None


def _reference(kind: str, value: Any, field: str) -> Any:
    if isinstance(value, str):
        try:
            return catalog.read(kind, value)
        except KeyError as exc:
            raise InputError(f"{field}: {exc.args[0]}") from None
    return value


def _resolve_references(data: dict) -> dict:
    data = dict(data)
    if "rail" in data:
        data["rail"] = _reference("rails", data["rail"], "rail")
    comps = data.get("components")
    if isinstance(comps, list):
        out = []
        for i, c in enumerate(comps):
            if isinstance(c, dict):
                c = dict(c)
                for key, kind in (("rail", "rails"), ("fastening", "fastenings")):
                    if key in c:
                        c[key] = _reference(kind, c[key], f"components[{i}].{key}")
            out.append(c)
        data["components"] = out
    return data


def _check_sizes(data: dict, origin: str) -> None:
    """Refuse a design with more sections, components or curve points than the limits
    (:data:`~tracktransition.model.limits.LIMITS`) before it is validated: validating
    21 000 sections takes minutes."""
    for key, lim in (("sections", "sections"), ("components", "components")):
        items = data.get(key)
        if isinstance(items, list):
            check_limit(lim, len(items), f"{origin}: {key}")
            for i, c in enumerate(items):
                curve = c.get("fastening") if isinstance(c, dict) else None
                if not isinstance(curve, dict):
                    continue
                for k in ("deflection", "force"):
                    if isinstance(curve.get(k), list):
                        where = f"{origin}: {key}[{i}].fastening.{k}"
                        check_limit("curve_points", len(curve[k]), where)


def design_from_dict(data: dict, origin: str = "design") -> Design:
    """Validate a design given as a dict, as read from a file (catalogue references allowed).

    The design is validated field by field, a dimensional value needing its unit
    (:func:`validate_as_written`), and then laid out, so that a design that cannot be
    built is refused here.

    Parameters
    ----------
    data : the design's fields; ``rail`` and the components' ``rail`` and
        ``fastening`` may be catalogue names
    origin : where the input came from, for the messages

    Raises
    ------
    InputError
        Naming the field, for a design that is invalid or cannot be laid out.
    """
    if not isinstance(data, dict):
        raise InputError(f"{origin}: expected a table of design fields")
    _check_sizes(data, origin)
    design = validate_or_refuse(Design, _resolve_references(data), origin)
    try:
        resolve_layout(design)
    except LayoutError as exc:
        raise InputError(f"invalid input in {origin}:\n  {exc}") from None
    check_bounds(design, warn=True)  # unusual values of a design from outside
    return design


def vehicle_from_dict(data: dict, origin: str = "vehicle") -> Vehicle:
    """Validate a vehicle given as a dict, as read from a file (quantities with units).

    Parameters
    ----------
    data : the vehicle's fields
    origin : where the input came from, for the messages

    Raises
    ------
    InputError
        Naming the field, for an invalid vehicle.
    """
    if not isinstance(data, dict):
        raise InputError(f"{origin}: expected a table of vehicle fields")
    vehicle = validate_or_refuse(Vehicle, data, origin)
    check_fields(vehicle, warn=True)  # unusual values of a vehicle from outside
    return vehicle


def read_source(kind: str, source: str | Path) -> tuple[dict, str]:
    """A catalogue entry by name, or a TOML file by path.

    Parameters
    ----------
    kind : catalogue kind, e.g. ``"designs"`` or ``"vehicles"``
    source : an entry's name, or a path (taken as a file when it ends in ``.toml``
        or exists)

    Returns
    -------
    table, origin : the entry as a plain dict, and where it came from (for messages)

    Raises
    ------
    InputError
        When the source is neither a catalogue entry nor a readable TOML file.
    """
    if "\0" in str(source):
        raise InputError(f"{kind[:-1]} {str(source)!r}: a name or path cannot hold a NUL character")
    p = Path(source)
    try:
        is_file = p.suffix == ".toml" or p.exists()
    except OSError as exc:  # a name too long for the file system, say
        raise InputError(f"{kind[:-1]} {str(source)[:80]!r}: {exc.strerror or exc}") from None
    if is_file:
        return read_toml(p), str(p)
    try:
        return catalog.read(kind, str(source)), f"catalogue {catalog.ENTRY[kind]} '{source}'"
    except KeyError as exc:
        raise InputError(f"{exc.args[0]} (nor is it a file)") from None


def load_design(source: str | Path) -> Design:
    """A design from the catalogue by name, or from a TOML file.

    Parameters
    ----------
    source : a catalogue design's name, or a path to a TOML file

    Raises
    ------
    InputError
        Naming the field, for a missing or invalid design.
    """
    return design_from_dict(*read_source("designs", source))


def load_vehicle(source: str | Path) -> Vehicle:
    """A vehicle from the catalogue by name, or from a TOML file.

    Parameters
    ----------
    source : a catalogue vehicle's name, or a path to a TOML file

    Raises
    ------
    InputError
        Naming the field, for a missing or invalid vehicle.
    """
    return vehicle_from_dict(*read_source("vehicles", source))


def _order(obj):
    if isinstance(obj, dict):
        head = {k: obj[k] for k in ("type", "name") if k in obj}
        rest = {k: _order(v) for k, v in obj.items() if k not in head and v is not None}
        return head | rest
    if isinstance(obj, list):
        return [_order(v) for v in obj]
    return obj


def design_to_dict(design: Design) -> dict:
    """The full design as plain data, every quantity a string with its unit.

    Parameters
    ----------
    design : the design

    Returns
    -------
    table : nested dicts and lists, ``type`` and ``name`` first in each table and
        fields that are None left out
    """
    return _order(TypeAdapter(Design).dump_python(design, mode="json"))
