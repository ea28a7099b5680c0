"""Why the controlled rule misses its bounds on the scattered samples (issue 23).

    python scripts/diagnose_scatter_accuracy.py run SAMPLE RULE OUT.npz [--option k=v ...]
    python scripts/diagnose_scatter_accuracy.py compare REF.npz RUN.npz [--json OUT.json]
    python scripts/diagnose_scatter_accuracy.py accuracy REF.npz RUN.npz ... [--json OUT.json]

``run``: one long-term run of ``benchmark-sample-<SAMPLE>-S`` (the benchmark to 80 MGT
with the scatter of the uncertainty example, as ``scripts/run_reevaluation.py
--scattered`` runs it; SAMPLE ``smooth`` for the case without scatter) under RULE
(``reference``: the literal rule at 0.05 mm; ``controlled``: the default; any name of
``run_reevaluation.RULES``), with ``--option`` overriding fields of the long-term
options (e.g. ``tolerance=1e-5``, ``gap_control=True``). It stores the history of
every accepted state: traffic, largest settlement and gap, dynamic factor, the
settlement and gap profiles of the settling sleepers and their peak loads (largest
over the axles, load factors in). Under the controlled rule it also stores every
attempted step: its start, passes, the rule's error estimate and the sleeper it sits
at, and (``--halve``) the actual error of the step: the same passes in two halves
with a train run at the middle, each half under loads carried forward from a train
run; the largest difference of the end states, and the same at the error
estimate's sleeper (for a first-order step the two-halves difference is about half
the full step's own error).

``compare``: the run against the reference, on the reference's history interpolated
to the run's traffic (linear in traffic): per state the differences of the largest
gap, the dynamic factor, the largest settlement and the settlement, gap and load of
the sleepers that end up hanging (gap at the end of the reference above 0.1 mm); and
the first traffic where each leaves the bounds of docs/speed.md (gap 0.02 mm, DF 0.3
points).

``accuracy``: the runs' summary figures against the reference's at the end (as
docs/speed.md tabulates them), beside the differences of the traffic means of the
largest gap and the dynamic factor over the last half and the last tenth of the traffic
(each state held until the next train run), and the reference's own swing (range)
over its last 5 % of traffic: what an end value of a sawtooth may differ by with the
phase alone.

Writes nothing but its files (and a table on stdout).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

#: Bounds of the controlled rule on the smooth designs (docs/speed.md).
BOUNDS = {"max_gap_mm": 0.02, "dynamic_factor_percent": 0.3}
#: Relative half-width of the traffic window of the reference a state is compared
#: with (is it within the reference's own range there: a phase error?) [-].
WINDOW = 0.02
#: A fall of the reference's largest gap from one state to the next that counts as a
#: relaxation event [m].
EVENT = 0.03e-3


def _case(sample: str):
    from run_reevaluation import scattered_case

    name = "benchmark-smooth-S" if sample == "smooth" else f"benchmark-sample-{sample}-S"
    return scattered_case(name)


def _parse(value: str):
    if value in ("True", "False"):
        return value == "True"
    try:
        return float(value)
    except ValueError:
        return value


def _instrument(halve: bool):
    """Wrap the loop and the controlled rule to record states and attempts."""
    import tracktransition.longterm.controlled as ctl
    import tracktransition.longterm.loop as lt

    rec: dict = {"states": [], "attempts": [], "stash": None, "run": None}
    real_values, real_record = lt._Run.values, lt._Run.record

    def values(self, r, settlement):
        out = real_values(self, r, settlement)
        rec["stash"] = self.loads(r)
        return out

    def record(self, vals, traffic):
        real_record(self, vals, traffic)
        loads = rec["stash"]
        rec["states"].append({"traffic": traffic, "peak_load": loads.max(axis=1).copy()})

    lt._Run.values, lt._Run.record = values, record

    real_advance, real_error = ctl.ControlledRule.advance, ctl.ControlledRule.local_error

    def advance(self, run, r, remaining):
        rec["run"], rec["axles"] = run, r.axles
        return real_advance(self, run, r, remaining)

    def local_error(self, base, s0, state, path, actual):
        clipped = self.clipped
        err = real_error(self, base, s0, state, path, actual)
        after = self.clipped
        again_err = actual - self.carried(base, s0, path.settlement)
        rise = float(np.max(path.settlement - s0, initial=0.0))
        row = {"n0": float(rec["run"].res.traffic[-1]), "passes": path.passes, "rise": rise,
               "err": err, "s_max": float(path.settlement.max()), "tolerance": self.tolerance,
               "min_step": self.min_step}  # fmt: skip
        if rise > 0:
            again = self.integrate(base, s0, state, None, path.passes, again_err, rise,
                                   path.substeps)  # fmt: skip
            d = np.abs(again.settlement - path.settlement)
            row["at"] = int(np.argmax(d))
        if halve and rise > 0 and path.passes >= 2:
            run = rec["run"]
            half = path.passes // 2
            p1 = self.integrate(base, s0, state, None, half)
            n_mid = row["n0"] + p1.passes * rec["axles"]
            mid = run.train_run(run.spread(p1.settlement), n_mid)
            p2 = self.integrate(run.loads(mid), p1.settlement, p1.state, None,
                                path.passes - p1.passes)  # fmt: skip
            diff = np.abs(p2.settlement - path.settlement)
            row["halved_diff"] = float(diff.max())
            row["halved_at"] = int(np.argmax(diff))
            row["halved_diff_at_estimate"] = float(diff[row.get("at", 0)])
            row["corrected_vs_halved"] = float(np.abs(p2.settlement - again.settlement).max())
        self.clipped = clipped or after
        rec["attempts"].append(row)
        return err

    ctl.ControlledRule.advance, ctl.ControlledRule.local_error = advance, local_error
    return rec


def _variants() -> dict:
    """Variants of the controlled rule that take one part of it out (experiments):

    - ``controlled-flat``: the loads held as the last train run gave them between
      runs (no J), as the literal rule holds them, the error control unchanged;
    - ``controlled-static``: J stays the load sensitivity of the unsettled track (no
      Broyden update);
    - ``controlled-drift``: the last step's load error (per axle, per settlement of the
      step's largest rise) added in proportion to the progress of the next step, a
      drift the carried-forward loads miss (the dynamic part about an opening gap that
      J, contacts closed, and its Broyden updates of the mean loads do not hold); its
      error estimate is the error left beyond it.
    """
    from dataclasses import dataclass

    from tracktransition.longterm.controlled import ControlledRule

    @dataclass
    class Flat(ControlledRule):
        def carried(self, base, s0, s):
            return base.copy()

    @dataclass
    class Static(ControlledRule):
        def learn(self, ds, dp):
            pass

    @dataclass
    class Drift(ControlledRule):
        drift: np.ndarray | None = None  #: load error per settlement [N/m]

        def carried(self, base, s0, s):  # the loads between train runs, with the drift
            loads = super().carried(base, s0, s)
            if self.drift is None or self.drift.shape != loads.shape:
                return loads
            progress = float(np.max(s - s0, initial=0.0))
            return np.maximum(0.0, loads + self.drift * progress)

        def local_error(self, base, s0, state, path, actual):
            err = super().local_error(base, s0, state, path, actual)
            rise = float(np.max(path.settlement - s0, initial=0.0))
            if rise > 0.0:  # what the train run teaches: the error the drift-free loads left
                self.drift = (actual - super().carried(base, s0, path.settlement)) / rise
            return err

        def restart(self, traffic):
            super().restart(traffic)
            self.drift = None

    return {"controlled-flat": Flat, "controlled-static": Static, "controlled-drift": Drift}


def run(args) -> None:
    import tracktransition.longterm.loop as lt
    from run_reevaluation import RULES
    from tracktransition.longterm.rules import REEVALUATION_RULES

    for name, cls in _variants().items():
        if name not in REEVALUATION_RULES:
            REEVALUATION_RULES.register(cls, name=name)
    case = _case(args.sample)
    extra = {k: _parse(v) for k, v in (o.split("=", 1) for o in args.option)}
    opt = replace(case.options, **RULES.get(args.rule, {"reevaluation": args.rule}), **extra)
    rec = _instrument(args.halve)
    t = time.process_time()
    res = lt.run_longterm(case.design, case.vehicle, case.speed, case.direction, opt,
                          case.pass_options, law=case.law)  # fmt: skip
    cpu = time.process_time() - t
    settles = np.asarray(res.settles, bool)
    out = {
        "traffic": np.array(res.traffic),
        "max_gap": np.array(res.max_gap),
        "max_settlement": np.array(res.max_settlement),
        "dynamic_factor": np.array(res.dynamic_factor),
        "settlement": np.array(res.settlement)[:, settles],
        "gap": np.array(res.gap)[:, settles],
        "peak_load": np.array([s["peak_load"] for s in rec["states"]]),
        "train_runs": res.reevaluations + 1 + res.rejected,
        "rejected": res.rejected,
        "cpu_s": cpu,
        "summary": json.dumps(res.summary().to_dict(), default=str),
        "attempts": json.dumps(rec["attempts"]),
    }
    np.savez(args.out, **out)
    print(f"{args.sample} {args.rule} {extra}: {out['train_runs']} train runs, {cpu:.0f} s CPU, "
          f"gap {res.max_gap[-1] * 1e3:.4f} mm, DF {res.dynamic_factor[-1]:.3f} %")  # fmt: skip


def _interp(ref, key, traffic):
    v = ref[key]
    if v.ndim == 1:
        return float(np.interp(traffic, ref["traffic"], v))
    return np.array([np.interp(traffic, ref["traffic"], v[:, j]) for j in range(v.shape[1])])


def _events(ref, drop: float) -> list[dict]:
    """The reference's relaxation events: states after which the largest gap falls by
    more than ``drop`` [m] (the sleeper beside the hanging ones takes a load spike and
    settles); their traffic, the fall and the dynamic factor's."""
    g, df, t = ref["max_gap"], ref["dynamic_factor"], ref["traffic"]
    out = []
    for i in range(1, len(t) - 1):
        if g[i] - g[i + 1] > drop and g[i] >= g[i - 1]:
            out.append({"traffic": float(t[i]), "gap_fall_mm": float(g[i] - g[i + 1]) * 1e3,
                        "df_fall": float(df[i] - df[i + 1])})  # fmt: skip
    return out


def _estimate_check(attempts: list[dict]) -> dict:
    """The error estimates against the two-halves runs (``run --halve``): for a
    first-order step twice the two-halves difference is about the step's own error, so
    the ratio 2 x difference / estimate is how far the estimate falls short (1: not)."""
    ok = [a for a in attempts if "halved_diff" in a and a["err"] > 0]
    if not ok:
        return {}
    r = [2 * a["halved_diff"] / a["err"] for a in ok]
    worst = max(ok, key=lambda a: a["halved_diff"] / a["err"])
    return {"steps": len(r), "median_ratio": float(np.median(r)),
            "share_above_2": float(np.mean(np.array(r) > 2)), "max_ratio": float(max(r)),
            "worst": {k: worst.get(k) for k in ("n0", "rise", "err", "at", "halved_diff",
                                                 "halved_at")},
            "estimates_above_tolerance": sum(a["err"] > a["tolerance"] for a in attempts),
            "their_sleepers": sorted({a.get("at") for a in attempts
                                      if a["err"] > a["tolerance"]})}  # fmt: skip


def _focus(ref) -> list[int]:
    """The sleepers about the largest gap at the end of the reference, to the first
    supported one either side and one beyond (settling-sleeper indices)."""
    g = ref["gap"][-1]
    i = j = int(np.argmax(g))
    while i > 0 and g[i - 1] > 0:
        i -= 1
    while j < len(g) - 1 and g[j + 1] > 0:
        j += 1
    return list(range(max(0, i - 2), min(len(g), j + 3)))


def compare(args) -> None:
    ref, new = np.load(args.ref), np.load(args.run)
    n = new["traffic"]
    sl = args.sleepers or _focus(ref)
    rows = []
    for i, t in enumerate(n):
        lo, hi = t * (1 - WINDOW), t * (1 + WINDOW)
        w = (ref["traffic"] >= lo) & (ref["traffic"] <= hi)
        row = {"traffic": float(t),
               "max_gap_mm": (new["max_gap"][i] - _interp(ref, "max_gap", t)) * 1e3,
               "dynamic_factor_percent": new["dynamic_factor"][i]
               - _interp(ref, "dynamic_factor", t),
               "max_settlement_mm": (new["max_settlement"][i]
                                     - _interp(ref, "max_settlement", t)) * 1e3}  # fmt: skip
        for k in ("max_gap", "dynamic_factor"):
            if w.any():  # is the run within the reference's own range about t?
                v = new[k][i]
                row[f"{k}_in_window"] = bool(ref[k][w].min() <= v <= ref[k][w].max())
        for key, scale in (("settlement", 1e3), ("gap", 1e3), ("peak_load", 1e-3)):
            d = new[key][i][sl] - _interp(ref, key, t)[sl]
            row[key] = [round(float(x) * scale, 4) for x in d]
        rows.append({k: (float(v) if isinstance(v, np.floating) else v) for k, v in row.items()})
    first = {}
    for k, b in BOUNDS.items():
        out = [r["traffic"] for r in rows if abs(r[k]) > b]
        first[k] = out[0] if out else None
    attempts = json.loads(str(new["attempts"]))
    check = _estimate_check(attempts)
    summary = {"sleepers": sl, "first_outside": first, "estimate_check": check,
               "train_runs": {"reference": int(ref["train_runs"]), "run": int(new["train_runs"])},
               "end": {k: rows[-1][k] for k in ("max_gap_mm", "dynamic_factor_percent")},
               "reference_events": _events(ref, EVENT), "rows": rows,
               "attempts": attempts}  # fmt: skip
    print(f"error estimate against two halves: {check}")
    print(
        f"train runs {summary['train_runs']}; first outside the bounds: {first}; "
        f"end: {summary['end']}"
    )
    print("reference events (largest gap falls > 0.03 mm):")
    for e in summary["reference_events"]:
        print(
            f"  {e['traffic'] / 1e6:.3f} M: gap {-e['gap_fall_mm']:+.3f} mm, "
            f"DF {-e['df_fall']:+.2f}"
        )
    print(
        f"M axle  dgap/mm in  dDF  in | differences at sleepers {sl}: settlement [mm] | "
        "gap [mm] | peak load [kN]"
    )
    for r in rows:
        flags = [
            " " if r.get(f"{k}_in_window", True) else "*" for k in ("max_gap", "dynamic_factor")
        ]
        print(f"{r['traffic'] / 1e6:6.3f} {r['max_gap_mm']:+7.3f} {flags[0]} "
              f"{r['dynamic_factor_percent']:+5.2f} {flags[1]} | "
              + " ".join(f"{x:+.3f}" for x in r["settlement"]) + " | "
              + " ".join(f"{x:+.3f}" for x in r["gap"]) + " | "
              + " ".join(f"{x:+.1f}" for x in r["peak_load"]))  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=1))


def _held_mean(d, key: str, a: float, b: float) -> float:
    """Mean of a history over traffic a..b [axle loads], each state held until the
    next train run (as the loads are)."""
    t, v = d["traffic"], d[key]
    grid = np.linspace(a, b, 4001)
    return float(np.mean(v[np.searchsorted(t, grid, side="right") - 1]))


#: Summary figures compared at the end, relative (%) or absolute, as docs/speed.md does.
_RELATIVE = ("max_settlement_mm", "max_sr_mm", "SR_A_exceeded_at_axle_loads",
             "SR_100_exceeded_at_axle_loads", "SR_lim_exceeded_at_axle_loads")  # fmt: skip
_ABSOLUTE = ("max_gap_mm", "dynamic_factor_percent", "cv_percent")


def accuracy(args) -> None:
    """End differences and those of the traffic means over the last half and tenth,
    against the reference's own swing over its last 5 % of traffic."""
    ref = np.load(args.ref)
    end = float(ref["traffic"][-1])
    last = ref["traffic"] >= 0.95 * end
    swing = {k: float(np.ptp(ref[k][last])) * (1e3 if k == "max_gap" else 1.0)
             for k in ("max_gap", "dynamic_factor")}  # fmt: skip
    rs = json.loads(str(ref["summary"]))
    out = {"reference": {"train_runs": int(ref["train_runs"]), "swing_last_5pct": swing,
                         "summary": {k: rs.get(k) for k in _RELATIVE + _ABSOLUTE}}}  # fmt: skip
    print(
        f"{args.ref}: {out['reference']['train_runs']} train runs; its own swing over the "
        f"last 5 % of traffic: gap {swing['max_gap']:.3f} mm, DF {swing['dynamic_factor']:.2f}"
    )
    for f in args.runs:
        d = np.load(f)
        s = json.loads(str(d["summary"]))
        row: dict = {"train_runs": int(d["train_runs"]), "rejected": int(d["rejected"])}
        for k in _RELATIVE:
            a, b = s.get(k), rs.get(k)
            row[k] = None if a is None or b is None else 100 * (a - b) / b
        for k in _ABSOLUTE:
            row[k] = s[k] - rs[k]
        for frac in (0.5, 0.9):
            for k, scale in (("max_gap", 1e3), ("dynamic_factor", 1.0)):
                m = _held_mean(d, k, frac * end, end) - _held_mean(ref, k, frac * end, end)
                row[f"{k}_mean_from_{frac:g}"] = m * scale
        out[f] = row
        print(
            f"{f}: {row['train_runs']} runs; end gap {row['max_gap_mm']:+.3f} mm, DF "
            f"{row['dynamic_factor_percent']:+.2f}, cv {row['cv_percent']:+.3f}, settlement "
            f"{row['max_settlement_mm']:+.2f} %, SR {row['max_sr_mm']:+.2f} %; means from 0.5 / "
            f"0.9 of the traffic: gap {row['max_gap_mean_from_0.5']:+.3f} / "
            f"{row['max_gap_mean_from_0.9']:+.3f} mm, DF {row['dynamic_factor_mean_from_0.5']:+.2f}"
            f" / {row['dynamic_factor_mean_from_0.9']:+.2f}; SR_A/100/lim at "
            + " / ".join("-" if row[k] is None else f"{row[k]:+.2f} %" for k in _RELATIVE[2:])
        )
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("sample")
    r.add_argument("rule")
    r.add_argument("out")
    r.add_argument("--option", nargs="*", default=[])
    r.add_argument("--halve", action="store_true", help="measure each step's actual error")
    c = sub.add_parser("compare")
    c.add_argument("ref")
    c.add_argument("run")
    c.add_argument("--json", default=None)
    c.add_argument("--sleepers", type=int, nargs="*", default=None, help="settling indices")
    a = sub.add_parser("accuracy")
    a.add_argument("ref")
    a.add_argument("runs", nargs="+")
    a.add_argument("--json", default=None)
    args = ap.parse_args()
    {"run": run, "compare": compare, "accuracy": accuracy}[args.cmd](args)


if __name__ == "__main__":
    main()
