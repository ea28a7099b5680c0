"""Benchmark (not a test): the speed figures of the long-term loop and the train run,
this checkout beside a baseline commit, measured in the same run on the same machine.

Run: python benchmarks/bench_speed.py [--baseline 8250b73] [--quick] [--skip-baseline]
                                      [--out docs/data/speed.json] [--markdown docs/speed.md]

The baseline (by default the last commit before the faster loop) is checked out into
a temporary git worktree; every figure is measured in a fresh subprocess with either
source tree on its path, warm (numba cache filled by a first run) unless it says cold:

- one P-300 pass over `standard` (wall, best of 5; DoF-steps per CPU second),
- the 80 MGT long-term run of `benchmark`, P-300-S (wall, CPU, train runs, peak RSS),
  and its cold time (an empty numba cache: what a new user's first run pays),
- the pass over `standard` lengthened 1, 2, 4 and 8 times (open track added at both
  ends) and the long-term run of the lengthened track to 10 MGT,
- the long-term run to 10, 80 and 320 MGT,
- `tracktransition pass standard --no-plots`: wall, and the share of it spent
  importing.

``--process`` measures only the whole process of `tracktransition pass standard
--no-plots` (CPU, and its imports' CPU) for the ensemble baseline and this checkout,
taking turns in the same run, and writes it into the ensemble table.

``--startup`` measures again only the three start-up rows of the ensemble table (one
pass over `standard`, the whole process of `tracktransition train-run standard
--no-plots` and the compilation of a cold start) for the ensemble baseline and this
checkout in the same run, and records its date and the machine's load average.

``--scatter`` measures again only the ensemble's scattered-vs-smooth runs (the first
row of the ensemble table and the breakdowns) for the ensemble baseline and this
checkout in the same run, and records its date and the machine's load average.

``--ensemble`` measures the targets of the ensemble work instead (baseline
``--ensemble-baseline``, by default the commit before it), CPU time throughout
(``time.process_time``, the children's rusage for whole processes; the machine is
shared): the scattered long-term run against the smooth one with the breakdown of
:mod:`bench_scatter`, a member's set-up, one pass over `standard`, the whole process of
`tracktransition pass standard --no-plots`, the compilation of a cold start, and
estimates of the shipped uncertainty example and optimisation from the members' costs.

Absolute times on shared machines drift: compare the two columns of one run.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from functools import partial
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

PRELUDE = r"""
import json, resource, sys, time, dataclasses
import numpy as np
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.dynamics.run import run_pass
from tracktransition.dynamics.setup import PassOptions, PassScenario
import tracktransition.longterm.loop as lt

def lengthened(name, m):
    d = load_design(name)
    if m == 1:
        return d
    total = sum(s.length for s in d.sections)
    first, last = d.sections[0], d.sections[-1]
    add1 = round((m - 1) * total / 2 / first.seat_spacing) * first.seat_spacing
    add2 = round((m - 1) * total / 2 / last.seat_spacing) * last.seat_spacing
    secs = [dataclasses.replace(first, length=first.length + add1), *d.sections[1:-1],
            dataclasses.replace(last, length=last.length + add2)]
    comps = [dataclasses.replace(c, start=c.start + add1, end=c.end + add1) for c in d.components]
    return dataclasses.replace(d, name=f"{name}-x{m}", sections=secs, components=comps)

def rss():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

def emit(**kw):
    print("RESULT " + json.dumps(kw))
"""

PASS = r"""
sc = PassScenario(lengthened("standard", M), load_vehicle("P"), 300 / 3.6, "B")
run_pass(sc)
best, cpu = 1e9, 1e9
for _ in range(REPEAT):
    t, c = time.perf_counter(), time.process_time()
    r = run_pass(sc)
    best, cpu = min(best, time.perf_counter() - t), min(cpu, time.process_time() - c)
from tracktransition.track.assembly import build_track
n_dof = build_track(sc.design).n_dof
emit(wall=best, cpu=cpu, steps=len(r.time), n_dof=n_dof, seats=int(r.seat_number.size),
     us_per_step=1e6 * best / len(r.time), dof_steps_per_cpu_s=n_dof * len(r.time) / cpu,
     rss_mb=rss())
"""

LONGTERM = r"""
d, v = lengthened("benchmark", M), load_vehicle("P")
if WARM:
    lt.run_longterm(d, v, 300 / 3.6, "S", lt.LongTermOptions(traffic_axles=2e3, **RULE))
t, c = time.perf_counter(), time.process_time()
res = lt.run_longterm(d, v, 300 / 3.6, "S", lt.LongTermOptions(traffic_axles=TRAFFIC, **RULE))
s = res.summary()
emit(wall=time.perf_counter() - t, cpu=time.process_time() - c,
     train_runs=res.reevaluations + 1 + getattr(res, "rejected", 0),
     reevaluations=res.reevaluations, rss_mb=rss(), max_settlement_mm=s.max_settlement_mm,
     dynamic_factor_percent=s.dynamic_factor_percent, max_gap_mm=s.max_gap_mm)
"""


def _measure(src: Path, code: str, env: dict | None = None, timeout: float = 3600) -> dict:
    """Run ``code`` in a fresh interpreter with ``src`` first on its path."""
    e = dict(os.environ, PYTHONPATH=str(src), **(env or {}))
    out = subprocess.run([sys.executable, "-c", PRELUDE + code], env=e, capture_output=True,
                         text=True, timeout=timeout, check=False)  # fmt: skip
    for line in out.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    lines = [ln for ln in out.stderr.strip().splitlines() if ln.strip()]
    return {"error": lines[-1][-300:] if lines else f"exit code {out.returncode}"}


def _code(template: str, **values) -> str:
    return "".join(f"{k} = {v!r}\n" for k, v in values.items()) + template


def _cli(src: Path) -> dict:
    """`tracktransition pass standard --no-plots`: wall, and the import share."""
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "tracktransition", "pass", "standard", "--no-plots",
               "--out", tmp]  # fmt: skip
        subprocess.run(cmd, env=env, capture_output=True, check=True)  # warm the cache
        t = time.perf_counter()
        subprocess.run(cmd, env=env, capture_output=True, check=True)
        wall = time.perf_counter() - t
    imp = subprocess.run([sys.executable, "-X", "importtime", "-c", "import tracktransition.cli"],
                         env=env, capture_output=True, text=True, check=True)  # fmt: skip
    total = sum(
        int(p[1]) for p in (line.split("|") for line in imp.stderr.splitlines())
        if len(p) == 3 and p[1].strip().isdigit() and not p[2].startswith("  ")
    )  # fmt: skip
    return {"wall": wall, "import_s": total / 1e6, "import_share": total / 1e6 / wall}


def _worktree(rev: str) -> Path:
    path = Path(tempfile.gettempdir()) / f"tracktransition-baseline-{rev}"
    if not path.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(path), rev],
                       check=True, capture_output=True)  # fmt: skip
    return path / "src"


#: The targets of the speed work, for the table.
TARGETS = {
    "pass standard": "wall <= 0.08 s",
    "80 MGT": "wall <= 6 s warm, peak RSS <= 300 MB",
    "80 MGT cold": "compilation <= 10 s",
    "cli pass --no-plots": "dominated by the computation",
}
#: ROSE's throughput on the same problem, as recorded in turns on one machine [DoF-steps/s].
ROSE = (0.29e6, 0.39e6)


def _cells(v: dict | None, keys: list[str]) -> str:
    if not v:
        return "-"
    if "error" in v:
        return f"failed: {v['error']}"
    fmt = {
        "wall": "{:.3g} s",
        "cpu": "{:.3g} s CPU",
        "rss_mb": "{:.0f} MB",
        "us_per_step": "{:.3g} us/step",
        "train_runs": "{} runs",
        "dof_steps_per_cpu_s": "{:.3g} DoF-steps/s",
        "import_s": "{:.2f} s import",
        "import_share": "{:.0%} importing",
        "seats": "{} seats",
    }
    return ", ".join(fmt[k].format(v[k]) for k in keys if k in v)


def render(out: dict) -> str:
    """docs/speed.md from the figures."""
    fig = out["figures"]
    keys = {
        "pass": ["wall", "cpu", "us_per_step", "dof_steps_per_cpu_s", "seats", "rss_mb"],
        "long": ["wall", "cpu", "train_runs", "rss_mb"],
        "cli": ["wall", "import_s", "import_share"],
    }
    lines = [
        "# Speed",
        "",
        f"Written by `benchmarks/bench_speed.py` on `{out['machine']}`; baseline: commit "
        f"`{out['baseline']}` (before the faster loop), measured in the same run, each figure "
        "in a fresh process, warm (numba cache filled) unless it says cold. Absolute times "
        "on shared machines drift; compare within a row.",
        "",
        "| figure | target | baseline | new | baseline / new (wall) |",
        "|---|---|---|---|---|",
    ]
    for name, row in fig.items():
        kind = "cli" if name.startswith("cli") else "pass" if name.startswith("pass") else "long"
        b, n = row.get("baseline"), row.get("new")
        ratio = f"{b['wall'] / n['wall']:.1f}" if b and n else "-"
        lines.append(f"| {name} | {TARGETS.get(name, '')} | {_cells(b, keys[kind])} | "
                     f"{_cells(n, keys[kind])} | {ratio} |")  # fmt: skip
    p = fig.get("pass standard", {}).get("new")
    lines += render_ensemble(out.get("ensemble", {}))
    lines += render_accuracy(ROOT / "docs/data/scatter-accuracy.json")
    lines += render_trace(ROOT / "docs/data/scatter-trace.json")
    lines += render_diagnosis(ROOT / "docs/data/scatter-diagnosis.json")
    lines += render_ensemble_accuracy(ROOT / "docs/data/scatter-ensemble.json")
    lines += render_profile(ROOT / "docs/data/pass-profile.json")
    if p:
        lines += ["", f"Throughput of one pass: {p['dof_steps_per_cpu_s'] / ROSE[1]:.0f} to "
                  f"{p['dof_steps_per_cpu_s'] / ROSE[0]:.0f} times ROSE's 0.29-0.39 M DoF-steps "
                  "per CPU second (recorded on the same problem in turns on one machine; ROSE "
                  "is not installed here)."]  # fmt: skip
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- the ensemble targets

#: Scattered samples of the uncertainty example measured, and the designs of the
#: estimates: members of 32 samples x 2 designs, 150 optimisation trials, 2 workers.
SAMPLES = (0, 1, 2, 3)
UNCERTAINTY = {"samples": 32, "designs": ("benchmark", "L123_U2"), "workers": 2}
OPTIMISATION = {"trials": 150, "design": "L123_U2", "workers": 2}

SHORT_RUN = r"""
from tracktransition.inputs import load_design, load_vehicle
import tracktransition.longterm.loop as lt
lt.run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S",
                lt.LongTermOptions(traffic_axles=2e3))
"""


def _child_cpu(cmd: list[str], env: dict) -> float:
    """CPU seconds (user + system) of a child process running ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, env=env, capture_output=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _process(src: Path, repeat: int = 3) -> dict:
    """`tracktransition pass standard --no-plots` as a whole process: CPU, best of
    ``repeat`` after a warm-up run."""
    return _processes({"tree": src}, repeat)["tree"]


def _processes(trees: dict[str, Path], repeat: int = 5) -> dict[str, dict]:
    """`tracktransition pass standard --no-plots` as a whole process, for each source
    tree, taking turns (so that a change in the machine's load meets every tree): CPU
    of the whole process and of its imports alone (`import tracktransition.cli`), best
    of ``repeat`` after a warm-up run. Warm means the numba cache and the bytecode
    cache filled, as an installed package has them: each tree's bytecode goes to a
    folder of its own (``PYTHONPYCACHEPREFIX``), written even where the environment
    says ``PYTHONDONTWRITEBYTECODE``; the warm-up run fills both. The import
    breakdown (:func:`_import_breakdown`) of each tree comes with its figures."""
    with tempfile.TemporaryDirectory() as tmp:
        env = {k: _warm_env(src, Path(tmp) / f"pyc-{k}") for k, src in trees.items()}
        imports = [sys.executable, "-c", "import tracktransition.cli"]
        best: dict[str, dict] = {k: {"cpu": float("inf"), "imports": float("inf")} for k in trees}
        cmd = [sys.executable, "-m", "tracktransition", "pass", "standard", "--no-plots",
               "--out", tmp + "/out"]  # fmt: skip
        for k in trees:
            _child_cpu(cmd, env[k])
        for _ in range(repeat):
            for k in trees:
                b = best[k]
                b["cpu"] = min(b["cpu"], _child_cpu(cmd, env[k]))
                b["imports"] = min(b["imports"], _child_cpu(imports, env[k]))
        for k in trees:
            best[k]["bytecode"] = "cached"
            best[k]["import_breakdown"] = _import_breakdown(cmd, env[k])
    return best


def _warm_env(src: Path, pycache: Path) -> dict:
    """The environment of a warm process of the tree ``src``: bytecode cached in
    ``pycache``."""
    env = dict(os.environ, PYTHONPATH=str(src), PYTHONPYCACHEPREFIX=str(pycache))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _import_breakdown(cmd: list[str], env: dict, top: int = 12) -> dict:
    """Where the imports of ``cmd`` go (``python -X importtime``, wall microseconds of
    each module's own execution, summed by top-level package): the ``top`` largest
    packages [s], and how many of our modules the command imports."""
    r = subprocess.run([cmd[0], "-X", "importtime", *cmd[1:]], env=env, capture_output=True,
                       text=True, check=True)  # fmt: skip
    by: dict[str, float] = {}
    ours = 0
    for line in r.stderr.splitlines():
        parts = line.split("|")
        if not line.startswith("import time:") or len(parts) != 3:
            continue
        self_us, name = parts[0].split(":")[1].strip(), parts[2].strip()
        if not self_us.isdigit():
            continue  # the header
        package = name.split(".")[0]
        by[package] = by.get(package, 0.0) + int(self_us) / 1e6
        ours += package == "tracktransition"
    largest = dict(sorted(by.items(), key=lambda kv: -kv[1])[:top])
    return {"packages_s": largest, "total_s": sum(by.values()), "our_modules": ours}


#: Cold starts per tree for the compilation row of ``--startup`` (the best is taken:
#: one cold start's CPU drifts by a quarter with the machine's load).
COMPILE_ROUNDS = 3


def _compile(src: Path) -> dict:
    """Compilation of a cold start: CPU of a short long-term run (every kernel of
    `tracktransition run`) with an empty numba cache less the same with it filled."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PYTHONPATH=str(src), NUMBA_CACHE_DIR=cache)
        cmd = [sys.executable, "-c", SHORT_RUN]
        cold = _child_cpu(cmd, env)
        warm = min(_child_cpu(cmd, env) for _ in range(2))
    return {"cold": cold, "warm": warm, "compile": cold - warm}


def _compiles(trees: dict, rounds: int) -> dict:
    """:func:`_compile` of each tree ``rounds`` times, the trees taking turns; the best
    (least) compilation of each, with every round's."""
    runs: dict = {name: [] for name in trees}
    for _ in range(rounds):
        for name, src in trees.items():
            runs[name].append(_compile(src))
            print(f"compile [{name}]: {json.dumps(runs[name][-1])}", flush=True)
    out = {}
    for name, rs in runs.items():
        best = min(rs, key=lambda r: r["compile"])
        out[name] = {**best, "rounds": [round(r["compile"], 2) for r in rs]}
    return out


def ensemble(src: Path, samples=SAMPLES) -> dict:
    """The figures of the ensemble targets for the source tree ``src``."""
    import bench_scatter

    rows = bench_scatter.in_tree(src, list(samples), [UNCERTAINTY["designs"][1]])
    out = {"scatter": rows}
    out["pass"] = _measure(src, _code(PASS, M=1, REPEAT=5))
    out["process"] = _process(src)
    out["compile"] = _compile(src)
    return out


def _breakdown_lines(ens: dict) -> list[str]:
    """The imports of the whole process of each tree, from its import breakdown."""
    lines = []
    for tree in ("baseline", "new"):
        b = ens.get(tree, {}).get("process", {}).get("import_breakdown")
        if b:
            top = ", ".join(f"{k} {v:.2f}" for k, v in list(b["packages_s"].items())[:8])
            lines.append(f"- {'this tree' if tree == 'new' else 'baseline'}: "
                         f"{b['our_modules']} of our modules imported; their own execution "
                         f"by package [s, wall, `-X importtime`]: {top}")  # fmt: skip
    if lines:
        lines = ["", "The imports of `pass standard --no-plots` (one run each, warm):", "", *lines]
    return lines


def _derived(e: dict) -> dict:
    """Ratios and estimates from one tree's ensemble figures."""
    rows = {r["case"]: r for r in e["scatter"]}
    smooth = rows["smooth"]
    scattered = [r for k, r in rows.items() if k.startswith("sample")]
    ratio = [r["cpu_s"] / smooth["cpu_s"] for r in scattered]
    runs = [r["train_runs"] / smooth["train_runs"] for r in scattered]
    mean = sum(r["cpu_s"] for r in scattered) / len(scattered)
    other = rows[f"smooth {UNCERTAINTY['designs'][1]}"]["cpu_s"]
    u, o = UNCERTAINTY, OPTIMISATION
    # the other design's samples are taken to cost its smooth run times the benchmark's ratio
    members = u["samples"] * (mean + other * mean / smooth["cpu_s"])
    return {
        "ratio": ratio,
        "runs_ratio": runs,
        "mean_ratio": sum(ratio) / len(ratio),
        "set_up": [r["set_up_s"] + r["case_s"] for r in scattered],
        "uncertainty_min": members / u["workers"] / 60,
        "optimisation_min": o["trials"] * other / o["workers"] / 60,
    }


#: The ensemble targets: (name, what is compared, limit or None, how to read the figures).
ENSEMBLE_TARGETS = (
    ("scattered 80 MGT / smooth (CPU)", "mean_ratio", 1.5),
    ("pass standard, warm (CPU)", "pass", 0.08),
    ("process `pass standard --no-plots`, warm (CPU)", "process", 1.5),
    ("compilation of a cold start (CPU)", "compile", 10.0),
    ("uncertainty example, 2 x 32 samples on 2 workers (estimate)", "uncertainty_min", 4.0),
    ("optimisation, 150 trials on 2 workers (estimate)", "optimisation_min", 5.0),
)


def _ensemble_value(e: dict, key: str) -> tuple[float, str]:
    d = _derived(e)
    if key == "mean_ratio":
        cells = ", ".join(f"{x:.2f}" for x in d["ratio"])
        return d["mean_ratio"], f"{d['mean_ratio']:.2f} (samples {cells})"
    if key == "pass":
        return e["pass"]["cpu"], f"{e['pass']['cpu']:.3f} s (wall {e['pass']['wall']:.3f} s)"
    if key == "process":
        p = e["process"]
        imports = f" ({p['imports']:.2f} s of it imports)" if "imports" in p else ""
        return p["cpu"], f"{p['cpu']:.2f} s{imports}"
    if key == "compile":
        c = e["compile"]
        return c[
            "compile"
        ], f"{c['compile']:.1f} s (cold {c['cold']:.1f} s, warm {c['warm']:.1f} s)"
    return d[key], f"{d[key]:.1f} min"


def _search_line() -> list[str]:
    """The search target of the issue on ensembles (4 of 5 seeds from the standard start
    better than L123_U2 within the file's budget), from bench_search_reliability's JSONs."""
    figures = []
    for name, what in (
        ("search-reliability", "the shipped settings"),
        ("search-reliability-one-search", "one search of the whole budget"),
    ):
        f = ROOT / "docs" / "data" / f"{name}.json"
        if f.exists():
            d = json.loads(f.read_text())
            figures.append(f"{d['seeds_beating_reference']} of {len(d['seeds'])} with {what}")
    if not figures:
        return []
    return [
        "",
        "The search from the standard start (at least 4 of 5 seeds reaching a design better "
        "than L123_U2 in both objectives within the file's budget) is measured by "
        "`benchmarks/bench_search_reliability.py`: " + ", ".join(figures) + " ([Why the "
        "standard-start search misses L123_U2](search.md#why-the-standard-start-search-misses-"
        "l123_u2)).",
    ]


def _breakdown(rows: list[dict]) -> list[str]:
    """Table rows: where each run's CPU time goes."""
    out = []
    for r in rows:
        p = r["parts_s"]
        runs = p.get("train runs", 0.0)
        inner = (
            p.get("run set-up", 0.0) + p.get("implicit matrix", 0.0) + p.get("time stepping", 0.0)
        )
        out.append(
            f"| {r['case']} | {r['cpu_s']:.1f} | {r['train_runs']} ({r['accepted']} accepted, "
            f"{r['rejected_error']} + {r['rejected_bracket']} discarded) | {r['per_run_s']:.3f} "
            f"| {p.get('run set-up', 0.0):.2f} / {p.get('implicit matrix', 0.0):.2f} / "
            f"{p.get('time stepping', 0.0):.2f} / {runs - inner:.2f} "
            f"| {p.get('settlement integration', 0.0):.2f} ({r['substeps']}) "
            f"| {p.get('module IV', 0.0):.2f} | {r['set_up_s'] + r.get('case_s', 0.0):.2f} |"
        )
    return out


def _where(label: str, rows: list[dict]) -> str:
    """One sentence: how the scattered runs differ from the smooth one."""
    smooth = rows[0]
    sc = [r for r in rows if r["case"].startswith("sample")]

    def span(f):
        v = [f(r) / f(smooth) for r in sc]
        return f"{min(v):.1f}-{max(v):.1f}"

    discarded = sum(r["rejected_error"] + r["rejected_bracket"] for r in sc)
    bracket = sum(r["rejected_bracket"] for r in sc)
    return (
        f"Where the scattered runs' time goes ({label}): {span(lambda r: r['train_runs'])} "
        f"times the smooth run's train runs ({discarded} of {sum(r['train_runs'] for r in sc)}"
        f" discarded, {bracket} of them to bracket an SR threshold), each "
        f"{span(lambda r: r['per_run_s'])} times as costly, and "
        f"{span(lambda r: r['substeps'])} times its substeps of the settlement integration; "
        f"a member's set-up is {min(r['set_up_s'] + r['case_s'] for r in sc):.2f}-"
        f"{max(r['set_up_s'] + r['case_s'] for r in sc):.2f} s of its "
        f"{min(r['cpu_s'] for r in sc):.0f}-{max(r['cpu_s'] for r in sc):.0f} s."
    )


def render_ensemble(ens: dict) -> list[str]:
    """The ensemble section of docs/speed.md."""
    b, n = ens.get("baseline"), ens.get("new")
    if not n:
        return []
    lines = [
        "",
        "## Ensembles",
        "",
        f"Baseline: commit `{ens['baseline_rev']}`, measured in the same run on "
        f"`{ens['machine']}`, CPU seconds (`time.process_time`; whole processes by their "
        "rusage), since the machine is shared and wall times drift. The scattered run is "
        "the benchmark to 80 MGT (P-300-S) with the scatter of the shipped uncertainty "
        "example (`uncertainty-transition`: the subgrade field and gamma CV 0.2), samples "
        f"{', '.join(str(i) for i in SAMPLES)}; the smooth run the same case without "
        "scatter. The estimates take the members' CPU times (the other design's samples "
        "at its smooth run times the benchmark's ratio) and divide by the workers. A "
        "member's set-up: building its case and key, and its long-term run before the "
        "first train run plus what that run costs beyond a later one (layout, load "
        "sensitivity, first factorisations).",
        "",
        "| target | limit | baseline | now | met | an earlier run: baseline / now |",
        "|---|---|---|---|---|---|",
    ]
    early = ens.get("earlier", {})
    for name, key, limit in ENSEMBLE_TARGETS:
        bt = _ensemble_value(b, key)[1] if b else "-"
        nv, nt = _ensemble_value(n, key)
        unit = "" if key == "mean_ratio" else " min" if key.endswith("_min") else " s"
        met = "yes" if nv <= limit else "no"
        again = " / ".join(
            f"{_ensemble_value(early[t], key)[0]:.3g}" for t in ("baseline", "new") if t in early
        )
        lines.append(f"| {name} | <= {limit:g}{unit} | {bt} | {nt} | {met} | {again or '-'} |")
    lines += [
        "",
        "The calibration of issue 22 §6 (64 members, five surveys to 40 MGT, within 10 min "
        "on 2 cores) is timed by `benchmarks/bench_assimilate.py`: "
        "[What a calibration costs](assimilate.md#what-a-calibration-costs).",
    ]
    lines += _search_line()
    if "process_run" in ens:
        r = ens["process_run"]
        lines += [
            "",
            f"The whole process was measured on its own (`--process`, {r['date']}), the "
            "baseline and this tree taking turns in the same run, best of 5 after a warm-up "
            f"run, with the machine's load average at {r['load'][0]:.0f}-{r['load'][1]:.0f} "
            "on its 2 cores: compare the two columns, not the limit.",
        ]
    if "startup_run" in ens:
        r = ens["startup_run"]
        bytecode = all(ens[t].get("process", {}).get("bytecode") for t in ("baseline", "new"))
        lines += [
            "",
            f"The pass, the whole process and the compilation (rows 2-4) were measured again "
            f"on their own (`--startup`, {r['date']}), the baseline and this tree in the same "
            "run (the processes taking turns, best of 5 after a warm-up run"
            + (", which fills the numba cache and the bytecode cache, as an installed "
               "package has them" if bytecode else "")
            + "; the pass best of "
            "7 in one process; the compilation a short long-term run with an empty numba "
            "cache less the same run warm"
            + (f", best of {len(ens['new']['compile']['rounds'])} such cold starts per tree "
               "taking turns (each: "
               + "; ".join(f"{t} " + ", ".join(f"{c:.1f}" for c in ens[t]["compile"]["rounds"])
                           + " s" for t in ("baseline", "new"))
               + ")" if "rounds" in ens["new"].get("compile", {}) else "")
            + f"), with the machine's load average at "
            f"{r['load'][0]:.0f}-{r['load'][1]:.0f} on its 2 cores: CPU time, which the load "
            "inflates less than wall time but still does; compare the two columns.",
        ]  # fmt: skip
        lines += _breakdown_lines(ens)
    if "scatter_run" in ens:
        r = ens["scatter_run"]
        lines += [
            "",
            f"The scattered and smooth runs (the first row and the breakdowns below) were "
            f"measured again on their own (`--scatter`, {r['date']}), the baseline and this "
            f"tree one after the other in the same run, with the machine's load average at "
            f"{r['load'][0]:.1f}-{r['load'][1]:.1f} on its 2 cores; the two estimates take "
            "these runs. The last column's figures of those three rows are from an earlier "
            "run whose tree (now) had a rule for foreseen threshold crossings, reverted since.",
        ]
    lines += [
        "",
        "CPU times on this shared machine drift by a third between runs (the last column: "
        "the same benchmark run earlier the same day); the train runs, discarded runs and "
        "substeps below do not, and are the evidence of what changed.",
    ]
    for label, tree in (("baseline", b), ("now", n)):
        if tree:
            lines += ["", _where(label, tree["scatter"])]
    head = [
        "",
        "| run | CPU / s | train runs | per run / s | run set-up / implicit matrix / "
        "time stepping / rest of the runs, s | settlement integration, s (substeps) | "
        "Module IV, s | set-up of the member, s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, tree in (("before (baseline)", b), ("after", n)):
        if tree:
            lines += ["", f"Where a long-term run's time goes, {label}:", *head,
                      *_breakdown(tree["scatter"])]  # fmt: skip
    return lines


#: The bounds the controlled rule keeps against the literal one on the smooth designs
#: (docs/validation.md): (summary field, relative or absolute, bound).
BOUNDS = (
    ("max_settlement_mm", "rel", 0.01),
    ("max_gap_mm", "abs", 0.02),
    ("dynamic_factor_percent", "abs", 0.3),
    ("cv_percent", "abs", 0.1),
    ("max_sr_mm", "rel", 0.02),
    ("SR_A_exceeded_at_axle_loads", "rel", 0.03),
    ("SR_100_exceeded_at_axle_loads", "rel", 0.03),
    ("SR_lim_exceeded_at_axle_loads", "rel", 0.03),
)
#: The rules of docs/data/scatter-accuracy.json, as the table names them.
ACCURACY_RULES = {
    "controlled-before": "controlled, baseline",
    "controlled": "controlled, now",
    "reference-0.025": "literal 0.025 mm",
}


def _deviation(value, ref, kind: str) -> float:
    """value's deviation from ref, relative (``kind`` "rel") or absolute."""
    return (value - ref) / ref if kind == "rel" else value - ref


def _within(value, ref, kind: str, bound: float) -> bool:
    """Within the bound (or neither value exists: a threshold both never reach)."""
    if value is None or ref is None:
        return value is ref
    return abs(_deviation(value, ref, kind)) <= bound


def _difference(value, ref, kind: str, bound: float) -> str:
    if value is None or ref is None:
        return "-" if value == ref else "**reached by one only**"
    d = _deviation(value, ref, kind)
    text = f"{100 * d:+.2f} %" if kind == "rel" else f"{d:+.3f}"
    return text if _within(value, ref, kind, bound) else f"**{text}**"


def render_trace(path: Path) -> list[str]:
    """Why the scattered runs make more train runs: the attempted steps of the
    controlled rule, from ``benchmarks/bench_scatter.py --trace``."""
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    rows = data.get("new", [])
    lines = [
        "",
        "### Where the scattered runs' train runs come from",
        "",
        f"From `benchmarks/bench_scatter.py --trace` (`{path.relative_to(ROOT)}`, samples "
        f"{', '.join(map(str, data.get('samples', [])))}; CPU includes the trace's own error "
        "integration). Each attempted step of the controlled rule: accepted within the "
        "tolerance; accepted at the step floor (`min_step`, the literal rule's delta_s) "
        "whatever its error; discarded for its error; discarded to bracket an SR "
        "threshold. The error constant is the median err / h^2 of the accepted steps (a "
        "step for a tolerance scales as its inverse square root); at the floor, the "
        "median error estimate and the relative error of the carried-forward load at the "
        "sleeper it sits at (settling-sleeper indices).",
        "",
        "| run | CPU / s | train runs | accepted | at the floor | discarded: error / bracket "
        "| median step / mm | error constant / (1/m) | floor from / M axle loads | error at "
        "the floor / mm | carried-load error there | sleepers |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        w = r.get("why", {})
        floor = w.get("floor", 0)
        cells = [
            r["case"], f"{r['cpu_s']:.1f}", str(r["train_runs"]), str(w.get("accepted", "-")),
            str(floor), f"{w.get('error', 0) + w.get('clipped', 0)} / {w.get('bracket', 0)}",
            f"{w['step_median_m'] * 1e3:.2f}" if "step_median_m" in w else "-",
            f"{w['err_per_h2_median']:.0f}" if "err_per_h2_median" in w else "-",
        ]  # fmt: skip
        if floor:
            cells += [f"{w['floor_from_axle_loads'] / 1e6:.2f}",
                      f"{w['floor_err_median_m'] * 1e3:.3f}",
                      f"{100 * w['floor_load_error_median']:.1f} %",
                      " ".join(map(str, w["floor_sleepers"]))]  # fmt: skip
        else:
            cells += ["-", "-", "-", "-"]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def render_profile(path: Path) -> list[str]:
    """Where a warm pass's time goes inside the kernels, from
    ``benchmarks/bench_pass_profile.py``."""
    if not path.exists():
        return []
    d = json.loads(path.read_text())
    lines = [
        "",
        "### Where a warm pass's time goes",
        "",
        f"From `benchmarks/bench_pass_profile.py` (`{path.relative_to(ROOT)}`, {d['date']}, "
        f"load average {d['load']:.1f}): {d['passes']} P-300 passes over `standard` under "
        f"`perf record` at {d['frequency']} Hz, {d['samples_compiled']} samples in compiled "
        f"code ({1e3 * d['wall_per_pass_s']:.0f} ms a pass with its set-up, sampled and with "
        "numba's debug information). Each sample is given to the function it fell in "
        "(numba compiles each helper of the Newmark kernel as a function of its own), and "
        "those in `newmark_run`'s own code to its source lines; shares of the samples in "
        "compiled code.",
        "",
        "| function | share |",
        "|---|---|",
    ]
    for name, share in d["functions"]:
        if share >= 0.005:
            lines.append(f"| `{name}` | {100 * share:.1f} % |")
    lines += ["", "`newmark_run`'s own code, its busiest lines:", "",
              "| line | share | source |", "|---|---|---|"]  # fmt: skip
    for line, share, text in d["kernel_lines"][:6]:
        lines.append(f"| {line} | {100 * share:.1f} % | `{text}` |")
    lines += ["", "The band solve's two sweeps are recurrences: each row's value needs the row "
              "before it through a multiplication, a subtraction and a division, taken in the "
              "order that keeps the validated numbers bit for bit; the busiest lines of "
              "`newmark_run` are the effective-force sum over the rows that move, which "
              "gathers u, v and a through the shared CSR pattern of K, M and C."]  # fmt: skip
    return lines


def _signed(v, digits: int) -> str:
    return "-" if v is None else f"{v:+.{digits}f}"


def render_diagnosis(path: Path) -> list[str]:
    """Why the controlled rule misses its bounds on the scattered samples, from
    ``scripts/diagnose_scatter_accuracy.py`` (its ``run``, ``compare`` and ``accuracy``)."""
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    lines = [
        "",
        "### Why the controlled rule misses its bounds on the scattered samples",
        "",
        f"From `scripts/diagnose_scatter_accuracy.py` (`{path.relative_to(ROOT)}`): rule "
        "variants against the literal rule at 0.05 mm (the reference), the difference at "
        "the end of the run and that of the means over the last half of the traffic, and "
        "the reference's own swing over its last 5 % of traffic. Each scattered sample has "
        "a group of hanging sleepers; the sleeper at the group's edge carries the dynamic "
        "factor, and its peak load jumps once the gap beside it is wide enough, settles it "
        "(a load above its previous largest), closes the gap and falls back: a sawtooth "
        "that the reference shows too. An end value then measures when the last tooth "
        "fell, in either run; the means over the last half do not. The error check: the "
        "difference of each attempted step from the same step in two halves (twice it) "
        "over the rule's estimate.",
        "",
        "| sample | run | train runs | max gap at the end / mean over the last half, mm "
        "| DF at the end / mean over the last half, points |",
        "|---|---|---|---|---|",
    ]
    for sample, v in sorted(data.get("samples", {}).items()):
        ref = v["reference"]
        swing = ref.get("swing_last_5pct", {})
        lines.append(
            f"| {sample} | reference: its swing over the last 5 % | {ref['train_runs']} | "
            f"{swing.get('max_gap', float('nan')):.3f} | "
            f"{swing.get('dynamic_factor', float('nan')):.2f} |"
        )
        for name, r in v.get("runs", {}).items():
            lines.append(
                f"| | {name} | {r['train_runs']} | {_signed(r.get('max_gap_mm'), 3)} / "
                f"{_signed(r.get('max_gap_mean_from_0.5'), 3)} | "
                f"{_signed(r.get('dynamic_factor_percent'), 2)} / "
                f"{_signed(r.get('dynamic_factor_mean_from_0.5'), 2)} |"
            )
    checks = [
        (s, v["controlled_against_reference"]["estimate_check"])
        for s, v in sorted(data.get("samples", {}).items())
        if (v.get("controlled_against_reference") or {}).get("estimate_check")
    ]
    if checks:
        lines += [
            "",
            "The controlled rule's error estimate against the two-halves runs (median and "
            "largest ratio of the actual error to the estimate; above 1: underestimated): "
            + "; ".join(
                f"sample {s}: {c['median_ratio']:.2f} and {c['max_ratio']:.1f} over "
                f"{c['steps']} steps"
                for s, c in checks
            )
            + ".",
        ]
    return lines


#: The rules of docs/data/scatter-ensemble.json, as its table names them.
ENSEMBLE_RULES = {
    "controlled": "controlled",
    "controlled-0.04": "tolerance 0.04 mm",
    "controlled-floor-0.4": "floor 0.4 mm",
    "controlled-0.04-floor-0.4": "both",
}


def render_ensemble_accuracy(path: Path) -> list[str]:
    """The rules on the statistics of an ensemble of scattered samples, from
    ``scripts/ensemble_accuracy.py``."""
    if not path.exists():
        return []
    st = json.loads(path.read_text()).get("stats", {})
    rules = {k: v for k, v in ENSEMBLE_RULES.items() if k in st.get("rules", {})}
    if not rules:
        return []
    rows = st["rules"]
    first = rows[next(iter(rules))]
    n, n_target = len(first["samples"]), st["n_target"]
    lines = [
        "",
        "### The rules on the ensemble",
        "",
        f"From `scripts/ensemble_accuracy.py` (`{path.relative_to(ROOT)}`): samples "
        f"{first['samples'][0]}-{first['samples'][-1]} of the scattered benchmark under each "
        "rule and under the literal rule at 0.05 mm (the reference). What an uncertainty "
        "study reports, the mean, P50 and P90 of a final figure over the samples, is "
        "taken from each rule's runs and from the reference's; beside the difference "
        f"stands the reference's own Monte Carlo standard error at the shipped example's "
        f"{n_target} samples (the study's bootstrap over these {n}, scaled by "
        f"sqrt({n} / {n_target})). A rule's error adds to it in quadrature: one of half "
        "the standard error makes the total 12 % larger; bold: more than that. The "
        "mean's difference is that of the samples' differences, with its standard error; "
        "below it the samples' differences themselves: their standard deviation and the "
        "largest, beside the reference's spread over the samples. Train runs and CPU: "
        "totals over the samples, and their ratio to the reference's; a member's mean CPU "
        "against the case without scatter under the same rule (run the same hour).",
        "",
        "| figure | statistic | reference | its standard error at "
        f"{n_target} | " + " | ".join(rules.values()) + " |",
        "|---|---|---|---|" + "---|" * len(rules),
    ]
    for key, unit in (("train_runs", ""), ("cpu_s", " s")):
        ref = sum(first[key]["reference"])
        cells = [f"{sum(rows[r][key][r]):.0f}{unit} ({sum(rows[r][key][r]) / ref:.2f})"
                 for r in rules]  # fmt: skip
        name = "train runs" if key == "train_runs" else "CPU"
        lines.append(f"| {name} | total | {ref:.0f}{unit} | | " + " | ".join(cells) + " |")
    if all("smooth" in rows[r] for r in rules):
        cells = [f"{sum(rows[r]['cpu_s'][r]) / n / rows[r]['smooth']['cpu_s']:.1f} (smooth "
                 f"{rows[r]['smooth']['cpu_s']:.1f} s, {rows[r]['smooth']['train_runs']} runs)"
                 for r in rules]  # fmt: skip
        lines.append("| a member's CPU / the smooth run's | mean | - | | " + " | ".join(cells)
                     + " |")  # fmt: skip
    for q, v in first["quantities"].items():
        for i, stat in enumerate(("mean", "P50", "P90")):
            cells = []
            for r in rules:
                c = rows[r]["quantities"][q][stat]
                text = f"{c['difference']:+.3f}"
                if stat == "mean":
                    text += f" ± {rows[r]['quantities'][q]['paired']['se']:.3f}"
                cells.append(f"**{text}**" if c["ratio"] > 0.5 else text)
            lines.append(f"| {q if i == 0 else ''} | {stat} | {v[stat]['reference']:.3f} | "
                         f"{v[stat]['se']:.3f} | " + " | ".join(cells) + " |")  # fmt: skip
        paired = [rows[r]["quantities"][q]["paired"] for r in rules]
        cells = [f"{d['sd']:.3f} / {d['largest']:+.3f}" for d in paired]
        lines.append(f"| | samples' differences: deviation / largest | spread "
                     f"{v['paired']['spread']:.3f} | | " + " | ".join(cells) + " |")  # fmt: skip
    worst = []
    for r, label in rules.items():
        ratio, q, stat = max((c[s]["ratio"], q, s) for q, c in rows[r]["quantities"].items()
                             for s in ("mean", "P50", "P90"))  # fmt: skip
        worst.append(f"{label} {ratio:.2f} ({q}, {stat})")
    lines += ["", "The largest difference of a statistic in standard errors at "
              f"{n_target} samples: " + "; ".join(worst) + "."]  # fmt: skip
    return lines + _smooth_tally(ROOT / "docs/data/reevaluation.json", "controlled-0.04")


def _smooth_tally(path: Path, rule: str) -> list[str]:
    """A rule on the smooth chapter 6 cases of ``scripts/run_reevaluation.py``: the
    bounds it keeps against the reference and its train runs, beside the default's."""
    if not path.exists():
        return []
    cases = {n: d for n, d in json.loads(path.read_text()).items()
             if {"reference", "controlled", rule} <= set(d)}  # fmt: skip
    if not cases:
        return []
    kept, runs = {}, {}
    for r in ("controlled", rule):
        kept[r] = sum(_within(d[r]["summary"].get(k), d["reference"]["summary"].get(k), kind, b)
                      for d in cases.values() for k, kind, b in BOUNDS)  # fmt: skip
        runs[r] = sum(d[r]["train_runs"] for d in cases.values())
    total = len(cases) * len(BOUNDS)
    label = ENSEMBLE_RULES.get(rule, rule)
    text = (
        f"On the {len(cases)} smooth cases of the validation document's re-evaluation "
        f"table (`{path.relative_to(ROOT)}`, `--rules {rule}`), {label} keeps "
        f"{kept[rule]} of its {total} bounds against the reference with {runs[rule]} "
        f"train runs; the controlled rule {kept['controlled']} with {runs['controlled']}."
    )
    return ["", text]


def render_accuracy(path: Path) -> list[str]:
    """The scattered samples against the literal rule at 0.05 mm (the reference)."""
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    lines = [
        "",
        "### Accuracy on the scattered samples",
        "",
        f"From `scripts/run_reevaluation.py --scattered` (`{path.relative_to(ROOT)}`): each "
        "rule's difference from the literal rule at 0.05 mm (the reference), bold "
        "outside the bound the controlled rule keeps on the smooth designs; the literal "
        "rule at 0.025 mm shows how far the reference itself is converged.",
        "",
        "| sample | quantity (bound) | reference | " + " | ".join(ACCURACY_RULES.values()) + " |",
        "|---|---|---|" + "---|" * len(ACCURACY_RULES),
    ]
    for case, rules in sorted(data.items()):
        ref = rules["reference"]["summary"]
        runs = {r: rules[r]["train_runs"] for r in ("reference", *ACCURACY_RULES) if r in rules}
        cells = [f"{runs.get(r, '-')}" for r in ACCURACY_RULES]
        lines.append(f"| {case} | train runs | {runs['reference']} | " + " | ".join(cells) + " |")
        for key, kind, bound in BOUNDS:
            shown = f"{100 * bound:g} %" if kind == "rel" else f"{bound:g}"
            v = ref[key]
            cells = [
                _difference(rules[r]["summary"][key], v, kind, bound) if r in rules else ""
                for r in ACCURACY_RULES
            ]
            ref_text = "-" if v is None else f"{v:.4g}"
            lines.append(f"| | {key} ({shown}) | {ref_text} | " + " | ".join(cells) + " |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--baseline", default="8250b73", help="commit to compare with")
    ap.add_argument("--skip-baseline", action="store_true")
    ap.add_argument("--quick", action="store_true", help="no 8x length, no 320 MGT baseline")
    ap.add_argument("--out", type=Path, default=ROOT / "docs/data/speed.json")
    ap.add_argument("--markdown", type=Path, default=ROOT / "docs/speed.md")
    ap.add_argument("--render", action="store_true", help="only write --markdown from --out")
    ap.add_argument("--resume", action="store_true", help="keep the figures already in --out")
    ap.add_argument("--ensemble", action="store_true", help="measure the ensemble targets")
    ap.add_argument("--ensemble-baseline", default="d46eaa8", help="their baseline commit")
    ap.add_argument(
        "--process",
        action="store_true",
        help="measure only the ensemble target of the whole process (both trees)",
    )
    ap.add_argument(
        "--startup",
        action="store_true",
        help="measure only the ensemble's pass, process and compilation rows (both trees)",
    )
    ap.add_argument(
        "--scatter",
        action="store_true",
        help="measure only the ensemble's scattered and smooth runs (both trees)",
    )
    args = ap.parse_args()
    if args.render:
        args.markdown.write_text(render(json.loads(args.out.read_text())))
        return
    if args.process:  # the baseline's and this tree's processes, in the same run
        out = json.loads(args.out.read_text())
        ens = out["ensemble"]
        trees = {"baseline": _worktree(ens["baseline_rev"]), "new": ROOT / "src"}
        load = os.getloadavg()[0]
        for name, value in _processes(trees).items():
            ens[name]["process"] = value
            print(f"process [{name}]: {json.dumps(value)}", flush=True)
        ens["process_run"] = {"date": time.strftime("%Y-%m-%d"),
                              "load": [load, os.getloadavg()[0]]}  # fmt: skip
        args.out.write_text(json.dumps(out, indent=1))
        args.markdown.write_text(render(out))
        return
    if args.startup:  # the baseline's and this tree's start-up rows, in the same run
        out = json.loads(args.out.read_text())
        ens = out["ensemble"]
        trees = {"baseline": _worktree(ens["baseline_rev"]), "new": ROOT / "src"}
        load = [os.getloadavg()[0]]
        for name, value in _processes(trees).items():
            ens[name]["process"] = value
            print(f"process [{name}]: {json.dumps(value)}", flush=True)
        load.append(os.getloadavg()[0])
        for name, src in trees.items():
            ens[name]["pass"] = _measure(src, _code(PASS, M=1, REPEAT=7))
            print(f"pass [{name}]: {json.dumps(ens[name]['pass'])}", flush=True)
        load.append(os.getloadavg()[0])
        for name, value in _compiles(trees, COMPILE_ROUNDS).items():
            ens[name]["compile"] = value
        load.append(os.getloadavg()[0])
        ens.pop("process_run", None)  # its figures are replaced
        ens["startup_run"] = {"date": time.strftime("%Y-%m-%d"),
                              "load": [min(load), max(load)]}  # fmt: skip
        args.out.write_text(json.dumps(out, indent=1))
        args.markdown.write_text(render(out))
        return
    if args.scatter:  # the baseline's and this tree's scattered runs, in the same run
        out = json.loads(args.out.read_text())
        ens = out["ensemble"]
        trees = {"baseline": _worktree(ens["baseline_rev"]), "new": ROOT / "src"}
        load = os.getloadavg()[0]
        import bench_scatter

        for name, src in trees.items():
            rows = bench_scatter.in_tree(src, list(SAMPLES), [UNCERTAINTY["designs"][1]])
            ens[name]["scatter"] = rows
            print(f"scatter [{name}]: " + ", ".join(
                f"{r['case']} {r['cpu_s']:.1f} s {r['train_runs']} runs" for r in rows),
                flush=True)  # fmt: skip
        ens["scatter_run"] = {"date": time.strftime("%Y-%m-%d"),
                              "load": [load, os.getloadavg()[0]]}  # fmt: skip
        args.out.write_text(json.dumps(out, indent=1))
        args.markdown.write_text(render(out))
        return
    if args.ensemble:
        out = json.loads(args.out.read_text()) if args.out.exists() else {"figures": {}}
        ens = out.setdefault("ensemble", {})
        ens.update(baseline_rev=args.ensemble_baseline, machine=os.uname().nodename)
        trees = {"baseline": _worktree(args.ensemble_baseline), "new": ROOT / "src"}
        for name, src in trees.items():
            if args.resume and name in ens:
                continue
            ens[name] = ensemble(src)
            args.out.write_text(json.dumps(out, indent=1))
            args.markdown.write_text(render(out))
            print(f"ensemble [{name}] measured", flush=True)
        return
    trees = {"new": ROOT / "src"}
    if not args.skip_baseline:
        trees["baseline"] = _worktree(args.baseline)
    rules = {"new": {}, "baseline": {"reevaluation": "settlement"}}
    out: dict = {"baseline": args.baseline, "machine": os.uname().nodename, "figures": {}}
    if args.resume and args.out.exists():
        out = json.loads(args.out.read_text())
    fig = out["figures"]

    def record(key, name, measure):
        if args.resume and "error" not in fig.get(key, {}).get(name, {"error": 1}):
            return  # measured already
        fig.setdefault(key, {})[name] = value = measure()
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1))
        args.markdown.write_text(render(out))
        print(f"{key} [{name}]: {json.dumps(value)}", flush=True)

    def longterm(src, m, traffic, rule, warm=True, env=None):
        code = _code(LONGTERM, M=m, WARM=warm, TRAFFIC=traffic, RULE=rule)
        return lambda: _measure(src, code, env=env)

    lengths = (1, 2, 4) if args.quick else (1, 2, 4, 8)
    for name, src in trees.items():
        rule = rules[name]
        record("pass standard", name, partial(_measure, src, _code(PASS, M=1, REPEAT=5)))
        record("80 MGT", name, longterm(src, 1, 4.1e6, rule))
        if name == "new":
            literal = {"reevaluation": "literal"}
            record("80 MGT literal rule", name, longterm(src, 1, 4.1e6, literal))
            with tempfile.TemporaryDirectory() as cache:
                cold = longterm(src, 1, 4.1e6, rule, warm=False, env={"NUMBA_CACHE_DIR": cache})
                record("80 MGT cold", name, cold)
        for m in lengths:
            record(f"pass x{m}", name, partial(_measure, src, _code(PASS, M=m, REPEAT=2)))
        for m in lengths if name == "new" else ():
            record(f"10 MGT x{m}", name, longterm(src, m, 10 / 80 * 4.1e6, rule))
        for mgt in (10, 80, 320):
            if mgt == 80 or (args.quick and name == "baseline" and mgt == 320):
                continue
            record(f"{mgt} MGT", name, longterm(src, 1, mgt / 80 * 4.1e6, rule))
        record("cli pass --no-plots", name, partial(_cli, src))


if __name__ == "__main__":
    main()
