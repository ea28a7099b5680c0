"""Content digests: what cache and checkpoint keys hash.

A key must change whenever an input does. A ``repr`` does not guarantee that: numpy
prints an array of more than 1000 values shortened (``[0. 0. 0. ... 0. 0. 0.]``),
so two long rail profiles that differ only in the middle print alike. The
description of :func:`canonical` is built from content instead: dataclasses field by
field, every array by the SHA-1 of its bytes; :func:`content_key` hashes it.
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
from pathlib import PurePath

import numpy as np

__all__ = ["array_digest", "canonical", "content_fields", "content_key"]


def array_digest(a) -> dict:
    """A short description of an array: its shape and the SHA-1 of its bytes.

    Parameters
    ----------
    a : the array (converted to float64)

    Returns
    -------
    digest : ``{"shape": [...], "sha1": "..."}``
    """
    arr = np.ascontiguousarray(np.asarray(a, float))
    return {"shape": list(arr.shape), "sha1": hashlib.sha1(arr.tobytes()).hexdigest()}


def content_fields(value) -> dict:
    """A dataclass instance's fields by name, or what its ``__content__()`` gives in
    their place: a class whose fields changed shape describes itself as before, so
    that the keys and files made from its description stay the same
    (:meth:`~tracktransition.dynamics.setup.PassOptions.__content__`).

    Parameters
    ----------
    value : a dataclass instance
    """
    content = getattr(type(value), "__content__", None)
    if content is not None:
        return content(value)
    return {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}


def canonical(value):
    """A JSON-serialisable description of ``value`` that changes whenever its content
    does.

    Dataclass instances become their type's name and their fields
    (:func:`content_fields`), dicts and sequences
    are described item by item, arrays by :func:`array_digest`, numpy scalars by their
    value; paths and enums by their text and value.

    Parameters
    ----------
    value : the value (an input object, options, plain data)

    Returns
    -------
    description : nested dicts, lists, strings and numbers

    Raises
    ------
    TypeError
        For a value of another kind, whose content this function cannot see (a
        ``repr`` would not do: see the module's docstring).
    """
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        cls = type(value)
        out = {k: canonical(v) for k, v in content_fields(value).items()}
        return {"__type__": f"{cls.__module__}.{cls.__qualname__}"} | out
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return {"__array__": array_digest(value)}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, (np.integer, np.floating, np.bool_)):
        return value.item()
    if isinstance(value, enum.Enum):
        return canonical(value.value)
    if isinstance(value, PurePath):
        return str(value)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(f"no content description of a {type(value).__name__}")


def content_key(value) -> str:
    """SHA-256 (hex) of the canonical description of ``value``.

    Parameters
    ----------
    value : the value (see :func:`canonical`)
    """
    text = json.dumps(canonical(value), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()
