"""Train runs: start in equilibrium, outputs, directions, bad input."""

import numpy as np
import pytest

from tracktransition.dynamics.run import (
    PassInputError,
    PassOptions,
    PassScenario,
    case_name,
    run_pass,
)
from tracktransition.inputs import load_design, load_vehicle


@pytest.fixture(scope="module")
def run_p300():
    return run_pass(PassScenario(load_design("no-intervention"), load_vehicle("P"), 300 / 3.6, "B"))


def test_start_transient_stays_within_the_margin(run_p300):
    # Static equilibrium at the start leaves only the small transient of setting the
    # wheels in motion over the discrete supports; outside the margin the force on
    # uniform track is the sleeper-passing ripple.
    r = run_p300
    dev = np.abs(r.force / r.static_wheel_load - 1)
    assert dev[r.evaluated & (r.wheel_x < 60.0)].max() < 0.012
    assert dev[r.evaluated & (r.wheel_x > 30.0) & (r.wheel_x < 60.0)].max() < 0.008


def test_names_follow_table_5_1(run_p300):
    assert run_p300.case == "P-300-B-N"
    assert case_name(load_design("standard"), load_vehicle("G"), 160 / 3.6, "S") == "G-160-S-S"


def test_wheels_move_in_the_travel_direction():
    r = run_pass(PassScenario(load_design("no-intervention"), load_vehicle("P"), 300 / 3.6, "S"))
    assert np.all(np.diff(r.wheel_x[:, 0]) < 0)
    assert r.wheel_x[0, 0] < r.wheel_x[0, 3]  # the leading wheel is ahead, towards -x


def test_peak_sleeper_forces_one_cycle_per_axle(run_p300):
    r = run_p300
    mid = (r.seat_number > 40) & (r.seat_number < 140)
    peak = r.peak_contact_force[mid]
    assert peak.shape[1] == 4
    # each axle loads each sleeper well above its self-weight share
    assert np.all(peak > 5 * r.static_contact_force[mid][:, None])
    # ...and well below the wheel load (the rail spreads it)
    assert np.all(peak < 0.6 * r.static_wheel_load)


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"speed": 0.0}, "speed"),
        ({"speed": -3.0}, "speed"),
        ({"direction": "X"}, "direction"),
    ],
)
def test_bad_scenarios(kw, words):
    args = (
        dict(design=load_design("standard"), vehicle=load_vehicle("P"), speed=50.0, direction="B")
        | kw
    )
    with pytest.raises(PassInputError, match=words):
        PassScenario(**args)


def test_vehicle_longer_than_the_track():
    from tracktransition.inputs import design_from_dict

    short = design_from_dict(
        {"sections": [{"type": "ballasted", "length": "12 m", "pad": {"stiffness": "65 kN/mm"}}]}
    )
    with pytest.raises(PassInputError, match="longer than the track"):
        run_pass(PassScenario(short, load_vehicle("P"), 50.0, "B"))


def test_time_step_above_the_stability_limit():
    with pytest.raises(PassInputError, match="stability limit"):
        run_pass(
            PassScenario(load_design("step-20-200"), load_vehicle("SIMPACK-coach"), 50.0, "B"),
            PassOptions(algorithm="zhai", time_step=1e-3),
        )


def test_wheels_start_in_equilibrium_with_the_hertz_compression():
    # after the first step the wheel forces are still the static wheel load: the wheels
    # were placed at rail level + eta + G P^(2/3) (eqs. 37-38)
    r = run_pass(
        PassScenario(load_design("step-20-200"), load_vehicle("SIMPACK-coach"), 50.0, "B"),
        PassOptions(time_step=1e-5, chunk=10),
        progress=None,
    )
    assert r.force[0] == pytest.approx([95e3, 95e3], rel=2e-3)


def test_result_does_not_depend_on_the_kernel_chunks(monkeypatch):
    """The kernel keeps no stale per-step scratch between steps: a velocity left from an
    earlier step once reached the damping of a gap element outside the solved range
    and made L123_U2 diverge after its first settlement increment."""
    import tracktransition.longterm.loop as lt

    seen = []
    real = lt.run_pass
    monkeypatch.setattr(lt, "run_pass", lambda sc, *a, **kw: seen.append(sc) or real(sc, *a, **kw))
    lt.run_longterm(
        load_design("L123_U2"),
        load_vehicle("P"),
        300 / 3.6,
        "S",
        lt.LongTermOptions(traffic_axles=8),
    )
    sc = seen[1]  # the track after one pass of settlement
    assert sc.settlement.max() > 1e-4
    a = run_pass(sc, PassOptions(chunk=1))
    b = run_pass(sc, PassOptions(chunk=4000))
    np.testing.assert_allclose(a.force, b.force, rtol=0, atol=1e-6)
