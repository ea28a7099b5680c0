"""Benchmark (not a test): where the time of a scattered long-term run goes.

Run: python benchmarks/bench_scatter.py [--samples 0 1 2 3] [--baseline REV]
                                         [--out docs/data/scatter.json]

The benchmark design to 80 MGT (P-300-S) without scatter ("smooth") and with the
scatter of the shipped uncertainty example (``uncertainty-transition``: the subgrade
field and gamma CV 0.2, its samples 0, 1, ...), each in one process after a warm-up
run (numba cache filled), CPU time (``time.process_time``; the machine is shared).
For each run: train runs (accepted, discarded for their error, discarded to bracket
an SR threshold), substeps of the settlement integration, and the CPU time of the
parts (set-up before the first train run, the train runs: their static start,
implicit matrix and time stepping; the settlement integration; Module IV).

With ``--trace`` every attempted step of the controlled rule is recorded too
(``attempts`` of each row): the traffic at its start, the settlement step h aimed at
and reached, the estimated local error and the sleeper it sits at (its settlement, its
own rise, the relative error of its carried-forward load), the error of the largest
settlement alone, and the outcome (accepted, discarded for the error, for leaving the
trusted loads, or to bracket an SR threshold); ``why`` sums them up, with the median
error constant err / h^2 of the accepted steps [1/m] (a step for a tolerance scales
as its inverse square root).

With ``--baseline`` the same figures of that commit are measured in the same run
(checked out into a temporary git worktree), each tree in its own process.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


class _Clock:
    """Counts and CPU seconds of wrapped functions."""

    def __init__(self):
        self.t: dict[str, float] = {}
        self.n: dict[str, int] = {}

    def wrap(self, owner, name: str, key: str, after=None, optional: bool = False):
        """Time ``owner.name`` under ``key``; ``optional``: a function an older tree
        (the baseline) may not have, whose time then stays in its caller's part."""
        if optional and not hasattr(owner, name):
            return
        real = getattr(owner, name)

        def timed(*a, **kw):
            t = time.process_time()
            try:
                out = real(*a, **kw)
            finally:
                self.t[key] = self.t.get(key, 0.0) + time.process_time() - t
                self.n[key] = self.n.get(key, 0) + 1
            if after is not None:
                after(out)
            return out

        setattr(owner, name, timed)


def _cases(samples: list[int], others: list[str]):
    """(name, case, CPU seconds to build it and its key) of the smooth run, the
    scattered samples and the smooth runs of the ``others`` designs."""
    from tracktransition import catalog
    from tracktransition.studies.spec import single_case
    from tracktransition.studies.uncertainty import read_uncertainty, sample_components

    text = (Path(catalog.__file__).parent / "studies" / "uncertainty-transition.toml").read_text()
    spec = read_uncertainty(tomllib.loads(text))
    base = dict(spec.base, designs=["benchmark"])
    plain = single_case(base, {}, ())
    out = [("smooth", plain, 0.0)]
    for i in samples:
        t = time.process_time()
        comps = sample_components(spec, plain.design, i)
        case = single_case(base, {}, comps, f"benchmark sample {i}")
        _ = case.key
        out.append((f"sample {i}", case, time.process_time() - t))
    for d in others:
        out.append((f"smooth {d}", single_case(dict(spec.base, designs=[d]), {}, ()), 0.0))
    return out


def _tracer(ctl):
    """Wrap the controlled rule so that each attempted step is recorded; returns the
    list the attempts are appended to (see the module text)."""
    import numpy as np

    attempts: list[dict] = []
    real_error, real_bracket, real_advance = (
        ctl.ControlledRule.local_error,
        ctl.ControlledRule.bracket,
        ctl.ControlledRule.advance,
    )

    aimed = {"step": math.nan}
    real_integrate = raw_integrate = ctl.ControlledRule.integrate

    def integrate(self, base, s0, state, step, *a, **kw):
        if step is not None:  # the step aimed at (not the error's integration)
            aimed["step"] = step
        return real_integrate(self, base, s0, state, step, *a, **kw)

    def advance(self, run, r, remaining):
        attempts.append({"start": True, "n0": float(run.res.traffic[-1])})
        return real_advance(self, run, r, remaining)

    def local_error(self, base, s0, state, path, actual):
        err = real_error(self, base, s0, state, path, actual)
        error = actual - self.carried(base, s0, path.settlement)
        rise = float(np.max(path.settlement - s0, initial=0.0))
        again = raw_integrate(self, base, s0, state, None, path.passes, error, rise, path.substeps)
        d = np.abs(again.settlement - path.settlement)
        i = int(np.argmax(d)) if d.size else 0
        n0 = next(a["n0"] for a in reversed(attempts) if a.get("start"))
        attempts.append({
            "n0": n0, "rise": rise, "passes": path.passes, "substeps": len(path.substeps),
            "err": err, "at": i, "s_at": float(path.settlement[i]),
            "rise_at": float(path.settlement[i] - s0[i]), "s_max": float(path.settlement.max()),
            "load_error_at": float(np.abs(error[i]).max() / max(float(actual[i].max()), 1.0)),
            "err_max_settlement": float(abs(again.settlement.max() - path.settlement.max())),
            "clipped": self.clipped, "outcome": "error" if err > self.tolerance else "accepted",
            "min_step": self.min_step, "aimed": aimed["step"],
        })  # fmt: skip
        return err

    def bracket(self, *a):
        stop = real_bracket(self, *a)
        if stop is not None:
            attempts[-1]["outcome"] = "bracket"
        return stop

    ctl.ControlledRule.local_error = local_error
    ctl.ControlledRule.bracket = bracket
    ctl.ControlledRule.advance = advance
    ctl.ControlledRule.integrate = integrate
    return attempts


def _why(attempts: list[dict]) -> dict:
    """Counts of the attempts' outcomes and the error constant of the accepted steps.

    An attempt whose error is above the tolerance but whose step is at the rule's floor
    (``min_step``) is accepted whatever its error: "floor" counts those.
    """
    import numpy as np

    steps = [a for a in attempts if not a.get("start")]
    for a in steps:
        if a["outcome"] == "error" and a["aimed"] <= a["min_step"]:
            a["outcome"] = "floor"
        elif a["clipped"] and a["outcome"] == "error":
            a["outcome"] = "clipped"
    kinds = ("accepted", "floor", "error", "clipped", "bracket")
    out: dict = {k: sum(a["outcome"] == k for a in steps) for k in kinds}
    ok = [a for a in steps if a["outcome"] == "accepted" and a["rise"] > 0.2e-3]
    if ok:
        out["err_per_h2_median"] = float(np.median([a["err"] / a["rise"] ** 2 for a in ok]))
        out["step_median_m"] = float(np.median([a["rise"] for a in ok]))
    floor = [a for a in steps if a["outcome"] == "floor"]
    if floor:
        out["floor_from_axle_loads"] = min(a["n0"] for a in floor)
        out["floor_err_median_m"] = float(np.median([a["err"] for a in floor]))
        out["floor_load_error_median"] = float(np.median([a["load_error_at"] for a in floor]))
        out["floor_sleepers"] = sorted({a["at"] for a in floor})
    return out


def measure(samples: list[int], others: list[str] = (), trace: bool = False) -> list[dict]:
    """The figures of this source tree (see the module text).

    Parameters
    ----------
    samples : the scattered samples to run
    others : designs whose smooth run is measured too
    trace : record every attempted step (its extra error integration costs CPU)
    """
    import tracktransition.dynamics.newmark as nm
    import tracktransition.dynamics.run as dr
    import tracktransition.longterm.controlled as ctl
    import tracktransition.longterm.loop as lt

    clock = _Clock()
    counts = {"substeps": 0, "bracket": 0, "first": None}

    def substeps(path):
        counts["substeps"] += len(path.substeps)

    def bracket(stop):
        counts["bracket"] += stop is not None

    def first(_):
        if counts["first"] is None:  # the end of the first train run
            counts["first"] = time.process_time()

    # first, so that its own error integration stays out of the clock's counts
    attempts = _tracer(ctl) if trace else None
    clock.wrap(lt, "run_pass", "train runs", first)
    clock.wrap(dr, "build_setup", "run set-up")
    clock.wrap(nm.Newmark, "_implicit", "implicit matrix")
    clock.wrap(nm, "newmark_run", "time stepping")
    clock.wrap(ctl.ControlledRule, "integrate", "settlement integration", substeps)
    clock.wrap(ctl.ControlledRule, "bracket", "bracket", bracket)
    clock.wrap(lt._Run, "values", "module IV")
    clock.wrap(ctl, "_settling_sensitivity", "rule set-up", optional=True)
    cases = _cases(samples, list(others))
    w = cases[0][1]
    short = type(w.options)(traffic_axles=2e3)
    lt.run_longterm(w.design, w.vehicle, w.speed, w.direction, short, w.pass_options, law=w.law)
    out = []
    for name, c, case_s in cases:
        clock.t.clear()
        clock.n.clear()
        counts.update(substeps=0, bracket=0, first=None)
        if attempts is not None:
            attempts.clear()
        t0 = time.process_time()
        res = lt.run_longterm(
            c.design, c.vehicle, c.speed, c.direction, c.options, c.pass_options, law=c.law
        )
        cpu = time.process_time() - t0
        runs = clock.n.get("train runs", 0)
        one = clock.t.get("train runs", 0.0) / max(runs, 1)
        s = res.summary().to_dict()
        out.append(
            {
                "case": name,
                "cpu_s": cpu,
                "train_runs": runs,
                "accepted": res.reevaluations,
                "rejected_error": res.rejected - counts["bracket"],
                "rejected_bracket": counts["bracket"],
                "substeps": counts["substeps"],
                # before the first train run, and what the first costs beyond a later one
                "set_up_s": (counts["first"] or t0) - t0 - one,
                "case_s": case_s,
                "parts_s": {k: v for k, v in clock.t.items() if k != "bracket"},
                "per_run_s": one,
                "summary": {k: v for k, v in s.items() if not isinstance(v, (list, str))},
            }
        )
        if attempts is not None:
            out[-1]["why"] = _why(attempts)
            out[-1]["attempts"] = list(attempts)
        print(json.dumps({k: v for k, v in out[-1].items() if k != "attempts"}),
              file=sys.stderr, flush=True)  # fmt: skip
    return out


def _worktree(rev: str) -> Path:
    path = Path(tempfile.gettempdir()) / f"tracktransition-baseline-{rev}"
    if not path.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(path), rev],
                       check=True, capture_output=True)  # fmt: skip
    return path / "src"


def in_tree(src: Path, samples: list[int], others: list[str] = (), trace: bool = False
            ) -> list[dict]:  # fmt: skip
    """:func:`measure` in a fresh interpreter with ``src`` first on the path."""
    env = dict(os.environ, PYTHONPATH=f"{src}{os.pathsep}{ROOT / 'benchmarks'}")
    code = (
        "import bench_scatter, json; "
        f"print(json.dumps(bench_scatter.measure({samples!r}, {list(others)!r}, {trace!r})))"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True)  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--samples", type=int, nargs="*", default=[0, 1, 2, 3])
    ap.add_argument("--baseline", default=None, help="commit to compare with")
    ap.add_argument("--out", type=Path, default=ROOT / "docs/data/scatter.json")
    ap.add_argument("--trace", action="store_true", help="record every attempted step")
    args = ap.parse_args()
    data = {"machine": os.uname().nodename, "samples": args.samples}
    trees = {"new": ROOT / "src"}
    if args.baseline:
        trees = {"baseline": _worktree(args.baseline), **trees}
        data["baseline"] = args.baseline
    for name, src in trees.items():
        data[name] = in_tree(src, args.samples, trace=args.trace)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(data, indent=1))
        for row in data[name]:
            print(f"{name} {row['case']}: {row['cpu_s']:.1f} s CPU, {row['train_runs']} train "
                  f"runs ({row['rejected_error']} + {row['rejected_bracket']} discarded), "
                  f"{row['substeps']} substeps", flush=True)  # fmt: skip
            if "why" in row:
                print(f"  {row['why']}", flush=True)


if __name__ == "__main__":
    main()
