"""Graded components: a bedding modulus and a pad stiffness that change seat by seat."""

import numpy as np
import pytest

from tracktransition.inputs import load_design
from tracktransition.track.components import graded
from tracktransition.track.layout import resolve_layout


def test_graded_values_run_between_the_ends():
    x = np.linspace(0.0, 10.0, 11)
    lin = graded(x, 0.0, 10.0, 1.0, 3.0, "linear")
    np.testing.assert_allclose(lin, np.linspace(1.0, 3.0, 11))
    cos = graded(x, 0.0, 10.0, 1.0, 3.0, "cosine")
    assert cos[0] == 1.0 and cos[-1] == 3.0 and cos[5] == pytest.approx(2.0)
    # a half cosine starts and ends without a kink: slope zero at both ends
    assert cos[1] - cos[0] < 0.3 * (lin[1] - lin[0])
    assert np.all(np.diff(cos) > 0)


@pytest.fixture(scope="module")
def layout():
    return resolve_layout(load_design("graded"))


def test_the_graded_design_grades_pads_and_subgrade_seat_by_seat(layout):
    d = layout.in_design
    x, k, c = layout.x[d], layout.pad_k[d], layout.support_bedding[d]
    zone = (x > 51.0) & (x <= 96.0)
    assert np.all(np.diff(k[zone]) < 0) and np.all(np.diff(c[zone]) > 0)
    assert k[zone][-1] == pytest.approx(27e6) and c[zone][-1] == pytest.approx(0.16e9)
    assert np.all(k[x <= 51.0] == 65e6) and np.all(c[x <= 51.0] == 0.1e9)
    # no step in the transition zone larger than 3 % of the pad stiffness
    assert np.max(np.abs(np.diff(k[zone])) / k[zone][1:]) < 0.03


def test_the_graded_design_length_is_the_standard_one():
    lengths = [sum(s.length for s in load_design(n).sections) for n in ("graded", "standard")]
    assert lengths[0] == pytest.approx(lengths[1])


def test_the_graded_design_settles_seat_by_seat_in_the_long_term():
    from tracktransition.inputs import load_vehicle
    from tracktransition.longterm import LongTermOptions, run_longterm

    opt = LongTermOptions(traffic_axles=5e4, tolerance=0.2e-3, delta_s=0.5e-3)
    res = run_longterm(load_design("graded"), load_vehicle("P"), 300 / 3.6, "S", opt)
    s, x = res.settlement[-1], res.seat_x
    zone = (x > 55.0) & (x <= 90.0)
    # a stiffer subgrade settles less: the settlement falls through the graded zone
    assert s[zone][0] > 1.3 * s[zone][-1] > 0
