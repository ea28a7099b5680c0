"""The array form of the Varandas law (numba kernel) against the one-sleeper closed
form of :class:`~tracktransition.settlement.laws.LoadHistogram`."""

import numpy as np
import pytest

from tracktransition.settlement.laws import LoadHistogram
from tracktransition.settlement.varandas import VarandasLaw

LAW = VarandasLaw(level_resolution=0.0)  # every level kept: the exact closed form
BEDDING = np.array([0.05e9, 0.12e9, 0.2e9, 0.12e9])  # soft, normal, stiff, normal [N/m^3]
FACTOR = np.array([1.0, 1.0, 1.0, 0.5])


def _reference():
    return [LoadHistogram(LAW.parameters(g)) for g in LAW.gamma(BEDDING, FACTOR)]


def _blocks(rng, n=12):
    for _ in range(n):
        loads = rng.uniform(20e3, 110e3, size=(len(BEDDING), 4))
        loads[rng.random(loads.shape) < 0.1] = 0.0  # a wheel that does not load the sleeper
        yield loads, float(rng.integers(1, 50_000))


def test_increments_and_history_match_the_one_sleeper_closed_form():
    rng = np.random.default_rng(7)
    state, ref = LAW.start(BEDDING, FACTOR), _reference()
    for loads, k in _blocks(rng):
        got = LAW.block(state, loads).increments(k)
        want = [h.increment(ld, k) for h, ld in zip(ref, loads)]
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-15)
        LAW.add(state, loads, k)
        for h, ld in zip(ref, loads):
            h.add(ld, k)
    arrays = LAW.to_arrays(state)
    for i, h in enumerate(ref):
        a, b = arrays["offsets"][i], arrays["offsets"][i + 1]
        np.testing.assert_array_equal(arrays["levels"][a:b], h.levels)
        np.testing.assert_array_equal(arrays["counts"][a:b], h.counts)


def test_gamma_follows_the_support_and_the_factor():
    state = LAW.start(BEDDING, FACTOR)
    loads = np.full((4, 1), LAW.f0)
    inc = LAW.block(state, loads).increments(LAW.n0)
    assert inc == pytest.approx([15e-3, 10e-3, 5e-3, 5e-3], rel=1e-9)


def test_checkpoint_arrays_and_copies_restore_the_same_state():
    rng = np.random.default_rng(3)
    state = LAW.start(BEDDING, FACTOR)
    for loads, k in _blocks(rng, 5):
        LAW.add(state, loads, k)
    back = LAW.from_arrays(LAW.to_arrays(state), BEDDING, FACTOR)
    twin = LAW.copy(state)
    loads, k = next(_blocks(rng, 1))
    LAW.add(twin, loads, k)  # the copy is independent of the original
    for other in (back, state):
        np.testing.assert_array_equal(
            LAW.block(other, loads).increments(k), LAW.block(state, loads).increments(k)
        )
    assert LAW.to_arrays(twin)["offsets"][-1] > LAW.to_arrays(state)["offsets"][-1]
    with pytest.raises(ValueError, match="do not match"):
        LAW.from_arrays(LAW.to_arrays(state), BEDDING[:2], FACTOR[:2])


def test_bad_loads_are_refused():
    state = LAW.start(BEDDING, FACTOR)
    with pytest.raises(ValueError, match="amplitudes"):
        LAW.add(state, np.full((4, 2), -1.0), 3)
    with pytest.raises(ValueError, match="amplitudes"):
        LAW.block(state, np.full((4, 2), np.nan))
