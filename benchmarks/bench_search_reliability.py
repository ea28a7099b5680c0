"""Benchmark (not a test): how reliably the shipped search beats its reference design.

Run: python benchmarks/bench_search_reliability.py [--file optimise-transition]
         [--seeds 1 2 3 4 5] [--trials N] [--chunk 10] [--set sampler=tpe ...]
         [--workers 2 | --serial] [--work DIR] [--no-stop]
         [--out docs/data/search-reliability.json] [--markdown docs/search.md] [--render]
         [--section search-reliability] [--note TEXT]

For each seed the file's search (its sampler, start, startup and budget; ``--trials``
and ``--set key=value`` override them, the value read as TOML) runs from the file's
start into a folder of its own under ``--work``; the case cache is shared between the
seeds (the start trial and the reference are computed once). A trial *beats* the
reference when it is feasible and better than the file's first reference in every
objective (strictly). Recorded per seed: the first trial that beats it (None: none
within the trials run), how many do, the best achievement (the largest ratio to the
reference, below 1: better in every objective), the trials run and their case wall
times. A seed stops at its first success unless ``--no-stop`` (the question is whether
and when a seed gets there).

The seeds run in turns of ``--chunk`` trials (by default the file's ``restart_after``,
else 10), so that an interrupted benchmark has taken every seed equally far. A turn
starts the seed's samplers again from their seeds, as a resumed search does; turns of
whole searches therefore give each seed the trials of one uninterrupted run of the
file, and shorter turns do not (the same kind of search, other trials after the
first turn's TPE trials). Run it again with the same ``--work`` and it continues
where it stopped (each seed's Optuna journal). The JSON is rewritten after every turn,
and with it the generated section of ``--markdown`` (between its
``<!-- search-reliability:begin -->`` and ``<!-- search-reliability:end -->`` lines);
``--render`` only writes that section from an existing ``--out``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
import tomllib
from pathlib import Path

from _doc_section import write_section
from tracktransition._atomic import atomic_write_text
from tracktransition.studies.optimise import (
    achievement,
    read_optimisation,
    reference_outputs,
    run_optimisation,
)
from tracktransition.studies.search import load_search

ROOT = Path(__file__).resolve().parents[1]


def _table(args) -> dict:
    table = load_search(args.file, "optimise")
    for item in args.set:
        key, _, text = item.partition("=")
        table[key.strip()] = tomllib.loads(f"v = {text}")["v"]
    return table


def _seed_folder(work: Path, seed: int) -> Path:
    """The seed's folder, its ``cases`` a link to the shared cache."""
    out = work / f"seed-{seed}"
    out.mkdir(parents=True, exist_ok=True)
    shared = work / "cases"
    shared.mkdir(exist_ok=True)
    link = out / "cases"
    if not link.exists():
        link.symlink_to(shared.resolve(), target_is_directory=True)
    return out


def _case_wall(work: Path, key: str) -> float | None:
    f = work / "cases" / f"{key}.json"
    try:
        return float(json.loads(f.read_text()).get("wall_s"))
    except (OSError, ValueError, TypeError):
        return None


def _record(spec, trials, reference: dict, work: Path) -> dict:
    ratios = [
        achievement(t.outputs, reference, spec.objectives) if t.feasible else None for t in trials
    ]
    beats = [t.number for t, a in zip(trials, ratios) if a is not None and a < 1.0]
    walls = [w for t in trials if (w := _case_wall(work, t.case)) is not None]
    best = min((a for a in ratios if a is not None), default=None)
    return {
        "trials_run": len(trials),
        "first_trial_beating_reference": beats[0] if beats else None,
        "trials_beating_reference": len(beats),
        "best_achievement": best,
        "best_outputs": next(
            (t.outputs for t, a in zip(trials, ratios) if a is not None and a == best), None
        ),
        "feasible": sum(t.feasible for t in trials),
        "case_wall_s_mean": sum(walls) / len(walls) if walls else None,
    }


def _write(args, table, spec, results: dict, reference: dict, wall: float) -> None:
    done = [r for r in results.values() if r["first_trial_beating_reference"] is not None]
    data = {
        "machine": f"{os.cpu_count()} cores (shared)",
        "file": args.file,
        "overrides": args.set,
        "sampler": spec.sampler,
        "startup": spec.startup,
        "startup_trials": spec.startup_trials,
        "budget": spec.trials,
        "restart_after": spec.restart_after,
        "chunk": args.chunk,
        "work": str(Path(args.work).resolve()),
        "note": args.note,
        "reference": spec.references[0],
        "reference_outputs": reference,
        "seeds": list(results),
        "seeds_beating_reference": len(done),
        "per_seed": results,
        "wall_s": wall,
        "stopped_at_first_success": not args.no_stop,
    }
    atomic_write_text(Path(args.out), json.dumps(data, indent=1, default=str) + "\n")
    if args.markdown:
        write_section(Path(args.markdown), args.section, render(data, _source(args.out)))


def _earlier_wall(args) -> float:
    """The wall time of the earlier runs of this benchmark that this one continues (the
    same file, overrides, seeds and ``--work``, into ``--out``), so that a resumed run
    reports the whole; 0 for a first run."""
    try:
        old = json.loads(Path(args.out).read_text())
    except (OSError, ValueError):
        return 0.0
    same = (old.get("file"), old.get("overrides"), old.get("seeds")) == (
        args.file,
        args.set,
        list(args.seeds),
    ) and old.get("work") == str(Path(args.work).resolve())
    return float(old.get("wall_s") or 0.0) if same else 0.0


def _percent(x) -> str:
    return "-" if x is None else f"{x:.2f}"


def _source(out: str) -> str:
    """``--out`` as the page names it (relative to the checkout where it lies in it)."""
    path = Path(out).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def render(data: dict, source: str = "docs/data/search-reliability.json") -> str:
    """The generated section of docs/search.md from the benchmark's JSON (``source``)."""
    ref = data["reference_outputs"]
    seeds = data["per_seed"]
    won = data["seeds_beating_reference"]
    runs = [r["trials_run"] for r in seeds.values()]
    over = ", ".join(data["overrides"])
    n, chunk = data.get("restart_after"), data.get("chunk")
    short = not all(
        r["trials_run"] >= data["budget"] or r["first_trial_beating_reference"] is not None
        for r in seeds.values()
    )
    lines = [
        f"Written by `benchmarks/bench_search_reliability.py` from "
        f"`{source}` ({data['machine']}): the file "
        f"`{data['file']}` {f'with the overrides {over}' if over else 'as shipped'} "
        f"(sampler {data['sampler']}, start "
        f"{data['startup']} with {data['startup_trials']} trials, budget "
        f"{data['budget']} trials"
        + (
            f" in independent searches of {data['restart_after']} trials"
            if data.get("restart_after")
            else " in one search"
        )
        + f"); the reference {data['reference']} at "
        f"{ref['dynamic_factor_percent']:.2f} % / {ref['max_sr_mm']:.2f} mm (dynamic factor / "
        "largest SR after 80 MGT). A seed stops at its first feasible trial better than "
        "the reference in both objectives"
        + ("" if data.get("stopped_at_first_success", True) else " (not here: --no-stop)")
        + f". The benchmark ran {data['wall_s'] / 60:.0f} min of wall time; each seed "
        f"ran {min(runs)}-{max(runs)} trials"
        + (
            ", in turns of whole searches (each search's samplers running uninterrupted)"
            if chunk and n and chunk % n == 0
            else f", in turns of {chunk} (each turn starts the seed's samplers again "
            "from their seeds, as a resumed search does)"
            if chunk
            else ""
        )
        + "."
        + (f" {data['note']}" if data.get("note") else ""),
        "",
        f"**{won} of {len(seeds)} seeds** reached a design better than {data['reference']} "
        f"within the trials they ran"
        + (
            f" (a seed without one stopped short of the {data['budget']}-trial budget "
            "when the run was ended)"
            if short
            else ""
        )
        + ".",
        "",
        "| seed | trials run | first trial better than the reference | trials better | "
        "best: DF % / SR mm (ratio to the reference) | feasible trials | mean case wall / s |",
        "|---|---|---|---|---|---|---|",
    ]
    for seed, r in seeds.items():
        b = r["best_outputs"] or {}
        best = (
            "-"
            if not b
            else f"{b['dynamic_factor_percent']:.2f} / {b['max_sr_mm']:.2f} "
            f"({r['best_achievement']:.3f})"
        )
        first = r["first_trial_beating_reference"]
        wall = r["case_wall_s_mean"]
        lines.append(
            f"| {seed} | {r['trials_run']} | {'-' if first is None else first} | "
            f"{r['trials_beating_reference']} | {best} | {r['feasible']} | "
            f"{'-' if wall is None else f'{wall:.0f}'} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--file", default="optimise-transition")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--trials", type=int, default=None, help="budget (default: the file's)")
    ap.add_argument(
        "--chunk", type=int, default=None, help="trials per turn (default: restart_after, or 10)"
    )
    ap.add_argument("--set", action="append", default=[], help="key=value (TOML) override")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--serial", action="store_true")
    ap.add_argument("--work", default=str(ROOT / "results" / "bench-search-reliability"))
    ap.add_argument("--no-stop", action="store_true")
    ap.add_argument("--out", default=str(ROOT / "docs" / "data" / "search-reliability.json"))
    ap.add_argument("--markdown", default=str(ROOT / "docs" / "search.md"))
    ap.add_argument("--render", action="store_true", help="only write --markdown from --out")
    ap.add_argument("--section", default="search-reliability", help="the page's section")
    ap.add_argument("--note", default=None, help="a sentence for the section (how it was run)")
    args = ap.parse_args()
    if args.render:
        write_section(
            Path(args.markdown),
            args.section,
            render(json.loads(Path(args.out).read_text()), _source(args.out)),
        )
        return
    table = _table(args)
    spec0 = read_optimisation(table, args.trials)
    args.chunk = args.chunk or spec0.restart_after or 10
    if not spec0.references:
        raise SystemExit("the file names no reference design to beat")
    work = Path(args.work)
    t0 = time.perf_counter() - _earlier_wall(args)
    from tracktransition.studies.runner import open_cluster

    with open_cluster(None, args.workers, args.serial) as client:
        address = None if client is None else client.scheduler.address
        ref_spec = read_optimisation(dict(table, seed=args.seeds[0]), args.trials)
        first = _seed_folder(work, args.seeds[0])
        refs = reference_outputs(ref_spec, first, client, args.serial)
        reference = refs[spec0.references[0]]
        results: dict[int, dict] = {}
        open_seeds = list(args.seeds)
        n = 0
        while open_seeds and n < spec0.trials:
            n = min(n + args.chunk, spec0.trials)
            for seed in list(open_seeds):
                spec = read_optimisation(dict(table, seed=seed), n)
                out = _seed_folder(work, seed)
                trials, _ = run_optimisation(spec, out, scheduler=address, serial=args.serial)
                results[seed] = _record(spec, trials, reference, work)
                if results[seed]["first_trial_beating_reference"] is not None and not args.no_stop:
                    open_seeds.remove(seed)
                print(f"seed {seed}: {results[seed]}", flush=True)
            _write(args, table, spec0, results, reference, time.perf_counter() - t0)


if __name__ == "__main__":
    main()
