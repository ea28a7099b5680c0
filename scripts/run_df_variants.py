"""The long-term dynamic factor of the chapter 6 benchmark under the details the
dissertation leaves unstated: one study of variants; writes docs/data/df_variants.json.

    python scripts/run_df_variants.py [--workers 2] [--out results/df-variants]

Each variant changes one thing of the benchmark run (P power car, 300 km/h from the
ballastless side, 4.1 million axle loads): the settlement law's N0, the re-evaluation
rule, the vehicle model, a seeded under-sleeper gap, a random rail irregularity. The
dissertation reports 38.9 % (§6.4.2); our default gives 12.9 %.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from tracktransition import __version__
from tracktransition.studies.runner import run_study
from tracktransition.studies.spec import single_case

DOCS = Path(__file__).resolve().parents[1] / "docs" / "data" / "df_variants.json"
BASE = {"kind": "longterm", "designs": ["benchmark"], "vehicles": ["P"], "speeds": [300],
        "directions": ["S"], "traffic": 4.1e6}  # fmt: skip
#: name: (what it changes, base changes, parameter values, added components)
VARIANTS = {
    "default": ("our defaults (N0 1e6, controlled rule, P power car, no gaps, smooth rail)",
                {}, {}, ()),
    "N0 1e5": ("N0 = 1e5 as Table 4-3 prints it", {}, {"settlement.n0": 1e5}, ()),
    "literal rule": ("a new train run at every 0.2 mm of settlement (§6.2.1 as written)", {},
                     {"settlement.reevaluation": "literal"}, ()),
    "bogie coach": ("the SIMPACK bogie coach of §3.3 in place of the P power car",
                    {"vehicles": ["SIMPACK-coach"]}, {}, ()),
    "seeded gap": ("a 1 mm under-sleeper gap seeded over the 3 m before the slab", {}, {},
                   ({"type": "gap", "name": "seeded gap", "start": "93 m", "end": "96 m",
                     "size": "1 mm"},)),
    "irregularity": ("a random rail irregularity, German low-interference PSD (seed 1), "
                     "which §1 excludes", {"irregularity": {"spectrum": "german-low"}}, {}, ()),
}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("results/df-variants"))
    a = ap.parse_args()
    cases = [single_case(BASE | base, values, comps, name)
             for name, (_, base, values, comps) in VARIANTS.items()]  # fmt: skip
    t0 = time.perf_counter()
    recs = run_study(cases, a.out, workers=a.workers)
    data = {"version": __version__, "wall_s": time.perf_counter() - t0, "workers": a.workers,
            "dissertation_percent": 38.9, "variants": {}}  # fmt: skip
    for (name, (text, *_)), r in zip(VARIANTS.items(), recs):
        s = r.get("summary") or {}
        data["variants"][name] = {
            "changes": text,
            "error": r.get("error"),
            **{
                k: s.get(k)
                for k in (
                    "dynamic_factor_percent",
                    "max_sr_mm",
                    "max_gap_mm",
                    "max_settlement_mm",
                    "reevaluations",
                )
            },
        }
    DOCS.write_text(json.dumps(data, indent=1) + "\n")
    print(json.dumps(data["variants"], indent=1))


if __name__ == "__main__":
    main()
