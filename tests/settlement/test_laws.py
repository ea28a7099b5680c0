"""Varandas law (eqs. 12-13) and the comparison laws of §4.1."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tracktransition.settlement.laws import (
    LoadHistogram,
    VarandasParameters,
    demharter_settlement,
    generalized_harmonic,
    hettler_dietrich_settlement,
    sato_dahlberg_rate,
)

PAR = VarandasParameters(gamma=5e-3)


def test_reference_load_for_n0_cycles_gives_gamma():
    for n0 in (1e5, 1e6):
        p = VarandasParameters(gamma=10e-3, n0=n0)
        h = LoadHistogram(p)
        h.add([p.f0], [p.n0])
        assert h.settlement() == pytest.approx(10e-3, rel=1e-12)


def test_partial_sums_match_the_series():
    m = np.array([1, 10, 4096, 4097, 10_000, 123_456])
    ref = [np.sum(np.arange(1, k + 1, dtype=float) ** -0.82) for k in m]
    assert generalized_harmonic(m, 0.82) == pytest.approx(ref, rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.tuples(st.floats(5e3, 150e3), st.integers(1, 200_000)), min_size=1, max_size=6),
    st.randoms(),
)
def test_final_settlement_does_not_depend_on_the_order(blocks, rnd):
    a, b = LoadHistogram(PAR), LoadHistogram(PAR)
    for f, n in blocks:
        a.add([f], [n])
    shuffled = list(blocks)
    rnd.shuffle(shuffled)
    for f, n in shuffled:
        b.add([f], [n])
    assert a.settlement() == pytest.approx(b.settlement(), rel=1e-12)


def test_k_cycles_at_once_equal_k_single_cycles():
    once, single = LoadHistogram(PAR), LoadHistogram(PAR)
    once.add([70e3], [2000])
    for _ in range(2000):
        single.add([70e3], [1])
    assert once.settlement() == pytest.approx(single.settlement(), rel=1e-3)


def test_a_load_below_the_earlier_maximum_adds_almost_nothing():
    used = LoadHistogram(PAR)
    used.add([80e3], [1e5])
    fresh = LoadHistogram(PAR)
    below = used.increment([60e3], [1e4])
    assert below < 0.05 * fresh.increment([60e3], [1e4])
    assert used.increment([90e3], [1e4]) > 10 * below


def test_demharter_laboratory_test_section_4_2():
    # 0.5 M cycles at 56.5 kN, then 0.3 M at 84.8 kN, gamma = 5 mm (Table 4-2)
    h = LoadHistogram(PAR)
    h.add([56.5e3], [5e5])
    s1 = h.settlement()
    h.add([84.8e3], [3e5])
    s2 = h.settlement()
    assert 0 < s1 < s2 < 30e-3
    assert s1 > PAR.gamma  # above F0 = 50 kN for 5 N0 cycles


def test_comparison_laws():
    assert hettler_dietrich_settlement([1, np.e], 2.0, 0.5) == pytest.approx([2.0, 3.0])
    # eq. (10): 100 kN -> 4.365e-12 * 100^5.276 mm per 1e4 cycles
    assert sato_dahlberg_rate(100e3) == pytest.approx(4.365e-12 * 100**5.276 * 1e-7)
    s = demharter_settlement([0.2e6, 0.3e6], [5e5, 3e5], "neutral")
    assert s[1] > s[0] > 0
    with pytest.raises(ValueError):
        demharter_settlement([1e5], [10], "wild")


def test_one_default_of_n0():
    import inspect

    import tracktransition.api as api
    from tracktransition.settlement import VarandasLaw
    from tracktransition.settlement.laws import N0

    assert N0 == 1e6
    assert VarandasParameters().n0 == N0 and VarandasLaw().n0 == N0
    assert inspect.signature(api.settlement_curves).parameters["n0"].default == N0
