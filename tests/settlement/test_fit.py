"""The law fitted to a settlement test (§4.2): closed form first, then Table 4-2."""

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.settlement.fit import (
    IDENTIFIABLE,
    fit_law,
    fit_parameters,
    law_values,
    with_values,
)
from tracktransition.settlement.laws import LoadHistogram, VarandasParameters
from tracktransition.settlement.measured import (
    DEMHARTER_PHASES,
    LoadPhase,
    SettlementCurve,
    SettlementTest,
    law_settlement,
)
from tracktransition.settlement.varandas import VarandasLaw

#: Table 4-2: the Varandas parameters fitted to Demharter's test.
TABLE_4_2 = {"gamma": 5e-3, "f0": 50e3, "n0": 1e5, "alpha": 0.6, "beta": 0.82}
TRUTH = with_values(VarandasLaw(), list(TABLE_4_2), list(TABLE_4_2.values()))
#: A start away from the truth.
START = with_values(TRUTH, ["gamma", "alpha", "beta"], [8e-3, 0.9, 0.6])


def _demharter_cycles(n1=25, n2=15):
    """Points spaced geometrically in each phase, as a test would log them."""
    return np.unique(
        np.concatenate(
            [np.round(np.geomspace(10, 5e5, n1)), 5e5 + np.round(np.geomspace(10, 3e5, n2))]
        )
    )


def _closed_form(gamma, force, n, beta=0.82, alpha=0.6, f0=50e3, n0=1e5):
    """Constant load (laws.py module text): gamma (F/f0)^(alpha+1) H_beta(n) / H_beta(n0)."""
    h = lambda m: np.array([np.sum(np.arange(1, k + 1) ** -beta) for k in np.atleast_1d(m)])  # noqa: E731
    return gamma * (force / f0) ** (alpha + 1) * h(n) / h(n0)


def test_the_forward_model_is_the_law_of_the_long_term_loop():
    cycles = _demharter_cycles()
    u = law_settlement(TRUTH, DEMHARTER_PHASES, cycles)
    h = LoadHistogram(VarandasParameters(**TABLE_4_2))
    ref, done = [], 0.0
    for n in cycles:
        phase = 0 if n <= 5e5 else 1
        h.add([DEMHARTER_PHASES[phase].force], [n - done])
        done = n
        ref.append(h.settlement())
    assert u == pytest.approx(ref, rel=1e-9)


def test_constant_load_forward_model_is_the_closed_form():
    n = np.array([1.0, 7, 100, 4096, 5000, 123_457])
    u = law_settlement(TRUTH, [LoadPhase(2e5, 60e3)], n)
    assert u == pytest.approx(_closed_form(5e-3, 60e3, n), rel=1e-9)


def test_constant_load_closed_form_is_fitted_back_exactly():
    n = np.round(np.geomspace(1, 1e6, 30))
    test = SettlementTest(
        "closed form",
        [LoadPhase(1e6, 60e3)],
        [SettlementCurve("a", n, _closed_form(5e-3, 60e3, n))],
    )
    start = with_values(TRUTH, ["gamma", "beta"], [9e-3, 0.5])
    f = fit_law(start, test, ["gamma", "beta"]).curves[0]
    assert f.value == pytest.approx([5e-3, 0.82], rel=1e-8)
    assert f.identified.all()
    assert np.abs(f.residual).max() < 1e-12


def test_one_constant_load_cannot_tell_gamma_from_alpha():
    n = np.round(np.geomspace(1, 1e6, 30))
    test = SettlementTest(
        "closed form",
        [LoadPhase(1e6, 60e3)],
        [SettlementCurve("a", n, _closed_form(5e-3, 60e3, n))],
    )
    f = fit_law(START, test, ["gamma", "alpha", "beta"]).curves[0]
    assert list(f.identified) == [False, False, True]
    assert np.isnan(f.interval[:2]).all() and np.isinf(f.standard_error[:2]).all()
    # what the data do determine is still met: beta, and the settlement itself
    assert f.get("beta") == pytest.approx(0.82, rel=1e-8)
    assert np.abs(f.residual).max() < 1e-12


@pytest.mark.parametrize("other", ["n0", "f0"])
def test_gamma_with_n0_or_f0_is_reported_as_not_identified(other):
    cycles = _demharter_cycles()
    test = SettlementTest(
        "t",
        DEMHARTER_PHASES,
        [SettlementCurve("a", cycles, law_settlement(TRUTH, DEMHARTER_PHASES, cycles))],
    )
    f = fit_law(TRUTH, test, ["gamma", "alpha", "beta", other]).curves[0]
    assert list(f.identified) == [False, True, True, False]
    assert f.value[1:3] == pytest.approx([0.6, 0.82], rel=1e-6)


def _singular_values(free, test):
    from tracktransition.settlement import fit as F

    slots = F._slots(free, (), (0,))
    fun = lambda th: F._residuals(TRUTH, test, free, slots, (0,), th)  # noqa: E731
    jac = F._jacobian(fun, np.log(law_values(TRUTH, free)))
    sv = np.linalg.svd(jac / np.linalg.norm(jac, axis=0), compute_uv=False)
    return sv / sv[0]


def test_the_identifiability_threshold_lies_far_from_both_kinds_of_direction():
    cycles = _demharter_cycles()
    test = SettlementTest(
        "t", DEMHARTER_PHASES, [SettlementCurve("a", cycles, np.zeros(cycles.size))]
    )
    assert _singular_values(["gamma", "alpha", "beta"], test).min() > 1e3 * IDENTIFIABLE
    assert _singular_values(["gamma", "n0"], test).min() < 1e-3 * IDENTIFIABLE
    assert _singular_values(["gamma", "f0"], test).min() < 1e-3 * IDENTIFIABLE


def _noisy_test(seed, sigma=0.05e-3, repetitions=1, gamma_cv=0.0):
    rng = np.random.default_rng(seed)
    cycles = _demharter_cycles()
    curves = []
    for k in range(repetitions):
        g = 5e-3 * np.exp(gamma_cv * rng.standard_normal() - gamma_cv**2 / 2)
        u = law_settlement(with_values(TRUTH, ["gamma"], [g]), DEMHARTER_PHASES, cycles)
        curves.append(SettlementCurve(f"rep {k + 1}", cycles, u + rng.normal(0, sigma, u.size)))
    return SettlementTest("synthetic Demharter", DEMHARTER_PHASES, curves)


def test_table_4_2_is_fitted_back_from_noisy_demharter_curves_within_the_95_percent_interval():
    """20 synthetic tests (Table 4-2, Demharter's load sequence, noise 0.05 mm): the 95 %
    intervals of gamma, alpha and beta cover Table 4-2 in at least 16 of 20 (a binomial
    count of 20 at 95 % falls below 16 with probability 1.6 %)."""
    covered = np.zeros(3, int)
    for seed in range(20):
        f = fit_law(START, _noisy_test(seed), ["gamma", "alpha", "beta"]).curves[0]
        assert f.identified.all()
        truth = np.array([5e-3, 0.6, 0.82])
        covered += (f.interval[:, 0] <= truth) & (truth <= f.interval[:, 1])
        assert f.sigma == pytest.approx(0.05e-3, rel=0.5)
    assert covered.min() >= 16, covered


def test_repetitions_give_the_spread_of_gamma_and_shared_exponents():
    test = _noisy_test(3, repetitions=6, gamma_cv=0.3)
    alone = fit_law(START, test, ["gamma", "alpha", "beta"])
    joint = fit_law(START, test, ["gamma", "alpha", "beta"], shared=["alpha", "beta"])
    g_alone = np.array([c.get("gamma") for c in alone.curves])
    g_joint = np.array([c.get("gamma") for c in joint.curves])
    assert g_joint == pytest.approx(g_alone, rel=0.05)
    # shared exponents: one value, Table 4-2's within its interval
    for k, true in ((1, 0.6), (2, 0.82)):
        assert len({c.value[k] for c in joint.curves}) == 1
        lo, hi = joint.curves[0].interval[k]
        assert lo <= true <= hi
    s = joint.scatter["gamma"]
    assert set(joint.scatter) == {"gamma"}
    assert s.n == 6 and s.mean == pytest.approx(g_joint.mean())
    assert s.log_sd == pytest.approx(np.std(np.log(g_joint), ddof=1))
    assert s.cv_interval[0] < 0.3 < s.cv_interval[1]
    assert s.cv_lognormal == pytest.approx(np.sqrt(np.expm1(s.log_sd_between**2)))


def test_varandas_gamma_sets_all_three_support_classes():
    law = with_values(VarandasLaw(), ["gamma"], [7e-3])
    assert law.gamma_stiff == law.gamma_normal == law.gamma_soft == 7e-3
    assert set(fit_parameters(VarandasLaw)) == {"gamma", "alpha", "beta", "n0", "f0"}


@pytest.mark.parametrize(
    ("free", "shared", "words"),
    [
        (["gamma", "level_resolution"], (), "'level_resolution' is not a parameter"),
        ([], (), "at least one parameter"),
        (["gamma", "gamma"], (), "named twice"),
        (["gamma"], ["beta"], "'beta' is not among the free"),
        (["gamma", "alpha", "beta", "n0"], (), "4 points after the start"),
    ],
)
def test_bad_fit_requests_name_the_problem(free, shared, words):
    n = np.array([0.0, 1e3, 1e4, 1e5, 4e5])
    test = SettlementTest(
        "t", DEMHARTER_PHASES, [SettlementCurve("a", n, n * 1e-8, "column 'a [mm]'")]
    )
    with pytest.raises(InputError, match=words):
        fit_law(START, test, free, shared)


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: LoadPhase(-5, 1e3), "cycles: must be a positive"),
        (lambda: LoadPhase(5, float("nan")), "force: must be a positive"),
        (lambda: SettlementCurve("a", [0, 2, 1], [0, 1, 2]), "increase"),
        (lambda: SettlementCurve("a", [0, 1], [0, float("nan")]), "finite"),
        (
            lambda: SettlementTest("t", DEMHARTER_PHASES, [SettlementCurve("a", [1, 9e5], [0, 1])]),
            "beyond the load",
        ),
    ],
)
def test_bad_tests_are_refused(make, words):
    with pytest.raises(InputError, match=words):
        make()
