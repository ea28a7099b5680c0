"""Settlement tests in (§4.2): a TOML test file and its CSV curves, or a CSV alone.

A test file names its load sequence and its data::

    name = "demharter"
    data = "demharter.csv"             # beside the TOML file
    contact_area = "2826 cm^2"          # for phases given as a pressure
    bedding = "0.1 N/mm^3"              # optional: the support, for a law graded by it
    [[phases]]
    cycles = 500000
    pressure = "0.2 N/mm^2"             # or force = "56.5 kN"
    [[phases]]
    cycles = 300000
    pressure = "0.3 N/mm^2"
    [law]                               # optional: the law's start and fixed values
    law = "varandas"
    n0 = 100000

The CSV holds the curves, cycles counted from the start of the test, with the unit of
every settlement column in its header, as ``settlement [mm]`` or ``settlement_mm``:

- wide: a column ``cycles`` and one settlement column per repetition
  (``rep 1 [mm], rep 2 [mm], ...``); an empty cell is a point not measured;
- long: columns ``test`` (the repetition's name), ``cycles`` and one settlement column.

Lines starting with ``#`` are comments. Every problem is an
:class:`~tracktransition.errors.InputError` naming the file, and for a value its line
and column; the numbers come out in SI.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import catalog
from ..errors import InputError
from ..inputs import read_toml
from ..settlement.measured import TEST_BEDDING, LoadPhase, SettlementCurve, SettlementTest
from ..units import to_si
from .csv_text import csv_lines

__all__ = [
    "TestFile",
    "read_settlement_test",
    "read_curves",
    "phases_from_table",
    "phase_from_text",
]

_KNOWN = {"name", "description", "data", "contact_area", "bedding", "phases", "law"}
_TEST_COLUMNS = ("test", "repetition", "curve")
_HEADER = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]$")


@dataclass(frozen=True)
class TestFile:
    """A settlement test as read.

    Attributes
    ----------
    test : the test, in SI
    law : the file's ``[law]`` table as written ({} for none or a CSV alone)
    origin : the file or catalogue entry, for messages and the provenance
    files : the files read (empty for a catalogue entry)
    """

    __test__ = False  # not a pytest class

    test: SettlementTest
    law: dict
    origin: str
    files: tuple[Path, ...] = ()


def _quantity(value, si_unit: str, field: str) -> float:
    try:
        v = to_si(value, si_unit, bare="refused")
    except ValueError as exc:
        raise InputError(f"{field}: {exc}") from None
    if not v > 0:
        raise InputError(f"{field}: must be positive, not {value!r}")
    return v


def phases_from_table(rows, contact_area: float | None, where: str = "phases") -> tuple:
    """The load sequence from a list of tables ``{cycles, force | pressure}``.

    Parameters
    ----------
    rows : one table per phase, as written (quantities with units)
    contact_area : the area that turns a pressure into a force [m^2]; None: none given
    where : the field's name in messages

    Returns
    -------
    phases : the :class:`~tracktransition.settlement.measured.LoadPhase` of each row

    Raises
    ------
    InputError
        Naming the phase and field: no phases, an unknown key, cycles that are not a
        positive number, neither or both of force and pressure, a load that is not a
        positive quantity, a pressure without a contact area.
    """
    if not isinstance(rows, list) or not rows:
        raise InputError(f"{where}: give the load sequence, one [[{where}]] table per phase")
    out = []
    for i, row in enumerate(rows):
        at = f"{where}[{i}]"
        if not isinstance(row, dict):
            raise InputError(f"{at}: a table with cycles and force or pressure")
        extra = set(row) - {"cycles", "force", "pressure"}
        if extra:
            raise InputError(f"{at}: unknown key(s) {', '.join(sorted(extra))}")
        n = row.get("cycles")
        if (
            isinstance(n, bool)
            or not isinstance(n, (int, float))
            or not (math.isfinite(n) and n > 0)
        ):
            raise InputError(f"{at}.cycles: a positive number of load cycles, not {n!r}")
        if ("force" in row) == ("pressure" in row):
            raise InputError(
                f"{at}: give one of force (e.g. '56.5 kN') or pressure (e.g. '0.2 N/mm^2')"
            )
        if "force" in row:
            force = _quantity(row["force"], "N", f"{at}.force")
        else:
            p = _quantity(row["pressure"], "Pa", f"{at}.pressure")
            if contact_area is None:
                raise InputError(f"{at}.pressure: give the contact_area that turns it into a force")
            force = p * contact_area
        out.append(LoadPhase(float(n), force))
    return tuple(out)


def phase_from_text(text: str) -> dict:
    """One phase as written on the command line, ``CYCLES:LOAD`` (``500000:0.2 N/mm^2``).

    Parameters
    ----------
    text : the cycles, a colon, and a force or a pressure with its unit

    Returns
    -------
    row : ``{"cycles": ..., "force" | "pressure": ...}`` for :func:`phases_from_table`

    Raises
    ------
    InputError
        Text that is not of that form, or a load that is neither a force nor a pressure.
    """
    cycles, sep, load = str(text).partition(":")
    try:
        n = float(cycles)
    except ValueError:
        n = math.nan
    if not sep or not math.isfinite(n):
        raise InputError(f"{text!r}: write a phase as CYCLES:LOAD, e.g. '500000:0.2 N/mm^2'")
    for key, unit in (("force", "N"), ("pressure", "Pa")):
        try:
            to_si(load.strip(), unit, bare="refused")
            return {"cycles": n, key: load.strip()}
        except ValueError:
            continue
    raise InputError(f"{text!r}: the load must be a force ('56.5 kN') or a pressure ('0.2 N/mm^2')")


def _header(cell: str) -> tuple[str, str | None]:
    """A column's name and unit: ``name [unit]``, ``name_unit`` or ``name`` (None)."""
    m = _HEADER.match(cell)
    if m:
        return m["name"].strip(), m["unit"].strip()
    base, _, suffix = cell.rpartition("_")
    if base and _length_scale(suffix) is not None:
        return base, suffix
    return cell, None


def _length_scale(unit: str) -> float | None:
    try:
        return to_si(f"1 {unit}", "m")
    except ValueError:
        return None


def _columns(header: list[str], where: str, line: int):
    """Index of cycles, of the test column (or None), and the settlement columns."""
    names = [_header(c) for c in header]
    low = [n.lower() for n, _ in names]
    if "cycles" not in low:
        raise InputError(f"{where}, line {line}: no column 'cycles' (header: {', '.join(header)})")
    i_cycles = low.index("cycles")
    if names[i_cycles][1] not in (None, "", "-", "1"):
        raise InputError(
            f"{where}, line {line}: column '{header[i_cycles]}': cycles are a count, with no unit"
        )
    i_test = next((k for k, n in enumerate(low) if n in _TEST_COLUMNS), None)
    settle = []
    for k, (name, unit) in enumerate(names):
        if k in (i_cycles, i_test):
            continue
        if not unit:
            raise InputError(
                f"{where}, line {line}: column '{header[k]}' has no unit; write it as "
                f"'{name} [mm]' or '{name}_mm'"
            )
        scale = _length_scale(unit)
        if scale is None:
            raise InputError(
                f"{where}, line {line}: column '{header[k]}': '{unit}' is not a unit of length"
            )
        settle.append((k, name, scale))
    if not settle:
        raise InputError(f"{where}, line {line}: no settlement column (e.g. 'settlement [mm]')")
    if i_test is not None and len(settle) > 1:
        raise InputError(
            f"{where}, line {line}: with a column '{header[i_test]}' give one settlement "
            f"column, not {len(settle)}"
        )
    return i_cycles, i_test, settle


def _value(cell: str, where: str, line: int, column: str, empty_ok: bool) -> float:
    if cell == "" and empty_ok:
        return math.nan
    try:
        v = float(cell)
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise InputError(f"{where}, line {line}: column '{column}': {cell!r} is not a number")
    return v


def _points(rows, header, where, i_cycles, i_test, settle):
    """Per curve: its name, source, and (line, cycles, settlement) points."""
    curves: dict[str, dict] = {}
    for line, row in rows:
        if len(row) != len(header):
            raise InputError(f"{where}, line {line}: expected {len(header)} fields, got {len(row)}")
        n = _value(row[i_cycles], where, line, header[i_cycles], False)
        if n < 0:
            raise InputError(
                f"{where}, line {line}: column '{header[i_cycles]}': {row[i_cycles]} is negative"
            )
        for k, name, scale in settle:
            key = name if i_test is None else row[i_test]
            if i_test is not None and not key:
                raise InputError(f"{where}, line {line}: column '{header[i_test]}' is empty")
            s = _value(row[k], where, line, header[k], i_test is None)
            if math.isnan(s):
                continue
            src = f"column '{header[k]}'" if i_test is None else f"{header[i_test]} '{key}'"
            c = curves.setdefault(key, {"source": f"{where}, {src}", "points": []})
            c["points"].append((line, n, s * scale))
    return curves


def _checked(curves, where, cycles_column, total):
    """The curves, after checking that cycles increase and stay within the sequence."""
    out = []
    for name, c in curves.items():
        pts = c["points"]
        for (_, a, _), (line, b, _) in itertools.pairwise(pts):
            if not b > a:
                raise InputError(
                    f"{where}, line {line}: column '{cycles_column}': {b:g} after {a:g}; the "
                    f"cycles of a curve must increase ({c['source'].split(', ', 1)[1]})"
                )
        line, last, _ = pts[-1]
        if total is not None and last > total:
            raise InputError(
                f"{where}, line {line}: column '{cycles_column}': {last:,.0f} cycles, beyond "
                f"the load sequence's {total:,.0f}"
            )
        n = np.array([p[1] for p in pts])
        out.append(SettlementCurve(name, n, np.array([p[2] for p in pts]), c["source"]))
    return tuple(out)


def read_curves(text: str, where: str, total: float | None = None) -> tuple:
    """The curves of a settlement-test CSV (see the module text).

    Parameters
    ----------
    text : the CSV text
    where : the file's name, for messages
    total : cycles of the load sequence, which no point may pass; None: unchecked [-]

    Returns
    -------
    curves : one :class:`~tracktransition.settlement.measured.SettlementCurve` per
        repetition, settlement in m

    Raises
    ------
    InputError
        Naming the line and column: no header, no ``cycles`` column, a settlement
        column without a unit of length, a value that is not a number, cycles that are
        negative, do not increase within a curve, or pass ``total``.
    """
    rows = csv_lines(text)
    if not rows:
        raise InputError(
            f"{where}: empty file (expected a header with 'cycles' and 'settlement [mm]')"
        )
    (hline, header), body = rows[0], rows[1:]
    i_cycles, i_test, settle = _columns(header, where, hline)
    if not body:
        raise InputError(f"{where}: no measurements below the header")
    curves = _points(body, header, where, i_cycles, i_test, settle)
    if not curves:
        raise InputError(f"{where}: no settlement values")
    return _checked(curves, where, header[i_cycles], total)


def _csv_text(path: Path) -> str:
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    try:
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text ({exc.reason}); save it as UTF-8") from None


def _from_table(data: dict, origin: str, csv_text, files) -> TestFile:
    extra = set(data) - _KNOWN
    if extra:
        raise InputError(
            f"{origin}: unknown key(s) {', '.join(sorted(extra))} "
            f"(known: {', '.join(sorted(_KNOWN))})"
        )
    if not isinstance(data.get("data"), str):
        raise InputError(f'{origin}: data: name the CSV file of the curves, e.g. data = "test.csv"')
    try:
        area = data.get("contact_area")
        area = None if area is None else _quantity(area, "m^2", "contact_area")
        bedding = data.get("bedding")
        bedding = TEST_BEDDING if bedding is None else _quantity(bedding, "N/m^3", "bedding")
        phases = phases_from_table(data.get("phases"), area)
    except InputError as exc:
        raise InputError(f"{origin}: {exc}") from None
    law = data.get("law", {})
    if not isinstance(law, dict):
        raise InputError(f"{origin}: law: a table of the law's parameters")
    text, where, more = csv_text(data["data"])
    total = float(sum(p.cycles for p in phases))
    curves = read_curves(text, where, total)
    test = SettlementTest(
        str(data.get("name", Path(origin).stem)),
        phases,
        curves,
        bedding,
        str(data.get("description", "")),
    )
    return TestFile(test, dict(law), origin, files + more)


def read_settlement_test(
    source: str | Path,
    phases: list[dict] | None = None,
    contact_area: float | str | None = None,
    bedding: float | str | None = None,
) -> TestFile:
    """A settlement test from a TOML test file, a CSV file, or the catalogue.

    Parameters
    ----------
    source : a ``.toml`` test file, a ``.csv`` of curves, or a catalogue name
        (``tracktransition.catalog``, kind ``settlement_tests``)
    phases : the load sequence of a CSV alone, as :func:`phases_from_table` reads it
    contact_area : with ``phases``, the area for pressures [m^2] (or with a unit)
    bedding : with ``phases``, the support below the ballast [N/m^3] (or with a unit)

    Returns
    -------
    test : the test, the file's ``[law]`` table, and where it came from

    Raises
    ------
    InputError
        For a missing or bad file, naming the field, or the line and column; for a
        CSV without ``phases``, or ``phases`` beside a test file.
    """
    p = Path(source)
    is_file = p.suffix.lower() in (".toml", ".csv") or p.exists()
    if is_file and p.suffix.lower() == ".csv":
        if not phases:
            raise InputError(
                f"{p}: a CSV alone needs its load sequence (phases CYCLES:LOAD), or use a "
                "TOML test file"
            )
        area = None if contact_area is None else _quantity(contact_area, "m^2", "contact_area")
        bed = TEST_BEDDING if bedding is None else _quantity(bedding, "N/m^3", "bedding")
        seq = phases_from_table(phases, area)
        curves = read_curves(_csv_text(p), str(p), float(sum(x.cycles for x in seq)))
        return TestFile(SettlementTest(p.stem, seq, curves, bed), {}, str(p), (p,))
    if phases or contact_area is not None or bedding is not None:
        raise InputError(
            f"{source}: the test file states its load sequence; give phases only with a CSV"
        )
    if is_file:
        data = read_toml(p)

        def from_disk(name):
            f = p.parent / name
            return _csv_text(f), str(f), (f,)

        return _from_table(data, str(p), from_disk, (p,))
    try:
        data = catalog.read("settlement_tests", str(source))
    except KeyError as exc:
        raise InputError(str(exc.args[0])) from None

    def from_catalogue(name):
        try:
            return catalog.companion("settlement_tests", name), f"catalogue {name}", ()
        except KeyError as exc:
            raise InputError(f"{source}: {exc.args[0]}") from None

    return _from_table(data, f"catalogue settlement test {source}", from_catalogue, ())
