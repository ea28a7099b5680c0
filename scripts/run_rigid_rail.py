"""Table 6-10 on a rigid rail: the minimum length of the ideal transition with the
vehicle alone on an immovable rail whose top holds the ramp; writes
docs/data/rigid_rail.json.

    python scripts/run_rigid_rail.py

The hypothesis under test (docs/validation.md, "Table 6-10 as a velocity criterion"):
the dissertation's lengths behave as if the wheel struck a rigid rail. Everything else
is the catalogue study `minimum-length` unchanged: the `ideal-transition` design, the P
power car from the ballastless side, the linear ramp, the 25 % limit, Brent's method on
L between 0.6 and 90 m. The track is the only thing taken away
(:mod:`tracktransition.dynamics.rigid_rail`).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from tracktransition import __version__, load_design, load_vehicle
from tracktransition.studies.minimum_length import minimum_length
from tracktransition.studies.reference import TABLE_6_10_MIN_LENGTH_M

DOCS = Path(__file__).resolve().parents[1] / "docs" / "data" / "rigid_rail.json"


def main() -> None:
    design, vehicle = load_design("ideal-transition"), load_vehicle("P")
    rows = []
    for (speed, dh), theirs in sorted(TABLE_6_10_MIN_LENGTH_M.items(), reverse=True):
        t0 = time.perf_counter()
        r = minimum_length(design, vehicle, speed / 3.6, dh * 1e-3, ramp="rigid")
        rows.append({"speed_kmh": speed, "dH_mm": dh, "dissertation_m": theirs,
                     "rigid_rail_m": r.length, "note": r.note,
                     "evaluations": r.evaluations,
                     "wall_s": round(time.perf_counter() - t0, 1)})  # fmt: skip
        print(speed, dh, theirs, r.length, rows[-1]["wall_s"], flush=True)
    DOCS.write_text(json.dumps({"version": __version__, "rows": rows}, indent=1) + "\n")
    print("wrote", DOCS)


if __name__ == "__main__":
    main()
