"""Level surveys of a transition as CSV: the measurement history of an assimilation.

One long table, one row per sleeper and survey: a position (``seat``, 1 = first seat of
the design, or ``x_m``, the position [m] from the first seat: the convention of
:mod:`.measurements`), a traffic (``traffic_mgt``, million gross tonnes at 19.5 t per
axle, or ``date``, ISO ``YYYY-MM-DD``, with a traffic rate and the date the line
opened), ``settlement_mm`` (positive down) and optionally ``sigma_mm``, the standard
deviation of that row's measurement. Rows come survey by survey, in order of traffic.
Lines starting with ``#`` are comments. Every problem is an
:class:`~tracktransition.errors.InputError` naming the file, the line and the column.

A recording car's loaded longitudinal level stands beside or in place of the level
survey: a column ``level_mm`` (positive down, relative to the reference as
``settlement_mm`` is), at positions ``x_m`` (any position, not only a sleeper's) or
``seat``, with its filter stated, as the car reports it: a comment line
``# level_filter: chord`` (Ril 821.2001's chord) or ``# level_filter: d1`` (the EN 13848
D1 band) before the header, or the reader's ``level_filter`` (the command line's
``--level-filter``); both given, they must agree. A file with both columns gives one of
them in each row and leaves the other empty. A level column without its filter is
refused with what is missing.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..assimilation.level import LEVEL_FILTERS, filter_names
from ..catalog import did_you_mean
from ..errors import InputError
from ..units import AXLE_LOAD_TONNES
from .csv_text import csv_file_lines
from .measurements import _number

__all__ = ["SurveyTable", "read_survey_csv", "LEVEL_COLUMNS", "LEVEL_COLUMN"]

#: The column of a recording car's loaded level (see the module).
LEVEL_COLUMN = "level_mm"
#: Names of that column refused with a pointer to :data:`LEVEL_COLUMN` (and the column).
LEVEL_COLUMNS = ("level_mm", "loaded_level_mm", "longitudinal_level_mm")
#: The comment line that states the level's filter: ``# level_filter: chord``.
_FILTER_LINE = re.compile(r"^\s*#\s*level_filter\s*[:=]\s*(\S*)\s*$")


@dataclass(frozen=True)
class SurveyTable:
    """The rows of a survey file, parsed (arrays of one entry per row).

    Attributes
    ----------
    path : the file
    by : ``"seat"`` or ``"x"``: how ``position`` is read
    position : seat numbers or positions [m]
    traffic : traffic at the survey [axle loads]
    settlement : measured settlement, positive down [m]
    sigma : standard deviation of each row's measurement [m]; NaN where not given
    line : the file's line of each row [-]
    date : the survey's date of each row (ISO text), or None without dates
    level : a recording car's loaded level of each row, positive down [m] (NaN in a
        level survey's rows, whose ``settlement`` is NaN in the level's), or None
        without a level column
    level_filter : the level's filter (``chord`` or ``d1``), or None
    """

    path: Path
    by: str
    position: np.ndarray
    traffic: np.ndarray
    settlement: np.ndarray
    sigma: np.ndarray
    line: np.ndarray
    date: tuple[str, ...] | None = None
    level: np.ndarray | None = None
    level_filter: str | None = None


def _date(text: str, column: str, path: Path, line: int) -> dt.date:
    try:
        return dt.date.fromisoformat(text)
    except ValueError:
        raise InputError(
            f"{path}, line {line}: column '{column}': {text!r} is not a date (YYYY-MM-DD)"
        ) from None


def _stated_filter(p: Path, given: str | None, line: int) -> str | None:
    """The level's filter: the file's comment line or the reader's option, checked."""
    stated = None
    for n, text in enumerate(p.read_text(encoding="utf-8-sig").splitlines(), 1):
        if n >= line:
            break
        m = _FILTER_LINE.match(text)
        if m:
            stated, where = m.group(1), f"{p}, line {n}: level_filter"
    for name, place in ((stated, None), (given, "--level-filter")):
        if name is not None and name not in LEVEL_FILTERS:
            raise InputError(
                f"{place or where}: {name!r} is not a filter of the level"
                f"{did_you_mean(name, LEVEL_FILTERS)}; one of {filter_names()}"
            )
    if stated and given and stated != given:
        raise InputError(
            f"{where}: the file states {stated!r}, --level-filter {given!r}: give one, or the same"
        )
    return stated or given


def _header(p: Path, rows, level_filter: str | None) -> tuple[list[str], str, str, str | None]:
    line, header = rows[0]
    level = [c for c in LEVEL_COLUMNS if c in header]
    if level and level[0] != LEVEL_COLUMN:
        raise InputError(
            f"{p}, line {line}: column '{level[0]}': name the loaded longitudinal level of a "
            f"recording car '{LEVEL_COLUMN}'"
        )
    name = _stated_filter(p, level_filter, line) if level else None
    if level and name is None:
        raise InputError(
            f"{p}, line {line}: column '{level[0]}': the loaded longitudinal level of a "
            "recording car needs its filter or chord (Ril 821.2001's chord, or the "
            "EN 13848 D1 band) to compare with the model, and none is stated: a comment "
            "line '# level_filter: chord' (or d1) before the header, or --level-filter "
            "chord|d1"
        )
    where = "seat" if "seat" in header else "x_m" if "x_m" in header else None
    when = "traffic_mgt" if "traffic_mgt" in header else "date" if "date" in header else None
    missing = [
        name
        for name, ok in (
            ("'seat' or 'x_m'", where),
            ("'traffic_mgt' or 'date'", when),
            ("'settlement_mm'", "settlement_mm" in header or level),
        )
        if not ok
    ]
    if missing:
        raise InputError(
            f"{p}, line {line}: missing column {' and '.join(missing)} "
            f"(header: {', '.join(header)})"
        )
    return header, str(where), str(when), name


def _sigma(row, cols: dict, p: Path, line: int) -> float:
    """A row's standard deviation [m], NaN where not given."""
    if "sigma_mm" not in cols or row[cols["sigma_mm"]] == "":
        return math.nan
    sd = _number(row[cols["sigma_mm"]], "sigma_mm", p, line)
    if not sd > 0:
        raise InputError(
            f"{p}, line {line}: column 'sigma_mm': must be positive, not {row[cols['sigma_mm']]!r}"
        )
    return sd * 1e-3


def _values(row, cols: dict, p: Path, line: int) -> tuple[float, float]:
    """A row's settlement and level [m], NaN for the one a row of both columns leaves
    empty (which of them a row gives is checked with the design)."""
    out = []
    both = "settlement_mm" in cols and LEVEL_COLUMN in cols
    for c in ("settlement_mm", LEVEL_COLUMN):
        if c not in cols:
            out.append(math.nan)
        elif both and row[cols[c]] == "":
            out.append(math.nan)
        else:
            out.append(_number(row[cols[c]], c, p, line) * 1e-3)
    return out[0], out[1]


def read_survey_csv(
    path: str | Path,
    traffic_rate: float | None = None,
    opened: str | dt.date | None = None,
    *,
    level_filter: str | None = None,
) -> SurveyTable:
    """The rows of a survey file, checked.

    Parameters
    ----------
    path : CSV file (see the module text)
    traffic_rate : traffic per year [axle loads/year], for a file with ``date``
    opened : the date of traffic zero (the line opened, or the transition was built),
        for a file with ``date``
    level_filter : the filter of a ``level_mm`` column (``chord`` or ``d1``) where the
        file states none

    Returns
    -------
    SurveyTable

    Raises
    ------
    InputError
        Naming the file, line and column: a missing file or column, a recording car's
        level without its filter (or with an unknown one, or two that differ), a
        value that is not a number (NaN included) or a date, a seat that is not a
        whole number, a traffic that goes back (the surveys must come in order)
        or lies before any traffic, a sigma that is not positive; for dates, a missing
        traffic rate or opening date.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file")
    rows = csv_file_lines(p)
    if not rows:
        raise InputError(
            f"{p}: empty file (expected a header with 'seat' or 'x_m', "
            "'traffic_mgt' or 'date', and 'settlement_mm')"
        )
    header, where, when, name = _header(p, rows, level_filter)
    if len(rows) == 1:
        raise InputError(f"{p}: no measurements below the header")
    if when == "date" and (traffic_rate is None or opened is None):
        need = " and ".join(
            n for n, v in (("a traffic rate", traffic_rate), ("the opening date", opened)) if not v
        )
        raise InputError(
            f"{p}, line {rows[0][0]}: column 'date': surveys by date need {need} "
            "(traffic_rate, opened) to know the traffic at each survey; or give 'traffic_mgt'"
        )
    start = dt.date.fromisoformat(str(opened)) if when == "date" else None
    names = (where, when, "settlement_mm", LEVEL_COLUMN, "sigma_mm")
    cols = {c: header.index(c) for c in names if c in header}
    measured = {c: cols[c] for c in ("settlement_mm", LEVEL_COLUMN) if c in cols}
    out: dict[str, list] = {"pos": [], "t": [], "s": [], "lv": [], "sd": [], "line": [],
                            "date": []}  # fmt: skip
    for line, row in rows[1:]:
        if len(row) <= max(cols.values()):
            raise InputError(f"{p}, line {line}: expected {len(header)} fields, got {len(row)}")
        v = _number(row[cols[where]], where, p, line)
        if where == "seat" and v != round(v):
            raise InputError(
                f"{p}, line {line}: column 'seat': {row[cols[where]]!r} is not a whole seat number"
            )
        if when == "date":
            d = _date(row[cols[when]], when, p, line)
            assert start is not None and traffic_rate is not None  # checked with the header
            t = (d - start).days / 365.25 * float(traffic_rate)
            out["date"].append(d.isoformat())
        else:
            t = _number(row[cols[when]], when, p, line) * 1e6 / AXLE_LOAD_TONNES
        if t < 0:
            raise InputError(
                f"{p}, line {line}: column '{when}': {row[cols[when]]!r} is a survey before any "
                "traffic (the long-term model starts from the as-built track at traffic 0)"
            )
        if out["t"] and t < out["t"][-1]:
            raise InputError(
                f"{p}, line {line}: column '{when}': {row[cols[when]]!r} comes after a later "
                f"survey (line {out['line'][-1]}): give the surveys in order of traffic"
            )
        sd = _sigma(row, cols, p, line)
        out["pos"].append(v)
        out["t"].append(t)
        settlement, level = _values(row, measured, p, line)
        out["s"].append(settlement)
        out["lv"].append(level)
        out["sd"].append(sd)
        out["line"].append(line)
    return SurveyTable(
        path=p,
        by="seat" if where == "seat" else "x",
        position=np.array(out["pos"], np.int64 if where == "seat" else np.float64),
        traffic=np.array(out["t"]),
        settlement=np.array(out["s"]),
        sigma=np.array(out["sd"]),
        line=np.array(out["line"], np.int64),
        date=tuple(out["date"]) if when == "date" else None,
        level=np.array(out["lv"]) if name is not None else None,
        level_filter=name,
    )
