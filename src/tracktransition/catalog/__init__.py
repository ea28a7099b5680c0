"""Built-in catalogue: rails, fastenings, vehicles and designs of the dissertation.

Entries are TOML data files in the folders beside this module, addressed by name
(the file name without ``.toml``); an entry may name a data file beside it (a
settlement test its CSV curves), read with :func:`companion`.
"""

from __future__ import annotations

import tomllib
from importlib import resources

__all__ = ["KINDS", "names", "read", "text", "companion"]

KINDS = ("designs", "vehicles", "rails", "fastenings", "load_paths", "studies", "reference",
         "costs", "settlement_tests")  # fmt: skip
#: What one entry of each kind is called in messages.
ENTRY = {
    "designs": "design",
    "vehicles": "vehicle",
    "rails": "rail",
    "fastenings": "fastening",
    "load_paths": "load path",
    "studies": "study",
    "reference": "reference table",
    "costs": "cost file",
    "settlement_tests": "settlement test",
}


def _folder(kind: str):
    if kind not in KINDS:
        raise ValueError(f"unknown catalogue kind {kind!r}; known: {', '.join(KINDS)}")
    return resources.files(__package__) / kind


def names(kind: str) -> list[str]:
    """Names of the entries of one kind, sorted.

    Parameters
    ----------
    kind : catalogue kind, one of :data:`KINDS`

    Returns
    -------
    names : the entry names (file names without ``.toml``)
    """
    return sorted(p.name[:-5] for p in _folder(kind).iterdir() if p.name.endswith(".toml"))


def text(kind: str, name: str) -> str:
    """The TOML text of a catalogue entry.

    Parameters
    ----------
    kind : catalogue kind, one of :data:`KINDS`
    name : entry name (the file name without ``.toml``)

    Raises
    ------
    KeyError
        If there is no such entry; the message names the known entries.
    """
    f = _folder(kind) / f"{name}.toml"
    if not f.is_file():
        raise KeyError(f"unknown {ENTRY[kind]} {name!r}; known: {', '.join(names(kind))}")
    return f.read_text(encoding="utf-8")


def read(kind: str, name: str) -> dict:
    """A catalogue entry as a plain dict.

    Parameters
    ----------
    kind : catalogue kind, one of :data:`KINDS`
    name : entry name (the file name without ``.toml``)
    """
    return tomllib.loads(text(kind, name))


def companion(kind: str, filename: str) -> str:
    """The text of a data file beside the entries of one kind (a settlement test's CSV).

    Parameters
    ----------
    kind : catalogue kind, one of :data:`KINDS`
    filename : the file's name in the kind's folder

    Raises
    ------
    KeyError
        If there is no such file.
    """
    f = _folder(kind) / filename
    if "/" in filename or "\\" in filename or not f.is_file():
        raise KeyError(f"no file {filename!r} among the {ENTRY[kind]} entries")
    return f.read_text(encoding="utf-8")
