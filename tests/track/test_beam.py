import numpy as np
import pytest

from tracktransition.track.beam import element_mass, element_stiffness, hermite, hermite_slope


def test_stiffness_has_rigid_body_modes():
    k = element_stiffness(2.0, np.array([0.7]))[0]
    assert np.allclose(k @ np.array([1, 0, 1, 0]), 0)  # translation
    assert np.allclose(k @ np.array([0, 1, 0.7, 1]), 0)  # rotation (w = x)


def test_consistent_mass_total_and_rotation():
    m = element_mass(60.0, np.array([0.5]))[0]
    ones = np.array([1, 0, 1, 0])
    assert ones @ m @ ones == pytest.approx(30.0)
    lin = np.array([0, 1, 0.5, 1])  # w = x: integral of m x^2 over [0, l]
    assert lin @ m @ lin == pytest.approx(60.0 * 0.5**3 / 3)


def test_hermite_interpolates_a_cubic_exactly():
    l = 0.6

    def w(x):
        return 1 + 2 * x - 3 * x**2 + 0.5 * x**3

    def dw(x):
        return 2 - 6 * x + 1.5 * x**2

    q = np.array([w(0), dw(0), w(l), dw(l)])
    for xi in (0.0, 0.3, 0.71, 1.0):
        assert hermite(xi, l) @ q == pytest.approx(w(xi * l))
        assert hermite_slope(xi, l) @ q == pytest.approx(dw(xi * l))


def test_static_deflection_under_a_load_between_nodes_includes_the_element():
    """A load 0.3 m from a seat on one element per bay: the deflection under it equals
    that of a mesh with a node there (the element's bending a^3 b^3 / 3 EI l^3 added)."""
    from tracktransition.inputs import design_from_dict
    from tracktransition.static.equilibrium import loaded_equilibrium, self_weight_equilibrium
    from tracktransition.track.assembly import ModelOptions, build_track

    table = {"name": "springs", "rail": "60E1", "boundary_seats": 20,
             "sections": [{"type": "spring", "name": "s", "length": "60 m",
                           "seat_spacing": "0.6 m",
                           "pad": {"stiffness": "65 kN/mm", "damping": "75 kN*s/m"},
                           "support": {"stiffness": "60 kN/mm"}}]}  # fmt: skip
    d = design_from_dict(table, "test")
    out = []
    for per_bay in (1, 2):
        t = build_track(d, ModelOptions(per_bay, False))
        base = self_weight_equilibrium(t)
        x = t.layout.x[t.layout.seat_index(50)] + 0.3
        st = loaded_equilibrium(t, base, [(x, 100e3)])
        out.append(t.rail_deflection(st.u, x, 100e3) - t.rail_deflection(base.u, x))
    assert out[0] == pytest.approx(out[1], rel=1e-9)
