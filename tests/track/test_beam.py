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
