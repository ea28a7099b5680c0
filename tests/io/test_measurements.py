"""Measured deflections from CSV, calibration results to CSV."""

import csv

import numpy as np
import pytest

from tracktransition.calibration import calibrate
from tracktransition.inputs import InputError, design_from_dict
from tracktransition.io.measurements import (
    CALIBRATION_COLUMNS,
    read_measurement_csv,
    write_calibration_csv,
)
from tracktransition.static import track_stiffness
from tracktransition.track.assembly import build_track


def write(tmp_path, text, name="m.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_reads_seats_and_converts_mm_to_m(tmp_path):
    p = write(
        tmp_path,
        "# bridge transition, 95 kN\nseat, deflection_mm, note\n"
        "1, 1.20, a\n2, 1.25,\n\n3, 1.3e0, c\n",
    )
    seats, w = read_measurement_csv(p)
    assert seats.dtype == np.int64 and list(seats) == [1, 2, 3]
    assert np.allclose(w, [1.2e-3, 1.25e-3, 1.3e-3])


def test_reads_positions_when_there_is_no_seat_column(tmp_path):
    x, w = read_measurement_csv(write(tmp_path, "x_m,deflection_mm\n0,1.1\n0.6,1.2\n"))
    assert x.dtype == np.float64 and list(x) == [0.0, 0.6] and np.allclose(w, [1.1e-3, 1.2e-3])
    both, _ = read_measurement_csv(write(tmp_path, "x_m,seat,deflection_mm\n0.6,2,1.1\n"))
    assert both.dtype == np.int64 and list(both) == [2]


@pytest.mark.parametrize(
    "text, words",
    [
        ("", "empty file"),
        ("# only a comment\n", "empty file"),
        ("seat,deflection_mm\n", "no measurements"),
        ("seat,defl_mm\n1,1.2\n", "line 1: missing column 'deflection_mm'"),
        ("pos,deflection_mm\n1,1.2\n", "missing column 'seat' or 'x_m'"),
        (
            "seat,deflection_mm\n1,1.2\n2,abc\n",
            "line 3: column 'deflection_mm': 'abc' is not a number",
        ),
        ("seat,deflection_mm\n1,1.2\n2,\n", "line 3: column 'deflection_mm': '' is not a number"),
        (
            "seat,deflection_mm\n1.5,1.2\n",
            "line 2: column 'seat': '1.5' is not a whole seat number",
        ),
        ("x_m,deflection_mm\nnan,1.2\n", "line 2: column 'x_m'"),
        ("seat,deflection_mm\n# note\n1\n", "line 3: expected 2 fields, got 1"),
    ],
)
def test_errors_name_the_problem_and_the_line(tmp_path, text, words):
    with pytest.raises(InputError, match=r"m\.csv") as e:
        read_measurement_csv(write(tmp_path, text))
    assert words in str(e.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_measurement_csv(tmp_path / "none.csv")


def test_calibration_round_trip_through_csv(tmp_path):
    design = design_from_dict(
        {
            "boundary_seats": 10,
            "sections": [
                {"type": "ballasted", "length": "9 m", "pad": {"stiffness": "200 kN/mm"}},
                {"type": "ballastless", "length": "1.3 m", "pad": {"stiffness": "22.5 kN/mm"}},
            ],
        }
    )
    system = build_track(design)
    res = track_stiffness(system, 95e3)
    seats = system.layout.number[res.seats]
    p = tmp_path / "meas.csv"
    p.write_text(
        "seat,deflection_mm\n"
        + "".join(f"{s},{w * 1e3 * 1.1:.9f}\n" for s, w in zip(seats, res.deflection)),
        encoding="utf-8",
    )
    s, w = read_measurement_csv(p)
    r = calibrate(design, s, w, 95e3, "least-squares", regularization=0.0)
    out = write_calibration_csv(tmp_path / "cal.csv", r)
    with out.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == CALIBRATION_COLUMNS and len(rows) == 18
    assert [int(q["seat"]) for q in rows] == list(range(1, 19))
    assert np.allclose([float(q["measured_mm"]) for q in rows], w * 1e3, rtol=1e-5)
    assert np.allclose([float(q["computed_mm"]) for q in rows], r.computed * 1e3, rtol=1e-5)
    k = [float(q["bedding_modulus_N_per_mm3"]) for q in rows]
    assert np.allclose(k, r.bedding_modulus * 1e-9, rtol=1e-5)
    assert all(q["hanging_suspected"] in ("true", "false") for q in rows)
    assert float(rows[0]["x_m"]) == 0.0 and float(rows[-1]["x_m"]) == 10.3
