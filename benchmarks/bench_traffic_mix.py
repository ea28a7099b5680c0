"""Benchmark (not a test): what a two-member traffic mix costs against one member.

The benchmark transition to 80 MGT under the controlled rule, P at 300 km/h from the
ballastless side alone, then the catalogue mix ``mixed-line`` (P 300 km/h S 70 % and G
120 km/h B 30 % of the axle passages). Each state of a mix costs one train run per
member; the number of states follows the settlement path, which the heavier freight
wagon lengthens.

Run: python benchmarks/bench_traffic_mix.py
"""

from __future__ import annotations

import time

import tracktransition.longterm.loop as loop
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.traffic_files import read_mix
from tracktransition.units import traffic_axles_from


def main() -> None:
    calls = {"n": 0, "s": 0.0}
    original = loop.run_pass

    def counted(*args, **kw):
        t = time.perf_counter()
        calls["n"] += 1
        try:
            return original(*args, **kw)
        finally:
            calls["s"] += time.perf_counter() - t

    loop.run_pass = counted
    opt = LongTermOptions(traffic_axles=traffic_axles_from("80 MGT"))
    design = load_design("benchmark")
    cases = (
        ("P-300-S", (load_vehicle("P"), 300 / 3.6, "S"), {}),
        ("mixed-line", (None, None, None), {"mix": read_mix("mixed-line")}),
    )
    for label, args, kw in cases:
        calls.update(n=0, s=0.0)
        t = time.perf_counter()
        r = run_longterm(design, *args, opt, **kw)
        wall = time.perf_counter() - t
        print(f"{label}: {wall:.1f} s, {calls['n']} train runs ({calls['s']:.1f} s in them), "
              f"{r.reevaluations} re-evaluations, {r.rejected} rejected; SR "
              f"{r.max_sr[-1] * 1e3:.4f} mm, settlement {r.max_settlement[-1] * 1e3:.4f} mm, "
              f"DF {r.dynamic_factor[-1]:.3f} %")  # fmt: skip
        if r.mix is not None:
            for m in r.summary().members:
                print(f"    {m.member}: share {m.axle_share:.2f}, DF "
                      f"{m.dynamic_factor_percent:.3f} %, SR {m.max_sr_mm:.4f} mm "
                      f"(SR_A {m.SR_A_mm:g} mm at its speed)")  # fmt: skip
    loop.run_pass = original


if __name__ == "__main__":
    main()
