"""The receptance's default mesh holds its stated accuracy for each beam theory: the
pinned-pinned resonance at mid-span within 0.1 % of its closed form (Euler-Bernoulli
and Timoshenko, :func:`~tracktransition.dynamics.receptance.pinned_pinned_frequency`).

The Euler-Bernoulli element is exact in statics and converges fast (4 per bay: about
0.03 %); the Timoshenko element converges as h^2 (4 per bay: about 1 %, 16: 0.06 %)."""

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.receptance import ELEMENTS_PER_BAY, receptance


def _peak(design, beam, elements_per_bay=None):
    """The pinned-pinned resonance at mid-span [Hz], and its closed form."""
    f_pp = receptance(design, 40, "midspan", np.array([1e3]), rail_beam=beam).pinned_pinned_hz
    f = f_pp * np.linspace(0.98, 1.02, 81)
    h = np.abs(receptance(design, 40, "midspan", f, elements_per_bay, beam).point)
    i = int(np.argmax(h))
    assert 0 < i < f.size - 1, "the resonance lies outside the band"
    a, b, c = np.log(h[i - 1 : i + 2])  # a parabola through the three highest points
    step = f[1] - f[0]
    return f[i] + 0.5 * step * (a - c) / (a - 2 * b + c), f_pp


@pytest.mark.parametrize("beam", ["euler-bernoulli", "timoshenko"])
def test_the_default_mesh_puts_pinned_pinned_within_a_tenth_of_a_percent(beam):
    peak, f_pp = _peak(tt.load_design("benchmark"), beam)
    assert peak == pytest.approx(f_pp, rel=1e-3), (beam, ELEMENTS_PER_BAY[beam])


def test_four_timoshenko_elements_per_bay_would_not():
    peak, f_pp = _peak(tt.load_design("benchmark"), "timoshenko", elements_per_bay=4)
    assert abs(peak / f_pp - 1) > 5e-3
