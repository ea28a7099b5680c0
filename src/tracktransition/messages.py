"""Validation errors of input files in engineers' words.

Pydantic reports a problem as a type code, a location and a text written for
programmers ("Input should be a valid number", "Field required", "Input tag 'x'
found using 'type' does not match any of the expected tags"), with the location
carrying the tags of tagged unions and the names of validator functions. Here each
problem becomes one line, ``field.path: what is wrong; what is expected``, the
expectation taken from the field's annotation: the kind of quantity with an example as
written (``a stiffness such as '65 kN/mm'``), the fields of a table, the names of the
section types. No class names, validator names or dimensions of the unit library.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping
from dataclasses import is_dataclass
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import ValidationError

from .catalog import did_you_mean
from .model.bounds import item_label
from .model.design import COMPONENTS, SECTIONS, SETTLEMENT_LAWS, Design
from .model.vehicle import Vehicle
from .units import QuantitySpec, format_quantity, kind_of_quantity

__all__ = [
    "format_validation_error",
    "describe_problem",
    "format_with_hints",
]

#: What the root of an input file is called, by its class's name.
_ROOTS = {"Design": "design", "Vehicle": "vehicle", "MaintenancePolicy": "maintenance policy",
          "OptimisationFile": "optimisation file", "SensitivityFile": "sensitivity file",
          "UncertaintyFile": "uncertainty file"}  # fmt: skip
#: Fields that a file may also give as a catalogue name.
_NAMED = {"rail": "'60E1'", "fastening": "'SKL24-stiff'"}


class _Node(typing.NamedTuple):
    """Where a location leads in the annotations: a type, its metadata and its name."""

    tp: Any
    meta: tuple
    noun: str  #: what a table of this type is called in messages ("pad", "design")


def _strip(tp, meta=()) -> tuple[Any, tuple]:
    """The core of an annotation: Optional and Annotated taken off, metadata kept."""
    while True:
        if get_origin(tp) is Annotated:
            meta = meta + tuple(tp.__metadata__)
            tp = tp.__origin__
        elif get_origin(tp) in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            if len(args) != 1:
                return tp, meta
            tp = args[0]
        else:
            return tp, meta


def _one_of(meta: tuple):
    return next((m for m in meta if hasattr(m, "registry") and hasattr(m, "tag")), None)


def _fields(tp) -> dict:
    return getattr(tp, "__pydantic_fields__", None) or {}


def _keys(node: _Node | None) -> list[str]:
    """The keys a table takes: its fields, then those its class takes beyond them
    (``extra_fields()``: a plug-in integrator's options in a study's ``[pass]`` table)."""
    if node is None:
        return []
    tp = _strip(node.tp, node.meta)[0]
    extra = getattr(tp, "extra_fields", None)
    return [*_fields(tp), *(extra() if callable(extra) else ())]


def _step(node: _Node, part) -> _Node | None:
    """The node one location part below ``node``; None where the annotations end."""
    tp, meta = _strip(node.tp, node.meta)
    one_of = _one_of(meta)
    if one_of is not None:
        if isinstance(part, str) and part in one_of.registry.names():
            noun = one_of.registry.what.removesuffix(" type")
            return _Node(one_of.registry.get(part), (), f"'{part}' {noun}")
        return None
    if isinstance(part, int) and get_origin(tp) in (list, tuple):
        args = get_args(tp)
        return _Node(args[0], (), node.noun) if args else None
    if isinstance(part, str) and get_origin(tp) is dict:  # a table of named entries
        args = get_args(tp)
        return _Node(args[1], (), node.noun.removesuffix("s")) if args else None
    info = _fields(tp).get(part) if isinstance(part, str) else None
    if info is None:
        return None
    return _Node(info.annotation, tuple(info.metadata), _noun(info.annotation, part))


def _noun(annotation, part: str) -> str:
    """What a table is called: its class's ``table_noun`` where it has one (a study's
    ``[pass]`` table: "pass options"), else the field's name."""
    noun = getattr(_strip(annotation)[0], "table_noun", None)
    return noun if isinstance(noun, str) else part.replace("_", " ")


def _is_noise(part) -> bool:
    """A location part pydantic adds: a validator's name, a union member."""
    return isinstance(part, str) and (part.startswith("function-") or "[" in part)


def _walk(
    root: type | None, loc: tuple, data: Any = None
) -> tuple[str, _Node | None, _Node | None]:
    """The location as the user writes it, the node it names and the node above.

    With the input as read (``data``), an entry of a list is named by its name where
    that is unique: ``sections['open track'].pad.stiffness``, not ``sections[0]``.
    """
    top = _Node(root, (), _ROOTS.get(getattr(root, "__name__", ""), "table"))
    noun = getattr(root, "table_noun", None)  # a table class may name itself
    if isinstance(noun, str):
        top = top._replace(noun=noun)
    if root is not None and hasattr(root, "law"):
        top = top._replace(noun="settlement law")
    node: _Node | None = top
    parent, out, raw = None, "", data
    for part in loc:
        if _is_noise(part):
            continue
        nxt = _step(node, part) if node is not None else None
        is_tag = node is not None and _one_of(_strip(node.tp, node.meta)[1]) is not None
        if not is_tag:  # a tag pydantic puts in the path is not written by the user
            if isinstance(part, int):
                named = isinstance(raw, list) and 0 <= part < len(raw)
                out += item_label(raw, part, "") if named else f"[{part}]"
            else:
                out += ("." if out else "") + str(part)
            parent = node
            raw = _below(raw, part)
        node = nxt
    return out, node, parent


def _below(raw: Any, part) -> Any:
    """The part of the input as read below one location part (None where it ends)."""
    if isinstance(raw, dict) and isinstance(part, str):
        return raw.get(part)
    if isinstance(raw, list) and isinstance(part, int) and 0 <= part < len(raw):
        return raw[part]
    return None


def _quantity(meta: tuple) -> QuantitySpec | None:
    return next((m for m in meta if isinstance(m, QuantitySpec)), None)


def expected(node: _Node | None) -> str:
    """What a field takes, as a user writes it: "a stiffness such as '65 kN/mm'".

    Parameters
    ----------
    node : the field's annotation (from the location of an error), or None

    Returns
    -------
    text : the expectation, or "" where the annotations do not say
    """
    if node is None:
        return ""
    tp, meta = _strip(node.tp, node.meta)
    spec, one_of = _quantity(meta), _one_of(meta)
    if spec is not None:
        word, example = kind_of_quantity(spec.si_unit)
        return f"{word} such as '{example}'"
    if one_of is not None:
        names = ", ".join(f"'{n}'" for n in one_of.registry.names())
        return f"a table with {one_of.tag} = one of {names}"
    if get_origin(tp) is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(tp))
    if get_origin(tp) in (list, tuple):
        args = get_args(tp)
        if args and _one_of(_strip(args[0])[1]) is not None:
            item = expected(_Node(args[0], (), node.noun)).removeprefix("a table ")
            return f"[[{node.noun}]] tables, each {item}"
        item = expected(_Node(args[0], (), node.noun)) if args else ""
        return f"a list, each {item}" if item else "a list"
    if is_dataclass(tp):
        named = f" or a catalogue name such as {_NAMED[node.noun]}" if node.noun in _NAMED else ""
        return f"a table of {node.noun} fields ({', '.join(_fields(tp))}){named}"
    return {str: "text in quotes", int: "a whole number", float: "a number",
            bool: "true or false"}.get(tp, "")  # fmt: skip


def _bound(node: _Node | None, limit) -> str:
    spec = _quantity(_strip(node.tp, node.meta)[1]) if node is not None else None
    if spec is not None and isinstance(limit, (int, float)):
        return format_quantity(float(limit), spec)
    return f"{limit}"


def _union_tag(e: Mapping[str, Any], node: _Node | None) -> tuple[str, str]:
    one_of = _one_of(_strip(node.tp, node.meta)[1]) if node is not None else None
    what = one_of.registry.what if one_of is not None else "type"
    tag = e["ctx"]["discriminator"].strip("'")
    names = e["ctx"].get("expected_tags") or (
        ", ".join(f"'{n}'" for n in one_of.registry.names()) if one_of else ""
    )
    if e["type"] == "union_tag_not_found":
        return tag, f"missing; expected the {what}, one of {names}"
    given = e["input"].get(tag) if isinstance(e.get("input"), dict) else e["ctx"]["tag"]
    return tag, f"{_shown(given)} is not a {what}; the known ones are: {names}"


def describe_problem(e: Mapping[str, Any], root: type | None, data: Any = None) -> str:
    """One pydantic error as ``field.path: problem; expectation``.

    Parameters
    ----------
    e : one entry of :meth:`pydantic.ValidationError.errors`
    root : the class validated (locations are read against its annotations), or None
    data : the input as read, to name list entries by their names (None: by index)

    Returns
    -------
    line : the problem in engineers' words
    """
    where, node, parent = _walk(root, tuple(e["loc"]), data)
    kind, msg = e["type"], e["msg"].removeprefix("Value error, ").removeprefix("Assertion failed, ")
    want = expected(node)
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        tag, msg = _union_tag(e, node)
        where = f"{where}.{tag}" if where else tag
    elif kind in ("missing", "missing_argument"):
        msg = f"missing; expected {want}" if want else "missing"
    elif kind in ("extra_forbidden", "unexpected_keyword_argument"):
        known = ", ".join(_keys(parent))
        noun = parent.noun if parent else "this table"
        msg = f"is not a field of the {noun} (check the spelling)"
        msg += f"; the fields are: {known}" if known else ""
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        rel = {"greater_than": "above", "greater_than_equal": "at least",
               "less_than": "below", "less_than_equal": "at most"}[kind]  # fmt: skip
        limit = next(iter(e.get("ctx", {}).values()), None)
        plain: dict[tuple[str, Any], str] = {
            ("greater_than", 0): "must be positive",
            ("greater_than_equal", 0): "must be 0 or more",
        }
        msg = plain.get((kind, limit), f"must be {rel} {_bound(node, limit)}")
        msg += f", not {_shown(e['input'])}" if "input" in e else ""
    elif kind == "finite_number":
        msg = f"must be a finite number, not {_shown(e.get('input'))}"
    elif kind in ("too_short", "too_long"):
        ctx = e.get("ctx", {})
        n = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
        msg = f"needs {'at least' if kind == 'too_short' else 'at most'} {n} "
        msg += "entry" if n == 1 else "entries"
    elif kind != "value_error" and want:
        msg = f"expected {want}, not {_shown(e.get('input'))}"
    elif kind != "value_error":
        msg = msg.replace("Input should be", "expected")
    else:  # a reader's own error may name its field already: named once
        field = next((p for p in reversed(e["loc"]) if not _is_noise(p)), None)
        msg = msg.removeprefix(f"{field}: ") if isinstance(field, str) else msg
    return f"{where}: {msg}" if where else msg


def _shown(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        return "a list"
    return repr(value)[:60]


def format_validation_error(
    exc: ValidationError, origin: str, root: type | None = None, data: Any = None
) -> str:
    """A pydantic validation error as one line per problem: ``field: message``.

    Parameters
    ----------
    exc : the validation error
    origin : where the input came from, for the first line (a file, a catalogue entry)
    root : the class validated (a design, a vehicle, a settlement law); None: found by
        the error's title among the design's, the vehicle's and the registered classes
    data : the input as read: a section or component is then named by its name
        (``sections['open track']``) where that is unique

    Returns
    -------
    message : a header line, then one indented line per problem (repeats left out)
    """
    return _formatted(exc, origin, root, data, hints=False)


def format_with_hints(
    exc: ValidationError, origin: str, root: type | None = None, data: Any = None
) -> str:
    """:func:`format_validation_error`, with " (did you mean 'x'?)" after an unknown key
    close to one of its table's fields.

    Parameters
    ----------
    exc, origin, root, data : as for :func:`format_validation_error`

    Returns
    -------
    message : a header line, then one indented line per problem (repeats left out)
    """
    return _formatted(exc, origin, root, data, hints=True)


def _formatted(exc: ValidationError, origin: str, root: type | None, data: Any, hints: bool) -> str:
    root = root or _class_named(exc.title)
    lines = [f"invalid input in {origin}:"]
    for e in exc.errors(include_url=False):
        line = f"  {describe_problem(e, root, data)}"
        unknown = e["type"] in ("extra_forbidden", "unexpected_keyword_argument")
        if hints and unknown and e["loc"]:
            _, _, parent = _walk(root, tuple(e["loc"]), data)
            line += did_you_mean(str(e["loc"][-1]), _keys(parent))
        if line not in lines:
            lines.append(line)
    return "\n".join(lines)


def _class_named(name: str) -> type | None:
    registered = [cls for reg in (SECTIONS, COMPONENTS, SETTLEMENT_LAWS) for _, cls in reg.items()]
    for cls in (Design, Vehicle, *registered):
        if cls.__name__ == name:
            return cls
    return None
