"""The key figures of a train run (§5.4): dynamic factor, loss factor, CV."""

import numpy as np
import pytest

from tracktransition.dynamics.run import PassScenario, run_pass
from tracktransition.evaluation.summaries import PassSummary, describe
from tracktransition.evaluation.wheel_rail import dynamic_factor_percent, pass_summary
from tracktransition.inputs import load_design, load_vehicle


@pytest.fixture(scope="module")
def run_p300():
    return run_pass(PassScenario(load_design("no-intervention"), load_vehicle("P"), 300 / 3.6, "B"))


def test_dynamic_factor_of_a_force_history():
    assert dynamic_factor_percent(np.array([90.0, 102.6, 95.0]), 100.0) == pytest.approx(2.6)


def test_summary_figures_agree(run_p300):
    s = pass_summary(run_p300)
    assert s.case == "P-300-B-N"
    f = run_p300.force[run_p300.evaluated]
    assert s.max_wrc_force_kN == pytest.approx(f.max() / 1e3)
    assert s.dynamic_factor_percent == pytest.approx(
        100 * (s.max_wrc_force_kN / s.static_wheel_load_kN - 1)
    )
    assert s.dynamic_loss_factor_percent == pytest.approx(
        100 * (1 - s.min_wrc_force_kN / s.static_wheel_load_kN)
    )
    assert s.cv_percent == pytest.approx(100 * f.std() / f.mean())
    assert 1 <= s.max_wheelset <= 4 and 1 <= s.min_wheelset <= 4


def test_every_figure_has_its_unit_in_its_name():
    assert describe(PassSummary, "dynamic_factor_percent")[0] == "%"
    assert describe(PassSummary, "max_wrc_force_kN")[0] == "kN"


def test_the_extremes_are_placed_in_x_on_the_design_track(run_p300):
    s = pass_summary(run_p300)
    r = run_p300
    force = np.where(r.evaluated, r.force, -np.inf)
    t, w = np.unravel_index(np.argmax(force), force.shape)
    assert s.max_wrc_force_at_m == r.wheel_x[t, w] and s.max_wheelset == w + 1
    assert r.seat_x[0] <= s.max_wrc_force_at_m <= r.seat_x[-1]
    assert r.seat_x[0] <= s.min_wrc_force_at_m <= r.seat_x[-1]
