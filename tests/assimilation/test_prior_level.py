"""The level of gamma from a fitted settlement test as the prior's median
(``Prior.gamma_median``, ``--prior-level fit``): the prior's median is the fit's gamma, a
closed-form twin whose truth sits at the fit's level is covered, and a prior without it
keeps its key."""

import json
from dataclasses import asdict, replace

import numpy as np
import pytest

from tracktransition import api
from tracktransition.assimilation import Prior, Problem, Settings, assimilate
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.run import _key, prior_ensemble, prior_offset
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.digest import content_fields
from tracktransition.errors import InputError
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import assimilation_contents, assimilation_summary
from tracktransition.io.fit_files import fitted_gamma_level, read_fit_summary
from tracktransition.settlement.contract import make_law

MGT = 1e6 / 19.5
HERE = __import__("pathlib").Path(__file__).parent


@pytest.fixture(scope="module")
def fit(tmp_path_factory):
    """A fit of gamma alone to the six synthetic Demharter curves (f0 and N0 fixed at
    the test's law's), saved as fit-law saves it."""
    out = tmp_path_factory.mktemp("fit")
    run = api.fit_law("demharter-synthetic", free=("gamma",))
    run.save(out, plots=False)
    return out, run.fit


@pytest.fixture(scope="module")
def problem(fit):
    """The short design under the fit's own law (its f0 and N0)."""
    _, f = fit
    d = load_design(HERE / "short.toml")
    return Problem(d, load_vehicle("P"), 300 / 3.6, "S", law=f.start)


def test_the_level_is_the_geometric_mean_of_the_fitted_curves(fit, problem):
    out, f = fit
    level = fitted_gamma_level(read_fit_summary(out), problem.law)
    values = np.array([c.value[list(c.names).index("gamma")] for c in f.curves])
    assert level == pytest.approx(np.exp(np.mean(np.log(values))), rel=1e-12)


def test_the_priors_median_is_the_fits_gamma(fit, problem):
    out, _ = fit
    g = fitted_gamma_level(read_fit_summary(out), problem.law)
    prior = Prior(gamma_median=g)
    m = prior_ensemble(problem, prior, 4000, seed=3)
    n = problem.n_sleepers
    base = problem.law.gamma(
        problem.layout.support_bedding[problem.settles],
        problem.layout.settlement_factor[problem.settles],
    )
    median = base * np.exp(np.median(m[:, :n], axis=0))
    # the median of 4000 log-normal draws of log-sd 0.55 lies within 3 % of the true one
    np.testing.assert_allclose(median, g, rtol=0.03)
    # the same draws as the design's prior, shifted by the offset alone
    m0 = prior_ensemble(problem, Prior(), 4000, seed=3)
    np.testing.assert_allclose(
        m[:, :n] - m0[:, :n], np.broadcast_to(prior_offset(problem, prior), (4000, n)), atol=1e-12
    )


def test_a_twin_whose_truth_sits_at_the_fits_level_is_covered(fit, problem):
    """The truth is a draw of the fit-level prior; gamma's 90 % intervals hold it at most
    sleepers, and the posterior's common level lies at the truth's, not at Table 4-3's."""
    out, _ = fit
    prior = Prior(gamma_median=fitted_gamma_level(read_fit_summary(out), problem.law))
    truth = twin_truth(problem, prior, seed=21)
    sv = twin_surveys(problem, truth, np.array([1, 10, 20, 40]) * MGT, noise=0.3e-3,
                      forward=closed_form)  # fmt: skip
    a = assimilate(problem, sv, prior, Settings(members=64, seed=2), forward=closed_form)
    n = a.n_sleepers
    lo, hi = np.quantile(a.params[-1][:, :n], [0.05, 0.95], axis=0)
    assert np.mean((truth[:n] >= lo) & (truth[:n] <= hi)) >= 0.8
    true_level = np.mean(truth[:n])
    assert abs(np.mean(a.params[-1][:, :n]) - true_level) < 0.1
    s = assimilation_summary(a)
    assert s["prior"]["gamma_median_mm"] == pytest.approx(prior.gamma_median * 1e3)
    assert "fitted" in s["prior"]["gamma_source"]
    c = assimilation_contents(a)
    assert c.attrs["prior_gamma_median_m"] == prior.gamma_median


def test_a_prior_without_a_fitted_level_keeps_its_key_and_files(problem):
    truth = twin_truth(problem, Prior(), seed=5)
    sv = twin_surveys(problem, truth, np.array([1, 10]) * MGT, forward=closed_form)
    p = replace(problem, stops=tuple(sv.traffic))
    plain, given = Prior(), Prior(gamma_median=problem.law.gamma_normal)
    assert _key(p, sv, plain, Settings()) != _key(p, sv, given, Settings())
    # the key of the design's prior hashes the four fields it always had
    old = {k: v for k, v in asdict(plain).items() if k != "gamma_median"}
    assert set(old) == {"level_cv", "sleeper_cv", "correlation_length", "scalar_sd"}
    assert json.dumps(content_fields(plain), sort_keys=True) == json.dumps(old, sort_keys=True)
    a = assimilate(problem, sv, plain, Settings(members=8, iterations=1), forward=closed_form)
    assert "prior_gamma_median_m" not in assimilation_contents(a).attrs
    assert "gamma_median_mm" not in assimilation_summary(a)["prior"]


def test_a_law_mismatch_or_a_fit_without_gamma_is_refused(fit, tmp_path):
    out, _ = fit
    s = read_fit_summary(out)
    with pytest.raises(InputError, match="prior_level: the fit's n0 is 100000"):
        fitted_gamma_level(s, make_law())  # the package's N0 of 1e6
    with pytest.raises(InputError, match="prior_level: the fit did not fit gamma"):
        fitted_gamma_level(s | {"free": ["alpha"]}, make_law(n0=1e5))
    with pytest.raises(InputError, match="prior_level: the fit freed n0"):
        fitted_gamma_level(s | {"free": ["gamma", "n0"]}, make_law(n0=1e5))
    with pytest.raises(InputError, match="prior_level: the fit's law is 'shenton'"):
        fitted_gamma_level(s | {"law": "shenton"}, make_law(n0=1e5))
    (tmp_path / "summary.json").write_text('{"kind": "study"}')
    with pytest.raises(InputError, match=r"prior_fit: .* is not the summary of a fit-law run"):
        read_fit_summary(tmp_path)
    with pytest.raises(Exception, match="gamma_median: must be a positive gamma"):
        Prior(gamma_median=-1.0)
