"""A line table: the transitions of a line, one row each, as CSV or TOML.

Columns (CSV header; TOML: the keys of each ``[[transitions]]`` table, with an
optional ``[defaults]`` table for every row):

- ``name``: the transition (unique), e.g. its kilometre; it names its folder;
- ``design``: a catalogue design or a TOML file (relative to the table's folder);
- ``measurements``: its level surveys, a CSV (:mod:`.surveys`; relative to the table);
- ``speed``: the line speed, a bare number in km/h or with its unit ('44.4 m/s');
- ``traffic_rate``: e.g. '25 MGT/year' or '3000 / day';
- optional: ``vehicle`` (P), ``direction`` (S), ``opened`` (the date of traffic
  zero, YYYY-MM-DD: for surveys by date and for the forecast's dates), ``reference``
  (first-survey or as-built), ``noise`` (the standard deviation of a reading
  without its own, '0.5 mm'), ``costs`` (the prices of its tampings: a cost file,
  relative to the table, or a shipped one; empty: the line's);
- ``design.PATH``: an override of the design at a dotted path, as in a study's
  parameters (``design.sections.subsection.length``, ``design.sections.0.subgrade.
  bedding_modulus``), with units as in design files; an empty cell: none.

Every row is read and checked up front, its measurements too: the first problem
raises :class:`~tracktransition.studies.line.LineError` naming the table, the row
(its line in a CSV, its number in a TOML file, and its name) and the column, so that a
bad table stops the run before anything runs or is written. Every row's prices must be
in one currency, so that the line's costs compare.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from pathlib import Path

from ..assimilation.data import REFERENCES, surveys_on
from ..choices import LINE_OPTIONAL, LINE_OVERRIDE, LINE_REQUIRED
from ..errors import InputError
from ..inputs import design_from_dict, read_source, read_toml, vehicle_from_dict
from ..lcc.costs import CostModel, read_costs
from ..longterm.loop import require_settling_seats
from ..model.vehicle import Vehicle
from ..studies.line import Horizon, LineError, Transition
from ..units import MAX_TRAFFIC_AXLES, speed_from, to_si, traffic_rate_from
from .csv_text import csv_file_lines

__all__ = ["read_line_table", "REQUIRED", "OPTIONAL", "OVERRIDE"]

#: The columns every row has, the optional ones with their defaults, and the start of
#: a column that overrides the design (:mod:`tracktransition.choices`).
REQUIRED, OPTIONAL, OVERRIDE = LINE_REQUIRED, LINE_OPTIONAL, LINE_OVERRIDE


@dataclass(frozen=True)
class _Row:
    where: str  #: the table and row, for messages
    values: dict  #: column -> text (or a TOML value)


def _csv_rows(path: Path) -> list[_Row]:
    rows = csv_file_lines(path, LineError)
    if not rows:
        raise LineError(f"{path}: empty table (expected a header: {', '.join(REQUIRED)})")
    (hline, header), body = rows[0], rows[1:]
    _check_header(path, header, f"line {hline}")
    out = []
    for n, row in body:
        if len(row) != len(header):
            raise LineError(f"{path}, line {n}: {len(row)} cells, the header has {len(header)}")
        out.append(_Row(f"{path}, line {n}", dict(zip(header, row))))
    return out


def _toml_rows(path: Path) -> list[_Row]:
    data = read_toml(path)
    unknown = sorted(set(data) - {"name", "description", "defaults", "transitions"})
    if unknown:
        raise LineError(
            f"{path}: unknown table '{unknown[0]}'; known: name, description, defaults, transitions"
        )
    defaults = data.get("defaults", {})
    rows = data.get("transitions")
    if not isinstance(defaults, dict):
        raise LineError(f"{path}: 'defaults' must be a table")
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise LineError(f"{path}: expected [[transitions]] tables, one per transition")
    out = []
    for i, r in enumerate(rows, 1):
        values = defaults | r
        _check_header(path, list(values), f"transition {i}")
        out.append(_Row(f"{path}, transition {i}", values))
    return out


def _check_header(path: Path, header: list[str], where: str) -> None:
    known = [*REQUIRED, *OPTIONAL]
    for col in header:
        if col not in known and not (col.startswith(OVERRIDE) and len(col) > len(OVERRIDE)):
            raise LineError(
                f"{path}, {where}: unknown column '{col}'; known: "
                f"{', '.join(known)}, and design.PATH overrides"
            )
    lack = [c for c in REQUIRED if c not in header]
    if lack:
        raise LineError(f"{path}, {where}: missing column {' and '.join(map(repr, lack))}")


def _folder(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "-", name).strip("-.")[:80] or "transition"


def _text(row: _Row, col: str) -> str:
    v = row.values.get(col, OPTIONAL.get(col, ""))
    return "" if v is None else str(v).strip()


class _Reader:
    """Reads the rows of one table, with the designs and vehicles read once."""

    def __init__(self, path: Path, horizon: Horizon, costs: CostModel | None):
        self.path, self.base, self.horizon, self.default = path, path.parent, horizon, costs
        self.vehicles: dict[str, Vehicle] = {}
        self.sources: dict[str, tuple[dict, str]] = {}
        self.prices: dict[str, CostModel] = {}

    def fail(self, row: _Row, col: str, message: str):
        name = _text(row, "name")
        return LineError(
            f"{row.where} ({name}): column '{col}': {message}"
            if name
            else f"{row.where}: column '{col}': {message}"
        )

    def file(self, row: _Row, col: str) -> Path:
        text = _text(row, col)
        if not text:
            raise self.fail(row, col, "empty: give a file")
        p = Path(text).expanduser()
        p = p if p.is_absolute() else self.base / p
        if not p.is_file():
            raise self.fail(row, col, f"no such file {p}")
        return p

    def design(self, row: _Row):
        from ..studies.spec import StudyError, set_path, split_path  # a study's, imported slowly

        text = _text(row, "design")
        if not text:
            raise self.fail(row, "design", "empty: give a catalogue design or a TOML file")
        local = self.base / text
        src = self.file(row, "design") if text.endswith(".toml") or local.exists() else text
        if str(src) not in self.sources:
            try:
                self.sources[str(src)] = read_source("designs", src)
            except InputError as exc:
                raise self.fail(row, "design", str(exc)) from None
        ddict, origin = copy.deepcopy(self.sources[str(src)])
        overrides = {}
        for col, value in row.values.items():
            if col.startswith(OVERRIDE) and str(value).strip() != "":
                try:
                    ddict = set_path(ddict, col, split_path(col[len(OVERRIDE) :]), value)
                except StudyError as exc:
                    raise self.fail(row, col, str(exc).removeprefix("parameters: ")) from None
                overrides[col] = str(value)
        try:
            d = design_from_dict(ddict, origin)
            require_settling_seats(d)
        except InputError as exc:
            col = next(iter(overrides), "design")
            raise self.fail(row, "design" if len(overrides) != 1 else col, str(exc)) from None
        return d, str(src), overrides

    def vehicle(self, row: _Row) -> Vehicle:
        text = _text(row, "vehicle")
        if text not in self.vehicles:
            try:
                self.vehicles[text] = vehicle_from_dict(*read_source("vehicles", text))
            except InputError as exc:
                raise self.fail(row, "vehicle", str(exc)) from None
        return self.vehicles[text]

    def costs(self, row: _Row) -> tuple[CostModel | None, str | None]:
        """The row's prices (its file's, else the line's) and where they are from."""
        text = _text(row, "costs")
        if not text:
            return self.default, None if self.default is None else self.default.source
        if self.default is None:
            raise self.fail(row, "costs", "the line is run without costs: leave it empty")
        local = self.base / text
        src = str(self.file(row, "costs")) if text.endswith(".toml") or local.exists() else text
        if src not in self.prices:
            try:
                self.prices[src] = read_costs(src)
            except InputError as exc:
                raise self.fail(row, "costs", str(exc)) from None
        return self.prices[src], src

    def quantities(self, row: _Row) -> tuple[float, str, float, float, str | None, str]:
        """Speed [m/s], direction, traffic rate [axle loads/year], noise [m], opened, reference."""
        try:
            speed = speed_from(row.values.get("speed", ""))
        except ValueError as exc:
            raise self.fail(row, "speed", str(exc)) from None
        direction = _text(row, "direction").upper()
        if direction not in ("B", "S"):
            raise self.fail(row, "direction", f"B or S (the start side), not {direction!r}")
        try:
            rate = traffic_rate_from(_text(row, "traffic_rate"))
        except ValueError as exc:
            raise self.fail(row, "traffic_rate", str(exc)) from None
        try:
            noise = to_si(_text(row, "noise"), "m", bare="refused")
        except ValueError as exc:
            raise self.fail(row, "noise", str(exc)) from None
        if not noise > 0:
            raise self.fail(row, "noise", "must be a positive standard deviation")
        opened = _text(row, "opened") or None
        if opened is not None:
            try:
                Horizon(None, opened)
            except LineError:
                raise self.fail(row, "opened", f"{opened!r} is not a date (YYYY-MM-DD)") from None
        reference = _text(row, "reference")
        if reference not in REFERENCES:
            raise self.fail(row, "reference", f"one of {', '.join(REFERENCES)}, not {reference!r}")
        return speed, direction, rate, noise, opened, reference

    def transition(self, row: _Row) -> Transition:
        name = _text(row, "name")
        if not name:
            raise self.fail(row, "name", "empty: every transition needs its name")
        design, dsrc, overrides = self.design(row)
        vehicle = self.vehicle(row)
        speed, direction, rate, noise, opened, reference = self.quantities(row)
        mfile = self.file(row, "measurements")
        from .surveys import read_survey_csv  # with the calibration's files: slowly

        try:
            t = read_survey_csv(mfile, rate, opened)
            sv = surveys_on(
                design,
                t.by,
                t.position,
                t.traffic,
                t.settlement,
                t.sigma,
                reference=reference,
                noise=noise,
                line=t.line,
                dates=t.date,
                origin=str(t.path),
            )
        except InputError as exc:
            raise self.fail(row, "measurements", str(exc)) from None
        by = self.by(row, float(sv.traffic[-1]), rate, opened)
        costs, csrc = self.costs(row)
        source = {"design": dsrc, "overrides": overrides, "measurements": str(mfile), "costs": csrc}
        return Transition(
            name,
            _folder(name),
            row.where,
            design,
            vehicle,
            speed,
            direction,
            sv,
            rate,
            opened,
            by,
            source,
            costs,
        )

    def by(self, row: _Row, last: float, rate: float, opened: str | None) -> float:
        try:
            by = self.horizon.traffic(last, rate, opened)
        except LineError as exc:
            raise self.fail(row, "opened", str(exc).removeprefix("opened: ")) from None
        if not by > last:
            raise self.fail(
                row,
                "measurements",
                f"the last survey is not before the horizon {self.horizon}",
            )
        if by > MAX_TRAFFIC_AXLES:
            raise self.fail(
                row,
                "traffic_rate",
                f"the horizon {self.horizon} is beyond "
                f"{MAX_TRAFFIC_AXLES:.0e} axle loads, the bound of a long-term run",
            )
        return by


def _unique(transitions: list[Transition]) -> None:
    names: dict[str, Transition] = {}
    folders: dict[str, Transition] = {}
    for t in transitions:
        if t.name in names:
            raise LineError(
                f"{t.where} ({t.name}): column 'name': '{t.name}' again (first at "
                f"{names[t.name].where}); names must be unique"
            )
        low = t.folder.lower()
        if low in folders:
            raise LineError(
                f"{t.where} ({t.name}): column 'name': '{t.name}' makes the same folder "
                f"'{t.folder}' as '{folders[low].name}' ({folders[low].where}); "
                "give names that differ in letters or digits"
            )
        names[t.name], folders[low] = t, t


def _one_currency(transitions: list[Transition]) -> None:
    priced = [(t, t.costs) for t in transitions if t.costs is not None]
    if not priced:
        return
    first, prices = priced[0]
    for t, costs in priced:
        if costs.currency != prices.currency:
            raise LineError(
                f"{t.where} ({t.name}): column 'costs': prices in {costs.currency}, those "
                f"of '{first.name}' ({first.where}) in {prices.currency}; a line's "
                "costs are in one currency"
            )


def read_line_table(
    path: str | Path, horizon: Horizon = Horizon(), costs: CostModel | None = None
) -> list[Transition]:
    """The transitions of a line table, every row checked (see the module text).

    Parameters
    ----------
    path : the table, ``.csv`` or ``.toml``
    horizon : the horizon of the risk (each transition's traffic of it is computed)
    costs : the line's prices, a row's where its ``costs`` cell is empty; None: a line
        without costs (a ``costs`` cell is then refused)

    Raises
    ------
    LineError
        Naming the table, row and column of the first problem: a missing file, an
        unknown column, a design that is neither in the catalogue nor a file (or an
        override that names no field), a measurements file that is missing or bad (its
        own line and column named too), a speed, rate or date without its unit or
        form, a name given twice, a horizon not after the last survey, a cost file
        that is missing or bad (its own problem named too), prices in two currencies.
    """
    p = Path(path)
    if not p.is_file():
        raise LineError(f"{p}: no such file")
    if p.suffix.lower() not in (".csv", ".toml"):
        raise LineError(f"{p}: a line table is a .csv or .toml file")
    rows = _toml_rows(p) if p.suffix.lower() == ".toml" else _csv_rows(p)
    if not rows:
        raise LineError(f"{p}: no transitions")
    reader = _Reader(p, horizon, costs)
    out = [reader.transition(r) for r in rows]
    _unique(out)
    _one_currency(out)
    return out
