"""Benchmark (not a test): calibrating the chapter 6 benchmark to five level surveys.

A twin: a hidden gamma field (a draw of the prior) is run to 40 MGT and surveyed at 0,
10, 20, 30 and 40 MGT (every settling sleeper, 0.5 mm noise; the first survey is the
reference); ES-MDA then learns gamma per sleeper with 64 members and 4 assimilations
(5 ensemble runs: four to the last survey, the posterior's to the horizon).

Run: python benchmarks/bench_assimilate.py [--members 64] [--workers 2] [--estimate 3]
         [--out docs/data/assimilate-speed.json] [--markdown docs/assimilate.md] [--render]

``--estimate K`` runs only K members of a data stage and K of the posterior stage, one
after another, and extrapolates the whole calibration from their CPU time (for a
shared machine where the full run would starve the others); it writes its figures to
``--out`` and the generated section of ``--markdown`` (between its
``<!-- assimilate-speed:begin -->`` and ``<!-- assimilate-speed:end -->`` lines;
``--render`` only writes that section from ``--out``). Without it the whole calibration
runs on a local Dask cluster of ``--workers`` processes and its wall time, its coverage
of the truth and where the time went are printed.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

import tracktransition.api as tt
from _doc_section import write_section
from tracktransition._atomic import atomic_write_text
from tracktransition.assimilation import Prior, Problem, Settings, run_member
from tracktransition.assimilation.run import prior_ensemble
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm.loop import LongTermOptions

MGT = 1e6 / 19.5
SURVEYS = [0.0, 10.0, 20.0, 30.0, 40.0]
ROOT = Path(__file__).resolve().parents[1]
#: The issue's target for the whole calibration on 2 cores [min].
TARGET_MIN = 10.0


def _problem(tolerance: float) -> Problem:
    opt = LongTermOptions(tolerance=tolerance)
    return Problem(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S", opt)


def _estimate(p: Problem, sv, args) -> None:
    p = replace(p, stops=tuple(sv.traffic))
    m = prior_ensemble(p, Prior(), args.members, 0)
    horizon = 5 * SURVEYS[-1] * MGT
    cpu, runs = {"data": [], "posterior": []}, {"data": [], "posterior": []}
    load = [os.getloadavg()[0]]
    for j in range(args.estimate):
        for stage, traffic, stop in (("data", SURVEYS[-1] * MGT, None),
                                     ("posterior", horizon, "SR_lim")):  # fmt: skip
            c0 = time.process_time()
            r = run_member(p, m[j], traffic, stop)
            cpu[stage].append(time.process_time() - c0)
            runs[stage].append(r.train_runs)
            print(f"member {j} {stage}: {cpu[stage][-1]:.1f} s CPU, {r.train_runs} train runs, "
                  f"{r.wall_s:.1f} s wall {r.error}", flush=True)  # fmt: skip
    per = {k: float(np.mean(v)) for k, v in cpu.items()}
    total = args.members * (args.iterations * per["data"] + per["posterior"])
    data = {
        "machine": f"{os.cpu_count()} cores",
        "load": [*load, os.getloadavg()[0]],
        "shared": args.shared,
        "members": args.members,
        "iterations": args.iterations,
        "workers": args.workers,
        "measured_members": args.estimate,
        "surveys_mgt": SURVEYS,
        "horizon_mgt": 5 * SURVEYS[-1],
        "tolerance_mm": args.tolerance,
        "cpu_s": cpu,
        "train_runs": runs,
        "total_cpu_s": total,
        "estimate_min": total / args.workers / 60,
        "target_min": TARGET_MIN,
    }
    print(_save(args, data))


def _save(args, update: dict) -> str:
    """Merge ``update`` into ``--out`` (an estimate and a full run keep each other's
    figures), write the section of ``--markdown``, and return it."""
    path = Path(args.out)
    data = json.loads(path.read_text()) if path.exists() else {}
    data.update(update)
    atomic_write_text(path, json.dumps(data, indent=1) + "\n")
    text = render(data)
    write_section(Path(args.markdown), "assimilate-speed", text)
    return text


def render(d: dict) -> str:
    """The generated section of docs/assimilate.md from the benchmark's JSON."""
    return (_render_estimate(d) if "cpu_s" in d else "") + (
        _render_full(d["full"], d.get("target_min", TARGET_MIN)) if "full" in d else ""
    )


def _render_full(f: dict, target: float) -> str:
    """A whole calibration's figures: each stage's runs as the members' runs record them."""
    last = len(f["stages"]) - 1
    names = [f"data stage {k + 1}" for k in range(last)] + ["the posterior, to the horizon"]
    rows = "".join(
        f"| {name} | {s['wall_mean']:.1f} s ({s['wall_median']:.1f}, {s['wall_max']:.1f}) | "
        f"{s['runs_mean']:.0f} ({s['runs_median']:.0f}, {s['runs_max']:.0f}) |\n"
        for name, s in zip(names, f["stages"])
    )
    per = sum(s["wall_mean"] for s in f["stages"])
    scaled = f["scale_to"] * per / f["workers"] / 60
    took = (
        "its runs came from the cache of an earlier run"
        if f["wall_min"] is None
        else f"it took **{f['wall_min']:.1f} min** of wall time"
    )
    return (
        f"\nA whole calibration with {f['members']} members on {f['workers']} local workers "
        f"({f['machine']}{', beside another benchmark' if f.get('shared') else ''}"
        + (f", load average {f['load'][0]:.1f} at the start" if "load" in f else "")
        + "): "
        f"{took}; its 90 % intervals held the true gamma at {100 * f['coverage']:.0f} % of "
        "the sleepers (a small ensemble). Each stage's runs, as the members' runs record "
        "their wall time:\n\n"
        "| stage | wall per member's run: mean (median, largest) | train runs: mean "
        "(median, largest) |\n|---|---|---|\n" + rows + "\n"
        f"The stages' mean runs scaled to {f['scale_to']} members on {f['workers']} workers: "
        f"{scaled:.0f} min (target {target:g} min). The first data stage runs the prior's "
        "members, the later ones members updated towards the data, which cost less.\n"
    )


def _render_estimate(d: dict) -> str:
    """The estimate from members timed one by one."""
    cpu = {k: float(np.mean(v)) for k, v in d["cpu_s"].items()}
    runs = {k: float(np.mean(v)) for k, v in d["train_runs"].items()}
    share = d["iterations"] * cpu["data"] / (d["iterations"] * cpu["data"] + cpu["posterior"])
    met = "met" if d["estimate_min"] <= d["target_min"] else "not met"
    surveys = ", ".join(f"{v:g}" for v in d["surveys_mgt"])
    beside = ", beside another benchmark" if d.get("shared") else ""
    load = (
        f", load average {d['load'][0]:.1f} at the start and {d['load'][1]:.1f} at the end"
        if "load" in d
        else ""
    )
    return (
        f"Written by `benchmarks/bench_assimilate.py --estimate {d['measured_members']}` "
        f"({d['machine']}{beside}{load}): the twin of the chapter 6 benchmark surveyed at "
        f"{surveys} MGT, "
        f"{d['members']} members, {d['iterations']} assimilations, the loop's tolerance "
        f"{d['tolerance_mm']:g} mm. {d['measured_members']} members' runs of a data stage "
        f"(to the last survey) and of the posterior stage (to the {d['horizon_mgt']:g} MGT "
        "horizon, or SR_lim) were timed one after another (CPU); the whole calibration is "
        "their mean times the members and stages, over the workers, with perfect parallel "
        "use (the ES-MDA update itself takes milliseconds). The timed members are draws of "
        "the prior, as the first data stage runs them; the later stages run members "
        "updated towards the data, so that the estimate holds for the first stage and "
        "bounds the others from above where the prior's members cost more than the "
        "posterior's.\n\n"
        "| figure | value |\n|---|---|\n"
        f"| a member's run to the last survey, mean | {cpu['data']:.1f} s CPU, "
        f"{runs['data']:.0f} train runs ({cpu['data'] / runs['data']:.2f} s each) |\n"
        f"| ... its members, CPU / s (train runs) | {_each(d, 'data')} |\n"
        f"| a member's run to the horizon, mean | {cpu['posterior']:.1f} s CPU, "
        f"{runs['posterior']:.0f} train runs "
        f"({cpu['posterior'] / runs['posterior']:.2f} s each) |\n"
        f"| ... its members, CPU / s (train runs) | {_each(d, 'posterior')} |\n"
        f"| the whole calibration: {d['members']} x ({d['iterations']} data stages + the "
        f"posterior) | {d['total_cpu_s']:.0f} s CPU, **{d['estimate_min']:.1f} min on "
        f"{d['workers']} cores** (target {d['target_min']:g} min: {met}) |\n"
        f"| share of the data stages | {100 * share:.0f} % |\n"
    )


def _each(d: dict, stage: str) -> str:
    """Each timed member's CPU and train runs of a stage, in order."""
    return ", ".join(f"{c:.0f} ({r})" for c, r in zip(d["cpu_s"][stage], d["train_runs"][stage]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--members", type=int, default=64)
    ap.add_argument("--iterations", type=int, default=4)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--estimate", type=int, default=0)
    ap.add_argument("--cache", default="results/bench-assimilate")
    ap.add_argument("--tolerance", type=float, default=0.05, help="controlled rule [mm]")
    ap.add_argument("--out", default=str(ROOT / "docs" / "data" / "assimilate-speed.json"))
    ap.add_argument("--markdown", default=str(ROOT / "docs" / "assimilate.md"))
    ap.add_argument("--render", action="store_true", help="only write --markdown from --out")
    ap.add_argument("--shared", action="store_true",
                    help="the machine ran other work beside the full run (recorded)")  # fmt: skip
    args = ap.parse_args()
    if args.render:
        write_section(
            Path(args.markdown), "assimilate-speed", render(json.loads(Path(args.out).read_text()))
        )
        return
    p = _problem(args.tolerance * 1e-3)
    truth = twin_truth(p, Prior(), seed=2026)
    t0 = time.perf_counter()
    sv = twin_surveys(p, truth, np.array(SURVEYS) * MGT, noise=0.5e-3)
    print(f"twin history: {time.perf_counter() - t0:.1f} s wall", flush=True)
    if args.estimate:
        _estimate(p, sv, args)
        return
    t0, c0 = time.perf_counter(), time.process_time()
    stages: dict[int, list] = {}
    load0 = os.getloadavg()[0]
    fresh = not (Path(args.cache) / "ensemble").exists()  # else runs come from the cache

    def seen(stage, member, run) -> None:  # each member's run as it is done
        stages.setdefault(stage, []).append((run.wall_s, run.train_runs))

    res = tt.assimilate(p.design, sv, p.vehicle, p.speed, p.direction, options=p.options,
                        settings=Settings(members=args.members, iterations=args.iterations),
                        cache=Path(args.cache) / "ensemble", workers=args.workers,
                        serial=args.workers <= 1, progress=seen)  # fmt: skip
    wall = time.perf_counter() - t0
    for stage, got in sorted(stages.items()):
        w, n = np.array(got, float).T
        print(f"  stage {stage}: {len(got)} runs, wall per run {w.mean():.1f} s (median "
              f"{np.median(w):.1f}, largest {w.max():.1f}), train runs {n.mean():.0f} "
              f"(median {np.median(n):.0f}, largest {n.max():.0f})")  # fmt: skip
    a = res.assimilation
    walls = [r.wall_s for r in a.posterior]
    lo, hi = np.quantile(a.params[-1][:, : a.n_sleepers], [0.05, 0.95], axis=0)
    t = truth[: a.n_sleepers]
    print(
        f"{args.members} members, {args.iterations} assimilations, {args.workers} workers: "
        f"{wall / 60:.1f} min wall ({(time.process_time() - c0):.0f} s CPU in this process)"
    )
    print(
        f"  posterior members' runs: {np.mean(walls):.1f} s wall on average; "
        f"failed per stage: {a.failed.tolist()}"
    )
    cover = float(np.mean((t >= lo) & (t <= hi)))
    print(
        f"  90 % intervals hold the true gamma at {cover:.0%} of "
        f"{a.n_sleepers} sleepers; median spread ratio {np.median(a.spread_ratio):.2f}"
    )
    stats = []
    for _, got in sorted(stages.items()):
        w, n = np.array(got, float).T
        stats.append({"wall_mean": w.mean(), "wall_median": float(np.median(w)),
                      "wall_max": w.max(), "runs_mean": n.mean(),
                      "runs_median": float(np.median(n)), "runs_max": n.max()})  # fmt: skip
    full = {"machine": f"{os.cpu_count()} cores", "members": args.members,
            "workers": args.workers, "wall_min": wall / 60 if fresh else None, "coverage": cover,
            "stages": stats, "scale_to": 64, "shared": args.shared,
            "load": [load0, os.getloadavg()[0]]}  # fmt: skip
    print(_save(args, {"full": full}))


if __name__ == "__main__":
    main()
