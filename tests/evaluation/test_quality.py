import numpy as np
import pytest

from tracktransition.evaluation.quality import (
    chord_transfer,
    chord_versine,
    first_exceedance,
    sr_profile,
    sr_thresholds,
)


def test_versine_vanishes_on_any_straight_line():
    x = np.linspace(0, 50, 501)
    for slope, offset in ((0.0, 1.0), (2e-3, -3.0), (-5e-4, 0.2)):
        _, m = chord_versine(x, offset + slope * x)
        assert np.abs(m).max() < 1e-12


@pytest.mark.parametrize("wavelength", [3.0, 8.6, 15.0, 40.0])
def test_transfer_function_of_a_sinusoid(wavelength):
    x = np.arange(0.0, 200.0, 0.01)
    k = 2 * np.pi / wavelength
    xs, m = chord_versine(x, np.sin(k * x))
    h = chord_transfer(wavelength)
    expected = np.imag(h * np.exp(1j * k * xs))  # response to Im(exp(i k x))
    assert np.abs(m - expected).max() < 1e-4 * max(1.0, abs(h))


def test_sr_is_the_peak_to_peak_within_the_chord():
    x = np.linspace(0, 40, 4001)
    m = np.where(np.abs(x - 20) < 0.5, 1e-3, 0.0)
    sr = sr_profile(x, m)
    assert sr.max() == pytest.approx(1e-3)
    assert sr[0] == 0.0


def test_table_6_3_and_exceedance():
    assert sr_thresholds(300 / 3.6) == pytest.approx({"SR_A": 5e-3, "SR_100": 7e-3, "SR_lim": 9e-3})
    assert sr_thresholds(160 / 3.6)["SR_lim"] == pytest.approx(14e-3)
    assert first_exceedance([0, 10, 20], [0, 4, 8], 6) == pytest.approx(15.0)
    assert first_exceedance([0, 10], [0, 1], 5) is None
