"""Twin experiments with the long-term loop as the forward model (slow: every member is
a long-term run): surveys of a hidden gamma field on a short transition."""

import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tracktransition.assimilation import Prior, Problem, Settings, assimilate, run_member
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm.loop import LongTermOptions

MGT = 1e6 / 19.5
DESIGN = Path(__file__).parent / "short.toml"


@pytest.fixture(scope="module")
def problem():
    opt = LongTermOptions(tolerance=0.05e-3)
    return Problem(load_design(DESIGN), load_vehicle("P"), 300 / 3.6, "S", opt)


def test_stops_put_a_reevaluation_at_every_survey(problem):
    stops = (0.0, 1 * MGT, 2 * MGT)
    r = run_member(replace(problem, stops=stops), np.zeros(problem.n_sleepers), stops[-1])
    assert not r.error
    for t in stops[1:]:  # to the nearest train pass: P has 4 axles
        assert np.min(np.abs(r.traffic - t)) <= 2


@pytest.mark.slow
@pytest.mark.skipif(
    not os.environ.get("TRACKTRANSITION_LONG_TWIN"),
    reason="about 20 min of CPU: run with TRACKTRANSITION_LONG_TWIN=1; "
    "scripts/run_assimilation_twins.py --longterm measures it for the validation document "
    "(at 32 members it covered 62 %: scripts/diagnose_longterm_twin.py says why)",
)
def test_the_posterior_covers_a_hidden_gamma_field(problem, tmp_path):
    """Four surveys to 20 MGT of every sleeper, 0.3 mm noise, 64 members: the 90 %
    intervals hold the true gamma at most sleepers, and the fit is within the noise."""
    truth = twin_truth(problem, Prior(), seed=4)
    sv = twin_surveys(problem, truth, np.array([0.0, 5, 10, 20]) * MGT, noise=0.3e-3)
    a = assimilate(problem, sv, Prior(), Settings(members=64, iterations=4, horizon=40 * MGT))
    n = a.n_sleepers
    lo, hi = np.quantile(a.params[-1][:, :n], [0.05, 0.95], axis=0)
    cover = np.mean((truth[:n] >= lo) & (truth[:n] <= hi))
    assert cover >= 0.8, cover
    assert np.median(a.spread_ratio[:n]) < 0.6
