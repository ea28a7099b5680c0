"""Twin experiments of the assimilation (issue 22 §5); writes docs/data/assimilation.json.

    python scripts/run_assimilation_twins.py [--twins 20] [--longterm] [--members 64]

``--twins 0 --longterm`` runs the long-term twin alone and adds it to the file.

Each twin draws a hidden gamma field from the prior (Table 4-3's classes times a common
level of CV 0.5 and a sleeper scatter of CV 0.3), surveys every settling sleeper of the
chapter 6 benchmark at 0, 10, 20 and 40 MGT with 0.5 mm noise, and calibrates with 64
members and 4 assimilations; the forecast check holds the truth's largest SR at 80 MGT
against the posterior's 90 % interval of it. The forward model is the Varandas law under
one constant load per sleeper (tracktransition.assimilation.reference), in closed form,
so that many twins are cheap; ``--longterm`` adds one twin with the long-term loop
itself on the short test transition (tests/assimilation/short.toml), ``--members``
members (64 by default, the package's: with 32 on this twin's 26 sleepers the ensemble's
sampling error alone leaves the intervals of the linearised problem well short of its
exact posterior's, scripts/diagnose_longterm_twin.py), which takes some twenty minutes
of CPU or more. The N0 twin frees N0 with one survey beyond the reference.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from tracktransition import __version__
from tracktransition._atomic import strict_json
from tracktransition.assimilation import Prior, Problem, Settings, assimilate, surveys_on
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm.loop import LongTermOptions

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "data" / "assimilation.json"
MGT = 1e6 / 19.5
NOISE = 0.5e-3
#: The traffic of the forecast check: the largest SR there against its 90 % interval [MGT].
SR_AT = 80.0


def _surveys(p: Problem, truth, mgt, seed):
    stops = tuple(np.asarray(mgt, float) * MGT)
    run = closed_form(replace(p, stops=stops), truth, stops[-1])
    first = int(np.flatnonzero(p.layout.in_design)[0])
    s = run.at_surveys[:, p.settles - first]
    s = s - s[0] + NOISE * np.random.default_rng(seed).standard_normal(s.shape)
    s[0] = 0.0
    seats = p.layout.number[p.settles]
    k = len(stops)
    return surveys_on(
        p.design, "seat", np.tile(seats, k), np.repeat(stops, seats.size), s.ravel(), noise=NOISE
    )


def _cover(a, truth) -> float:
    n = a.n_sleepers
    lo, hi = np.quantile(a.params[-1][:, :n], [0.05, 0.95], axis=0)
    return float(np.mean((truth[:n] >= lo) & (truth[:n] <= hi)))


def _sr_covered(p: Problem, a, truth, sv, at: float) -> tuple[bool, float, float, float]:
    """Whether the posterior's 90 % interval of the largest SR at traffic ``at`` holds the
    truth's: (covered, truth, P5, P95) [m]. Each posterior member's run reaches the
    forecast's horizon; its largest SR at ``at`` is interpolated in traffic."""
    true = float(closed_form(replace(p, stops=tuple(sv.traffic)), truth, at).max_sr[-1])
    got = [float(np.interp(at, r.traffic, r.max_sr)) for r in a.posterior if not r.error]
    lo, hi = np.quantile(got, [0.05, 0.95])
    return bool(lo <= true <= hi), true, float(lo), float(hi)


def _longterm(args) -> dict:
    """The twin with the long-term loop as the forward model, on the short transition."""
    design = load_design(ROOT / "tests" / "assimilation" / "short.toml")
    pl = Problem(design, load_vehicle("P"), 300 / 3.6, "S", LongTermOptions(tolerance=5e-5))
    truth = twin_truth(pl, Prior(), seed=4)
    sv = twin_surveys(pl, truth, np.array([0.0, 5, 10, 20]) * MGT, noise=0.3e-3)
    t0 = time.process_time()
    settings = Settings(members=args.members, iterations=args.iterations, horizon=40 * MGT)
    a = assimilate(pl, sv, Prior(), settings)
    return {
        "design": design.name,
        "sleepers": pl.n_sleepers,
        "members": args.members,
        "iterations": args.iterations,
        "coverage": _cover(a, truth),
        "spread_ratio": float(np.median(a.spread_ratio)),
        "failed": a.failed.tolist(),
        "cpu_s": time.process_time() - t0,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--twins", type=int, default=20)
    ap.add_argument("--longterm", action="store_true")
    ap.add_argument("--members", type=int, default=64)
    ap.add_argument("--iterations", type=int, default=4)
    args = ap.parse_args()
    old = json.loads(DOCS.read_text()) if DOCS.exists() else {}
    if args.twins == 0:
        out = old
    else:
        out = _closed_form_twins(args.twins)
        if "longterm" in old:  # the long-term twin is kept unless run again
            out["longterm"] = old["longterm"]
    if args.longterm:
        out["longterm"] = _longterm(args)
    DOCS.write_text(strict_json(out, indent=1) + "\n")
    print(json.dumps({k: v for k, v in out.items() if k != "coverage"}, indent=1))
    print(f"coverage: {out['coverage']['mean']:.3f} over {out['coverage']['twins']} twins")


def _closed_form_twins(twins: int) -> dict:
    p = Problem(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S")
    out: dict = {
        "version": __version__,
        "noise_mm": NOISE * 1e3,
        "members": 64,
        "iterations": 4,
        "surveys_mgt": [0, 10, 20, 40],
        "sleepers": p.n_sleepers,
    }
    cover, ratio, sr = [], {"two": [], "four": []}, []
    for k in range(twins):
        truth = twin_truth(p, Prior(), seed=1000 + k)
        sv = _surveys(p, truth, [0, 10, 20, 40], k)
        a = assimilate(p, sv, Prior(), Settings(seed=k), forward=closed_form)
        cover.append(_cover(a, truth))
        sr.append(_sr_covered(p, a, truth, sv, SR_AT * MGT))
        ratio["four"].append(float(np.median(a.spread_ratio)))
        sv = _surveys(p, truth, [0, 40], k)
        b = assimilate(p, sv, Prior(), Settings(seed=k), forward=closed_form)
        ratio["two"].append(float(np.median(b.spread_ratio)))
    out["coverage"] = {"per_twin": cover, "mean": float(np.mean(cover)), "twins": twins}
    out["sr_forecast"] = {
        "at_mgt": SR_AT,
        "covered": int(sum(c for c, *_ in sr)),
        "twins": twins,
        "per_twin_mm": [
            {"covered": c, "truth": 1e3 * t, "p5": 1e3 * lo, "p95": 1e3 * hi} for c, t, lo, hi in sr
        ],
    }
    out["spread_ratio"] = {k: float(np.median(v)) for k, v in ratio.items()}
    pn = replace(p, free=("n0",))
    truth = twin_truth(pn, Prior(), seed=77)
    a = assimilate(pn, _surveys(pn, truth, [0, 20], 77), Prior(), Settings(), forward=closed_form)
    out["n0"] = a.diagnostics()["scalars"]["n0"]
    return out


if __name__ == "__main__":
    main()
