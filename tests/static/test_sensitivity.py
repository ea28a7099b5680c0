"""J = dF / d(settlement): symmetric, blind to a uniform settlement, and the static
solver's answer to a small settlement of one seat."""

import numpy as np
import pytest

from tracktransition.inputs import load_design
from tracktransition.static import self_weight_equilibrium
from tracktransition.static.sensitivity import settlement_sensitivity
from tracktransition.track.assembly import build_track


@pytest.fixture(scope="module")
def track():
    return build_track(load_design("benchmark"))


@pytest.fixture(scope="module")
def jac(track):
    return settlement_sensitivity(track).toarray()


def test_symmetric_and_blind_to_a_uniform_settlement(jac):
    scale = np.abs(np.diag(jac)).max()
    assert np.abs(jac - jac.T).max() < 1e-9 * scale
    # the whole track lowered by the same amount moves as a body: no force changes
    assert np.abs(jac.sum(axis=1)).max() < 1e-4 * scale
    assert np.all(np.diag(jac) < 0)


def test_matches_the_static_solver_for_one_settling_seat(track, jac):
    lay = track.layout
    j = int(np.flatnonzero(lay.has_ballast & lay.in_design)[40])
    base = self_weight_equilibrium(track)
    assert np.all(base.gap < 1e-12)  # every contact closed: the linear regime
    s = np.zeros(lay.n)
    s[j] = 1e-5  # small enough for the neighbours to stay on their supports
    moved = self_weight_equilibrium(track, s)
    df = moved.contact_force - base.contact_force
    np.testing.assert_allclose(df, jac[:, j] * 1e-5, atol=1e-6 * np.abs(jac[j, j]) * 1e-5)
