"""Why the long-term twin of run_assimilation_twins.py under-covers (issue 22 §5).

    python scripts/diagnose_longterm_twin.py [--twins 40] [--branch] > diagnosis.json

The twin of ``run_assimilation_twins.py --longterm`` (short transition, seed 4, four
surveys to 20 MGT, 0.3 mm noise), taken apart in three measurements:

1. smoothness: a member's observations as one sleeper's log gamma moves by 0.002 to
   0.1 about the truth, the scatter about a quadratic fit (the controlled rule picks
   other step sequences as gamma moves);
2. the linearised problem: the Jacobian of the observations at the truth (forward
   differences of 0.05 in each log gamma, n + 1 long-term runs), its exact Gaussian
   posterior (the prior's covariance: a common level and the sleepers' scatter) and
   its 90 % coverage of the truth on the twin's own data; then ES-MDA with the
   package's update on that linear model over ``--twins`` twins drawn from the prior,
   for several ensemble sizes and localisation widths, beside the exact posterior's
   coverage of the same twins and that of as many draws of the exact posterior as the
   ensemble has members, counted as the twin counts (the 5 and 95 % quantiles of a
   few draws hold less than 90 % of a further one): what the ensemble's sampling
   error costs alone;
3. nonlinearity: the linearisation's error at members of the prior ensemble (the
   first stage of the assimilation), against the noise; with ``--branch`` also the
   settlement at the prior's median as one sleeper near the ballastless side moves,
   under the controlled rule and the literal rule at 0.05 mm (some ten minutes).

It writes nothing but its JSON on stdout.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from tracktransition.assimilation import Prior, Problem, run_member
from tracktransition.assimilation.esmda import esmda_update, inflation
from tracktransition.assimilation.run import _observe, _tapers, prior_ensemble
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm.loop import LongTermOptions

ROOT = Path(__file__).resolve().parents[1]
MGT = 1e6 / 19.5
STEP = 0.05  # forward-difference step in log gamma [-]
Z90 = 1.6448536269514722  # two-sided 90 % of a normal


def _problem(**options) -> tuple[Problem, np.ndarray, object]:
    design = load_design(ROOT / "tests" / "assimilation" / "short.toml")
    opt = LongTermOptions(**{"tolerance": 5e-5, **options})
    p = Problem(design, load_vehicle("P"), 300 / 3.6, "S", opt)
    truth = twin_truth(p, Prior(), seed=4)
    sv = twin_surveys(p, truth, np.array([0.0, 5, 10, 20]) * MGT, noise=0.3e-3)
    return replace(p, stops=tuple(float(t) for t in sv.traffic)), truth, sv


def _g(p, sv, z) -> tuple[np.ndarray, int]:
    run = run_member(p, z, float(sv.traffic[-1]))
    if run.error:
        raise RuntimeError(run.error)
    return _observe(p, sv, run), run.train_runs


def _smoothness(p, sv, truth, seat: int) -> dict:
    h = np.array([0.0, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1])
    g = []
    for dz in h:
        z = truth.copy()
        z[seat] += dz
        g.append(_g(p, sv, z)[0])
    a = np.vstack([np.ones_like(h), h, h**2]).T
    r = np.asarray(g) - a @ np.linalg.lstsq(a, np.asarray(g), rcond=None)[0]
    return {"sleeper": seat, "scatter_rms_um": float(np.sqrt(np.mean(r**2)) * 1e6),
            "scatter_max_um": float(np.abs(r).max() * 1e6)}  # fmt: skip


def _jacobian(p, sv, z0) -> tuple[np.ndarray, np.ndarray]:
    g0 = _g(p, sv, z0)[0]
    jac = np.empty((g0.size, z0.size))
    for i in range(z0.size):
        z = z0.copy()
        z[i] += STEP
        jac[:, i] = (_g(p, sv, z)[0] - g0) / STEP
    return g0, jac


def _prior_cov(n: int, prior: Prior) -> np.ndarray:
    level = math.log1p(prior.level_cv**2)
    return level * np.ones((n, n)) + math.log1p(prior.sleeper_cv**2) * np.eye(n)


def _linearised(p, sv, truth, g0, jac, twins: int) -> dict:
    n = truth.size
    sd = sv.sigma[sv.observed]
    cov = _prior_cov(n, Prior())
    post = np.linalg.inv(np.linalg.inv(cov) + jac.T @ (jac / sd[:, None] ** 2))
    post_sd = np.sqrt(np.diag(post))

    def fwd(m):
        return g0 + (m - truth) @ jac.T

    chol = np.linalg.cholesky(post)

    def exact_mean(d):
        return post @ (jac.T @ ((d - g0 + jac @ truth) / sd**2))

    def exact_cover(d, t):
        return float(np.mean(np.abs(t - exact_mean(d)) <= Z90 * post_sd))

    def sampled_cover(d, t, members, seed):
        """The exact posterior drawn ``members`` times, its bands counted as the twin's."""
        z = np.random.default_rng(seed).standard_normal((members, n))
        lo, hi = np.quantile(exact_mean(d) + z @ chol.T, [0.05, 0.95], axis=0)
        return float(np.mean((t >= lo) & (t <= hi)))

    def esmda(d, members, loc, seed):
        m = prior_ensemble(p, Prior(), members, seed)
        md, dd = _tapers(p, sv, loc)
        for i, a in enumerate(inflation(4)):
            rng = np.random.default_rng(np.random.SeedSequence([seed, i + 1]))
            m = esmda_update(m, fwd(m), d, sd, a, rng, md, dd)
        lo, hi = np.quantile(m, [0.05, 0.95], axis=0)
        return m, lo, hi

    out = {
        "exact_spread_ratio": float(np.median(post_sd / np.sqrt(np.diag(cov)))),
        "exact_coverage_twin_data": exact_cover(sv.value[sv.observed], truth),
        "esmda": [],
    }
    rng = np.random.default_rng(7)
    draws = []
    for k in range(twins):
        t = twin_truth(p, Prior(), seed=100 + k)
        draws.append((t, fwd(t[None])[0] + sd * rng.standard_normal(sd.size)))
    for members, loc in [(32, 3.0), (32, 2.0), (32, 0.0), (64, 3.0), (64, 2.0), (128, 3.0)]:
        cover, exact, sampled = [], [], []
        for k, (t, d) in enumerate(draws):
            _, lo, hi = esmda(d, members, loc, k)
            cover.append(float(np.mean((t >= lo) & (t <= hi))))
            exact.append(exact_cover(d, t))
            sampled.append(sampled_cover(d, t, members, k))
        _, lo, hi = esmda(sv.value[sv.observed], members, loc, 0)
        out["esmda"].append({
            "members": members, "localisation_m": loc, "twins": twins,
            "coverage": float(np.mean(cover)), "coverage_sd_over_twins": float(np.std(cover)),
            "exact_coverage": float(np.mean(exact)),
            "exact_sampled_coverage": float(np.mean(sampled)),
            "coverage_twin_data_seed0": float(np.mean((truth >= lo) & (truth <= hi))),
        })  # fmt: skip
    return out


def _nonlinearity(p, sv, truth, g0, jac, members: int) -> dict:
    m = prior_ensemble(p, Prior(), 32, 0)[:members]
    rows = []
    for z in m:
        g, runs = _g(p, sv, z)
        lin = g0 + jac @ (z - truth)
        err = float(np.sqrt(np.mean((g - lin) ** 2)) * 1e3)
        big = float(g.max() * 1e3)
        rows.append({"level": float(z.mean()), "train_runs": runs, "largest_mm": big,
                     "linearisation_error_rms_mm": err})  # fmt: skip
    return {"truth_train_runs": _g(p, sv, truth)[1], "noise_mm": 0.3, "prior_members": rows}


def _branch(seat: int = 24, watch: int = 20) -> dict:
    out = {}
    rules = {"controlled_0.02mm": {"tolerance": 2e-5},
             "literal_0.05mm": {"reevaluation": "literal", "delta_s": 0.05e-3}}  # fmt: skip
    for name, opt in rules.items():
        p, truth, sv = _problem(**opt)
        rows = []
        for dz in (0.0, 0.01, 0.02, 0.05):
            z = np.zeros(truth.size)
            z[seat] += dz
            g, runs = _g(p, sv, z)
            rows.append({"dz": dz, "train_runs": runs, "mm": float(g[-truth.size + watch] * 1e3)})
        out[name] = rows
    return {"moved_sleeper": seat, "watched_sleeper": watch, "at_20_mgt": out}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--twins", type=int, default=40)
    ap.add_argument("--prior-members", type=int, default=6)
    ap.add_argument("--branch", action="store_true")
    args = ap.parse_args()
    p, truth, sv = _problem()
    g0, jac = _jacobian(p, sv, truth)
    out = {
        "smoothness": _smoothness(p, sv, truth, 12),
        "linearised": _linearised(p, sv, truth, g0, jac, args.twins),
        "nonlinearity": _nonlinearity(p, sv, truth, g0, jac, args.prior_members),
    }
    if args.branch:
        out["branch"] = _branch()
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
