"""A kink in the rail's top against the classical P1 force (``dynamics.impact``).

This is what §6.8's minimum lengths rest on (docs/validation.md, "Table 6-10 as a
velocity criterion").
"""

import tomllib

import numpy as np
import pytest

from tracktransition.dynamics.impact import kink_impedance
from tracktransition.dynamics.run import PassScenario, run_pass
from tracktransition.inputs import design_from_dict, load_vehicle
from tracktransition.track.assembly import build_track

UNIFORM = tomllib.loads("""
name = "uniform"
rail = "60E1"
boundary_seats = 20
[[sections]]
type = "ballasted"
name = "ballasted track"
length = "72 m"
seat_spacing = "0.6 m"
pad = { stiffness = "65 kN/mm", damping = "75 kN*s/m" }
subgrade = { bedding_modulus = "0.1 N/mm^3" }
""")


@pytest.fixture(scope="module")
def track():
    d = design_from_dict(UNIFORM)
    system = build_track(d)
    lay = system.layout
    design_x = lay.x[lay.in_design]
    x_kink = 0.5 * (design_x.min() + design_x.max()) + 0.3  # midway between two seats
    return d, system, x_kink


def _max_force(track, speed, alpha):
    """Largest wheel-rail force [N] over a ramp going down at alpha that ends in a kink."""
    d, system, xk = track
    lay = system.layout
    x = np.union1d(np.arange(lay.x[0] - 100, lay.x[-1] + 100, 0.02), [xk - 30, xk])
    eta = alpha * np.clip(x - (xk - 30), 0.0, 30.0)  # downwards positive
    r = run_pass(PassScenario(d, load_vehicle("P"), speed, "B", irregularity=(x, eta)))
    return float(r.force[r.evaluated].max())


def test_force_at_a_kink_grows_with_the_velocity_change_alone(track):
    f0 = _max_force(track, 300 / 3.6, 0.0)
    df1 = _max_force(track, 300 / 3.6, 1e-3) - f0
    df2 = _max_force(track, 300 / 3.6, 2e-3) - f0
    df_slow = _max_force(track, 150 / 3.6, 2e-3) - _max_force(track, 150 / 3.6, 0.0)
    assert df2 == pytest.approx(2 * df1, rel=0.10)  # linear in alpha
    assert df_slow == pytest.approx(df1, rel=0.15)  # alpha V, not V, counts


def test_force_at_a_kink_is_the_p1_force(track):
    z = kink_impedance(track[0], load_vehicle("P"))  # at the middle seat
    speed, alpha = 300 / 3.6, 1e-3
    df = _max_force(track, speed, alpha) - _max_force(track, speed, 0.0)
    assert df == pytest.approx(z.p1 * alpha * speed, rel=0.20)
    # far from a wheel striking a rigid rail, which would give about five times more
    assert df < 0.4 * z.rigid_rail * alpha * speed
