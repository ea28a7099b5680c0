"""Benchmark (not a test): static track stiffness of the standard design, 241 load cases.

Run: python benchmarks/bench_static.py
"""

from __future__ import annotations

import time

from tracktransition.inputs import load_design
from tracktransition.static import track_stiffness
from tracktransition.track.assembly import build_track


def main() -> None:
    design = load_design("standard")
    t0 = time.perf_counter()
    system = build_track(design)
    t1 = time.perf_counter()
    best = float("inf")
    for _ in range(3):
        s = time.perf_counter()
        r = track_stiffness(system)
        best = min(best, time.perf_counter() - s)
    print(f"assembly: {1e3 * (t1 - t0):.1f} ms ({system.n_dof} DoFs)")
    print(
        f"track stiffness, {len(r.seats)} load cases: best of 3 {best:.3f} s "
        f"({1e3 * best / len(r.seats):.2f} ms per case, max "
        f"{r.newton_iterations.max()} Newton iterations)"
    )


if __name__ == "__main__":
    main()
