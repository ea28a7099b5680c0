"""Tamping in the long-term loop: never changes nothing, tamping restores the level and
restarts the load history, an interrupted run resumes to the same result, a policy that
cannot work is refused."""

import numpy as np
import pytest

from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.loop import MaintenanceError
from tracktransition.longterm.maintenance import NEVER, MaintenancePolicy

SPEED = 300 / 3.6
TRAFFIC = 3e5


@pytest.fixture(scope="module")
def design():
    return load_design("benchmark")


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("P")


def _run(design, vehicle, policy=NEVER, traffic=TRAFFIC, **kw):
    # a loose tolerance: few train runs, the tamping is what is tested
    rule = {"tolerance": 0.2e-3, "delta_s": 0.5e-3} | kw.pop("opt", {})
    opt = LongTermOptions(traffic_axles=traffic, **rule)
    return run_longterm(design, vehicle, SPEED, "S", opt, maintenance=policy, **kw)


@pytest.fixture(scope="module")
def plain(design, vehicle):
    return _run(design, vehicle)


@pytest.fixture(scope="module")
def tamped(design, vehicle):
    return _run(design, vehicle, MaintenancePolicy(interval=1e5))


def test_never_is_the_long_term_run(design, vehicle, plain):
    again = _run(design, vehicle, MaintenancePolicy())
    assert again.traffic == plain.traffic
    np.testing.assert_array_equal(np.array(again.settlement), np.array(plain.settlement))
    assert again.dynamic_factor == plain.dynamic_factor
    assert again.events == []


def test_tamping_at_intervals_restores_the_level(tamped, plain):
    ev = tamped.events
    assert [e.reason for e in ev] == ["interval", "interval"]
    np.testing.assert_allclose([e.axle_loads for e in ev], [1e5, 2e5], atol=4)
    for e in ev:
        i = tamped.traffic.index(e.axle_loads)  # the state just before, then just after
        assert tamped.traffic[i + 1] == e.axle_loads
        before, after = tamped.settlement[i], tamped.settlement[i + 1]
        inside = (tamped.seat_x > e.start - 1e-9) & (tamped.seat_x <= e.end + 1e-9)
        assert before[inside].max() > 1e-4
        # the settlement difference over the tamped extent is zero right after it
        assert np.abs(after[inside]).max() == 0.0
        assert tamped.max_gap[i + 1] < tamped.max_gap[i]
        assert e.sr_after < e.sr_before
        assert e.sleepers == inside.sum() and e.length == pytest.approx(0.6 * e.sleepers, rel=0.05)
    # no settlement is lost outside the ballast: the ballastless track never settles
    assert tamped.traffic[-1] == pytest.approx(plain.traffic[-1], abs=4)


def test_tamping_restarts_the_load_history(tamped):
    """After tamping the fast initial settlement comes back: each cycle of the same
    traffic settles about as much as the first one did, much more than the first
    cycle's continuation would (Varandas: the rate falls with the cycles)."""
    t = np.array(tamped.traffic)
    s = np.array(tamped.max_settlement)
    first = np.interp(1e5 - 1, t[t < 1e5 + 1], s[t < 1e5 + 1])
    last = s[-1]
    assert last == pytest.approx(first, rel=0.1)


def test_partial_extent_tamps_only_there(design, vehicle):
    res = _run(design, vehicle, MaintenancePolicy(interval=1e5, start=30.0, end=60.0), 1.5e5)
    (e,) = res.events
    i = res.traffic.index(e.axle_loads)
    x = res.seat_x
    inside = (x > 30.0) & (x <= 60.0)
    outside = ~inside & (res.settlement[i] > 0)
    assert np.all(res.settlement[i + 1][inside] == 0.0)
    np.testing.assert_array_equal(res.settlement[i + 1][outside], res.settlement[i][outside])
    assert 30.0 < e.start and e.end <= 60.0


def test_a_trigger_in_mm_tamps_once_the_sr_exceeds_it(design, vehicle, plain):
    trig = float(np.interp(1e5, plain.traffic, plain.max_sr))
    res = _run(design, vehicle, MaintenancePolicy(trigger=trig), 1.5e5)
    assert res.events, "the SR passed the trigger in the plain run, so it must tamp"
    for e in res.events:
        assert e.reason == "trigger" and e.sr_before > trig > e.sr_after
        assert e.trigger == trig


def test_extra_settlement_after_tamping(design, vehicle):
    res = _run(design, vehicle, MaintenancePolicy(interval=1e5, extra_settlement=0.5e-3), 1.2e5)
    (e,) = res.events
    i = res.traffic.index(e.axle_loads)
    x = res.seat_x
    settles = res.settlement[i] > 0
    np.testing.assert_allclose(res.settlement[i + 1][settles], 0.5e-3)
    assert x[settles].size == e.sleepers


def test_an_interrupted_run_resumes_to_the_same_result(design, vehicle, tamped, tmp_path):
    store = NpzCheckpoint(tmp_path / "checkpoint.npz")
    policy = MaintenancePolicy(interval=1e5)
    part = _run(design, vehicle, policy, opt={"max_reevaluations": 6}, store=store)
    assert not part.completed and len(part.events) < 2
    done = _run(design, vehicle, policy, store=store, resume=True)
    assert done.completed
    assert done.traffic == tamped.traffic
    np.testing.assert_array_equal(np.array(done.settlement), np.array(tamped.settlement))
    assert [e.to_dict() for e in done.events] == [e.to_dict() for e in tamped.events]


def test_policies_that_cannot_work_are_refused(design, vehicle, plain):
    with pytest.raises(MaintenanceError, match="trigger"):
        _run(design, vehicle, MaintenancePolicy(trigger=0.5 * plain.max_sr[0]))
    with pytest.raises(MaintenanceError, match="no settling"):
        _run(design, vehicle, MaintenancePolicy(interval=1e5, start=140.0, end=148.0))
    with pytest.raises(MaintenanceError, match="stop_at"):
        _run(design, vehicle, MaintenancePolicy(trigger="SR_A"), opt={"stop_at": "SR_lim"})


def test_the_policy_validates_its_fields():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="trigger"):
        MaintenancePolicy(trigger="SR_B")
    with pytest.raises(ValidationError, match="end"):
        MaintenancePolicy(interval=1e5, start=10.0, end=5.0)
    with pytest.raises(ValidationError):
        MaintenancePolicy(interval=float("nan"))
    assert MaintenancePolicy(trigger="3 mm").trigger == pytest.approx(3e-3)
    assert not NEVER.active and MaintenancePolicy(interval=1.0).active


def test_glued_ballast_is_not_tamped(vehicle):
    d = load_design("standard")
    res = _run(d, vehicle, MaintenancePolicy(interval=5e4), 6e4)
    (e,) = res.events
    glued = (res.seat_x > 51.0) & (res.seat_x <= 96.0)  # glued over 45 m: never settles
    assert e.end <= 51.0 + 1e-9
    assert not np.any(np.array(res.settlement)[:, glued])
