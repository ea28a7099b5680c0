import numpy as np
import pytest

from tracktransition.inputs import load_vehicle
from tracktransition.vehicle.contact import hertz_constant, hertz_deflection, hertz_force
from tracktransition.vehicle.model import build_vehicle, vehicle_static_state


@pytest.mark.parametrize("name, load", [("P", 95.6e3), ("G", 125.0e3), ("SIMPACK-coach", 95.0e3)])
def test_static_wheel_loads_are_statically_determinate(name, load):
    m = build_vehicle(load_vehicle(name))
    assert m.static_wheel_load == pytest.approx(load, abs=100.0)
    # wheels at uneven heights: every wheel still carries the same load
    uw = np.array([1.0, 1.4, 0.7, 1.1][: m.n_wheels]) * 1e-3
    u, p = vehicle_static_state(m, uw)
    assert p == pytest.approx(np.full(m.n_wheels, m.static_wheel_load), rel=1e-9)
    assert m.B @ u == pytest.approx(uw, abs=1e-12)


@pytest.mark.parametrize("name", ["P", "G", "SIMPACK-coach"])
def test_matrices_are_symmetric_and_rigid_modes_free(name):
    m = build_vehicle(load_vehicle(name))
    for a in (m.M, m.C, m.K):
        assert np.allclose(a, a.T)
    # vertical translation of the whole vehicle stores no energy
    t = np.array([0.0 if n.startswith("phi") else 1.0 for n in m.dof_names])
    assert np.allclose(m.K @ t, 0.0)


def test_freight_wheels_follow_the_bogie_eq23():
    m = build_vehicle(load_vehicle("G"))
    u = np.zeros(6)
    u[2], u[3] = 1e-3, 2e-4  # bogie 1 bounce and pitch
    l1 = load_vehicle("G").wheelset_semi_spacing
    assert m.B @ u == pytest.approx([1e-3 + l1 * 2e-4, 1e-3 - l1 * 2e-4, 0, 0])


def test_hertz_deflection_at_the_static_wheel_load():
    # eq. (38): G = 4.57 R^-0.149 1e-8; R = 0.52 m, P = 95.6 kN: delta = G P^(2/3)
    g = hertz_constant(0.52)
    assert g == pytest.approx(5.041e-8, rel=1e-3)
    d = hertz_deflection(95.6e3, g)
    assert d == pytest.approx(1.0543e-4, rel=1e-3)
    assert hertz_force(d, g) == pytest.approx(95.6e3, rel=1e-12)
    assert hertz_force(-1e-5, g) == 0.0  # loss of contact
