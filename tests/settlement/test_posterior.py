"""The posterior of the law's parameters (emcee, ArviZ) beside the least squares."""

import numpy as np
import pytest

from tracktransition.settlement.fit import fit_law, with_values
from tracktransition.settlement.measured import (
    DEMHARTER_PHASES,
    SettlementCurve,
    SettlementTest,
    law_settlement,
)
from tracktransition.settlement.posterior import credible_band, sample_posterior
from tracktransition.settlement.varandas import VarandasLaw

TRUTH = with_values(VarandasLaw(n0=1e5), ["gamma"], [5e-3])


def _test(points=(8, 5), seed=0):
    n = np.concatenate(
        [
            np.round(np.geomspace(10, 5e5, points[0])),
            5e5 + np.round(np.geomspace(10, 3e5, points[1])),
        ]
    )
    u = law_settlement(TRUTH, DEMHARTER_PHASES, n)
    u += np.random.default_rng(seed).normal(0, 0.05e-3, u.size)
    return SettlementTest("t", DEMHARTER_PHASES, [SettlementCurve("a", n, u)])


def test_with_a_flat_prior_the_posterior_sits_on_the_least_squares_answer():
    """Few, well-determined parameters: the posterior is nearly the Gaussian of the
    linearised least squares, so its median lies within a standard error of it and its
    interval has about the same width (the width itself scatters with the draws)."""
    ls = fit_law(TRUTH, _test(), ["gamma", "beta"])
    f = sample_posterior(ls, walkers=12, steps=400, seed=3)
    (p,) = f.posterior
    c = ls.curves[0]
    for k, name in enumerate(c.names):
        st = p.stats[name]
        assert abs(st["median"] - c.value[k]) < c.standard_error[k]
        width = (st["upper"] - st["lower"]) / (c.interval[k, 1] - c.interval[k, 0])
        assert 0.6 < width < 1.6, (name, width)
    assert p.samples.shape == (12, 300, 3) and p.labels == ("gamma", "beta", "sigma")
    band = credible_band(f, 0, np.array([1e3, 5e5, 8e5]), draws=50)
    fitted = law_settlement(c.law, DEMHARTER_PHASES, [1e3, 5e5, 8e5])
    assert np.all(band[0] <= fitted) and np.all(fitted <= band[1])


def test_too_few_walkers_or_steps_are_refused():
    ls = fit_law(TRUTH, _test(), ["gamma", "beta"])
    with pytest.raises(ValueError, match="walkers: at least 6"):
        sample_posterior(ls, walkers=4, steps=100)
    with pytest.raises(ValueError, match="at least 10 steps"):
        sample_posterior(ls, walkers=8, steps=12)


@pytest.mark.slow
def test_a_parameter_the_test_cannot_see_fails_the_diagnostics():
    ls = fit_law(TRUTH, _test(), ["gamma", "n0"])
    (p,) = sample_posterior(ls, walkers=12, steps=1500, seed=1).posterior
    assert not ls.curves[0].identified.any()
    assert not p.stats["gamma"]["converged"] and not p.stats["n0"]["converged"]
    # it wanders along the ridge gamma / H(n0) = const, far wider than any noise
    assert p.stats["n0"]["upper"] / p.stats["n0"]["lower"] > 3
