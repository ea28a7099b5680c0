"""The kink impedances of P1 on any design, a ballastless one included."""

import numpy as np
import pytest


def test_kink_impedance_on_a_design_without_ballast():
    from tracktransition.dynamics.impact import kink_impedance
    from tracktransition.errors import InputError
    from tracktransition.inputs import design_from_dict, load_vehicle, read_source

    table, origin = read_source("designs", "ideal-transition")
    table["sections"] = [table["sections"][1]]  # the ballastless section alone
    d = design_from_dict(table, origin)
    k = kink_impedance(d, load_vehicle("P"))
    assert k.track_stiffness > 0 and np.isfinite(k.beta)
    with pytest.raises(InputError, match="seat: index 9999"):
        kink_impedance(d, load_vehicle("P"), seat=9999)


def test_p2_follows_jenkins_formula():
    from tracktransition.dynamics.impact import KinkImpedance

    # Jenkins et al. (1974), British track: Mt 245 kg, Kt 150 MN/m, Ct 55.1 kN s/m;
    # Mu 250 kg per wheel, 2a = 10 mrad at 160 km/h
    z = KinkImpedance(wheel_load=100e3, wheel_mass=250.0, hertz_stiffness=1.4e9,
                      track_stiffness=150e6, beta=1.0, rail_mass=60.0, track_mass=245.0,
                      track_damping=55.1e3)  # fmt: skip
    v, a = 160 / 3.6, 0.01
    mu, mt, kt, ct = 250.0, 245.0, 150e6, 55.1e3
    want = 100e3 + a * v * np.sqrt(mu / (mu + mt)) * (
        1 - np.pi * ct / (4 * np.sqrt(kt * (mu + mt)))) * np.sqrt(kt * mu)  # fmt: skip
    assert z.p2_force(a, v) == pytest.approx(want)
    assert 100e3 < z.p2_force(a, v) < 100e3 + z.p1 * a * v  # below the P1 rise


def test_p2_of_a_design_uses_its_masses():
    from tracktransition.dynamics.impact import kink_impedance
    from tracktransition.inputs import load_design, load_vehicle

    z = kink_impedance(load_design("ideal-transition"), load_vehicle("P"))
    assert z.track_mass > z.rail_mass and z.track_damping > 0
    assert 0 < z.p2 < z.p1
