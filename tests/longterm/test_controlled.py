"""The controlled re-evaluation rule: its parts on closed forms, and the whole against a
converged literal run (slow)."""

import math
import os

import numpy as np
import pytest

from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.controlled import BRACKET, TRUST, ControlledRule, passes_until
from tracktransition.settlement import VarandasLaw


class _Power:
    """Increments a_i k^0.5: the passes until the largest reaches d are (d / a_max)^2."""

    subsets = True

    def __init__(self, a):
        self.a = np.asarray(a, float)

    def increments(self, k, rows=None):
        a = self.a if rows is None else self.a[rows]
        return a * math.sqrt(k)


@pytest.mark.parametrize("guess", [1, 50, 10_000, 10**7])
def test_passes_until_finds_the_closed_form_root(guess):
    block = _Power([1e-6, 3e-6, 2e-6])
    k = passes_until(block, 0.3e-3, 10**8, guess)
    exact = (0.3e-3 / 3e-6) ** 2  # 10 000 passes
    assert exact <= k <= exact * 1.001 + 1
    assert passes_until(block, 0.3e-3, 5000, guess) == 5000  # the traffic ends first
    assert passes_until(_Power([1.0]), 1e-3, 10**6) == 1  # one pass already overshoots


def _rule(n=3, **kw):
    jac = -np.eye(n) * 2e7 + np.eye(n, k=1) * 1e7 + np.eye(n, k=-1) * 1e7
    opts = dict(tolerance=0.02e-3, substep=0.02e-3, max_step=2e-3, min_step=0.2e-3)
    return ControlledRule(law=VarandasLaw(), jac=jac, **(opts | kw))


def test_carried_loads_follow_the_sensitivity_and_are_trusted_only_nearby():
    rule = _rule()
    base = np.full((3, 2), 60e3)
    s0 = np.zeros(3)
    s = np.array([0.0, 1e-4, 0.0])  # the middle sleeper settles 0.1 mm
    loads = rule.carried(base, s0, s)
    np.testing.assert_allclose(loads[:, 0], [61e3, 58e3, 61e3])
    assert not rule.clipped
    far = rule.carried(base, s0, np.array([0.0, 5e-3, 0.0]))  # 100 kN of change: cut
    assert rule.clipped and far[1, 0] == pytest.approx(60e3 * (1 - TRUST))


def test_the_step_follows_the_error_within_its_limits():
    rule = _rule()
    assert rule.next_step(0.5e-3, 0.02e-3 / 4, True) == pytest.approx(0.75e-3)  # growth cap
    assert rule.next_step(0.5e-3, 0.02e-3, True) == pytest.approx(0.45e-3)
    assert rule.next_step(0.5e-3, 0.08e-3, False) == pytest.approx(0.225e-3)
    assert rule.next_step(0.3e-3, 1.0, False) == pytest.approx(0.2e-3)  # never below min
    assert rule.next_step(1.9e-3, 0.0, True) == pytest.approx(2e-3)  # never above max


def test_threshold_crossings_are_bracketed_closely():
    rule, thr = _rule(), {"SR_A": 2e-3, "SR_lim": 9e-3}
    # crossing SR_A halfway through a wide step: end the retry just before it
    stop = rule.bracket(thr, 1e5, 1.5e-3, 3e5, 2.5e-3)
    assert stop == pytest.approx(0.995 * 2e5)
    # the start is already close: end the retry within BRACKET after it
    assert rule.bracket(thr, 1.99e5, 1.99e-3, 3e5, 2.5e-3) == pytest.approx((1 + BRACKET) * 1.99e5)
    # a narrow step, or no crossing: keep it
    assert rule.bracket(thr, 1.99e5, 1.99e-3, 2.02e5, 2.01e-3) is None
    assert rule.bracket(thr, 1e5, 2.1e-3, 3e5, 2.5e-3) is None


#: The literal runs at 0.05 mm to 80 MGT are the slow suite's longest (about 90 s of CPU
#: for the benchmark, minutes for L123_U2): run them with TRACKTRANSITION_LONG=1. The
#: validation document's re-evaluation table (scripts/run_reevaluation.py) holds both
#: designs' comparison, and the default run's
#: test_loop.py::test_controlled_rule_fewer_runs_close_to_a_fine_literal_run the same
#: check on a shorter history.
_LONG = pytest.mark.skipif(
    not os.environ.get("TRACKTRANSITION_LONG"),
    reason="minutes of CPU: run with TRACKTRANSITION_LONG=1 (docs/validation.md holds it)",
)


@pytest.mark.slow
@_LONG
@pytest.mark.parametrize("design", ["benchmark", "L123_U2"])
def test_the_controlled_rule_keeps_the_bounds_of_a_converged_literal_run(design):
    """80 MGT, P-300-S, against the literal rule at 0.05 mm (converged to 0.01 % in the
    settlement, see docs/validation.md), with the bounds the rule was asked to keep."""
    d, v = load_design(design), load_vehicle("P")
    fine = LongTermOptions(reevaluation="literal", delta_s=0.05e-3)
    ref = run_longterm(d, v, 300 / 3.6, "S", fine).summary()
    res = run_longterm(d, v, 300 / 3.6, "S")
    ctl = res.summary()
    assert ctl.max_settlement_mm == pytest.approx(ref.max_settlement_mm, rel=0.01)
    assert ctl.max_gap_mm == pytest.approx(ref.max_gap_mm, abs=0.02)
    assert ctl.dynamic_factor_percent == pytest.approx(ref.dynamic_factor_percent, abs=0.3)
    assert ctl.cv_percent == pytest.approx(ref.cv_percent, abs=0.1)
    assert ctl.max_sr_mm == pytest.approx(ref.max_sr_mm, rel=0.02)
    assert res.reevaluations + res.rejected < ref.reevaluations / 5
