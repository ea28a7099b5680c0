"""Benchmark (not a test): where a cold start's compilation goes, function by function.

Run: python benchmarks/bench_compile.py [--top 25] [--src SRC] [--env NUMBA_OPT=1 ...]

One short long-term run (every kernel of `tracktransition run`) in a fresh interpreter
with an empty numba cache, ``SRC`` (default: this checkout's ``src``) first on its path.
numba's compile events (``numba:compile``, :mod:`numba.core.event`) give each compiled
function's wall time, its own (exclusive: less the functions it compiled on the way)
and with those (inclusive); then the functions compiled for more than one signature,
each signature with its own time. The process's CPU time comes with them, and the
same run's CPU with the cache filled, the difference being the compilation's CPU.

Wall times on a shared machine drift with its load: compare the shares, or run two
trees in turns.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import collections, json, time
from numba.core import event
from tracktransition.inputs import load_design, load_vehicle
import tracktransition.longterm.loop as lt

c0 = time.process_time()
with event.install_recorder("numba:compile") as rec:
    lt.run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S",
                    lt.LongTermOptions(traffic_axles=2e3))
own, total, count = collections.Counter(), collections.Counter(), collections.Counter()
stack = []
for ts, ev in rec.buffer:
    d = ev.data
    f = d["dispatcher"].py_func
    key = (f.__module__.split(".")[-1] + "." + f.__qualname__, str(d["args"]))
    if ev.is_start:
        stack.append([key, ts, 0.0])
    else:
        k, t0, inner = stack.pop()
        own[k] += ts - t0 - inner
        total[k[0]] += ts - t0
        count[k[0]] += 1
        if stack:
            stack[-1][2] += ts - t0
print("RESULT " + json.dumps({
    "cpu": time.process_time() - c0,
    "own": [[n, a, s] for (n, a), s in own.items()],
    "total": total, "count": count,
}))
"""

WARM = r"""
from tracktransition.inputs import load_design, load_vehicle
import tracktransition.longterm.loop as lt
lt.run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S",
                lt.LongTermOptions(traffic_axles=2e3))
"""


def _child_cpu(cmd: list[str], env: dict) -> tuple[float, str]:
    """CPU seconds (user + system) of a child process running ``cmd``, and its output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, out.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=25, help="functions listed")
    parser.add_argument("--src", type=Path, default=ROOT / "src", help="source tree")
    parser.add_argument("--env", nargs="*", default=[], help="NAME=VALUE for the runs")
    args = parser.parse_args()
    extra = dict(kv.split("=", 1) for kv in args.env)
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PYTHONPATH=str(args.src), NUMBA_CACHE_DIR=cache, **extra)
        cold, out = _child_cpu([sys.executable, "-c", CHILD], env)
        warm, _ = _child_cpu([sys.executable, "-c", WARM], env)
    res = json.loads(next(ln[7:] for ln in out.splitlines() if ln.startswith("RESULT ")))
    by_name: dict[str, float] = {}
    sigs: dict[str, list[tuple[str, float]]] = {}
    for name, sig, s in res["own"]:
        by_name[name] = by_name.get(name, 0.0) + s
        sigs.setdefault(name, []).append((sig, s))
    print(f"process CPU: cold {cold:.2f} s, warm {warm:.2f} s, compilation {cold - warm:.2f} s")
    print(f"compile events, wall: {sum(by_name.values()):.2f} s in {len(res['own'])} compilations")
    print(f"{'own [s]':>8} {'with callees [s]':>17} {'times':>6}  function")
    for name, s in sorted(by_name.items(), key=lambda kv: -kv[1])[: args.top]:
        print(f"{s:8.2f} {res['total'][name]:17.2f} {res['count'][name]:6d}  {name}")
    print("compiled for more than one signature:")
    for name, lst in sorted(sigs.items()):
        if len(lst) > 1:
            print(f"  {name}: " + "; ".join(f"{sig} {s:.2f} s" for sig, s in lst))


if __name__ == "__main__":
    main()
