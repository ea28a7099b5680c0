"""Provenance: what a result was computed from, recorded in every result file.

A run's provenance is a plain dict (JSON): the kind of run, the package version, the
design (its name and fingerprint; the full design is ``design.toml`` beside it), the
vehicle (name and full TOML), speed and direction, every numerical option of the run
and of the long-term loop, the settlement law and its parameters, where the rail
irregularity came from (spectrum, seed and scale, or a file and its hash), and the
command line when the run was started from it. ``summary.json`` holds it under
``provenance``, the NetCDF files as the attribute ``provenance_json``;
``tracktransition rerun RESULT_DIR`` reads it back and repeats the run.
"""

from __future__ import annotations

import dataclasses
import hashlib
import shlex
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path

import numpy as np

from .._atomic import strict_json
from .._version import __version__
from ..digest import array_digest, content_fields

__all__ = [
    "recording_command_line",
    "command_line",
    "described",
    "array_digest",
    "file_sha1",
    "run_provenance",
    "provenance_json",
]

#: The command-line arguments of the command running in this context (None: Python).
_COMMAND_LINE: ContextVar[tuple[str, ...] | None] = ContextVar("command_line", default=None)


@contextmanager
def recording_command_line(argv: list[str] | None):
    """Within the block, runs record ``argv`` as their command line (the CLI's
    arguments after the program name); afterwards, the one before.

    Parameters
    ----------
    argv : the arguments, or None when the run is not started from the command line
    """
    token = _COMMAND_LINE.set(None if argv is None else tuple(str(a) for a in argv))
    try:
        yield
    finally:
        _COMMAND_LINE.reset(token)


def command_line() -> list[str] | None:
    """The recorded command-line arguments, or None (a run from Python)."""
    argv = _COMMAND_LINE.get()
    return None if argv is None else list(argv)


def file_sha1(path) -> str:
    """The SHA-1 of a file's bytes (hex), which a rerun checks the file against.

    Parameters
    ----------
    path : the file
    """
    return hashlib.sha1(Path(path).read_bytes()).hexdigest()


def described(value):
    """A JSON-serialisable description of an option value: dataclasses
    (:func:`~tracktransition.digest.content_fields`) and dicts field by field, arrays
    by :func:`array_digest`, other objects by their ``repr``.

    Parameters
    ----------
    value : the value
    """
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {k: described(v) for k, v in content_fields(value).items()}
    if isinstance(value, dict):
        return {str(k): described(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return array_digest(value)
    if isinstance(value, (list, tuple)):
        if len(value) == 2 and all(isinstance(v, np.ndarray) for v in value):
            return {"x": array_digest(value[0]), "y": array_digest(value[1])}
        return [described(v) for v in value]
    if isinstance(value, (np.integer, np.floating, np.bool_)):
        return value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


def run_provenance(kind: str, **items) -> dict:
    """The provenance of one run.

    Parameters
    ----------
    kind : "static", "pass", "longterm", "lifecycle", "study", ...
    **items : what the run was computed from (described by :func:`described`)

    Returns
    -------
    provenance : kind, version, command line (None from Python) and the items
    """
    argv = command_line()
    out = {"kind": kind, "tracktransition_version": __version__, "command_line": argv,
           "command": None if argv is None else shlex.join(["tracktransition", *argv])}  # fmt: skip
    return out | {k: described(v) for k, v in items.items()}


def provenance_json(provenance: dict | None) -> str:
    """The provenance as a JSON text for a NetCDF attribute ("{}" when there is none).

    Parameters
    ----------
    provenance : the provenance dict
    """
    return strict_json(provenance or {}, sort_keys=True)
