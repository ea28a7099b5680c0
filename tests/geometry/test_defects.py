"""A dipped joint's shape (geometry.defects): its depth, its three kinks and their angles,
exact between the samples, and the bad input it refuses."""

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.geometry.defects import RailDip, dip_profile, with_dips


def test_the_v_shape_has_its_depth_and_its_angles():
    d = RailDip(position=50.0, angle=8e-3, half_length=0.75)
    assert d.depth == pytest.approx(0.5 * 8e-3 * 0.75)
    x = np.array([48.0, 49.25, 49.625, 50.0, 50.375, 50.75, 52.0])
    eta = d.profile(x)
    assert eta[3] == pytest.approx(d.depth)  # deepest at the joint
    assert eta[0] == eta[1] == eta[-2] == eta[-1] == 0.0  # flat outside the ramps
    assert eta[2] == pytest.approx(d.depth / 2) and eta[4] == pytest.approx(d.depth / 2)
    # the slope changes by the total angle at the joint, by half of it at each end
    slope = lambda a, b: (d.profile(np.array([b])) - d.profile(np.array([a])))[0] / (b - a)  # noqa: E731
    assert slope(49.5, 50.0) - slope(50.0, 50.5) == pytest.approx(8e-3)
    assert slope(49.25, 49.5) - slope(48.5, 49.25) == pytest.approx(4e-3)


def test_with_dips_samples_the_kinks_so_that_interpolation_is_exact():
    dips = (RailDip(20.0, 5e-3), RailDip(23.0, 3e-3, 0.5, "weld"))
    x, eta = with_dips(None, dips, 0.0, 40.0)
    assert {19.0, 20.0, 21.0, 22.5, 23.0, 23.5} <= set(np.round(x, 12))
    fine = np.linspace(-50, 90, 20001)
    assert np.allclose(np.interp(fine, x, eta), dip_profile(dips, fine), atol=1e-15)


def test_with_dips_adds_to_a_profile_and_leaves_it_alone_without_dips():
    x = np.linspace(-60, 100, 3201)
    base = (x, 1e-3 * np.sin(x))
    assert with_dips(base, (), 0.0, 40.0) is base
    xd, eta = with_dips(base, (RailDip(10.0, 2e-3),), 0.0, 40.0)
    assert np.allclose(eta, 1e-3 * np.sin(xd) + RailDip(10.0, 2e-3).profile(xd), atol=2e-7)


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"position": float("nan"), "angle": 1e-3}, "position"),
        ({"position": 1.0, "angle": 0.0}, "angle"),
        ({"position": 1.0, "angle": 0.5}, "angle"),
        ({"position": 1.0, "angle": 1e-3, "half_length": -1.0}, "ramp length"),
    ],
)
def test_bad_dips_are_refused_naming_the_field(kw, words):
    with pytest.raises(InputError, match=words):
        RailDip(**kw)


def test_a_dip_beyond_the_profile_is_refused():
    with pytest.raises(InputError, match="beyond the rail profile"):
        with_dips(None, (RailDip(1e4, 1e-3),), 0.0, 40.0)
