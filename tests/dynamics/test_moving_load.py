"""A moving constant load on a long, densely and uniformly supported rail against the
steady-state solution of EI w'''' + m v^2 w'' - c v w' + k w = P delta (Fryba)."""

import numpy as np
import pytest

from tracktransition.dynamics.run import PassOptions, PassScenario, run_pass
from tracktransition.model.design import Design, Pad, Sleeper, SpringSupport
from tracktransition.static import self_weight_equilibrium
from tracktransition.track.assembly import build_track
from tracktransition.track.sections import SpringSection
from tracktransition.validation import constant_force_vehicle
from tracktransition.vehicle.contact import hertz_constant, hertz_deflection

A, K_F, C_F, M_S = 0.05, 50e6, 2e5, 1.0  # spacing [m], foundation [N/m^2], [N s/m^2], [kg]
P = 95e3


def steady_state_under_load(v, ei, m, k, c, n=2**18, span=400.0):
    """Deflection at the load point by a numerical Fourier transform [m]."""
    kappa = 2 * np.pi * np.fft.fftfreq(n, d=span / n)
    w_hat = P / (ei * kappa**4 - m * v**2 * kappa**2 + k + 1j * c * v * kappa)
    return float(np.real(np.sum(w_hat)) / span)


@pytest.mark.parametrize("speed", [50.0, 300.0])
def test_moving_load_matches_the_steady_state(speed):
    sec = SpringSection(
        pad=Pad(1e12, damping=0.0),
        length=90.0,
        seat_spacing=A,
        support=SpringSupport(stiffness=K_F * A, damping=C_F * A),
        sleeper=Sleeper(mass=M_S),
    )
    # A large gravity preloads the tensionless supports, so that none lifts off where the
    # rail rises ahead of and behind the load: the closed form's foundation takes tension.
    design = Design(sections=[sec], boundary_seats=200, gravity=9.81e3)
    r = run_pass(
        PassScenario(design, constant_force_vehicle(P, semi_spacing=15.0), speed, "B"),
        PassOptions(time_step=A / speed / 4),
    )
    sw = self_weight_equilibrium(build_track(design))
    ei = design.rail.bending_stiffness
    m = design.rail.mass_per_length + M_S / A
    ref = steady_state_under_load(speed, ei, m, K_F, C_F)
    # the wheel rides the rail: rail deflection = wheel position - Hertz compression;
    # take the middle of the run, after the start transient has died out
    mid = (r.wheel_x[:, 0] > 45.0) & (r.wheel_x[:, 0] < 50.0)
    rail = (
        r.wheel_displacement[mid, 0]
        - hertz_deflection(P, hertz_constant(0.46))
        - sw.rail[design.boundary_seats + 1000]
    )
    static = P * (K_F / (4 * ei)) ** 0.25 / (2 * K_F)
    assert abs(r.force[mid, 0] / P - 1).max() < 2e-3
    assert rail.mean() == pytest.approx(ref, rel=0.01)
    if speed > 100:  # the speed effect is really there (damping moves the basin back)
        assert abs(ref / static - 1) > 0.2
    else:
        assert abs(ref / static - 1) < 0.05
