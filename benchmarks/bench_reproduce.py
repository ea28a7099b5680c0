"""Benchmark (not a test): the whole of `tracktransition reproduce` on this machine.

Run: python benchmarks/bench_reproduce.py [--workers 2] [--out /tmp/reproduce-bench]
Starts from an empty output folder (no cached cases) and prints, per study, the wall
time, the number of cases and the summed time of its cases (where the time goes).
The target of issue 5 is 15 minutes on the 2-core development machine.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

STUDIES = ("chapter-5", "chapter-6", "scenarios", "transition-length", "minimum-length")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("/tmp/reproduce-bench"))
    args = ap.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    total = 0.0
    for name in STUDIES:
        t = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "tracktransition",
                "reproduce",
                name,
                "--out",
                str(args.out),
                "--workers",
                str(args.workers),
                "--docs",
                str(args.out / "no-docs"),
            ],
            check=True,
        )
        wall = time.perf_counter() - t
        total += wall
        data = json.loads((args.out / name / "comparison.json").read_text())
        n = len(list((args.out / name / "cases").glob("*.json")))
        print(
            f"{name}: {wall:.0f} s wall, {n} cases, {data['wall_s']:.0f} s of case time", flush=True
        )
    print(
        f"reproduce, all five: {total:.0f} s wall ({total / 60:.1f} min) on {args.workers} workers"
    )


if __name__ == "__main__":
    main()
