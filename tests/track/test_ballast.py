import math

import pytest

from tracktransition.track.ballast import (
    series,
    zhai_ballast_mass,
    zhai_ballast_stiffness,
    zhai_overlap_height,
    zhai_subgrade_stiffness,
)

A = math.radians(35.0)


def test_overlap_height_eq29():
    assert zhai_overlap_height(0.6, 0.285, 0.35, A) == pytest.approx(
        0.35 - 0.315 / (2 * math.tan(A)), rel=1e-12
    )


def test_mass_is_bounded_by_the_ballast_prism_under_one_bay():
    # The vibrating mass cannot exceed all the ballast under the bay and within the
    # pyramid base width, and must exceed the frustum cut at the overlap depth.
    m = zhai_ballast_mass(0.6, 1.04, 0.285, 0.35, A, 1800.0)
    prism = 0.6 * (1.04 + 2 * 0.35 * math.tan(A)) * 0.35 * 1800.0
    assert 0 < m < prism


def test_mass_continuous_where_the_pyramids_start_to_overlap():
    l_s0 = 0.285 + 2 * 0.35 * math.tan(A)  # h_0 = 0
    lo = zhai_ballast_mass(l_s0 - 1e-9, 1.04, 0.285, 0.35, A, 1800.0)
    hi = zhai_ballast_mass(l_s0 + 1e-9, 1.04, 0.285, 0.35, A, 1800.0)
    assert lo == pytest.approx(hi, rel=1e-6)


def test_stiffness_eq31_is_series_of_eq32_eq33():
    k = zhai_ballast_stiffness(0.6, 1.04, 0.285, 0.35, A, 1.2e8)
    t = math.tan(A)
    k1 = 2 * t * (1.04 - 0.285) / math.log(1.04 * 0.6 / (0.285 * (1.04 + 0.6 - 0.285))) * 1.2e8
    assert k < k1
    assert k == pytest.approx(200.55e6, rel=1e-3)


def test_subgrade_eq34():
    assert zhai_subgrade_stiffness(0.6, 1.04, 0.35, A, 1e8) == pytest.approx(
        0.6 * (1.04 + 0.7 * math.tan(A)) * 1e8, rel=1e-12
    )


def test_series():
    assert series(2.0, 2.0) == pytest.approx(1.0)
