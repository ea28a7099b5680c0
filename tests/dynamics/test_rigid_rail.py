"""The vehicle on a rigid rail: a wheel on its Hertz spring meeting a kink of the rail
top takes dF = sqrt(k_H m) dv (the classical P1 limit of a rigid rail)."""

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.rigid_rail import rigid_rail_run
from tracktransition.studies.spec import expand
from tracktransition.vehicle.model import VehicleModel, build_vehicle


def one_wheel(mass, load, g):
    """A wheel of ``mass`` carrying ``load`` in total (its own weight included)."""
    return VehicleModel("wheel", ("z",), np.array([[mass]]), np.zeros((1, 1)),
                        np.zeros((1, 1)), np.array([load]), np.ones((1, 1)), np.zeros(1), g,
                        load, mass)  # fmt: skip


def test_kink_force_is_the_rigid_rail_impedance_times_the_velocity_change():
    p_car = build_vehicle(tt.load_vehicle("P"))
    q, g, m = p_car.static_wheel_load, p_car.hertz_g, p_car.wheel_mass
    speed, slope = 300 / 3.6, 2.5e-5  # the rail top rises by 0.025 mm per m after x = 5 m
    x = np.array([-10.0, 5.0, 60.0])
    eta = -slope * np.clip(x - 5.0, 0.0, None)
    run = rigid_rail_run(one_wheel(m, q, g), speed, (x, eta), 0.0, 8.0, time_step=2e-5)
    k_h = 1.5 * q ** (1 / 3) / g  # eq. (38) linearised at Q
    df = np.sqrt(k_h * m) * speed * slope
    assert run.force.max() - q == pytest.approx(df, rel=0.02)
    # level rail before the kink: the static load, undisturbed
    before = run.wheel_x[:, 0] < 4.9
    np.testing.assert_allclose(run.force[before], q, rtol=1e-6)


def test_level_rigid_rail_keeps_the_vehicle_at_rest():
    p_car = build_vehicle(tt.load_vehicle("P"))
    run = rigid_rail_run(p_car, 300 / 3.6, (np.array([-100.0, 100.0]), np.zeros(2)), 0.0, 5.0)
    assert abs(run.dynamic_factor_percent) < 1e-6


def test_minimum_length_study_accepts_the_rigid_ramp():
    cases = expand({"name": "rigid", "kind": "minimum-length",
                        "designs": ["ideal-transition"], "vehicles": ["P"], "speeds": [300],
                        "directions": ["S"], "settlement_differences": ["10 mm"],
                        "ramps": ["rigid"]})  # fmt: skip
    assert [dict(c.extra)["ramp"] for c in cases] == ["rigid"]
