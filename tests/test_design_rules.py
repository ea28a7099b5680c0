import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tracktransition.design_rules import (
    din_minimum_transition_length,
    eq17_target_deflections,
    hbl_bedding_modulus,
    pad_stiffness_for_deflection,
    point_load_deflection,
)


def test_eq17_uniform_steps_from_the_ballasted_side():
    s = eq17_target_deflections(3, 1.02e-3, 1.57e-3)
    assert s == pytest.approx([1.1575e-3, 1.295e-3, 1.4325e-3], rel=1e-12)
    steps = np.diff(np.concatenate([[1.02e-3], s, [1.57e-3]]))
    assert steps == pytest.approx(np.full(4, 0.1375e-3), rel=1e-9)


def test_eq1_din_length():
    assert din_minimum_transition_length(300 / 3.6) == pytest.approx(41.6667, rel=1e-4)
    with pytest.raises(ValueError):
        din_minimum_transition_length(0.0)


def test_eq14_hbl():
    assert hbl_bedding_modulus(1e10, 1e8, 0.15) == pytest.approx(0.1596e9, rel=1e-3)


def test_pad_root_search_inverts_the_deflection():
    d = point_load_deflection(40e6, 1.0e8)
    assert pad_stiffness_for_deflection(d, 1.0e8) == pytest.approx(40e6, rel=1e-6)


def test_unreachable_target_is_an_error():
    with pytest.raises(ValueError, match="not reachable"):
        pad_stiffness_for_deflection(0.1e-3, 1.0e8)


@settings(max_examples=15, deadline=None)
@given(st.floats(15e6, 150e6), st.floats(5e7, 4e8))
def test_deflection_falls_with_pad_stiffness(pad, bedding):
    assert point_load_deflection(pad * 1.2, bedding) < point_load_deflection(pad, bedding)
