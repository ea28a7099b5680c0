"""Tamping on the EN 13848 D1 level: a policy with a D1 trigger (or a D1 SD trigger, on
the level's standard deviation) tamps at a state when and only when the largest D1 defect
(standard deviation) of its loaded level reaches the trigger; a trigger the track starts
above, or on a track too short for the filter, is refused; a D1 trigger needs the user's
limits; an SR policy's checkpoint key is that of before. The D1 SD trigger's own rules
are tests/longterm/test_maintenance_d1_sd.py's."""

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.evaluation.en13848 import SpeedClass, largest_defect, largest_sd
from tracktransition.inputs import design_from_dict, load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.loop import MaintenanceError, _policy_key
from tracktransition.longterm.maintenance import (
    MaintenanceEvent,
    MaintenancePolicy,
    events_from_arrays,
    events_to_arrays,
    policy_from_text,
)

SPEED = 300 / 3.6
#: A short transition whose standard deviation grows with the settlement (61 m of design).
SHORT = Path(__file__).parents[1] / "data" / "short-transition.toml"


@dataclass(frozen=True)
class Level:
    """A trigger on the D1 level: the policy's field, the events' reason, the level's
    largest figure, the design, and per rule (traffic, where the trigger is taken from
    the plain run's history) [axle loads]: the controlled rule brackets the crossing
    (retried train runs), the literal rule tamps at the first state at or above the
    trigger."""

    field: str
    reason: str
    figure: Callable
    design: str | Path
    cases: dict

    def largest(self, res) -> np.ndarray:
        """The largest figure of each state of a long-term run [m]."""
        return np.array([self.figure(res.seat_x, lv) for lv in res.level])


LEVELS = {
    "D1": Level("d1_trigger", "D1", largest_defect, "benchmark",
                {"literal": (3e4, 1e4), "controlled": (1.5e5, 0.7e5)}),
    "D1_SD": Level("d1_sd_trigger", "D1_SD", largest_sd, SHORT,
                   {"literal": (6e3, 2e3), "controlled": (5e3, 2e3)}),
}  # fmt: skip


def _run(design, policy, traffic, rule="controlled"):
    # a loose tolerance: few train runs, the tamping is what is tested
    opt = LongTermOptions(
        traffic_axles=traffic, tolerance=0.2e-3, delta_s=0.5e-3, reevaluation=rule
    )
    return run_longterm(design, load_vehicle("P"), SPEED, "S", opt, maintenance=policy)


@pytest.mark.parametrize(
    ("level", "rule"),
    [
        pytest.param("D1", "literal", marks=pytest.mark.slow),  # two long-term runs (> 10 s)
        pytest.param("D1", "controlled", marks=pytest.mark.slow),
        ("D1_SD", "literal"),  # train runs of a second
        pytest.param("D1_SD", "controlled", marks=pytest.mark.slow),  # ~13 s
    ],
)
def test_a_d1_trigger_tamps_when_and_only_when_the_level_reaches_it(level, rule):
    lv = LEVELS[level]
    design = load_design(lv.design)
    traffic, taken_at = lv.cases[rule]
    plain = _run(design, MaintenancePolicy(), traffic, rule)
    fig = lv.largest(plain)
    assert fig[-1] > fig[0]  # the defect (standard deviation) grows with the settlement
    trig = float(np.interp(taken_at, plain.traffic, fig))
    res = _run(design, MaintenancePolicy(**{lv.field: trig}), traffic, rule)
    assert res.events, "the level passed the trigger in the plain run, so it must tamp"
    fig = lv.largest(res)
    at = {e.axle_loads for e in res.events}
    # every state but the last (the life is over there) is tamped iff it reaches the
    # trigger: the state after tamping follows at the same traffic
    for i, (t, d) in enumerate(zip(res.traffic[:-1], fig[:-1], strict=True)):
        tamped_next = res.traffic[i + 1] == t
        assert tamped_next == (d >= trig), (t, d, trig)
        assert tamped_next == (t in at and not (i > 0 and res.traffic[i - 1] == t))
    for e in res.events:
        assert e.reason == lv.reason and e.trigger == trig
        i = res.traffic.index(e.axle_loads)
        assert fig[i] >= trig > fig[i + 1]
        assert e.sr_before == res.max_sr[i]


@pytest.mark.parametrize(("level", "traffic", "rule"),
                         [("D1", 1e5, "controlled"), ("D1_SD", 1e4, "literal")])  # fmt: skip
def test_a_d1_trigger_the_track_starts_above_is_refused(level, traffic, rule):
    # the track's loaded level has D1 defects before any settlement (its stiffness steps)
    lv = LEVELS[level]
    with pytest.raises(MaintenanceError, match=rf"maintenance\.{lv.field}: the track starts"):
        _run(load_design(lv.design), MaintenancePolicy(**{lv.field: 1e-6}), traffic, rule)


@pytest.mark.parametrize(("level", "traffic", "rule"),
                         [("D1", 1e5, "controlled"), ("D1_SD", 1e4, "literal")])  # fmt: skip
def test_a_d1_trigger_on_a_track_too_short_for_the_filter_is_refused(level, traffic, rule):
    short = design_from_dict(
        {
            "name": "short",
            "boundary_seats": 20,
            "sections": [{"type": "ballasted", "length": "30 m", "pad": {"stiffness": "65 kN/mm"}}],
        }
    )
    field = LEVELS[level].field
    with pytest.raises(MaintenanceError, match=rf"maintenance\.{field}: .* too short"):
        _run(short, MaintenancePolicy(**{field: 1e-3}), traffic, rule)


def test_a_d1_trigger_names_its_limit_and_needs_limits():
    limits = SpeedClass(max_speed=100.0, alert=4e-3, intervention=6e-3, immediate_action=8e-3)
    p = policy_from_text("D1_intervention", limits=limits)
    assert p.d1_trigger == 6e-3 and p.trigger is None and p.active
    both = policy_from_text("SR_100 + D1_alert", limits=limits)
    assert both.trigger == "SR_100" and both.d1_trigger == 4e-3
    with pytest.raises(InputError, match="D1_intervention needs the EN 13848-5 limits"):
        policy_from_text("D1_intervention")
    with pytest.raises(InputError, match="more than one trigger"):
        policy_from_text("SR_100 + SR_A")
    with pytest.raises(InputError, match=r"maintenance\.d1_trigger"):
        policy_from_text("D1_intervention", limits=SpeedClass(100.0, 0.2, 0.3, 0.4))  # 0.3 m
    assert MaintenancePolicy(d1_trigger="6 mm").d1_trigger == pytest.approx(6e-3)


def test_an_sr_policys_key_and_events_are_those_of_before():
    p = MaintenancePolicy(trigger="SR_100")
    before = {"__type__", "trigger", "interval", "start", "end", "extra_settlement"}
    assert set(_policy_key(p)) == before  # the fields hashed before the D1 trigger
    assert _policy_key(MaintenancePolicy(d1_trigger=5e-3))["d1_trigger"] == 5e-3
    # an event of each reason through the checkpoint's arrays: reasons 0 and 1 as before
    events = [
        MaintenanceEvent(
            1.0, r, math.nan if r == "interval" else 3e-3, 4e-3, 1e-3, 5e-3, 0.0, 10.0, 10, 6.0
        )
        for r in ("interval", "trigger", "D1")
    ]
    arrays = events_to_arrays(events)
    assert list(arrays["reason"]) == [0.0, 1.0, 2.0]
    assert [e.reason for e in events_from_arrays(arrays)] == ["interval", "trigger", "D1"]
