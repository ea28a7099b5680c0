"""Benchmark (not a test): the 80 MGT long-term run of `benchmark`, P-300-S, default settings.

Run: python benchmarks/bench_longterm.py [--rule controlled|literal] [--traffic 4.1e6]
Prints the wall time after compilation (the numba cache is warmed by a short run
first), the number of re-evaluations, the time per re-evaluation and where it goes
(train run, settlement law, the rest).
"""

from __future__ import annotations

import argparse
import time

import tracktransition.longterm.loop as lt
from tracktransition.inputs import load_design, load_vehicle


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--rule", default="controlled", choices=["controlled", "literal"])
    ap.add_argument("--traffic", type=float, default=4.1e6)
    args = ap.parse_args()
    d, v = load_design("benchmark"), load_vehicle("P")
    lt.run_longterm(d, v, 300 / 3.6, "S", lt.LongTermOptions(traffic_axles=2e3))  # warm-up

    spent = {"pass": 0.0}
    real = lt.run_pass

    def timed(*a, **kw):
        t = time.perf_counter()
        try:
            return real(*a, **kw)
        finally:
            spent["pass"] += time.perf_counter() - t

    lt.run_pass = timed
    t0 = time.perf_counter()
    res = lt.run_longterm(
        d, v, 300 / 3.6, "S", lt.LongTermOptions(traffic_axles=args.traffic, reevaluation=args.rule)
    )
    wall = time.perf_counter() - t0
    lt.run_pass = real
    n = res.reevaluations + res.rejected  # train runs after the first, discarded ones in
    s = res.summary().to_dict()
    print(
        f"benchmark P-300-S, {res.traffic[-1]:.3g} axle loads, rule '{args.rule}': "
        f"{wall:.1f} s wall, {res.reevaluations} re-evaluations, {res.rejected} discarded "
        f"({n + 1} train runs)"
    )
    print(
        f"  {wall / (n + 1):.3f} s per train run and re-evaluation: train run "
        f"{spent['pass'] / (n + 1):.3f} s, the rest (Module I inside the run excluded; "
        f"settlement law, evaluation, bisection) {(wall - spent['pass']) / (n + 1):.3f} s"
    )
    print(
        f"  max settlement {s['max_settlement_mm']:.2f} mm, max gap {s['max_gap_mm']:.2f} mm, "
        f"{s['unsupported_sleepers']} unsupported, DF {s['dynamic_factor_percent']:.1f} %, "
        f"SR {s['max_sr_mm']:.2f} mm"
    )


if __name__ == "__main__":
    main()
