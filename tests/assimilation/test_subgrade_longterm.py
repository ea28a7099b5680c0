"""The subgrade modulus freed with the long-term loop as the forward model (slow: every
member is a long-term run): the loop's settlement answers the member's modulus, and
ES-MDA updates the moduli beside gamma on the two-section design."""

from pathlib import Path

import numpy as np
import pytest

from tracktransition.assimilation import Prior, Problem, Settings, assimilate
from tracktransition.assimilation.forward import run_member, subgrade_sections
from tracktransition.assimilation.run import NOT_IDENTIFIED
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import assimilation_summary
from tracktransition.longterm.loop import LongTermOptions

MGT = 1e6 / 19.5
DESIGN = Path(__file__).parents[1] / "data" / "two-sections.toml"
NOISE = 0.05e-3


@pytest.fixture(scope="module")
def problem():
    d = load_design(DESIGN)
    opt = LongTermOptions(tolerance=0.1e-3)
    return Problem(d, load_vehicle("P"), 300 / 3.6, "S", opt, subgrade=subgrade_sections(d))


@pytest.mark.slow
def test_the_loops_settlement_answers_the_members_subgrade(problem):
    """Halving one section's modulus and doubling the other's moves the settlement at
    5 MGT by more than the twin's noise: the moduli are seen, through the loads."""
    from dataclasses import replace

    p = replace(problem, stops=(0.0, 5 * MGT))
    n = p.n_sleepers
    runs = [run_member(p, np.concatenate([np.zeros(n), s]), 5 * MGT)
            for s in (np.zeros(2), np.log([0.5, 2.0]))]  # fmt: skip
    assert not any(r.error for r in runs)
    assert np.abs(runs[1].at_surveys[-1] - runs[0].at_surveys[-1]).max() > NOISE


@pytest.mark.slow
def test_es_mda_updates_the_moduli_beside_gamma(problem):
    """A small twin (8 members, one update, surveys to 5 MGT): every member runs, the
    moduli move from their prior, and the report's verdict is its own criterion's."""
    truth = twin_truth(problem, Prior(), seed=2)
    sv = twin_surveys(problem, truth, np.array([0.0, 2, 5]) * MGT, noise=NOISE)
    a = assimilate(problem, sv, Prior(), Settings(members=8, iterations=1, horizon=5 * MGT))
    n = a.n_sleepers
    assert not a.failed.any()
    assert not np.allclose(a.params[-1][:, n:], a.params[0][:, n:])
    for row in assimilation_summary(a)["subgrade_modulus"].values():
        ok = row["spread_ratio"] <= NOT_IDENTIFIED and abs(row["correlation_with_gamma"]) <= 0.9
        assert row["identified"] == ok
        assert row["low_N_per_mm3"] <= row["P50_N_per_mm3"] <= row["high_N_per_mm3"]
