"""A dipped joint (geometry.defects) in a train run against Jenkins et al.'s closed forms
of :mod:`tracktransition.dynamics.impact`: P1, the wheel on the rail's effective mass
(a few hundred hertz), and P2, wheel and track moving together on the track's stiffness
(a few tens of hertz), read from the force low-passed at 100 Hz.

Slow-marked: each run needs a time step of 0.05 ms to resolve P1.
"""

import pytest
from scipy.signal import butter, filtfilt
from test_kink_impact import UNIFORM  # the uniform ballasted track of that test

from tracktransition.dynamics.impact import kink_impedance
from tracktransition.dynamics.run import PassOptions, PassScenario, run_pass
from tracktransition.geometry.defects import RailDip, with_dips
from tracktransition.inputs import design_from_dict, load_vehicle
from tracktransition.track.assembly import build_track

pytestmark = pytest.mark.slow

#: Low-pass cut-off that keeps P2 (tens of hertz) and removes P1 (hundreds) [Hz].
P2_CUT_OFF = 100.0


@pytest.fixture(scope="module")
def track():
    d = design_from_dict(UNIFORM)
    lay = build_track(d).layout
    xs = lay.x[lay.in_design]
    return d, lay, 0.5 * (xs.min() + xs.max()) + 0.3  # the joint midway between two seats


def _forces(track, speed: float, angle: float) -> tuple[float, float]:
    """(P1, P2) of the leading wheel over a dip of total angle ``angle`` [N]."""
    d, lay, x0 = track
    irr = with_dips(None, (RailDip(x0, angle),), lay.x[0], lay.x[-1])
    options = PassOptions(time_step=0.05e-3)
    r = run_pass(PassScenario(d, load_vehicle("P"), speed, "B", irregularity=irr), options)
    f = r.force[:, 0]
    b, a = butter(2, P2_CUT_OFF * 2 * (r.time[1] - r.time[0]))
    return float(f.max()), float(filtfilt(b, a, f).max())


@pytest.mark.parametrize("speed_kmh, angle", [(160, 10e-3), (100, 10e-3)])
def test_a_dipped_joint_gives_jenkins_p1_and_p2(track, speed_kmh, angle):
    z = kink_impedance(track[0], load_vehicle("P"))
    speed = speed_kmh / 3.6
    p1, p2 = _forces(track, speed, angle)
    # P1: the wheel against the rail's effective mass over 1/beta, within 10 %
    assert p1 == pytest.approx(z.wheel_load + z.p1 * angle * speed, rel=0.10)
    # P2: Jenkins' formula, an empirical fit itself, within 12 % of the force
    assert p2 == pytest.approx(z.p2_force(angle, speed), rel=0.12)
    assert z.wheel_load < p2 < p1  # the later force is the lower one


def test_p2_grows_with_angle_times_speed(track):
    q = load_vehicle("P").wheel_load(track[0].gravity)
    small = _forces(track, 160 / 3.6, 5e-3)[1] - q
    large = _forces(track, 160 / 3.6, 10e-3)[1] - q
    assert large == pytest.approx(2 * small, rel=0.10)
