"""A generated section of a hand-written page: the lines between ``<!-- NAME:begin -->``
and ``<!-- NAME:end -->``, replaced by a benchmark from its JSON (docs/search.md,
docs/assimilate.md), so that no measured figure is typed into the prose."""

from __future__ import annotations

from pathlib import Path

from tracktransition._atomic import atomic_write_text


def markers(name: str) -> tuple[str, str]:
    """The first and last line of the section ``name``."""
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def write_section(path: Path, name: str, text: str) -> None:
    """Replace the section ``name`` of the page ``path`` by ``text``.

    Raises
    ------
    SystemExit
        Where the page has no such section.
    """
    begin, end = markers(name)
    doc = path.read_text()
    head, sep, rest = doc.partition(begin + "\n")
    _, sep2, tail = rest.partition(end)
    if not sep or not sep2:
        raise SystemExit(f"{path}: no {begin} ... {end} section")
    atomic_write_text(path, head + begin + "\n" + text + end + tail)
