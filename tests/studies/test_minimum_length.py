"""§6.8: the settlement ramp and the root search on the transition length."""

import numpy as np
import pytest

from tracktransition.evaluation.limits import din_minimum_transition_length
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.studies.minimum_length import (
    dynamic_factor_for_length,
    minimum_length,
    ramp_profile,
    ramp_settlement,
)
from tracktransition.track.layout import resolve_layout


def test_ramp_runs_from_the_slab_to_the_full_depth():
    lay = resolve_layout(load_design("ideal-transition"))
    s = ramp_settlement(lay, 10e-3, 30.0)
    slab = ~lay.has_ballast
    assert np.all(s[slab] == 0.0)
    assert s.max() == pytest.approx(10e-3)
    ramp = (s > 0) & (s < 10e-3)
    assert 30.0 / 0.6 - 2 <= ramp.sum() <= 30.0 / 0.6 + 1
    slope = np.diff(s[ramp]) / np.diff(lay.x[ramp])
    assert np.allclose(slope, -10e-3 / 30.0)


def test_din_rule_is_half_the_speed_in_metres_per_second():
    assert din_minimum_transition_length(300 / 3.6) == pytest.approx(41.67, abs=0.01)


def test_minimum_length_is_the_root_of_the_dynamic_factor():
    d, v = load_design("ideal-transition"), load_vehicle("P")
    m = minimum_length(d, v, 300 / 3.6, 15e-3, 25.0)
    assert m.length is not None and 0.6 < m.length < 90
    assert len(m.evaluations) <= 20
    df = dict(m.evaluations)
    near = min(df, key=lambda L: abs(L - m.length))
    assert df[near] == pytest.approx(25.0, abs=1.0)
    assert dynamic_factor_for_length(d, v, 300 / 3.6, 15e-3, 0.5 * m.length) > 25.0
    assert dynamic_factor_for_length(d, v, 300 / 3.6, 15e-3, 2.0 * m.length) < 25.0


def test_rail_ramp_has_the_settlement_ramp_at_the_seats_and_sharp_kinks():
    lay = resolve_layout(load_design("ideal-transition"))
    x, eta = ramp_profile(lay, 10e-3, 30.0)
    s = ramp_settlement(lay, 10e-3, 30.0)
    ballasted = lay.has_ballast
    assert np.allclose(np.interp(lay.x[ballasted], x, eta), s[ballasted], atol=1e-12)
    assert np.allclose(np.interp(lay.x[~ballasted], x, eta), 0.0)
    # the gradient jumps from 0 to dH/L within one sample: the kink is not rounded
    g = np.diff(eta) / np.diff(x)
    assert abs(g).max() == pytest.approx(10e-3 / 30.0, rel=1e-9)
    assert x[0] <= lay.x[0] - 50 and x[-1] >= lay.x[-1] + 50


def test_a_kink_in_the_rail_loads_the_wheel_more_than_settled_sleepers():
    # the rail bending over settled sleepers rounds the kink that a rail ramp keeps
    d, v = load_design("ideal-transition"), load_vehicle("P")
    on_ballast = dynamic_factor_for_length(d, v, 300 / 3.6, 10e-3, 6.0)
    in_rail = dynamic_factor_for_length(d, v, 300 / 3.6, 10e-3, 6.0, ramp="rail")
    assert in_rail > 1.5 * on_ballast


def test_unknown_ramp_is_refused_by_name():
    d, v = load_design("ideal-transition"), load_vehicle("P")
    with pytest.raises(ValueError, match="ramp: must be one of ballast, rail"):
        dynamic_factor_for_length(d, v, 300 / 3.6, 10e-3, 6.0, ramp="sleeper")
