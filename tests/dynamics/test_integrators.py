"""Each scheme on a damped single-degree oscillator: exact limit and order of accuracy."""

import numpy as np
import pytest

from tracktransition.dynamics.linear import SCHEMES

M, C, K = 2.0, 0.8, 200.0


def exact(t):
    w0 = np.sqrt(K / M)
    z = C / (2 * np.sqrt(K * M))
    wd = w0 * np.sqrt(1 - z**2)
    return np.exp(-z * w0 * t) * (np.cos(wd * t) + z * w0 / wd * np.sin(wd * t))


def error(scheme, dt, t_end=2.0):
    n = int(round(t_end / dt))
    u = SCHEMES[scheme](M, C, K, lambda t: np.zeros(1), [1.0], [0.0], dt, n)[:, 0]
    return np.abs(u - exact(dt * np.arange(n + 1))).max()


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_second_order(scheme):
    e = [error(scheme, dt) for dt in (0.02, 0.01, 0.005)]
    orders = np.log2(np.array(e[:-1]) / np.array(e[1:]))
    assert np.all(np.abs(orders - 2.0) < 0.1), orders
    assert e[-1] < 3e-3


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_static_load_is_kept(scheme):
    # started in equilibrium under a constant load, the oscillator stays there
    u = SCHEMES[scheme](M, C, K, lambda t: np.array([100.0]), [0.5], [0.0], 0.01, 200)
    assert np.allclose(u, 0.5, atol=1e-12)


def test_zhai_is_unstable_beyond_omega_dt_2_and_newmark_is_not():
    w = np.sqrt(K / M)
    big = 2.2 / w
    zu = SCHEMES["zhai"](M, 0.0, K, lambda t: np.zeros(1), [1.0], [0.0], big, 400)
    nu = SCHEMES["newmark"](M, 0.0, K, lambda t: np.zeros(1), [1.0], [0.0], big, 400)
    assert np.abs(zu).max() > 1e3
    assert np.abs(nu).max() <= 1.0 + 1e-9
