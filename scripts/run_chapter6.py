"""Long-term cases of chapter 6 for the validation document (several minutes).

Run: python scripts/run_chapter6.py [--out docs/data/chapter6.json]
Writes the summaries and histories that scripts/make_validation.py puts beside the
dissertation's numbers. Nothing in the output is typed by hand.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from tracktransition import __version__
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.settlement import VarandasLaw

CASES = {  # name: (design, N0, traffic [axle loads], re-evaluation rule)
    "benchmark N0=1e6": ("benchmark", 1e6, 4.1e6, "controlled"),
    "benchmark N0=1e5": ("benchmark", 1e5, 4.1e6, "controlled"),
    "L123_U2 N0=1e6": ("L123_U2", 1e6, 4.1e6, "controlled"),
    "scenario-1 N0=1e6": ("scenario-1", 1e6, 1.5e6, "controlled"),
    "scenario-2 N0=1e6": ("scenario-2", 1e6, 1.5e6, "controlled"),
    "scenario-3 N0=1e6": ("scenario-3", 1e6, 1.5e6, "controlled"),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/data/chapter6.json"))
    ap.add_argument("--only", nargs="*", default=None)
    args = ap.parse_args()
    data = json.loads(args.out.read_text()) if args.out.exists() and args.only else {}
    vehicle = load_vehicle("P")
    for name, (design, n0, traffic, rule) in CASES.items():
        if args.only and name not in args.only:
            continue
        t = time.perf_counter()
        res = run_longterm(
            load_design(design),
            vehicle,
            300 / 3.6,
            "S",
            LongTermOptions(traffic_axles=traffic, reevaluation=rule),
            law=VarandasLaw(n0=n0),
        )
        wall = time.perf_counter() - t
        data[name] = {
            "summary": res.summary().to_dict(),
            "wall_s": wall,
            "version": __version__,
            "traffic": res.traffic,
            "max_sr": res.max_sr,
            "max_settlement": res.max_settlement,
            "design": design,
            "rule": rule,
            "rejected": res.rejected,
            "seat_number": [int(x) for x in res.seat_number],
            "settlement_final": [float(x) for x in res.settlement[-1]],
            "gap_final": [float(x) for x in res.gap[-1]],
        }
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(data, indent=1))
        print(f"{name}: {wall:.0f} s, {res.reevaluations} re-evaluations", flush=True)


if __name__ == "__main__":
    main()
