"""The numbers a transition is judged by, on settlement patterns whose figures are known
in closed form: a plateau, a linear ramp and a slab; a bridge between two embankments."""

import numpy as np
import pytest

from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.evaluation.quality import sr_profile
from tracktransition.evaluation.transition import (
    differential_settlement,
    differential_settlement_history,
    largest_at,
    settlement_gradient,
    sr_location,
    structure_boundaries,
    transition_figures,
)
from tracktransition.longterm.loop import LongTermResult

S_FAR, S_RAMP_END = 3e-3, 1e-3  # [m]
X_PLATEAU, X_RAMP = 30.0, 48.0  # the ramp from the plateau's end to the last sleeper [m]


def _embankment_then_slab():
    """Sleepers every 0.6 m up to 48 m, then slab seats every 0.65 m: a plateau of
    3 mm to 30 m, a linear ramp to 1 mm at 48 m, the slab unsettled."""
    xo = np.arange(0.0, X_RAMP + 1e-9, 0.6)
    xs = X_RAMP + 0.65 * np.arange(1, 40)
    x = np.concatenate([xo, xs])
    ramp = S_FAR + (S_RAMP_END - S_FAR) * (xo - X_PLATEAU) / (X_RAMP - X_PLATEAU)
    s = np.concatenate([np.where(xo <= X_PLATEAU, S_FAR, ramp), np.zeros(len(xs))])
    return x, s, x <= X_RAMP + 1e-9


def test_the_boundaries_are_where_settling_seats_meet_the_structure():
    assert structure_boundaries(np.array([1, 1, 0, 0, 1], bool)) == [(1, 2), (4, 3)]
    assert structure_boundaries(np.ones(5, bool)) == []


def test_differential_settlement_is_the_far_open_track_minus_the_structure():
    x, s, settles = _embankment_then_slab()
    d, at = differential_settlement(x, s, settles)
    assert d == pytest.approx(S_FAR - 0.0, abs=1e-15)
    assert at == pytest.approx(X_RAMP + 0.65 / 2)
    # the same track the other way round: the same figure, at the same boundary
    d2, at2 = differential_settlement(-x[::-1], s[::-1], settles[::-1])
    assert d2 == pytest.approx(d) and at2 == pytest.approx(-at)


def test_the_largest_gradient_is_the_step_onto_the_slab_not_the_ramp():
    x, s, _ = _embankment_then_slab()
    g, at = settlement_gradient(x, s)
    ramp = (S_FAR - S_RAMP_END) / (X_RAMP - X_PLATEAU)  # [m/m]
    step = S_RAMP_END / 0.65
    assert step > ramp
    assert g == pytest.approx(step) and at == pytest.approx(X_RAMP + 0.325)
    # without the step (the ramp reaching 0 at the last sleeper) the ramp is the figure
    s2 = np.where(
        x <= X_PLATEAU, S_FAR, np.clip(S_FAR * (X_RAMP - x) / (X_RAMP - X_PLATEAU), 0, None)
    )
    assert settlement_gradient(x, s2)[0] == pytest.approx(S_FAR / (X_RAMP - X_PLATEAU))


def test_a_bridge_between_two_embankments_gives_the_larger_side():
    x = np.arange(0.0, 60.0, 0.5)
    settles = (x < 20) | (x > 40)
    s = np.where(x < 20, 2e-3, np.where(x > 40, 5e-3, 0.2e-3))  # ballast on the deck settles a bit
    d, at = differential_settlement(x, s, settles)
    assert d == pytest.approx(5e-3 - 0.2e-3)
    assert at == pytest.approx(40.25)


def test_no_boundary_no_differential_settlement():
    x = np.arange(10.0)
    assert differential_settlement(x, np.ones(10), np.ones(10, bool)) is None
    assert differential_settlement(x, np.zeros(10), np.zeros(10, bool)) is None


def test_the_largest_sr_value_lies_midway_between_its_two_extremes():
    x = np.arange(0.0, 40.0, 0.5)
    m = np.zeros_like(x)
    m[x == 10.0], m[x == 13.0] = 1e-3, -0.5e-3
    m[:4] = m[-4:] = np.nan  # where the chord does not reach
    ok = np.isfinite(m)
    assert sr_profile(x[ok], m[ok]).max() == pytest.approx(1.5e-3)
    assert sr_location(x, m) == pytest.approx(11.5)
    assert sr_location(x, np.zeros_like(x)) is None


def test_positions_of_the_largest_value():
    x = np.array([1.0, 2.0, 3.0])
    assert largest_at(x, [0.0, np.nan, 2.0]) == 3.0
    assert largest_at(x, np.zeros(3)) is None and largest_at(x, np.full(3, np.nan)) is None


def test_the_history_is_the_figure_of_each_state():
    x, s, settles = _embankment_then_slab()
    diff, grad = differential_settlement_history(x, [0 * s, 0.5 * s, s], settles)
    assert diff == pytest.approx([0.0, 0.5 * S_FAR, S_FAR])
    assert grad == pytest.approx([0.0, 0.5 * S_RAMP_END / 0.65, S_RAMP_END / 0.65])


def test_a_long_term_summary_carries_the_figures_in_mm_and_m():
    x, s, settles = _embankment_then_slab()
    gap = np.where(np.isclose(x, X_RAMP), 0.4e-3, 0.0)
    force = np.where(np.isclose(x, X_RAMP + 0.65), 120e3, 100e3)
    versine = np.zeros_like(x)
    res = LongTermResult(
        case="c",
        seat_number=np.arange(1, len(x) + 1),
        seat_x=x,
        traffic=[0.0, 1e5],
        max_sr=[0.0, 1e-3],
        max_settlement=[0.0, S_FAR],
        max_gap=[0.0, 0.4e-3],
        unsupported=[0, 1],
        dynamic_factor=[0.0] * 2,
        cv=[0.0] * 2,
        settlement=[0 * s, s],
        gap=[0 * gap, gap],
        force=[force, force],
        versine=[versine, versine],
        settles=settles,
        thresholds=sr_thresholds(300 / 3.6),
    )
    sm = res.summary()
    assert sm.differential_settlement_mm == pytest.approx(3.0)
    assert sm.max_settlement_gradient_mm_per_m == pytest.approx(1.0 / 0.65)
    assert sm.max_gap_at_m == pytest.approx(X_RAMP)
    assert sm.max_wrc_force_kN == pytest.approx(120.0)
    assert sm.max_wrc_force_at_m == pytest.approx(X_RAMP + 0.65)
    assert sm.max_sr_at_m is None and sm.years is None
    assert sm.max_settlement_mm == pytest.approx(3.0)  # beside it, unchanged
    figs = transition_figures(x, s, None, gap, versine, force)
    assert figs["differential_settlement_mm"] is None  # without knowing what settles


def test_traffic_in_years_at_a_rate():
    thr = sr_thresholds(300 / 3.6)
    res = LongTermResult(
        case="c",
        seat_number=np.arange(1, 4),
        seat_x=np.zeros(3),
        traffic=[0.0, 1e6, 2e6],
        max_sr=[0.0, 0.5 * thr["SR_A"], 1.2 * thr["SR_A"]],
        max_settlement=[0.0] * 3,
        max_gap=[0.0] * 3,
        unsupported=[0] * 3,
        dynamic_factor=[0.0] * 3,
        cv=[0.0] * 3,
        thresholds=thr,
    )
    rate = 1e6  # [axle loads/year]
    sm = res.summary(traffic_rate=rate)
    assert sm.years == pytest.approx(2.0)
    assert sm.traffic_rate_mgt_per_year == pytest.approx(19.5)
    assert sm.SR_A_exceeded_at_years == pytest.approx(sm.SR_A_exceeded_at_axle_loads / rate)
    assert sm.SR_lim_exceeded_at_years is None
