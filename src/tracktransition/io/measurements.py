"""Measured rail deflections in and calibration results out, as CSV (§3.4).

Input: one row per rail seat, a column ``seat`` (seat number, 1 = first seat of the
design) or ``x_m`` (position [m] from the first seat), and ``deflection_mm``, the
static rail deflection with the wheel over that seat [mm]. Lines starting with
``#`` are comments. Every problem is an :class:`~tracktransition.errors.InputError`
that names the file and, for a bad value, its line.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from .._atomic import atomic_write_text
from ..calibration import CalibrationResult
from ..errors import InputError
from .csv_text import csv_file_lines

__all__ = ["read_measurement_csv", "write_calibration_csv", "CALIBRATION_COLUMNS"]

#: Columns of the calibration table.
CALIBRATION_COLUMNS = (
    "seat",
    "x_m",
    "bedding_modulus_N_per_mm3",
    "measured_mm",
    "computed_mm",
    "hanging_suspected",
)


def _number(value: str, column: str, path: Path, line: int) -> float:
    try:
        v = float(value)
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise InputError(f"{path}, line {line}: column '{column}': {value!r} is not a number")
    return v


def read_measurement_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Measured deflection per seat from a CSV file.

    Parameters
    ----------
    path : CSV with a header row naming ``seat`` or ``x_m``, and ``deflection_mm``
        (other columns are ignored; with both ``seat`` and ``x_m``, ``seat`` is used)

    Returns
    -------
    positions : seat numbers (int64) from ``seat``, or positions [m] (float64) from
        ``x_m``; :func:`tracktransition.calibration.calibrate` tells them apart by dtype
    deflection : measured deflection [m]

    Raises
    ------
    InputError
        Missing file, empty file, no data rows, a missing column, a value that is
        not a number or a seat that is not a whole number (with its line), a row
        with too few fields.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file")
    rows = csv_file_lines(p)
    if not rows:
        raise InputError(
            f"{p}: empty file (expected a header with 'seat' or 'x_m' and 'deflection_mm')"
        )
    header = rows[0][1]
    where = "seat" if "seat" in header else "x_m" if "x_m" in header else None
    missing = ([] if where else ["'seat' or 'x_m'"]) + (
        [] if "deflection_mm" in header else ["'deflection_mm'"]
    )
    if missing or where is None:
        raise InputError(
            f"{p}, line {rows[0][0]}: missing column {' and '.join(missing)} "
            f"(header: {', '.join(header)})"
        )
    if len(rows) == 1:
        raise InputError(f"{p}: no measurements below the header")
    ip, iw = header.index(where), header.index("deflection_mm")
    pos, w = [], []
    for line, row in rows[1:]:
        if len(row) <= max(ip, iw):
            raise InputError(f"{p}, line {line}: expected {len(header)} fields, got {len(row)}")
        v = _number(row[ip], where, p, line)
        if where == "seat" and v != round(v):
            raise InputError(
                f"{p}, line {line}: column 'seat': {row[ip]!r} is not a whole seat number"
            )
        pos.append(v)
        w.append(_number(row[iw], "deflection_mm", p, line) * 1e-3)
    positions = np.array(pos, dtype=np.int64 if where == "seat" else np.float64)
    return positions, np.array(w)


def write_calibration_csv(path: str | Path, result: CalibrationResult) -> Path:
    """Write a calibration as CSV, one row per measured seat.

    Columns: ``seat, x_m, bedding_modulus_N_per_mm3, measured_mm, computed_mm,
    hanging_suspected`` (bedding modulus empty where the seat has none: a lumped
    spring support).

    Parameters
    ----------
    path : the CSV file
    result : the calibration

    Returns
    -------
    path : the file written
    """
    p = Path(path)
    with io.StringIO(newline="") as f:
        out = csv.writer(f)
        out.writerow(CALIBRATION_COLUMNS)
        for s, x, k, wm, wc, h in zip(
            result.seats,
            result.x,
            result.bedding_modulus,
            result.measured,
            result.computed,
            result.hanging_suspected,
        ):
            out.writerow(
                [
                    int(s),
                    f"{x:.6g}",
                    "" if not np.isfinite(k) else f"{k * 1e-9:.6g}",
                    f"{wm * 1e3:.6g}",
                    f"{wc * 1e3:.6g}",
                    str(bool(h)).lower(),
                ]
            )
        atomic_write_text(p, f.getvalue())
    return p
