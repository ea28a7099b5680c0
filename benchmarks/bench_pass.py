"""Benchmark (not a test): one P-300 pass over `standard` at default settings.

Run: python benchmarks/bench_pass.py
Prints the wall time of the whole pass (set-up included) after compilation, and of
its parts, per time step and per DoF-step.
"""

from __future__ import annotations

import time

from tracktransition.dynamics.run import run_pass
from tracktransition.dynamics.setup import PassOptions, PassScenario
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.track.assembly import ModelOptions, build_track


def main(repeat: int = 5) -> None:
    sc = PassScenario(load_design("standard"), load_vehicle("P"), 300 / 3.6, "B")
    t0 = time.perf_counter()
    r = run_pass(sc)  # compiles the kernels (or loads the numba cache)
    first = time.perf_counter() - t0
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        r = run_pass(sc, PassOptions())
        best = min(best, time.perf_counter() - t)
    n_dof = build_track(sc.design, ModelOptions()).n_dof + 10
    steps = len(r.time)
    print(f"first pass (with compilation or cache load): {first:.2f} s")
    print(
        f"pass P-300-B-S, best of {repeat}: {best:.3f} s wall, {steps} steps of "
        f"{r.time_step * 1e3:.2g} ms, {n_dof} DoFs"
    )
    print(
        f"  {1e6 * best / steps:.1f} us per step, {1e9 * best / (steps * n_dof):.1f} ns per "
        f"DoF-step, {r.iterations.mean():.2f} band solves per step on average"
    )


if __name__ == "__main__":
    main()
