"""§4.2 on synthetic data: Table 4-2's law under Demharter's load sequence, with noise,
fitted back; writes docs/data/fit_law.json, and with --write-example the catalogue's
settlement test ``demharter-synthetic`` (TOML and CSV).

    python scripts/run_fit_law.py [--write-example]

Everything is made by the tool itself: the curves are the Varandas law of Table 4-2
(F0 50 kN, N0 1e5, alpha 0.6, beta 0.82, gamma 5 mm) run through the long-term loop's
law contract (tracktransition.settlement.measured.law_settlement) under 0.5 million
cycles at 0.2 N/mm^2 and 0.3 million at 0.3 N/mm^2 on 2826 cm^2, with Gaussian noise.
The six repetitions of the example draw their gamma from a log-normal of mean 5 mm and
CV 0.3 (a choice: Demharter's spread is in the lost Fig. 4-2).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

from tracktransition import __version__, api
from tracktransition.io.fit_files import strict_json
from tracktransition.settlement.fit import fit_law, with_values
from tracktransition.settlement.laws import generalized_harmonic
from tracktransition.settlement.measured import (
    DEMHARTER_PHASES,
    LoadPhase,
    SettlementCurve,
    SettlementTest,
    law_settlement,
)
from tracktransition.settlement.posterior import sample_posterior
from tracktransition.settlement.varandas import VarandasLaw

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "data" / "fit_law.json"
CATALOG = ROOT / "src" / "tracktransition" / "catalog" / "settlement_tests"
TABLE_4_2 = {"gamma": 5e-3, "f0": 50e3, "n0": 1e5, "alpha": 0.6, "beta": 0.82}
TRUTH = with_values(VarandasLaw(), list(TABLE_4_2), list(TABLE_4_2.values()))
#: Where the fits start: away from Table 4-2.
START = with_values(TRUTH, ["gamma", "alpha", "beta"], [8e-3, 0.9, 0.6])
FREE = ["gamma", "alpha", "beta"]
NOISE = 0.05e-3  # [m]
GAMMA_CV = 0.3
SEED = 4
COVERAGE_TESTS = 100
#: The posterior's steps per walker and burn-in: the walkers start in the least-squares
#: ellipse, so a short burn-in; emcee asks for 50 autocorrelation times after it.
STEPS, BURN = 3000, 500


def demharter_cycles() -> np.ndarray:
    """0, then 20 points spaced geometrically in phase 1 and 12 in phase 2 [-]."""
    p1 = np.round(np.geomspace(10, 5e5, 20))
    p2 = 5e5 + np.round(np.geomspace(10, 3e5, 12))
    return np.concatenate([[0.0], p1, p2])


def synthetic(seed: int, repetitions: int, gamma_cv: float) -> tuple[SettlementTest, list]:
    """A synthetic Demharter test and the true gamma of each repetition [m]."""
    rng = np.random.default_rng(seed)
    n = demharter_cycles()
    curves, gammas = [], []
    for k in range(repetitions):
        g = 5e-3 * float(np.exp(gamma_cv * rng.standard_normal() - gamma_cv**2 / 2))
        u = law_settlement(with_values(TRUTH, ["gamma"], [g]), DEMHARTER_PHASES, n)
        u[1:] += rng.normal(0.0, NOISE, u.size - 1)  # the reading at 0 is the zero
        curves.append(SettlementCurve(f"rep {k + 1}", n, np.round(u * 1e3, 4) * 1e-3))
        gammas.append(g)
    return SettlementTest("demharter-synthetic", DEMHARTER_PHASES, curves), gammas


def write_example(test: SettlementTest, gammas: list) -> None:
    """The catalogue's settlement test: its TOML and its CSV (wide, settlement in mm)."""
    header = ",".join(["cycles"] + [f"{c.name} [mm]" for c in test.curves])
    rows = [
        ",".join([f"{n:.0f}"] + [f"{c.settlement[i] * 1e3:.4f}" for c in test.curves])
        for i, n in enumerate(test.curves[0].cycles)
    ]
    note = (
        "# Synthetic repetitions of Demharter's test (§4.2), made by scripts/run_fit_law.py:\n"
        "# Table 4-2's law (alpha 0.6, beta 0.82, F0 50 kN, N0 1e5), gamma drawn log-normal\n"
        f"# (mean 5 mm, CV {GAMMA_CV}), Gaussian noise {NOISE * 1e3} mm; not measurements.\n"
        f"# true gamma [mm]: {', '.join(f'{g * 1e3:.4f}' for g in gammas)}\n"
    )
    (CATALOG / "demharter-synthetic.csv").write_text(note + header + "\n" + "\n".join(rows) + "\n")
    (CATALOG / "demharter-synthetic.toml").write_text(
        "# Demharter's laboratory test (§4.2) with synthetic curves: a 30 cm ballast bed on a\n"
        "# 30 cm frost protection layer, half a B70 sleeper's contact area. The six curves are\n"
        "# made by the tool from Table 4-2 (see the CSV's head), not digitised from Fig. 4-2,\n"
        "# which is lost with the dissertation's figures.\n"
        'name = "demharter-synthetic"\n'
        'description = "Demharter (1982) load sequence, six synthetic repetitions from '
        'Table 4-2 (gamma log-normal, CV 0.3), noise 0.05 mm"\n'
        'data = "demharter-synthetic.csv"\n'
        'contact_area = "2826 cm^2"\n\n'
        '[[phases]]\ncycles = 500000\npressure = "0.2 N/mm^2"\n\n'
        '[[phases]]\ncycles = 300000\npressure = "0.3 N/mm^2"\n\n'
        "# Table 4-2's reference values; gamma, alpha and beta start here and are fitted\n"
        '[law]\nlaw = "varandas"\nn0 = 100000\nf0 = "50 kN"\n'
    )


def closed_form() -> dict:
    """Noise-free curve under one constant load: the fit gives Table 4-2 back exactly."""
    n = np.round(np.geomspace(1, 1e6, 30))
    f = 60e3
    u = 5e-3 * (f / 50e3) ** 1.6 * generalized_harmonic(n, 0.82) / generalized_harmonic(1e5, 0.82)
    test = SettlementTest("constant load", [LoadPhase(1e6, f)], [SettlementCurve("a", n, u)])
    c = fit_law(with_values(TRUTH, ["gamma", "beta"], [9e-3, 0.5]), test, ["gamma", "beta"]).curves[
        0
    ]
    three = fit_law(START, test, FREE).curves[0]
    return {
        "force_kN": f / 1e3,
        "gamma_rel_error": abs(c.get("gamma") / 5e-3 - 1),
        "beta_rel_error": abs(c.get("beta") / 0.82 - 1),
        "max_residual_mm": float(np.abs(c.residual).max() * 1e3),
        "alpha_free_identified": dict(zip(three.names, map(bool, three.identified))),
    }


def coverage() -> dict:
    """Single synthetic curves: how often the 95 % intervals cover Table 4-2."""
    truth = np.array([5e-3, 0.6, 0.82])
    hits, width, t0, c0 = np.zeros(3), [], time.perf_counter(), time.process_time()
    for seed in range(COVERAGE_TESTS):
        test, _ = synthetic(1000 + seed, 1, 0.0)
        c = fit_law(START, test, FREE).curves[0]
        hits += (c.interval[:, 0] <= truth) & (truth <= c.interval[:, 1])
        width.append((c.interval[:, 1] - c.interval[:, 0]) / 2 / truth)
    return {
        "tests": COVERAGE_TESTS,
        "covered": dict(zip(FREE, (hits / COVERAGE_TESTS).tolist())),
        "median_half_width_rel": dict(zip(FREE, np.median(width, axis=0).tolist())),
        "wall_s_per_fit": (time.perf_counter() - t0) / COVERAGE_TESTS,
        "cpu_s_per_fit": (time.process_time() - c0) / COVERAGE_TESTS,
    }


def repetitions(test, gammas) -> dict:
    """The six repetitions: alone, and with alpha and beta shared."""
    out = {
        "true_gamma_mm": [g * 1e3 for g in gammas],
        "true_gamma_cv_sample": float(np.std(gammas, ddof=1) / np.mean(gammas)),
    }
    for key, shared in (("alone", ()), ("shared_alpha_beta", ("alpha", "beta"))):
        t0 = time.perf_counter()
        f = fit_law(START, test, FREE, shared)
        wall = time.perf_counter() - t0
        s = f.scatter["gamma"]
        out[key] = {
            "wall_s": wall,
            "curves": [
                {
                    "name": c.curve,
                    "values": c.value.tolist(),
                    "lower": c.interval[:, 0].tolist(),
                    "upper": c.interval[:, 1].tolist(),
                    "sigma_mm": c.sigma * 1e3,
                }
                for c in f.curves
            ],
            "gamma_mean_mm": s.mean * 1e3,
            "gamma_cv": s.cv,
            "gamma_cv_lognormal": s.cv_lognormal,
            "gamma_cv_interval_90": list(s.cv_interval),
        }
    return out


def posterior(test) -> dict:
    """emcee on the first repetition; ArviZ's diagnostics beside the least squares."""
    one = SettlementTest(test.name, test.phases, test.curves[:1])
    t0, c0 = time.perf_counter(), time.process_time()
    f = sample_posterior(fit_law(START, one, FREE), walkers=32, steps=STEPS, burn=BURN, seed=1)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    p, c = f.posterior[0], f.curves[0]
    return {
        "walkers": 32,
        "steps": STEPS,
        "burn": p.burn,
        "wall_s": wall,
        "cpu_s": cpu,
        "acceptance": p.acceptance,
        "converged": p.converged,
        "autocorrelation_steps": dict(zip(p.labels, p.autocorrelation.tolist())),
        "stats": p.stats,
        "least_squares": {
            n: {"value": float(v), "lower": float(lo), "upper": float(hi)}
            for n, v, (lo, hi) in zip(c.names, c.value, c.interval)
        },
    }


def machine() -> dict:
    """Cores and load of this machine while the timings were taken."""
    return {"cores": os.cpu_count(), "load_average_1min": os.getloadavg()[0]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--write-example", action="store_true", help="rewrite the catalogue test")
    args = ap.parse_args()
    test, gammas = synthetic(SEED, 6, GAMMA_CV)
    if args.write_example:
        write_example(test, gammas)
    shipped = api.fit_law("demharter-synthetic", free=FREE, shared=["alpha", "beta"])
    data = {
        "version": __version__,
        "machine": machine(),
        "table_4_2": TABLE_4_2,
        "noise_mm": NOISE * 1e3,
        "gamma_cv": GAMMA_CV,
        "points_per_curve": int(demharter_cycles().size),
        "closed_form": closed_form(),
        "coverage": coverage(),
        "repetitions": repetitions(test, gammas),
        "catalogue_matches": bool(
            np.allclose(
                [c.get("gamma") for c in shipped.fit.curves],
                [c.get("gamma") for c in fit_law(START, test, FREE, ("alpha", "beta")).curves],
                rtol=1e-3,
            )
        ),
        "not_identified": {
            k: [n for n, ok in zip(c.names, c.identified) if not ok]
            for k, free in (("gamma+n0", FREE + ["n0"]), ("gamma+f0", FREE + ["f0"]))
            for c in fit_law(
                START, SettlementTest(test.name, test.phases, test.curves[:1]), free
            ).curves
        },
        "posterior": posterior(test),
    }
    DOCS.write_text(strict_json(data))
    print(json.dumps({k: data[k] for k in ("closed_form", "coverage")}, indent=1))
    print("wrote", DOCS)


if __name__ == "__main__":
    main()
