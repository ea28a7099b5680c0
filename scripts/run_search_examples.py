"""Run the shipped optimisation and uncertainty examples; write docs/data/search.json.

    python scripts/run_search_examples.py [--only optimise|refine|uncertainty] [--workers 2]
        [--out results/examples]

Each example runs into its own folder under --out (run again to continue an
interrupted one: finished cases and trials are kept). The JSON holds what the
validation document and the closing note report: the best designs and the
references, the percentiles, and the wall time on this machine.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

import numpy as np

import tracktransition as tt

DOCS = Path(__file__).resolve().parents[1] / "docs" / "data" / "search.json"
#: the search settings an optimisation's record keeps (its spec's fields)
SETTINGS = ("trials", "sampler", "startup", "startup_trials", "screen", "penalty", "restart_after")
#: the settings of optimise-transition before a record kept them (the file at b852862)
EARLIER = {"trials": 150, "sampler": "tpe", "startup": "qmc", "startup_trials": 32,
           "screen": True, "penalty": None, "restart_after": None}  # fmt: skip


def _clean(x):
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    if isinstance(x, (float, np.floating)):
        return None if not math.isfinite(x) else float(x)
    if isinstance(x, np.integer):
        return int(x)
    return x


def _trials_wall(out: Path) -> float | None:
    """Seconds from the first trial's start to the last one's end, over every search of
    the journal (its restarts) and resumed calls (minus nothing: a pause between calls
    counts, so resume at once)."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.ERROR)
    storage = JournalStorage(JournalFileBackend(str(out / "optuna.journal")))
    ts = [
        t
        for name in optuna.get_all_study_names(storage)
        for t in optuna.load_study(study_name=name, storage=storage).trials
        if t.datetime_complete is not None
    ]
    if not ts:
        return None
    first = min(t.datetime_start for t in ts)
    return (max(t.datetime_complete for t in ts) - first).total_seconds()


def optimise(out: Path, workers: int, name: str = "optimise-transition") -> dict:
    t0 = time.perf_counter()
    r = tt.optimise(name, out, workers=workers)
    wall = time.perf_counter() - t0
    ref = r.references.get("L123_U2", {})
    keys = ("dynamic_factor_percent", "max_sr_mm")
    better = [t for t in r.trials if t.feasible and all(t.outputs[k] < ref[k] for k in keys)]
    best = r.best
    return {
        "settings": {k: getattr(r.spec, k) for k in SETTINGS},
        "wall_s": _trials_wall(out) or wall,
        "wall_s_last_call": wall,
        "workers": workers,
        "trials": len(r.trials),
        "failed": sum(t.state == "FAIL" for t in r.trials),
        "feasible": sum(t.feasible for t in r.trials),
        "reference_L123_U2": ref,
        "start_trial": {"values": r.trials[0].values, "outputs": r.trials[0].outputs},
        "front": [{"trial": t.number, "values": t.values, "outputs": t.outputs} for t in r.front],
        "best": None
        if best is None
        else {"trial": best.number, "values": best.values, "outputs": best.outputs},
        "better_than_L123_U2": [t.number for t in better],
        "first_trial_better_than_L123_U2": better[0].number if better else None,
    }


def uncertainty(out: Path, workers: int) -> dict:
    t0 = time.perf_counter()
    r = tt.uncertainty("uncertainty-transition", out, workers=workers)
    wall = time.perf_counter() - t0
    res = {"wall_s": wall, "workers": workers, "samples": r.spec.samples, "designs": {}}
    for d, st in r.stats.items():
        final = st["final_max_sr_mm"]
        res["designs"][d] = {
            "n": st["n"],
            "failed": st["failed"],
            "final_max_sr_mm": {f"P{q}": float(np.percentile(final, q)) for q in (10, 50, 90)},
            "final_max_sr_mm_P90_se": st["P90_final_max_sr_mm_se"],
            "final_max_sr_mm_mean": float(final.mean()),
            "final_max_sr_mm_mean_se": float(final.std(ddof=1) / math.sqrt(final.size)),
            "to_threshold": st["to_threshold"],
            "p_exceed_at_end": {k: float(v[-1]) for k, v in st["p_exceed"].items()},
            "p_exceed_at_end_se": {k: float(v[-1]) for k, v in st["p_exceed_se"].items()},
        }
    a = r.stats["benchmark"]["final_max_sr_mm"]
    b = r.stats["L123_U2"]["final_max_sr_mm"]
    diff = a - b  # common random numbers: paired by sample
    res["paired_difference_mm"] = {
        "mean": float(diff.mean()),
        "se": float(diff.std(ddof=1) / math.sqrt(diff.size)),
        "share_of_samples_L123_U2_lower": float(np.mean(diff > 0)),
    }
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=("optimise", "refine", "uncertainty"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("results/examples"))
    a = ap.parse_args()
    data = json.loads(DOCS.read_text()) if DOCS.exists() else {}
    data["machine"] = f"{os.cpu_count()} cores"

    def refine(out, workers):
        return optimise(out, workers, "optimise-from-L123_U2")

    for name, run in (("optimise", optimise), ("refine", refine), ("uncertainty", uncertainty)):
        if a.only in (None, name):
            old, data[name] = data.get(name), _clean(run(a.out / name, a.workers))
            changed = old and old.get("settings", EARLIER) != data[name]["settings"]
            if name == "optimise" and changed:
                # the file's search changed: the validation document shows what it found before
                data["optimise_before"] = {"settings": EARLIER} | old
            DOCS.write_text(json.dumps(data, indent=1) + "\n")
            print(name, "done:", json.dumps(data[name])[:400])


if __name__ == "__main__":
    main()
