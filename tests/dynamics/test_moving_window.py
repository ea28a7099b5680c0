"""The Newmark solver's moving window holds the track's response: a load above the
critical speed on a lightly damped beam on a viscous Winkler foundation against the
steady state of EI w'''' + m v^2 w'' - c v w' + k w = P delta (Fryba 1999, ch. 1).

At 1.2 times the critical speed with 5 % damping the response decays over about 20 m
behind and ahead of the load; a fixed 20 m window cut it off. The window now reaches
seven decay lengths where the default is too short, and stays 20 m (bit for bit)
where it is not (every built-in design at 300 km/h)."""

import math

import numpy as np
import pytest

from tracktransition.dynamics import setup as dynamics_setup
from tracktransition.dynamics.run import PassOptions, PassScenario, run_pass
from tracktransition.dynamics.setup import build_setup, moving_window
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.model.design import Design, Pad, Rail, Sleeper, SpringSupport
from tracktransition.model.vehicle import Vehicle
from tracktransition.static import self_weight_equilibrium
from tracktransition.track.assembly import build_track
from tracktransition.track.critical_speed import beam_critical_speed, beam_decay_length
from tracktransition.track.sections import SpringSection
from tracktransition.vehicle.contact import hertz_constant, hertz_deflection

P = 95e3
RAIL = Rail()
EI = RAIL.bending_stiffness
A, M_S = 0.1, 100.0  # seat spacing [m], sleeper mass [kg]: a heavy track, m = 1060 kg/m
M = RAIL.mass_per_length + M_S / A
V_CR = 480 / 3.6  # [m/s], so that 1.2 v_cr stays below the 600 km/h of the tool
K = V_CR**4 * M**2 / (4 * EI)  # foundation modulus with that critical speed [N/m^2]
C = 2 * 0.05 * math.sqrt(K * M)  # 5 % of critical damping [N s/m^2]
SEMI = 15.0  # half the distance of the two loads [m]


def steady_state(v, xi, n=2**20, span=4000.0):
    """Deflection at xi (ahead of the load: xi > 0) of the steady state [m]."""
    kappa = 2 * np.pi * np.fft.fftfreq(n, d=span / n)
    w_hat = P / (EI * kappa**4 - M * v**2 * kappa**2 - 1j * C * v * kappa + K)
    return float(np.real(np.sum(w_hat * np.exp(1j * kappa * xi))) / span)


def test_the_decay_length_is_one_over_beta_for_a_slow_load():
    beta = (K / (4 * EI)) ** 0.25
    assert beam_decay_length(K, EI, M, C, 1e-3) == pytest.approx(1 / beta, rel=1e-4)


def test_an_undamped_wave_above_the_critical_speed_does_not_decay():
    v_cr = beam_critical_speed(K, EI, M)
    assert v_cr == pytest.approx(V_CR, rel=1e-12)
    assert math.isinf(beam_decay_length(K, EI, M, 0.0, 1.2 * v_cr))
    assert beam_decay_length(K, EI, M, C, 1.2 * v_cr) > 15.0 / (K / (4 * EI)) ** 0.25


@pytest.mark.parametrize("name", ["benchmark", "standard", "L123_U2", "graded", "step-20-200"])
def test_the_default_window_is_unchanged_at_300_km_h(name):
    sc = PassScenario(load_design(name), load_vehicle("P"), 300 / 3.6, "S")
    setup = build_setup(sc, PassOptions(), False)
    assert moving_window(setup, 20.0) == 20.0


def _two_loads():
    # a light bogie on soft primary springs: in the steady state each wheel force is P
    return Vehicle(name="two loads", kind="bogie", bogie_mass=1.0, wheelset_mass=20.0,
                   bogie_pitch_inertia=1.0, primary_stiffness=1e3, primary_damping=0.0,
                   secondary_stiffness=1.0, secondary_damping=0.0,
                   wheelset_semi_spacing=SEMI, static_wheel_load=P)  # fmt: skip


def _run_above_critical():
    sec = SpringSection(pad=Pad(1e12, damping=0.0), length=200.0, seat_spacing=A,
                        support=SpringSupport(stiffness=K * A, damping=C * A),
                        sleeper=Sleeper(mass=M_S))  # fmt: skip
    # gravity preloads the tensionless supports so that none lifts off in the waves
    design = Design(sections=[sec], boundary_seats=200, gravity=98.1)
    v = 1.2 * V_CR
    r = run_pass(PassScenario(design, _two_loads(), v, "B"), PassOptions(time_step=A / v / 4))
    sw = self_weight_equilibrium(build_track(design))
    static = P * (K / (4 * EI)) ** 0.25 / (2 * K)
    errors = []
    # each wheel: its own load and the other's, 2 SEMI behind (leading) or ahead (rear)
    for wheel, other in ((0, 2 * SEMI), (1, -2 * SEMI)):
        ref = steady_state(v, 0.0) + steady_state(v, other)
        late = (r.wheel_x[:, wheel] > 140.0) & (r.wheel_x[:, wheel] < 170.0)
        rail = (r.wheel_displacement[late, wheel] - hertz_deflection(P, hertz_constant(0.46))
                - sw.rail[design.boundary_seats + 1000])  # fmt: skip
        errors.append(abs(rail.mean() - ref) / static)
    return max(errors)


@pytest.mark.slow
def test_a_load_above_the_critical_speed_matches_the_steady_state():
    # the deflection under the loads is a tenth of the static one or less there: the
    # error is measured in static deflections
    assert _run_above_critical() < 0.01


@pytest.mark.slow
def test_a_fixed_20_m_window_would_cut_the_waves_off(monkeypatch):
    monkeypatch.setattr(dynamics_setup, "WAKE_DECAY_LENGTHS", 0.0)
    assert _run_above_critical() > 0.05
