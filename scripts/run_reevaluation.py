"""The re-evaluation rules side by side on every chapter 6 design (long, ~1 hour).

Run: python scripts/run_reevaluation.py [--out docs/data/reevaluation.json]
                                        [--only CASE ...] [--workers 2]

For every chapter 6 design in both directions (P, 300 km/h, 80 MGT) and the three
scenarios of §6.5.1 (from the ballastless side, to SR_lim or 1.5 million axle loads,
as the `scenarios` study runs them) three runs:

- ``literal``: a train run whenever the largest increment reaches 0.2 mm (§6.2.1),
- ``controlled``: the default rule,
- ``reference``: the literal rule with a step of 0.05 mm, which is converged: on the
  benchmark and L123_U2 it agrees with 0.025 and 0.0125 mm to 0.01 % in the largest
  settlement and 0.03 points in the dynamic factor.

Where the controlled rule misses a bound against the reference, ``--rules
reference-0.025 controlled-0.01 --only CASE ...`` adds the literal rule at 0.025 mm (is
the reference converged there?) and the controlled rule at a tolerance of 0.01 mm.

`scripts/make_validation.py` tabulates them. Each finished run is written at once, so
an interrupted run keeps what it has (``--only`` reruns some).

``--scattered N`` adds the benchmark with the scatter of the shipped uncertainty
example (``uncertainty-transition``: subgrade field and gamma CV 0.2, log-linear
gamma), its samples 0 .. N-1 (``benchmark-sample-<i>-S``) and the same case without
scatter (``benchmark-smooth-S``); `benchmarks/bench_speed.py` tabulates them in
docs/speed.md (``--out docs/data/scatter-accuracy.json``).
"""

from __future__ import annotations

import argparse
import json
import resource
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from tracktransition import __version__

DESIGNS = ["benchmark", "SS", "SL", "FS", "L12", "L123", "L1234", "L123_U", "L123_U2"]
SCENARIOS = ["scenario-1", "scenario-2", "scenario-3"]
RULES = {
    "literal": {"reevaluation": "literal"},
    "controlled": {},
    "reference": {"reevaluation": "literal", "delta_s": 0.05e-3},
    # where the controlled rule misses a bound: is the reference converged there, and
    # does a tighter tolerance help? (run with --only on those cases)
    "reference-0.025": {"reevaluation": "literal", "delta_s": 0.025e-3},
    "controlled-0.01": {"tolerance": 0.01e-3},
    # cheaper variants of the controlled rule, for an ensemble of scattered samples
    # (scripts/ensemble_accuracy.py): a looser tolerance, a higher step floor, both
    "controlled-0.04": {"tolerance": 0.04e-3},
    "controlled-floor-0.4": {"delta_s": 0.4e-3},
    "controlled-0.04-floor-0.4": {"tolerance": 0.04e-3, "delta_s": 0.4e-3},
}
#: The rules run on every case; the others with --only.
DEFAULT_RULES = ["literal", "controlled", "reference"]


def cases() -> dict[str, tuple[str, str, float, str | None]]:
    """name: (design, direction, traffic [axle loads], stop_at)."""
    out = {f"{d}-{di}": (d, di, 4.1e6, None) for d in DESIGNS for di in ("S", "B")}
    out |= {f"{d}-S": (d, "S", 1.5e6, "SR_lim") for d in SCENARIOS}
    return out


def scattered_case(name: str):
    """The study case of ``benchmark-sample-<i>-S`` or ``benchmark-smooth-S``."""
    import tomllib

    from tracktransition import catalog
    from tracktransition.studies.spec import single_case
    from tracktransition.studies.uncertainty import read_uncertainty, sample_components

    text = (Path(catalog.__file__).parent / "studies" / "uncertainty-transition.toml").read_text()
    spec = read_uncertainty(tomllib.loads(text))
    base = dict(spec.base, designs=["benchmark"])
    plain = single_case(base, {}, ())
    if name == "benchmark-smooth-S":
        return plain
    i = int(name.split("-")[2])
    return single_case(base, {}, sample_components(spec, plain.design, i), name)


def run_one(name: str, rule: str) -> dict:
    """One long-term run; its summary, wall and CPU time."""
    from dataclasses import replace

    from tracktransition.inputs import load_design, load_vehicle
    from tracktransition.longterm import LongTermOptions, run_longterm

    t, c = time.perf_counter(), time.process_time()
    if name.startswith("benchmark-s"):
        case = scattered_case(name)
        opt = replace(case.options, **RULES[rule])
        res = run_longterm(case.design, case.vehicle, case.speed, case.direction, opt,
                           case.pass_options, law=case.law)  # fmt: skip
    else:
        design, direction, traffic, stop = cases()[name]
        opt = LongTermOptions(traffic_axles=traffic, stop_at=stop, **RULES[rule])
        res = run_longterm(load_design(design), load_vehicle("P"), 300 / 3.6, direction, opt)
    return {
        "summary": res.summary().to_dict(),
        "wall_s": time.perf_counter() - t,
        "cpu_s": time.process_time() - c,
        "train_runs": res.reevaluations + 1 + res.rejected,
        "rejected": res.rejected,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "version": __version__,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/data/reevaluation.json"))
    ap.add_argument("--only", nargs="*", default=None, help="case names, e.g. benchmark-S")
    ap.add_argument("--rules", nargs="*", default=DEFAULT_RULES, choices=list(RULES))
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--scattered", type=int, default=0, help="scattered samples to add")
    args = ap.parse_args()
    data = json.loads(args.out.read_text()) if args.out.exists() else {}
    names = list(cases())
    if args.scattered:
        names = ["benchmark-smooth-S"] + [f"benchmark-sample-{i}-S" for i in range(args.scattered)]
    todo = [(n, r) for r in args.rules for n in names if not args.only or n in args.only]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(args.workers) as pool:
        jobs = {pool.submit(run_one, n, r): (n, r) for n, r in todo}
        for job in as_completed(jobs):
            n, r = jobs[job]
            data.setdefault(n, {})[r] = job.result()
            args.out.write_text(json.dumps(data, indent=1, sort_keys=True))
            print(f"{n} {r}: {data[n][r]['wall_s']:.0f} s", flush=True)


if __name__ == "__main__":
    main()
