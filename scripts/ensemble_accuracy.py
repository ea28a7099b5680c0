"""The re-evaluation rules on an ensemble of scattered samples (issue 23).

    python scripts/ensemble_accuracy.py run N [--rules RULE ...] [--workers 2] [--smooth]
                                           [--take docs/data/scatter-accuracy.json]
    python scripts/ensemble_accuracy.py stats

``run``: samples 0 .. N-1 of the benchmark with the scatter of the shipped uncertainty
example (``benchmark-sample-<i>-S``, as ``scripts/run_reevaluation.py --scattered``
runs them), each under every rule (default: ``reference``, the literal rule at
0.05 mm, and ``controlled``, the default rule; any name of ``run_reevaluation.RULES``),
into ``docs/data/scatter-ensemble.json``; ``--smooth`` adds the case without scatter
(``benchmark-smooth-S``) under each rule but the reference. A finished run is written
at once and runs already there are kept, so an interrupted run loses nothing. ``--take FILE`` first
copies the runs of those samples and rules that FILE holds (another output of
``run_reevaluation``, e.g. docs/data/scatter-accuracy.json), so that expensive
reference runs are not made twice; the file's records keep their version.

``stats``: what an uncertainty study would report from each rule's runs against what
it reports from the reference's: per quantity the mean, P50 and P90 over the samples;
the mean of the per-sample differences with its standard error; and the Monte Carlo
standard error of the reference's statistic at the shipped example's 32 samples (the
study's bootstrap over the samples at hand, scaled by sqrt(n / 32)). A rule's error in
a statistic adds to the Monte Carlo error in quadrature: an error of half the standard
error makes the total 12 % larger. Written into the JSON (``stats``);
`benchmarks/bench_speed.py` renders it in docs/speed.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

OUT = ROOT / "docs" / "data" / "scatter-ensemble.json"
#: The same case without scatter: what a member costs against.
SMOOTH = "benchmark-smooth-S"
#: Samples of the shipped uncertainty example (``uncertainty-transition``).
SHIPPED_SAMPLES = 32
#: The final figures an uncertainty study reports percentiles of.
QUANTITIES = (
    "max_settlement_mm",
    "max_gap_mm",
    "dynamic_factor_percent",
    "cv_percent",
    "max_sr_mm",
)
STATISTICS = ("mean", "P50", "P90")


def _statistic(name: str):
    if name == "mean":
        return np.mean
    q = float(name[1:])
    return lambda v: float(np.percentile(v, q))


def compare(ref: np.ndarray, run: np.ndarray, n_target: int = SHIPPED_SAMPLES) -> dict:
    """One quantity over the samples: a rule's statistics against the reference's.

    Parameters
    ----------
    ref, run : the quantity of each sample under the reference and under the rule
        (the same samples in the same order)
    n_target : the ensemble size the Monte Carlo error is given for

    Returns
    -------
    out : per statistic (``mean``, ``P50``, ``P90``): the reference's value, the rule's
        difference from it, the reference's Monte Carlo standard error at
        ``n_target`` samples and the ratio of the difference to it; and
        ``paired``: the per-sample differences' mean and its standard error, their
        standard deviation and the largest, beside the reference's spread over the
        samples (standard deviation)
    """
    from tracktransition.studies.uncertainty import _bootstrap_se

    ref, run = np.asarray(ref, float), np.asarray(run, float)
    n = ref.size
    out: dict = {"n": n}
    for name in STATISTICS:
        f = _statistic(name)
        se = _bootstrap_se(ref, f) * math.sqrt(n / n_target)
        diff = float(f(run) - f(ref))
        out[name] = {"reference": float(f(ref)), "difference": diff, "se": se,
                     "ratio": abs(diff) / se if se > 0 else math.inf}  # fmt: skip
    d = run - ref
    sd = float(d.std(ddof=1)) if n > 1 else math.nan
    out["paired"] = {"mean": float(d.mean()), "se": sd / math.sqrt(n), "sd": sd,
                     "largest": float(d[np.argmax(np.abs(d))]),
                     "spread": float(ref.std(ddof=1)) if n > 1 else math.nan}  # fmt: skip
    return out


def stats(data: dict) -> dict:
    """Every rule's comparison with the reference over the samples both ran."""
    runs = data["runs"]
    rules = sorted({r for v in runs.values() for r in v} - {"reference"})
    out: dict = {"n_target": SHIPPED_SAMPLES, "rules": {}}
    for rule in rules:
        samples = sorted((s for s, v in runs.items()
                      if s.startswith("benchmark-sample-") and "reference" in v and rule in v),
                         key=lambda s: int(s.split("-")[2]))  # fmt: skip
        if len(samples) < 2:
            continue
        row: dict = {
            "samples": [int(s.split("-")[2]) for s in samples],
            "train_runs": {k: [runs[s][k]["train_runs"] for s in samples]
                           for k in ("reference", rule)},
            "cpu_s": {k: [runs[s][k]["cpu_s"] for s in samples] for k in ("reference", rule)},
            "quantities": {},
        }  # fmt: skip
        smooth = runs.get(SMOOTH, {}).get(rule)
        if smooth:
            row["smooth"] = {"train_runs": smooth["train_runs"], "cpu_s": smooth["cpu_s"]}
        for q in QUANTITIES:
            ref = np.array([runs[s]["reference"]["summary"][q] for s in samples], float)
            run = np.array([runs[s][rule]["summary"][q] for s in samples], float)
            row["quantities"][q] = compare(ref, run)
        out["rules"][rule] = row
    return out


def _run(args) -> None:
    from run_reevaluation import RULES, run_one

    data = json.loads(OUT.read_text()) if OUT.exists() else {}
    runs = data.setdefault("runs", {})
    names = [f"benchmark-sample-{i}-S" for i in range(args.n)]
    if args.smooth:
        names.append(SMOOTH)
    for rule in args.rules:
        if rule not in RULES:
            raise SystemExit(f"--rules: unknown rule {rule!r}; one of {', '.join(RULES)}")
    if args.take:
        other = json.loads(Path(args.take).read_text())
        for n in names:
            for r in args.rules:
                if r in other.get(n, {}) and r not in runs.get(n, {}):
                    runs.setdefault(n, {})[r] = other[n][r] | {"taken_from": args.take}
    todo = [(n, r) for r in args.rules for n in names
            if r not in runs.get(n, {}) and not (n == SMOOTH and r == "reference")]  # fmt: skip
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1, sort_keys=True))
    with ProcessPoolExecutor(args.workers) as pool:
        jobs = {pool.submit(run_one, n, r): (n, r) for n, r in todo}
        for job in as_completed(jobs):
            n, r = jobs[job]
            runs.setdefault(n, {})[r] = job.result()
            OUT.write_text(json.dumps(data, indent=1, sort_keys=True))
            print(f"{n} {r}: {runs[n][r]['cpu_s']:.0f} s CPU", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the samples")
    r.add_argument("n", type=int, help="samples 0 .. N-1")
    r.add_argument("--rules", nargs="*", default=["reference", "controlled"])
    r.add_argument("--workers", type=int, default=1)
    r.add_argument("--take", default=None, help="a run_reevaluation JSON to copy runs from")
    r.add_argument("--smooth", action="store_true",
                   help="also the case without scatter (not under the reference)")  # fmt: skip
    sub.add_parser("stats", help="the ensemble statistics of the runs")
    args = ap.parse_args()
    if args.command == "run":
        _run(args)
    else:
        data = json.loads(OUT.read_text())
        data["stats"] = stats(data)
        OUT.write_text(json.dumps(data, indent=1, sort_keys=True))
        for rule, row in data["stats"]["rules"].items():
            print(f"{rule} against the reference, samples {row['samples']}:")
            for q, v in row["quantities"].items():
                cells = "  ".join(f"{k} {v[k]['difference']:+.3f} ({v[k]['ratio']:.2f} SE)"
                                  for k in STATISTICS)  # fmt: skip
                print(f"  {q}: {cells}")


if __name__ == "__main__":
    main()
