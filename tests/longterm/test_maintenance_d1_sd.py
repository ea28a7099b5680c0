"""Tamping on the standard deviation of the EN 13848 D1 level (``D1_SD_*``), on a short
transition (train runs of a second): a trigger at a state's own standard deviation tamps
there; the trigger needs the user's standard-deviation limit; one still reached after
tamping is refused; policies without it keep their checkpoint key. That it tamps when
and only when the standard deviation reaches it, and the refusals it shares with the D1
trigger, are tests/longterm/test_maintenance_d1.py's."""

import math
from pathlib import Path

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.evaluation.en13848 import SpeedClass, largest_sd
from tracktransition.inputs import load_design, load_vehicle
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

#: A short transition: 61 m of design (the D1 filter needs 50 m), soft ballasted track
#: before slab track; its standard deviation grows with the settlement.
SHORT = Path(__file__).parents[1] / "data" / "short-transition.toml"


@pytest.fixture(scope="module")
def design():
    return load_design(SHORT)


def _run(design, policy, traffic, rule="literal"):
    opt = LongTermOptions(
        traffic_axles=traffic, tolerance=0.2e-3, delta_s=0.5e-3, reevaluation=rule
    )
    return run_longterm(design, load_vehicle("P"), SPEED, "S", opt, maintenance=policy)


def _sd(res) -> np.ndarray:
    return np.array([largest_sd(res.seat_x, lv) for lv in res.level])


def test_equality_counts(design):
    # the trigger at a state's own SD: that state is tamped
    plain = _run(design, MaintenancePolicy(), 2e3)
    sd = _sd(plain)
    res = _run(design, MaintenancePolicy(d1_sd_trigger=float(sd[-2])), 2e3)
    assert res.events[0].axle_loads == plain.traffic[-2]


def test_a_d1_sd_trigger_names_its_limit_and_needs_it():
    limits = SpeedClass(100.0, 4e-3, 6e-3, 8e-3, sd_alert=1e-3, sd_intervention=1.5e-3)
    p = policy_from_text("D1_SD_intervention", limits=limits)
    assert p.d1_sd_trigger == 1.5e-3 and p.d1_trigger is None and p.trigger is None and p.active
    both = policy_from_text("SR_100 + D1_SD_alert + D1_intervention", limits=limits)
    assert (both.trigger, both.d1_sd_trigger, both.d1_trigger) == ("SR_100", 1e-3, 6e-3)
    with pytest.raises(InputError, match="D1_SD_alert needs the limits of the D1 standard"):
        policy_from_text("D1_SD_alert")
    with pytest.raises(InputError, match="D1_SD_immediate_action needs sd_immediate_action"):
        policy_from_text("D1_SD_immediate_action", limits=limits)
    with pytest.raises(InputError, match="'D1_SD_often': a D1 SD trigger is one of"):
        policy_from_text("D1_SD_often", limits=limits)
    with pytest.raises(InputError, match="more than one d1 sd trigger"):
        policy_from_text("D1_SD_alert + D1_SD_intervention", limits=limits)
    assert MaintenancePolicy(d1_sd_trigger="1 mm").d1_sd_trigger == pytest.approx(1e-3)


def test_a_d1_sd_trigger_still_reached_after_tamping_is_refused(design):
    # a trigger just above the start's SD, the tamping only over the first metres: the
    # settled rest keeps the SD above it
    sd0 = _sd(_run(design, MaintenancePolicy(), 1.0))[0]
    pol = MaintenancePolicy(d1_sd_trigger=1.05 * sd0, start=-1.0, end=2.0)
    with pytest.raises(MaintenanceError, match="still at or above the D1 SD trigger"):
        _run(design, pol, 3e4)


def test_keys_and_events_of_policies_without_it_are_those_of_before():
    before = {"__type__", "trigger", "interval", "start", "end", "extra_settlement"}
    assert set(_policy_key(MaintenancePolicy(trigger="SR_100"))) == before
    assert set(_policy_key(MaintenancePolicy(d1_trigger=5e-3))) == before | {"d1_trigger"}
    assert _policy_key(MaintenancePolicy(d1_sd_trigger=1e-3))["d1_sd_trigger"] == 1e-3
    events = [
        MaintenanceEvent(1.0, r, 3e-3, 4e-3, 1e-3, 5e-3, 0.0, 10.0, 10, 6.0)
        for r in ("interval", "trigger", "D1", "D1_SD")
    ]
    arrays = events_to_arrays(events)
    assert list(arrays["reason"]) == [0.0, 1.0, 2.0, 3.0]  # the codes of before kept
    assert [e.reason for e in events_from_arrays(arrays)] == ["interval", "trigger", "D1", "D1_SD"]
    assert not math.isnan(events[-1].trigger)


def test_a_crossing_that_one_more_pass_cannot_bracket_ends(design):
    # the SD reaches the trigger within a step the controlled rule cannot cut finer to
    # whole passes (it asked for the same three passes again, without end): it is taken
    plain = _run(design, MaintenancePolicy(), 3e3, "controlled")
    trig = float(np.interp(1e3, plain.traffic, _sd(plain)))
    res = _run(design, MaintenancePolicy(d1_sd_trigger=trig), 3e3, "controlled")
    assert res.traffic[-1] == 3e3 and res.events
    assert all(e.reason == "D1_SD" for e in res.events)
