"""Write docs/validation.md: our numbers beside the dissertation's, with deviations.

Run: python scripts/make_validation.py [--out docs/validation.md]
Never edit the output by hand; change the checks in tracktransition.validation and the
prose in scripts/validation/*.md (templates whose {placeholders} this script fills with
numbers it computes or reads from docs/data: no result is typed into the prose).
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import re
from dataclasses import replace
from datetime import date
from itertools import groupby
from pathlib import Path

import numpy as np

from tracktransition import __version__
from tracktransition.calibration import calibrate, moving_load_deflection
from tracktransition.dynamics.impact import flat_forces, kink_impedance
from tracktransition.dynamics.run import run_pass
from tracktransition.dynamics.setup import PassOptions, PassScenario
from tracktransition.evaluation.components import (
    characteristic_length,
    discrete_support_seat_force,
    zimmermann_seat_force,
)
from tracktransition.evaluation.en13848 import D1_WAVELENGTHS, d1_level, standard_deviation
from tracktransition.evaluation.quality import chord_transfer, chord_versine
from tracktransition.evaluation.wheel_rail import pass_summary
from tracktransition.geometry.defects import WheelFlat
from tracktransition.geometry.irregularity import generate
from tracktransition.inputs import design_from_dict, load_design, load_vehicle
from tracktransition.settlement.laws import LoadHistogram, VarandasParameters
from tracktransition.studies.reference import TABLE_6_10_MIN_LENGTH_M
from tracktransition.track.assembly import ModelOptions, build_track
from tracktransition.track.components import SubgradeSupport
from tracktransition.track.layout import resolve_layout
from tracktransition.units import AXLE_LOAD_TONNES, traffic_axles_from
from tracktransition.validation import (
    SEAT_PAD,
    SEAT_Q,
    SEAT_SUPPORT,
    Check,
    constant_force_vehicle,
    convergence_study,
    dynamic_checks,
    gaps_as_settlement_variant,
    implied_usp_factor,
    noted_deviations,
    seat_stiffness,
    seat_track,
    static_checks,
    static_seat_forces,
)

#: The prose of the document: Markdown templates, their {placeholders} filled by str.format.
TEMPLATES = Path(__file__).with_name("validation")


def _template(name: str) -> str:
    """The text of template ``name`` under scripts/validation/, exactly as written."""
    return (TEMPLATES / name).read_text(encoding="utf-8")


INTRO = _template("intro.md")

DEVIATIONS = _template("deviations.md")


DYNAMICS = _template("dynamics.md")

CONVERGENCE = _template("convergence.md")

LONGTERM = _template("longterm.md")


#: The bounds of the re-evaluation comparison: quantity: (bound, relative?).
REEVALUATION_BOUNDS = {
    "max_settlement_mm": (0.01, True),
    "max_gap_mm": (0.02, False),
    "dynamic_factor_percent": (0.3, False),
    "cv_percent": (0.1, False),
    "max_sr_mm": (0.02, True),
    "SR_A_exceeded_at_axle_loads": (0.03, True),
    "SR_100_exceeded_at_axle_loads": (0.03, True),
    "SR_lim_exceeded_at_axle_loads": (0.03, True),
}


def _within(x, ref, bound: float, relative: bool) -> tuple[str, bool]:
    """The deviation of x from ref as text, and whether it is within the bound."""
    if x is None or ref is None:
        return ("both never" if x is None and ref is None else "one never"), x is ref
    dev = (x - ref) / ref if relative else x - ref
    text = f"{100 * dev:+.2f} %" if relative else f"{dev:+.3f}"
    return text, abs(dev) <= bound


def reevaluation_rows(path: Path) -> list[str]:
    """The controlled rule beside the literal one and the converged reference."""
    if not path.exists():
        return ["Re-evaluation comparison not computed: run scripts/run_reevaluation.py.", ""]
    data = json.loads(path.read_text())
    full = {n: d for n, d in data.items() if {"literal", "controlled", "reference"} <= set(d)}
    tally = {"literal": [0, 0], "reference": [0, 0], "literal vs reference": [0, 0]}
    body = []
    for key, (bound, rel) in REEVALUATION_BOUNDS.items():
        body += [f"#### {key.replace('_', ' ')} (bound {100 * bound:g} %)" if rel else
                 f"#### {key.replace('_', ' ')} (bound {bound:g})", "",
                 "| case | literal 0.2 mm | controlled | reference 0.05 mm | controlled - "
                 "literal | controlled - reference | literal - reference |",
                 "|---|---|---|---|---|---|---|"]  # fmt: skip
        for name, d in full.items():
            v = {r: d[r]["summary"].get(key) for r in ("literal", "controlled", "reference")}
            cells = []
            for a, b, t in (("controlled", "literal", "literal"),
                            ("controlled", "reference", "reference"),
                            ("literal", "reference", "literal vs reference")):  # fmt: skip
                text, ok = _within(v[a], v[b], bound, rel)
                tally[t][0] += ok
                tally[t][1] += 1
                cells.append(text if ok else f"**{text}**")
            body.append(f"| {name} | {_fmt(v['literal'])} | {_fmt(v['controlled'])} | "
                        f"{_fmt(v['reference'])} | " + " | ".join(cells) + " |")  # fmt: skip
        body.append("")
    body += ["#### cost", "",
             "| case | literal: train runs, wall | controlled: train runs (discarded), wall "
             "| reference: train runs, wall | controlled / literal wall |",
             "|---|---|---|---|---|"]  # fmt: skip
    for name, d in full.items():
        lit, ctl, ref = d["literal"], d["controlled"], d["reference"]
        body.append(
            f"| {name} | {lit['train_runs']}, {lit['wall_s']:.1f} s | {ctl['train_runs']} "
            f"({ctl['rejected']}), {ctl['wall_s']:.1f} s | {ref['train_runs']}, "
            f"{ref['wall_s']:.1f} s | {ctl['wall_s'] / lit['wall_s']:.2f} |"
        )
    body.append("")
    summary = (
        f"Within the bounds, bold where not: controlled against literal "
        f"{tally['literal'][0]} of {tally['literal'][1]}, controlled against the reference "
        f"{tally['reference'][0]} of {tally['reference'][1]}, and the literal rule against "
        f"the reference {tally['literal vs reference'][0]} of "
        f"{tally['literal vs reference'][1]}, over {len(full)} cases."
    )
    version = next(iter(full.values()))["controlled"]["version"] if full else "-"
    above = {
        name: _literal_above_reference(full.get(name)) for name in ("benchmark-S", "L123_U2-S")
    }
    bounds = {k: f"{100 * b:g} %" if rel else f"{b:g}" for k, (b, rel) in
              REEVALUATION_BOUNDS.items()}  # fmt: skip
    text = REEVALUATION.format(note=f"generated {version}", summary=summary,
                               above_benchmark=above["benchmark-S"],
                               above_l123_u2=above["L123_U2-S"], **bounds)  # fmt: skip
    return [text, ""] + body + _misses(full)


def _literal_above_reference(case: dict | None) -> str:
    """How far the literal rule at 0.2 mm lies above the reference in the largest
    settlement [%], as text ("-" where the case was not run)."""
    if case is None:
        return "-"
    lit, ref = (case[r]["summary"]["max_settlement_mm"] for r in ("literal", "reference"))
    return f"{100 * (lit / ref - 1):.1f}"


def _open_track(path: Path) -> tuple[str, str]:
    """The benchmark's settlement on its first (open, ballasted) section, the median of its
    seats, and its largest anywhere [mm] (N0 = 1e6), as text ("-" where not run)."""
    if not path.exists():
        return "-", "-"
    case = json.loads(path.read_text())["benchmark N0=1e6"]
    first = load_design("benchmark").sections[0]
    x = (np.asarray(case["seat_number"]) - 1) * first.seat_spacing
    settled = np.asarray(case["settlement_final"])[x <= first.length]
    largest = case["summary"]["max_settlement_mm"]
    return f"{1e3 * np.median(settled):.1f}", f"{largest:.1f}"


def _n0_ratio(path: Path) -> str:
    """The benchmark's largest settlement with N0 = 1e5 over that with 1e6 [-], as text."""
    if not path.exists():
        return "-"
    data = json.loads(path.read_text())
    s = [data[f"benchmark N0={n0}"]["summary"]["max_settlement_mm"] for n0 in ("1e5", "1e6")]
    return f"{s[0] / s[1]:.1f}"


LIFECYCLE = _template("lifecycle.md")


def lifecycle_rows(path: Path) -> list[str]:
    """The graded design beside the 3-step designs: 80 MGT, and 30 years with tamping."""
    if not path.exists():
        return ["Life-cycle runs not computed: run scripts/run_lifecycle.py.", ""]
    data = json.loads(path.read_text())
    version = next(iter(data.values()))["version"] if data else "-"
    lines = [LIFECYCLE.format(note=f"generated {version}"), "",
             "### Long term to 80 MGT, P-300", "",
             "| design | direction | largest settlement / mm | largest gap / mm | dynamic "
             "factor / % | CV / % | largest SR / mm | train runs |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    designs = sorted({k.split()[1].rsplit("-", 1)[0] for k in data})
    for d in designs:
        for di in ("S", "B"):
            r = data.get(f"longterm {d}-{di}")
            if r is None:
                continue
            s = r["summary"]
            lines.append(
                f"| {d} | {di} | {_fmt(s['max_settlement_mm'])} | {_fmt(s['max_gap_mm'])} | "
                f"{_fmt(s['dynamic_factor_percent'])} | {_fmt(s['cv_percent'])} | "
                f"{_fmt(s['max_sr_mm'])} | {r['train_runs']} |"
            )
    std = [data[k]["train_runs"] for k in data if k.startswith("longterm standard-")]
    if std:
        lines += ["", f"`standard` glues its ballast over 45 m; in front of the glued ballast "
                  "the free ballast forms a trough whose sleepers settle fast, so the "
                  "controlled rule stays at its smallest step there "
                  f"({min(std)}-{max(std)} train runs to 80 MGT against "
                  f"{data['longterm benchmark-S']['train_runs']} for `benchmark`), and its "
                  "30-year life is not run here (tens of minutes)."]  # fmt: skip
    for trig in ("SR_100", "SR_A"):
        lines += ["", f"### 30 years at 25 MGT a year, tamping at {trig}, example costs", "",
                  "| design | direction | tampings | mean interval / years | largest SR at "
                  "the end / mm | construction / EUR | maintenance, discounted / EUR | "
                  "NPV / EUR |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for d in designs:
            for di in ("S", "B"):
                r = data.get(f"lifecycle {d}-{di} {trig}")
                if r is None:
                    continue
                s = r["summary"]
                lines.append(
                    f"| {d} | {di} | {s['interventions']} | {_fmt(s['mean_interval_years'])} "
                    f"| {_fmt(s['final']['max_sr_mm'])} | {s['construction_cost']:,.0f} | "
                    f"{s['maintenance_cost_discounted']:,.0f} | {s['npv']:,.0f} |"
                )
    return lines + [""]


SEARCH = _template("search.md")


def _short(path: str) -> str:
    from tracktransition.studies.spec import split_path

    parts = split_path(path)
    if parts[:1] == ["design"] and len(parts) > 2 and parts[1] in ("sections", "components"):
        parts = parts[2:]
    return ".".join(parts)


def _search_settings(st: dict) -> str:
    """An optimisation's search settings (its record's ``settings``) in words."""
    kind = "Sobol'" if st["startup"] == "qmc" else "random"
    start = f"{st['startup_trials']} {kind}"
    if st.get("restart_after"):
        words = (f"independent searches of {st['restart_after']} trials, each with a seed and "
                 f"{start} start trials of its own")  # fmt: skip
    else:
        words = f"one search with {start} start trials"
    if st.get("screen"):
        words += ", a trial outside the 0.5 mm rule screened out by its static companion"
    if st.get("penalty") is not None:
        words += (f", the rule's relative violation added to the objective (penalty "
                  f"{st['penalty']:g})")  # fmt: skip
    return f"{st['sampler'].upper()}, {words}"


def search_rows(path: Path) -> list[str]:
    """The shipped optimisation and uncertainty examples: what they found, how long."""
    if not path.exists():
        return ["Optimisation and uncertainty examples not run: scripts/run_search_examples.py.",
                ""]  # fmt: skip
    data = json.loads(path.read_text())
    opt, unc = data.get("optimise"), data.get("uncertainty")
    w = (opt or unc or {}).get("workers", "-")
    ref = (opt or {}).get("reference_L123_U2", {}).get("dynamic_factor_percent", math.nan)
    c6 = json.loads(Path("docs/data/chapter6.json").read_text())["L123_U2 N0=1e6"]["summary"]
    lines = [
        SEARCH.format(
            workers=w,
            machine=data.get("machine", "-"),
            axles=traffic_axles_from("80 MGT") / 1e6,
            tonnes=AXLE_LOAD_TONNES,
            df_search=ref,
            df_chapter6=c6["dynamic_factor_percent"],
        ),
        "",
    ]
    for key, title, start in (("optimise", "from the standard variables to better than L123_U2",
                               "benchmark (start)"),
                              ("refine", "from L123_U2 itself (optimise-from-L123_U2)",
                               "L123_U2 (start)")):  # fmt: skip
        opt = data.get(key)
        if not opt:
            continue
        ref = opt["reference_L123_U2"]
        lines += [f"### Optimisation: {title}", "",
                  f"{opt['trials']} trials ({opt['feasible']} within the DIN EN 16432-2 rule, "
                  f"{opt['failed']} failed) in {opt['wall_s'] / 60:.1f} min. The first trial is "
                  f"{start.split()[0]} itself."
                  + (f" The search: {_search_settings(opt['settings'])}." if opt.get("settings")
                     else ""), "",
                  "| design | trial | dynamic factor / % | largest SR at 80 MGT / mm |",
                  "|---|---|---|---|",
                  f"| L123_U2 (reference, Table 6-8) | - | {_fmt(ref['dynamic_factor_percent'])} | "
                  f"{_fmt(ref['max_sr_mm'])} |",
                  f"| {start} | 0 | "
                  f"{_fmt(opt['start_trial']['outputs']['dynamic_factor_percent'])} | "
                  f"{_fmt(opt['start_trial']['outputs']['max_sr_mm'])} |"]  # fmt: skip
        best = opt.get("best")
        if best:
            lines.append(f"| best trial | {best['trial']} | "
                         f"{_fmt(best['outputs']['dynamic_factor_percent'])} | "
                         f"{_fmt(best['outputs']['max_sr_mm'])} |")  # fmt: skip
        better = opt["better_than_L123_U2"]
        lines += ["", (f"{len(better)} trials are better than L123_U2 in both; the first is "
                       f"trial {opt['first_trial_better_than_L123_U2']}." if better else
                       "No trial is better than L123_U2 in both.")]  # fmt: skip
        before = data.get("optimise_before") if key == "optimise" else None
        if before and before.get("best"):
            b, n = before["best"], len(before["better_than_L123_U2"])
            lines += ["", f"The file's earlier search ({_search_settings(before['settings'])}; "
                      f"{before['trials']} trials in {before['wall_s'] / 60:.1f} min) ended at "
                      f"best trial {b['trial']}, {_fmt(b['outputs']['dynamic_factor_percent'])} % "
                      f"/ {_fmt(b['outputs']['max_sr_mm'])} mm, with "
                      + (f"{n} trials better than L123_U2 in both." if n else
                         "no trial better than L123_U2 in both.")
                      + " How often each setting gets there over seeds: docs/search.md, "
                      "\"Why the standard-start search misses L123_U2\"."]  # fmt: skip
        if best:
            from tracktransition.studies.search import load_search
            from tracktransition.studies.search_specs import OptimisationFile

            name = "optimise-transition" if key == "optimise" else "optimise-from-L123_U2"
            read = OptimisationFile.read(load_search(name, "optimise"))
            units = {v.label: v.unit for v in read.variables}
            lines += ["", "The best trial's variables:", "", "| variable | value | unit |",
                      "|---|---|---|"]  # fmt: skip
            lines += [f"| {_short(k)} | {_fmt(v) if isinstance(v, float) else v} | "
                      f"{units.get(k, '')} |" for k, v in best["values"].items()]  # fmt: skip
        if key == "refine" and better and not data.get("optimise", {}).get("better_than_L123_U2"):
            lines += ["", "Its variables and ranges are those of `optimise-transition`, so that "
                      "space holds designs better than L123_U2 in both; the searches from the "
                      "standard variables did not reach that region (the stiff auxiliary-rail "
                      "fastening with both under-sleeper pads) within their trials."]  # fmt: skip
        pareto = data.get("optimise_pareto") if key == "optimise" else None
        if pareto:
            lines += ["", f"Before it, a Pareto search of the same space (the two objectives "
                      f"given to Optuna's multi-objective TPE, random start, {pareto['trials']} "
                      "trials) found no design better than "
                      "L123_U2 in both: it settled on the 2 mm-gap fastening without "
                      "under-sleeper pads, whose front reaches "
                      + ", ".join(f"{_fmt(t['outputs']['dynamic_factor_percent'])} % / "
                                  f"{_fmt(t['outputs']['max_sr_mm'])} mm"
                                  for t in pareto["front"])
                      + ". The shipped file therefore asks for one objective, the larger ratio "
                      "to L123_U2's figures (the reference-point method), with a space-filling "
                      "start."]  # fmt: skip
        lines.append("")
    if unc:
        lines += ["### Uncertainty: benchmark and L123_U2 under the same scatter", "",
                  f"{unc['samples']} samples per design (the same seeds for both) in "
                  f"{unc['wall_s'] / 60:.1f} min: subgrade bedding modulus a log-normal field "
                  "(CV 0.2, exponential correlation, 10 m), Varandas's gamma scattered from "
                  "sleeper to sleeper (CV 0.2), log-linear gamma rule; a smooth rail (the "
                  "chapter 6 runs have none either). Standard errors: the largest SR's "
                  "percentiles by bootstrap, probabilities binomial.", "",
                  "| design | largest SR at 80 MGT, P10 / P50 / P90 / mm | SE of P90 / mm | "
                  "P(SR_A exceeded by 80 MGT) | traffic to SR_A, P10 / P50 / P90 / MGT |",
                  "|---|---|---|---|---|"]  # fmt: skip
        for d, r in unc["designs"].items():
            q = r["final_max_sr_mm"]
            t = r["to_threshold"]["SR_A"]
            tq = " / ".join("not reached" if t.get(f"P{k}_mgt") is None else _fmt(t[f"P{k}_mgt"])
                            for k in (10, 50, 90))  # fmt: skip
            lines.append(f"| {d} | {_fmt(q['P10'])} / {_fmt(q['P50'])} / {_fmt(q['P90'])} | "
                         f"{_fmt(r['final_max_sr_mm_P90_se'])} | "
                         f"{_fmt(r['p_exceed_at_end']['SR_A'])} ± "
                         f"{_fmt(r['p_exceed_at_end_se']['SR_A'])} | {tq} |")  # fmt: skip
        pd = unc["paired_difference_mm"]
        b, u = unc["designs"]["benchmark"], unc["designs"]["L123_U2"]
        gap = b["final_max_sr_mm"]["P90"] - u["final_max_sr_mm"]["P90"]
        se = (b["final_max_sr_mm_P90_se"] ** 2 + u["final_max_sr_mm_P90_se"] ** 2) ** 0.5
        holds = "holds" if gap > 2 * se else ("is within the noise" if gap > -2 * se else
                                              "is reversed")  # fmt: skip
        lines += [
            "",
            f"At P90 the largest SR of benchmark exceeds L123_U2's by {_fmt(gap)} mm "
            f"(standard error {_fmt(se)} mm): L123_U2's advantage {holds} at P90. Sample by "
            f"sample (common random numbers) benchmark is higher by {_fmt(pd['mean'])} ± "
            f"{_fmt(pd['se'])} mm on average, and L123_U2 is lower in "
            f"{pd['share_of_samples_L123_U2_lower'] * 100:.0f} % of the samples.",
        ]
        c6 = Path("docs/data/chapter6.json")
        if c6.exists():
            det = json.loads(c6.read_text())
            sb, su = (det[f"{d} N0=1e6"]["summary"]["max_sr_mm"] for d in ("benchmark", "L123_U2"))
            lines[-1] += (f" Without scatter (the chapter 6 runs above) they reach {_fmt(sb)} and "
                          f"{_fmt(su)} mm.")  # fmt: skip
        lines.append("")
    return lines


FUZZ = _template("fuzz.md")
FUZZ_RECHECK = _template("fuzz-recheck.md")

#: Columns of the fuzzing table: the kinds of case, as the benchmark names them.
FUZZ_KINDS = {"design": "design files", "study": "study files", "command": "command lines",
              "folder": "second writers", "checkpoint": "damaged checkpoints",
              "refusal": "refused writes"}  # fmt: skip
#: Rows: the outcome classes (the defect classes from "traceback" down).
FUZZ_CLASSES = ["ok", "refused", "unwritable", "traceback", "hang", "accepted-nonfinite",
                "nonphysical-written", "bad-exit", "written-on-failure",
                "written-while-locked", "lock-left", "resumed-from-damaged",
                "checkpoint-changed", "half-written", "unnamed-refusal", "escaped"]  # fmt: skip


def fuzz_rows(path: Path) -> list[str]:
    """The outcome counts of the fuzzing benchmark."""
    if not path.exists():
        return ["Fuzzing benchmark not run: python benchmarks/bench_fuzz.py.", ""]
    d = json.loads(path.read_text())
    c = d["by_kind_and_class"]
    kinds = [k for k in FUZZ_KINDS if any(key.startswith(f"{k}:") for key in c)]
    stopped = (f"; stopped before the end of the {d['cases_asked']:,} asked for"
               if d.get("stopped_before_the_end") else "")  # fmt: skip
    if len(d.get("legs", [])) > 1:  # a stopped run carried on (bench_fuzz.py --go-on)
        stopped += "; run in {} legs, a stopped run carried on: {}".format(
            len(d["legs"]), ", ".join(
                f"{leg['cases']:,} cases in {leg['wall_s'] / 60:.1f} min"
                + (f" at commit {leg['commit']}" if leg.get("commit") else "")
                for leg in d["legs"]))  # fmt: skip
    lines = [FUZZ.format(cases=d["cases"], minutes=d["wall_s"] / 60,
                         processes=d.get("processes", 2), stopped=stopped), "",
             "| outcome | " + " | ".join(FUZZ_KINDS[k] for k in kinds) + " | all |",
             "|---|" + "---|" * (len(kinds) + 1)]  # fmt: skip
    seen = {key.split(":", 1)[1] for key in c if key.split(":", 1)[0] in kinds}
    names = FUZZ_CLASSES + sorted(seen - set(FUZZ_CLASSES))
    for n in names:
        row = [c.get(f"{k}:{n}", 0) for k in kinds]
        lines.append(f"| {n} | " + " | ".join(map(str, row)) + f" | {sum(row)} |")
    lines += [
        "",
        "`unwritable`: the mutation cannot be written as TOML (a user cannot make "
        "such a file); the defect classes are every row from `traceback` down.",
        "",
    ]
    return lines + fuzz_recheck_rows(d)


def fuzz_recheck_rows(d: dict) -> list[str]:
    """The defect examples run again (``bench_fuzz.py --recheck``), if they were."""
    re_ = d.get("rechecked")
    if not re_:
        return []
    lines = [FUZZ_RECHECK.format(commit=re_["commit"], n=len(re_["examples"])), "",
             "| class then | the harness's own alarm | case | now |",
             "|---|---|---|---|"]  # fmt: skip
    for r in re_["examples"]:
        case = r.get("case", "(cut when stored)").replace("|", "\\|")
        lines.append(f"| {r['class']} | {r['harness_alarm']} | "
                     f"`{case[:90]}` | {r['now']} |")  # fmt: skip
    return [*lines, ""]


DF_VARIANTS = _template("df-variants.md")


def df_variant_rows(path: Path) -> list[str]:
    """The variants of the long-term dynamic factor beside the dissertation's 38.9 %."""
    if not path.exists():
        return ["Long-term dynamic factor variants not run: scripts/run_df_variants.py.", ""]
    d = json.loads(path.read_text())
    note = f"{d['wall_s']:.0f} s on {d['workers']} workers, version {d['version']}"
    ours = _fmt(d["variants"]["default"]["dynamic_factor_percent"])
    lines = [DF_VARIANTS.format(note=note, ours=ours), "",
             "| variant | what it changes | dynamic factor / % | largest SR / mm | largest gap / mm |",
             "|---|---|---|---|---|",
             "| dissertation | - | 38.9 | 3.8 | 1.8 |"]  # fmt: skip
    near = []
    for name, v in d["variants"].items():
        if v.get("error"):
            lines.append(f"| {name} | {v['changes']} | failed: {v['error']} | | |")
            continue
        lines.append(f"| {name} | {v['changes']} | {_fmt(v['dynamic_factor_percent'])} | "
                     f"{_fmt(v['max_sr_mm'])} | {_fmt(v['max_gap_mm'])} |")  # fmt: skip
        if abs(v["dynamic_factor_percent"] - 38.9) <= 0.25 * 38.9:
            near.append((name, v))
    if near:
        text = "; ".join(f"`{n}` ({_fmt(v['dynamic_factor_percent'])} %, but a largest SR of "
                         f"{_fmt(v['max_sr_mm'])} mm against 3.8)" for n, v in near)  # fmt: skip
        lines += ["", f"Within 25 % of 38.9 %: {text}. No variant gives the dissertation's "
                  "dynamic factor, SR value and gap together."]  # fmt: skip
    else:
        lines += ["", "No variant comes within 25 % of 38.9 %."]
    return lines + [""]


def _misses(full: dict) -> list[str]:
    """Where the controlled rule misses a bound: a finer reference and a tighter tolerance."""
    rows = []
    for name, d in full.items():
        if not {"reference-0.025", "controlled-0.01"} <= set(d):
            continue
        for key, (bound, rel) in REEVALUATION_BOUNDS.items():
            v = {r: d[r]["summary"].get(key) for r in
                 ("controlled", "controlled-0.01", "reference", "reference-0.025")}  # fmt: skip
            if _within(v["controlled"], v["reference"], bound, rel)[1]:
                continue
            ref_ok = _within(v["reference"], v["reference-0.025"], bound, rel)
            rows.append(
                f"| {name} | {key.replace('_', ' ')} | {_fmt(v['controlled'])} | "
                f"{_fmt(v['controlled-0.01'])} ({d['controlled-0.01']['train_runs']} runs) | "
                f"{_fmt(v['reference'])} | {_fmt(v['reference-0.025'])} | "
                + (ref_ok[0] if ref_ok[1] else f"**{ref_ok[0]}**")
                + " |"
            )
    if not rows:
        return []
    return [MISSES.format(gap_above=_gap_above(full)), "",
            "| case | quantity | controlled (0.02 mm) | controlled at 0.01 mm | reference "
            "0.05 mm | literal 0.025 mm | reference - literal 0.025 |",
            "|---|---|---|---|---|---|---|", *rows, ""]  # fmt: skip


def _gap_above(full: dict) -> str:
    """How far the controlled rule's largest gap lies above the reference in scenarios 1
    and 2, at both tolerances, as "lo-hi mm (lo-hi %)" ("-" where they were not run)."""
    mm, pct = [], []
    for name in ("scenario-1-S", "scenario-2-S"):
        d = full.get(name, {})
        if not {"controlled-0.01", "reference"} <= set(d):
            return "-"
        ref = d["reference"]["summary"]["max_gap_mm"]
        for rule in ("controlled", "controlled-0.01"):
            mm.append(d[rule]["summary"]["max_gap_mm"] - ref)
            pct.append(100 * mm[-1] / ref)
    return f"{min(mm):.2f}-{max(mm):.2f} mm ({min(pct):.1f}-{max(pct):.1f} %)"


MISSES = _template("misses.md")


_CELL = re.compile(r"\s*\([^)]*\)")


def _rows(lines) -> dict:
    """(heading, row) -> our number, from the tables of a validation document."""
    out, head, cols = {}, "", []
    for line in lines:
        if line.startswith("#"):
            head = _CELL.sub("", line.lstrip("# ").strip())
            cols = []
        elif line.startswith("|") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if "ours" in cells:
                cols = cells
                continue
            if not cols or len(cells) != len(cols):
                continue
            i = cols.index("ours")
            key = " / ".join(_CELL.sub("", c) for c in cells[: cols.index("ours")] if c)
            try:
                out[(head, key)] = float(cells[i])
            except ValueError:
                continue
    return out


def moved_rows(previous: Path, new: list[str]) -> list[str]:
    """Every number of ours that this version moved against the previous document."""
    if not previous.exists():
        return []
    old, now = _rows(previous.read_text().splitlines()), _rows(new)
    same = [k for k in old if k in now and old[k] == now[k]]
    moved = [k for k in old if k in now and old[k] != now[k]]
    counts = {
        "same": len(same),
        "moved": len(moved),
        "gone": len([k for k in old if k not in now]),
        "new": len([k for k in now if k not in old]),
    }
    lines = [
        MOVED.format(previous=previous.name, **counts),
        "",
        "| section | row | previous | now | change |",
        "|---|---|---|---|---|",
    ]
    for head, key in moved:
        a, b = old[(head, key)], now[(head, key)]
        change = f"{100 * (b - a) / a:+.2f} %" if a else f"{b - a:+.3g}"
        lines.append(f"| {head} | {key} | {_fmt(a)} | {_fmt(b)} | {change} |")
    return lines + [""]


MOVED = _template("moved.md")


def law_checks():

    out = []
    g = "Varandas law (§4.2)"
    p = VarandasParameters(gamma=5e-3, n0=1e5)
    h = LoadHistogram(p)
    h.add([p.f0], [p.n0])
    out.append(Check(g, "F0 for N0 cycles gives gamma", "mm", h.settlement() * 1e3, 5.0, 1e-9))
    h = LoadHistogram(p)
    h.add([56.5e3], [5e5])
    s1 = h.settlement()
    h.add([84.8e3], [3e5])
    out.append(
        Check(
            g,
            "Demharter test, gamma 5 mm: after 0.5 M cycles at 56.5 kN",
            "mm",
            s1 * 1e3,
            float("nan"),
            None,
            "Fig. 4-2 lost; plotted by settlement-laws",
        )
    )
    out.append(
        Check(
            g,
            "Demharter test: after a further 0.3 M cycles at 84.8 kN",
            "mm",
            h.settlement() * 1e3,
            float("nan"),
            None,
        )
    )
    x = np.arange(0.0, 200.0, 0.01)
    worst = 0.0
    for lam in (3.0, 8.6, 15.0, 40.0):
        k = 2 * np.pi / lam
        xs, m = chord_versine(x, np.sin(k * x))
        worst = max(
            worst, float(np.abs(m - np.imag(chord_transfer(lam) * np.exp(1j * k * xs))).max())
        )
    out.append(
        Check(
            "eq. (16) chord filter",
            "largest error against the closed-form transfer function, unit sinusoids of 3-40 m",
            "-",
            worst,
            1e-4,
            0.0,
            mode="below",
        )
    )
    return out


def chapter6_checks(path):

    if not path.exists():
        return [], "not computed: run scripts/run_chapter6.py"
    data = json.loads(path.read_text())
    out = []
    ref = {
        "benchmark": {
            "max_settlement_mm": 8.1,
            "dynamic_factor_percent": 38.9,
            "cv_percent": 3.30,
            "max_sr_mm": 3.8,
            "max_gap_mm": 1.8,
        },
        "L123_U2": {
            "dynamic_factor_percent": 3.9,
            "cv_percent": 1.22,
            "max_sr_mm": 1.8,
            "max_gap_mm": 0.5,
        },
    }
    for name, d in data.items():
        if d.get("design") not in ref or d.get("rule", "controlled") != "controlled":
            continue
        s = d["summary"]
        g = (
            f"§6 {name}, P-300-S, 80 MGT ({d['wall_s']:.0f} s, {s['reevaluations']} "
            f"re-evaluations, {d.get('rejected', 0)} train runs discarded)"
        )
        for key, theirs in ref[d["design"]].items():
            out.append(Check(g, key.replace("_", " "), "", s[key], theirs, None))
        if "settlement_final" in d:
            lay = resolve_layout(load_design(d["design"]))
            ballasted = lay.has_ballast[lay.in_design]
            st = np.asarray(d["settlement_final"])[ballasted] * 1e3
            out.append(
                Check(
                    g,
                    "settlement of the open track (median of the ballasted seats)",
                    "mm",
                    float(np.median(st)),
                    float("nan"),
                    None,
                    "the dissertation's loaded level there is about 7.9 mm"
                    if d["design"] == "benchmark"
                    else "",
                )
            )
        out.append(
            Check(
                g,
                "unsupported sleepers (whole track)",
                "-",
                s["unsupported_sleepers"],
                11 if d["design"] == "benchmark" else float("nan"),
                None,
                "the dissertation counts 6 between ballastless track and "
                "subsection 1 plus 5 at the HBL end"
                if d["design"] == "benchmark"
                else "",
            )
        )
    b, u = data.get("benchmark N0=1e6"), data.get("L123_U2 N0=1e6")
    if b and u:
        g = "§6.9 ranking: L123_U2 against the benchmark (N0 = 1e6)"
        for key in ("dynamic_factor_percent", "max_sr_mm"):
            out.append(
                Check(
                    g,
                    f"{key.replace('_', ' ')}: L123_U2 below the benchmark",
                    "",
                    u["summary"][key],
                    b["summary"][key],
                    0.0,
                    mode="below",
                )
            )
        for key in ("max_gap_mm", "cv_percent"):
            out.append(
                Check(
                    g,
                    f"{key.replace('_', ' ')}: L123_U2 beside the benchmark",
                    "",
                    u["summary"][key],
                    b["summary"][key],
                    None,
                )
            )
    sc = [data.get(f"scenario-{i} N0=1e6") for i in (1, 2, 3)]
    if all(sc):
        g = "§6.5.1 scenarios 1-3: axle loads until SR_lim (9 mm)"
        for i, (d, theirs) in enumerate(zip(sc, (3e5, 1.2e5, 5e4)), start=1):
            t = d["summary"]["SR_lim_exceeded_at_axle_loads"]
            out.append(
                Check(
                    g,
                    f"scenario {i}",
                    "axle loads",
                    float("nan") if t is None else t,
                    theirs,
                    None,
                    "not reached within 1.5e6" if t is None else "",
                )
            )
    return out, f"generated {data and next(iter(data.values()))['version']}"


REEVALUATION = _template("reevaluation.md")

REPRODUCE = _template("reproduce.md")


GEOMETRY = _template("geometry.md")


def geometry_rows() -> list[str]:

    d, v = load_design("standard"), load_vehicle("P")
    lay = resolve_layout(d)
    x0 = lay.x[0] - 1.0
    x, eta = generate("german-low", lay.x[-1] + 1.0 - x0, 0.05, 1)
    lines = [GEOMETRY.rstrip("\n")]
    for scale in (0.0, 0.25, 0.5, 1.0):
        r = run_pass(PassScenario(d, v, 300 / 3.6, "B", irregularity=(x + x0, scale * eta)))
        lines.append(
            f"| {scale:g} | {1e3 * scale * float(np.std(eta)):.2f} | "
            f"{pass_summary(r).dynamic_factor_percent:.2f} |"
        )
    return lines + [""]


DEFECTS = _template("defects.md")

#: The uniform ballasted track of the wheel-flat rows (tests/dynamics/test_kink_impact.py).
UNIFORM_TRACK = {
    "name": "uniform",
    "rail": "60E1",
    "boundary_seats": 20,
    "sections": [
        {
            "type": "ballasted",
            "name": "ballasted track",
            "length": "72 m",
            "seat_spacing": "0.6 m",
            "pad": {"stiffness": "65 kN/mm", "damping": "75 kN*s/m"},
            "subgrade": {"bedding_modulus": "0.1 N/mm^3"},
        }
    ],
}


def _flat_row(d, v, x0: float, length: float, depth: float, kmh: float) -> str:
    from scipy.signal import butter, filtfilt

    speed = kmh / 3.6
    cf = flat_forces(kink_impedance(d, v), length, depth, speed)
    flat = WheelFlat(length, depth, wheel=0, position=x0)
    r = run_pass(PassScenario(d, v, speed, "B"), PassOptions(wheel_flats=(flat,)))
    f, x = r.force[:, 0], r.wheel_x[:, 0]
    dt = r.time[1] - r.time[0]
    i0 = int(np.argmin(abs(x - (x0 - length / 2))))
    i1 = int(np.argmin(abs(x - (x0 + length / 2))))
    b, a = butter(2, 100.0 * 2 * dt)
    low = filtfilt(b, a, f)
    p1 = f[i0 : i1 + int(4e-3 / dt)].max()
    p2 = low[i1 + int(4e-3 / dt) : i1 + int(0.06 / dt)].max()
    return (
        f"| {length * 1e3:g} x {depth * 1e3:g} mm | {cf.contact_speed * 3.6:.0f} | "
        f"{cf.equivalent_angle * 1e3:.2f} | {p1 / 1e3:.1f} | {cf.p1 / 1e3:.1f} | "
        f"{p2 / 1e3:.2f} | {cf.p2 / 1e3:.2f} |"
    )


def _d1_gain(wavelength: float) -> tuple[float, float]:
    """Gain of the D1 filter for a sine [-], and the standard deviation of its D1 level
    over 200 m relative to a / sqrt(2) [-]."""
    x = np.arange(0.0, 3000.0, 0.05)
    xs, d1 = d1_level(x, 1e-3 * np.sin(2 * np.pi * x / wavelength + 0.3))
    inner = (xs > 500) & (xs < 2500)
    gain = math.sqrt(2) * float(np.sqrt(np.mean(d1[inner] ** 2))) / 1e-3
    sd = standard_deviation(xs[inner], d1[inner])[0] / (1e-3 / math.sqrt(2))
    return gain, sd


def defect_rows() -> list[str]:
    """Wheel flats against their closed forms, and the D1 band-pass on sines."""
    d, v = design_from_dict(UNIFORM_TRACK), load_vehicle("P")
    lay = build_track(d).layout
    xs = lay.x[lay.in_design]
    x0 = 0.5 * (xs.min() + xs.max()) + 0.3
    lines = [DEFECTS.rstrip("\n")]
    lines += [_flat_row(d, v, x0, le, de, 40.0) for le, de in ((0.05, 0.1e-3), (0.1, 0.3e-3))]
    lines += [
        "",
        "The longitudinal level in band D1 (EN 13848-1, 3-25 m) by the zero-phase "
        f"Butterworth band-pass of `evaluation.en13848` (cut-offs at {D1_WAVELENGTHS[0]:g} "
        f"and {D1_WAVELENGTHS[1]:g} m): its gain for sines of 1 mm over 3 km (the middle "
        "2 km), and the standard deviation of the filtered sine over 200 m against "
        "a / sqrt(2); tests/evaluation/test_en13848.py asserts gain 1 within 1 % at 10 m, "
        "below 2 % at 1 and 100 m, 1/2 within 1 % at the cut-offs.",
        "",
        "| wavelength [m] | gain [-] | standard deviation / (a / sqrt 2) [-] |",
        "|---|---|---|",
    ]
    for wavelength in (1.0, 3.0, 10.0, 25.0, 100.0):
        gain, sd = _d1_gain(wavelength)
        lines.append(f"| {wavelength:g} | {gain:.4f} | {sd:.4f} |")
    return lines + [""]


RAIL_SEAT = _template("rail-seat.md")


def _seat_row(a: float) -> str:
    d, k = seat_track(a), seat_stiffness(a)
    f, _, _ = static_seat_forces(d)
    ei = d.rail.bending_stiffness
    closed = discrete_support_seat_force(SEAT_Q, a, k, ei)
    zim = zimmermann_seat_force(SEAT_Q, a, k, ei)
    return (
        f"| {a:g} | {a / characteristic_length(a, k, ei):.3f} | {f.sum() / SEAT_Q:.12f} | "
        f"{f.max() / 1e3:.4f} | {closed / 1e3:.4f} | {zim / 1e3:.4f} | "
        f"{f.max() / closed - 1:+.1e} | {zim / closed - 1:+.2e} |"
    )


def _slow_run_row(speed: float) -> str:
    """The largest rail-seat force of a slow train run against the static one."""
    d = seat_track(0.6)
    f, base, _ = static_seat_forces(d)
    lay = build_track(d).layout
    veh = constant_force_vehicle(SEAT_Q)
    r = run_pass(PassScenario(d, veh, speed, "B"), PassOptions(time_step=2.5e-4, full_passage=True))
    peak = r.peak_seat_force - base.pad_force[lay.in_design][:, None]
    return (
        f"A train run at {speed * 3.6:g} km/h over the 0.6 m bay (Newmark, 0.25 ms): the "
        f"seats' peak forces under each wheel, self-weight taken off, lie between "
        f"{peak.min() / 1e3:.4f} and {peak.max() / 1e3:.4f} kN against the static "
        f"{f.max() / 1e3:.4f} kN; the wheel force stays within "
        f"{100 * np.abs(r.force / SEAT_Q - 1).max():.3f} % of Q."
    )


def rail_seat_rows() -> list[str]:
    """The rail-seat force against the discrete-support closed form and Zimmermann."""
    speed = 10.0
    lines = [
        RAIL_SEAT.format(
            load_kn=SEAT_Q / 1e3,
            pad=SEAT_PAD / 1e6,
            support=SEAT_SUPPORT / 1e6,
            speed_kmh=speed * 3.6,
        ).rstrip("\n")
    ]
    lines += [_seat_row(a) for a in (0.6, 0.3, 0.15)]
    return lines + ["", _slow_run_row(speed), ""]


def calibration_rows() -> list[str]:

    d = load_design("standard")
    lay = resolve_layout(d)
    seats = lay.number[lay.in_design]
    patch = (seats >= 30) & (seats <= 40)

    xs = lay.x[lay.in_design]
    comp = SubgradeSupport(
        name="soft patch",
        start=float(xs[29] - 0.3),
        end=float(xs[39] + 0.3),
        bedding_modulus=0.05e9,
    )
    dt = replace(d, components=tuple(d.components) + (comp,))
    sys_t = build_track(dt, ModelOptions())
    idx = np.flatnonzero(lay.in_design)[:100]
    w = moving_load_deflection(sys_t, idx, 95e3).deflection
    rng = np.random.default_rng(0)
    meas = w + rng.normal(0.0, 0.02e-3, w.shape)
    lines = [
        "Calibration (§3.4) on synthetic data: deflections of `standard` with the "
        "subgrade halved at seats 30-40 (0.05 N/mm^3), 95 kN, noise 0.02 mm (seed 0), "
        "seats 1-100 measured; identified modulus at the patch and beside it. The neighbour "
        "term (weight 1) rounds the patch's edges, where the largest errors sit; "
        "tests/calibration checks the 5 % recovery where the deflection is sensitive.",
        "",
        "| method | evaluations | RMS residual [mm] | patch median [N/mm^3] | "
        "open track median [N/mm^3] | median error [%] | 90th percentile error [%] |",
        "|---|---|---|---|---|---|---|",
    ]
    for m in ("fixed-point", "least-squares"):
        res = calibrate(d, seats[:100], meas, 95e3, m)
        k = res.bedding_modulus / 1e9
        t = np.where(patch[:100], 0.05, 0.10)
        e = 100 * np.abs(k[res.calibrated] / t[res.calibrated] - 1)
        lines.append(
            f"| {m} | {res.iterations} | {res.residual_rms * 1e3:.4f} | "
            f"{np.median(k[patch[:100]]):.4f} | {np.median(k[(~patch[:100]) & res.calibrated]):.4f} "
            f"| {np.median(e):.1f} | {np.percentile(e, 90):.1f} |"
        )
    return lines + [""]


def reproduce_tables(folder: Path) -> list[str]:

    files = sorted(folder.glob("*.json")) if folder.exists() else []
    if not files:
        return [
            REPRODUCE.format(note="not computed: run tracktransition reproduce --docs docs"),
            "",
        ]
    lines = [
        REPRODUCE.format(
            note=", ".join(f"{f.stem} {json.loads(f.read_text())['version']}" for f in files)
        ),
        "",
    ]
    for f in files:
        d = json.loads(f.read_text())
        lines += [
            f"### {d['name']} ({d['wall_s']:.0f} s of case time)",
            "",
            "| case | quantity | ours | dissertation | deviation |",
            "|---|---|---|---|---|",
        ]
        for r in d["rows"]:
            ours = "failed: " + r["error"] if r.get("error") else _fmt(r["ours"])
            dev = "-" if r["deviation_percent"] is None else f"{r['deviation_percent']:+.1f} %"
            lines.append(
                f"| {_md(r['case'])} | {r['quantity']} | {ours} | {_fmt(r['dissertation'])} | {dev} |"
            )
        lines.append("")
    return lines


KINK = _template("kink.md")


def kink_criterion(folder: Path) -> list[str]:
    """Table 6-10 and our minimum lengths as the vertical velocity change at a kink."""

    f = folder / "minimum-length.json"
    if not f.exists():
        return []
    ours = {}
    for r in json.loads(f.read_text())["rows"]:
        m = re.match(r"P-(\d+)-S-\S+ \[dH=(\d+) mm\]( \[rail ramp\])?", r["case"])
        if m and r["quantity"] == "minimum_length_m" and r["ours"] is not None:
            ours[(int(m[1]), int(m[2]), "rail" if m[3] else "ballast")] = r["ours"]
    rows, dv_t, dv_r = [], [], []
    for (sp, dh), lt in sorted(TABLE_6_10_MIN_LENGTH_M.items(), reverse=True):
        v = sp / 3.6
        lr, lb = ours.get((sp, dh, "rail")), ours.get((sp, dh, "ballast"))
        dv_t.append(v * dh * 1e-3 / lt)
        if lr:
            dv_r.append(v * dh * 1e-3 / lr)
        lb_text = "<= 0.6" if lb is not None and lb <= 0.6 + 1e-9 else _fmt(lb)
        rows.append(
            f"| {sp} | {dh} | {lt:g} | {dv_t[-1]:.4f} | {_fmt(lr)} | "
            f"{f'{v * dh * 1e-3 / lr:.4f}' if lr else '-'} | {lb_text} |"
        )
    if not dv_r:
        return []
    z = kink_impedance(load_design("ideal-transition"), load_vehicle("P"))
    q, mw, kh, k_track, beta, me = (
        z.wheel_load,
        z.wheel_mass,
        z.hertz_stiffness,
        z.track_stiffness,
        z.beta,
        z.rail_mass,
    )
    z_rigid, z_p1 = z.rigid_rail, z.p1
    dF = 0.25 * q
    tm, rm = float(np.mean(dv_t)), float(np.mean(dv_r))
    head = KINK.format(
        theirs_mean=tm,
        theirs_min=min(dv_t),
        theirs_max=max(dv_t),
        rail_min=min(dv_r),
        rail_max=max(dv_r),
        ratio=rm / tm,
        q=q / 1e3,
        z_theirs=dF / tm,
        z_ours=dF / rm,
        mw=mw,
        kh=kh,
        z_rigid=z_rigid,
        dv_rigid=dF / z_rigid,
        me=me,
        lb=1 / beta,
        kt=k_track / 1e6,
        z_p1=z_p1,
        dv_p1=dF / z_p1,
        mt=z.track_mass,
        ct=z.track_damping,
        z_p2=z.p2,
        dv_p2=dF / z.p2,
        dev_rigid=100 * abs(dF / z_rigid - tm) / tm,
        dev_p1=100 * abs(dF / z_p1 - rm) / rm,
    )
    return [head.rstrip("\n")] + rows + [""]


RIGID = _template("rigid.md")


def rigid_rail_rows(path: Path, folder: Path) -> list[str]:
    """The minimum lengths on a rigid rail beside Table 6-10 and ours."""
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    ours = {}
    f = folder / "minimum-length.json"
    for r in json.loads(f.read_text())["rows"] if f.exists() else []:
        m = re.match(r"P-(\d+)-S-\S+ \[dH=(\d+) mm\]( \[rail ramp\])?", r["case"])
        if m and r["quantity"] == "minimum_length_m" and r["ours"] is not None:
            ours[(int(m[1]), int(m[2]), "rail" if m[3] else "ballast")] = r["ours"]
    rows, devs = [], []
    for r in data["rows"]:
        sp, dh, lt, lr = r["speed_kmh"], r["dH_mm"], r["dissertation_m"], r["rigid_rail_m"]
        dev = None if lr is None else 100 * (lr / lt - 1)
        devs.append((dev, f"{sp} km/h, {dh} mm"))
        lb = ours.get((sp, dh, "ballast"))
        lb_text = "<= 0.6" if lb is not None and lb <= 0.6 + 1e-9 else _fmt(lb)
        rows.append(f"| {sp} | {dh} | {lt:g} | {_fmt(lr)} | "
                    f"{'-' if dev is None else f'{dev:+.1f} %'} | "
                    f"{_fmt(ours.get((sp, dh, 'rail')))} | {lb_text} |")  # fmt: skip
    ok = [d for d, _ in devs if d is not None]
    worst, at = max(((d, w) for d, w in devs if d is not None), key=lambda t: abs(t[0]))
    n_in = sum(abs(d) <= 25 for d in ok)
    verdict = (
        "The rigid rail reproduces Table 6-10 within 25 %: this is the explanation the "
        "velocity criterion above pointed to, now shown by a run."
        if n_in == len(devs)
        else f"The rigid rail does not reproduce Table 6-10 within 25 % ({len(devs) - n_in} "
        "lengths outside), so it is not the whole explanation."
    )
    head = RIGID.format(version=data["version"], n_in=n_in, mean_dev=float(np.mean(ok)),
                        mean_abs=float(np.mean(np.abs(ok))), worst=worst, worst_at=at,
                        verdict=verdict)  # fmt: skip
    return [head.rstrip("\n")] + rows + [""]


FIT_LAW = _template("fit-law.md")

FIT_LAW_COVERED = _template("fit-law-covered.md")

FIT_LAW_SPREAD = _template("fit-law-spread.md")

FIT_LAW_FIG_4_2 = _template("fit-law-fig-4-2.md")


def _gamma_cell(c: dict) -> str:
    """A repetition's fitted gamma and its interval [mm]."""
    return f"{c['values'][0] * 1e3:.3f} ({c['lower'][0] * 1e3:.3f}-{c['upper'][0] * 1e3:.3f})"


def fit_law_rows(path: Path) -> list[str]:
    """The synthetic §4.2 fit: closed form, coverage, repetitions, posterior."""
    if not path.exists():
        return ["The §4.2 fit is not computed: run scripts/run_fit_law.py.", ""]
    from scipy import stats

    d = json.loads(path.read_text())
    cf, cov, rep, post = d["closed_form"], d["coverage"], d["repetitions"], d["posterior"]
    names = ("gamma", "alpha", "beta")
    blo, bhi = (100 * stats.binom.ppf(q, cov["tests"], 0.95) / cov["tests"] for q in (0.025, 0.975))
    missing = lambda flags: ", ".join(n for n, ok in flags.items() if not ok)  # noqa: E731
    head = FIT_LAW.format(
        version=d["version"],
        f1=56.52,
        f2=84.78,
        points=d["points_per_curve"],
        noise=d["noise_mm"],
        fc=cf["force_kN"],
        ge=cf["gamma_rel_error"],
        be=cf["beta_rel_error"],
        res=cf["max_residual_mm"],
        closed_missing=missing(cf["alpha_free_identified"]),
        tests=cov["tests"],
        cov=" / ".join(f"{100 * cov['covered'][n]:.0f} %" for n in names),
        blo=blo,
        bhi=bhi,
        hw=" / ".join(f"±{100 * cov['median_half_width_rel'][n]:.2g} %" for n in names),
        n0_missing=", ".join(d["not_identified"]["gamma+n0"]),
        f0_missing=", ".join(d["not_identified"]["gamma+f0"]),
        cpu=cov["cpu_s_per_fit"],
        gcv=d["gamma_cv"],
    )
    rows = []
    for g, a, s in zip(
        rep["true_gamma_mm"], rep["alone"]["curves"], rep["shared_alpha_beta"]["curves"]
    ):
        rows.append(f"| {a['name']} | {g:.3f} | {_gamma_cell(a)} | {_gamma_cell(s)} |")
    sh, al = rep["shared_alpha_beta"], rep["alone"]
    covered = {
        k: sum(
            c["lower"][0] <= g * 1e-3 <= c["upper"][0]
            for g, c in zip(rep["true_gamma_mm"], r["curves"])
        )
        for k, r in (("alone", al), ("shared", sh))
    }
    tau = post["autocorrelation_steps"].values()
    spread = FIT_LAW_SPREAD.format(
        true_cv=rep["true_gamma_cv_sample"],
        cv_alone=al["gamma_cv_lognormal"],
        lo_a=al["gamma_cv_interval_90"][0],
        hi_a=al["gamma_cv_interval_90"][1],
        cv_shared=sh["gamma_cv_lognormal"],
        lo_s=sh["gamma_cv_interval_90"][0],
        hi_s=sh["gamma_cv_interval_90"][1],
        alpha=sh["curves"][0]["values"][1],
        beta=sh["curves"][0]["values"][2],
        walkers=post["walkers"],
        steps=post["steps"],
        burn=post["burn"],
        wall_post=post["wall_s"],
        cpu_post=post["cpu_s"],
        cores=d["machine"]["cores"],
        load=d["machine"]["load_average_1min"],
        acc=post["acceptance"],
        span=sh["gamma_cv_interval_90"][1] / sh["gamma_cv_interval_90"][0],
        tau_lo=min(tau),
        tau_hi=max(tau),
    )
    prow = []
    for n in (*names, "sigma"):
        st = post["stats"][n]
        f = 1e3 if n in ("gamma", "sigma") else 1.0
        ls = post["least_squares"].get(n)
        ls_text = (
            "-"
            if ls is None
            else f"{ls['value'] * f:.4g} ({ls['lower'] * f:.4g}-{ls['upper'] * f:.4g})"
        )
        unit = " [mm]" if f != 1.0 else ""
        prow.append(
            f"| {n}{unit} | {ls_text} | {st['median'] * f:.4g} ({st['lower'] * f:.4g}-"
            f"{st['upper'] * f:.4g}) | {st['r_hat']:.3f} | {st['ess_bulk']:.0f} |"
        )
    rule = "R-hat <= 1.05, ESS >= 400 and 50 autocorrelation times (docs/cli.md)"
    verdict = f"All four pass {rule}." if post["converged"] else f"Not all pass {rule}."
    return (
        [head.rstrip("\n")]
        + rows
        + ["", FIT_LAW_COVERED.format(**covered).rstrip("\n")]
        + ["", spread.rstrip("\n")]
        + prow
        + ["", verdict, "", FIT_LAW_FIG_4_2.rstrip("\n"), ""]
    )


def assimilation_rows(path: Path) -> list[str]:
    """The assimilation's twins (issue 22 §5), from scripts/run_assimilation_twins.py."""
    if not path.exists():
        return ["The assimilation's twins are not computed: run "
                "scripts/run_assimilation_twins.py.", ""]  # fmt: skip
    d = json.loads(path.read_text())
    cov, n0 = d["coverage"], d["n0"]
    lines = [
        "### Calibration from repeated surveys: twin experiments (issue 22)",
        "",
        f"Made by scripts/run_assimilation_twins.py (version {d['version']}): a hidden gamma "
        f"field drawn from the prior on the {d['sleepers']} settling sleepers of `benchmark`, "
        f"surveyed at {', '.join(f'{v:g}' for v in d['surveys_mgt'])} MGT with "
        f"{d['noise_mm']:g} mm noise, calibrated by ES-MDA ({d['members']} members, "
        f"{d['iterations']} assimilations) with the Varandas law in closed form under "
        "constant loads as the forward model.",
        "",
        "| check | result | asked |",
        "| --- | --- | --- |",
        f"| 90 % intervals holding the true gamma, mean over {cov['twins']} twins | "
        f"{100 * cov['mean']:.1f} % | 80-98 % |",
        *_sr_forecast_row(d),
        f"| posterior / prior spread, median: 2 surveys / 4 surveys | "
        f"{d['spread_ratio']['two']:.2f} / {d['spread_ratio']['four']:.2f} | narrower with more |",
        f"| N0 freed, one survey: spread ratio, correlation with gamma | "
        f"{n0['spread_ratio']:.2f}, {n0['correlation_with_gamma']:.2f}: "
        f"{'identified' if n0['identified'] else 'not identified'} | not identified |",
    ]
    if "longterm" in d:
        lt = d["longterm"]
        lines.append(f"| long-term loop as the forward model ({lt['design']}, {lt['members']} "
                     f"members): coverage, spread ratio | {100 * lt['coverage']:.0f} %, "
                     f"{lt['spread_ratio']:.2f} | 80-98 % |")  # fmt: skip
        lines += [
            "",
            "The long-term twin is one twin, so each sleeper moves its coverage by several "
            "points. Its ensemble size is the package's default: with half as many members "
            "the sampling error of ES-MDA, and the forward model's nonlinearity far from the "
            "data (prior members that settle towards a runaway), left the posterior mean "
            "off by more than its spread. `scripts/diagnose_longterm_twin.py` takes the "
            "twin apart (the exact posterior of the linearised problem, coverage by "
            "ensemble size and localisation, smoothness in gamma) and prints its numbers.",
        ]
    return lines + [""]


def _sr_forecast_row(d: dict) -> list[str]:
    """The forecast check's row: the truth's largest SR within the posterior's 90 %
    interval, in how many twins (none where the twins were computed before it)."""
    if "sr_forecast" not in d:
        return []
    f = d["sr_forecast"]
    below = sum(r["truth"] < r["p5"] for r in f["per_twin_mm"])
    missed = f["twins"] - f["covered"]
    return [
        f"| largest SR at {f['at_mgt']:g} MGT (the forecast) within its 90 % interval | "
        f"{f['covered']} of {f['twins']} twins ({missed} missed: the truth below the "
        f"interval in {below}, above in {missed - below}) | within its interval (90 % "
        "of twins) |"
    ]


def _md(text: str) -> str:
    """Square brackets of case names escaped, so that Markdown does not read links."""
    return text.replace("[", "\\[").replace("]", "\\]")


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.4g}" if isinstance(x, (int, float)) else str(x)


def table(checks) -> list[str]:
    lines = []
    for group, rows in groupby(checks, key=lambda c: c.group):
        lines += [
            f"### {group}",
            "",
            "| quantity | unit | ours | dissertation | deviation | tolerance | status |",
            "|---|---|---|---|---|---|---|",
        ]
        for c in rows:
            if math.isnan(c.theirs):
                dev = "-"
            elif c.mode == "abs":
                dev = f"{c.deviation:+.3g}"
            elif c.mode == "below":
                dev = "below" if c.ours < c.theirs else "above"
            else:
                dev = f"{100 * c.deviation:+.2f} %"
            if c.tolerance is None:
                tol = "shown"
            elif c.mode == "abs":
                tol = f"±{c.tolerance:g}"
            elif c.mode == "below":
                tol = f"< {c.theirs:g}"
            else:
                tol = f"±{100 * c.tolerance:g} %"
            status = {None: "shown", True: "ok", False: "**outside**"}[c.ok]
            note = f" ({c.note})" if c.note else ""
            lines.append(
                f"| {c.quantity}{note} | {c.unit} | {_fmt(c.ours)} | {_fmt(c.theirs)} "
                f"| {dev} | {tol} | {status} |"
            )
        lines.append("")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/validation.md"))
    args = ap.parse_args()
    checks = static_checks()
    dyn = dynamic_checks()
    n_ok = sum(1 for c in checks + dyn if c.ok)
    n_asserted = sum(1 for c in checks + dyn if c.ok is not None)
    text = [
        INTRO.format(
            version=__version__, python=platform.python_version(), today=date.today().isoformat()
        ),
        f"{n_ok} of {n_asserted} asserted checks within tolerance.",
        "",
    ]
    text += table(checks)
    coach = load_vehicle("SIMPACK-coach")  # the bogie model of §3.3, Table 3-3
    # the whole car of Table 3-3: body, two bogies, four wheelsets
    car = coach.car_body_mass + 2 * coach.bogie_mass + 4 * coach.wheelset_mass
    mass_kn = car * 9.81 / 8 / 1e3
    dynamics = DYNAMICS.format(given_kn=coach.wheel_load() / 1e3, mass_kn=mass_kn)
    text += [dynamics, ""] + table(dyn)
    misses = [c for c in dyn if c.known_miss]
    if misses:
        text += [
            "Numbers asked for and not met: "
            + "; ".join(
                f"{c.quantity} ({_fmt(c.ours)} vs {_fmt(c.theirs)} {c.unit})" for c in misses
            )
            + ".",
            "",
        ]
    conv = convergence_study()
    base = conv["default"][0]
    text.append(CONVERGENCE.rstrip("\n"))
    for name, (df, dt, ne) in conv.items():
        text.append(f"| {name} | {dt * 1e3:.2g} ms | {ne} | {df:.3f} | {df - base:+.3f} |")
    text += [
        "",
        "### §3.3 gaps read as settlement (shown, not asserted)",
        "",
        "The sagging hanging sleepers close part of each gap under self-weight; more "
        "load then reaches seats 25 and 26.",
        "",
    ]
    text += table(gaps_as_settlement_variant())
    c6, note = chapter6_checks(Path("docs/data/chapter6.json"))
    n0_ratio = _n0_ratio(Path("docs/data/chapter6.json"))
    open_track, largest = _open_track(Path("docs/data/chapter6.json"))
    text += (
        [
            LONGTERM.format(
                data_note=note, n0_ratio=n0_ratio, open_track=open_track, largest=largest
            ),
            "",
        ]
        + table(law_checks())
        + table(c6)
    )
    text += fit_law_rows(Path("docs/data/fit_law.json"))
    text += assimilation_rows(Path("docs/data/assimilation.json"))
    text += reevaluation_rows(Path("docs/data/reevaluation.json"))
    text += df_variant_rows(Path("docs/data/df_variants.json"))
    text += lifecycle_rows(Path("docs/data/lifecycle.json"))
    text += search_rows(Path("docs/data/search.json"))
    text += fuzz_rows(Path("docs/data/fuzz.json"))
    text += reproduce_tables(Path("docs/data/reproduce"))
    text += kink_criterion(Path("docs/data/reproduce"))
    text += rigid_rail_rows(Path("docs/data/rigid_rail.json"), Path("docs/data/reproduce"))
    text += geometry_rows() + calibration_rows() + defect_rows() + rail_seat_rows()
    f2 = implied_usp_factor("L123_U", 124, 1.30e-3)
    f1 = implied_usp_factor("L123_U", 153, 1.44e-3)
    area = 1.04 * 0.285
    text += [DEVIATIONS.format(area=area, f2=f2, a2=f2 * area, f1=f1, a1=f1 * area), ""]
    text += table(noted_deviations())
    text += moved_rows(Path("docs/data/previous/validation-8250b73.md"), text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(text), encoding="utf-8")
    print(f"wrote {args.out}: {n_ok}/{n_asserted} checks within tolerance")


if __name__ == "__main__":
    main()
