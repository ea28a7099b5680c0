"""Our study results beside the dissertation's numbers (``reference``), with deviations."""

from __future__ import annotations

import math

from ..choices import REPRODUCIBLE as _REPRODUCIBLE
from ..evaluation.summaries import LONG_TERM_COMPARED as _LONG_KEYS
from ..evaluation.summaries import PASS_COMPARED as _PASS_KEYS
from ..filenames import MINIMUM_LENGTH_CSV
from . import reference as ref

__all__ = ["compare", "reference_for", "REPRODUCIBLE"]

#: The dissertation's studies shipped as study files, compared by :func:`compare`
#: (:mod:`tracktransition.choices`).
REPRODUCIBLE = _REPRODUCIBLE


def reference_for(study: str, rec: dict) -> dict:
    """The dissertation's numbers for one case (empty where it gives none).

    Parameters
    ----------
    study : the study's name, one of :data:`REPRODUCIBLE`
    rec : the case's record, as the study runner returns it

    Returns
    -------
    numbers : quantity name to the dissertation's value
    """
    sp = int(round(rec["speed_kmh"]))
    if study == "chapter-5":
        return dict(ref.SHORT_TERM.get((rec["vehicle"], sp, rec["direction"], rec["design"]), {}))
    if study == "chapter-6":
        return {
            k: v
            for k, v in ref.LONG_TERM.get((rec["design"], rec["direction"]), {}).items()
            if k in _LONG_KEYS
        }
    if study == "scenarios":
        return dict(ref.SCENARIOS.get(rec["design"], {}))
    if study == "minimum-length":
        dh = int(round(rec["summary"]["settlement_difference_mm"])) if rec.get("summary") else None
        v = None if dh is None else ref.TABLE_6_10_MIN_LENGTH_M.get((sp, dh))
        return {} if v is None else {"minimum_length_m": float(v)}
    return {}


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.4g}" if isinstance(x, float) else str(x)


def compare(study: str, records: list[dict]) -> tuple[list, str, dict[str, str]]:
    """Our numbers beside the dissertation's, as rows, a Markdown table and extra tables.

    Parameters
    ----------
    study : the study's name, one of :data:`REPRODUCIBLE`
    records : the cases' records, as the study runner returns them

    Returns
    -------
    rows : one dict per case and quantity: case, quantity, ours, dissertation,
        deviation_percent, error
    markdown : the comparison as a Markdown document
    files : the text of any extra table by file name (minimum-length:
        ``minimum_length.csv``)
    """
    files = {}
    rows = []
    for rec in records:
        theirs = reference_for(study, rec)
        s = rec.get("summary") or {}
        keys = list(theirs) or [
            k
            for k in (
                _PASS_KEYS
                if rec["kind"] == "pass"
                else ("minimum_length_m",)
                if rec["kind"] == "minimum-length"
                else _LONG_KEYS
            )
            if k in s
        ]
        if rec["kind"] == "minimum-length":
            keys += [k for k in ("din_en_16432_2_m",) if k not in keys]
        if study == "scenarios":
            keys += [
                k
                for k in (
                    "SR_A_exceeded_at_axle_loads",
                    "SR_100_exceeded_at_axle_loads",
                    "max_sr_mm",
                )
                if k not in keys
            ]
        for k in keys:
            ours, th = s.get(k), theirs.get(k)
            dev = 100.0 * (ours - th) / th if isinstance(ours, (int, float)) and th else None
            rows.append(
                {
                    "case": rec["name"],
                    "quantity": k,
                    "ours": ours,
                    "dissertation": th,
                    "deviation_percent": dev,
                    "error": rec.get("error"),
                }
            )
    lines = [
        f"# {study}: ours beside the dissertation",
        "",
        "| case | quantity | ours | dissertation | deviation |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        ours = "failed: " + r["error"] if r["error"] else _fmt(r["ours"])
        dev = "-" if r["deviation_percent"] is None else f"{r['deviation_percent']:+.1f} %"
        lines.append(
            f"| {r['case']} | {r['quantity']} | {ours} | {_fmt(r['dissertation'])} | {dev} |"
        )
    if study == "chapter-6":
        lines += ["", _ranking(records)]
    if study == "minimum-length":
        files[MINIMUM_LENGTH_CSV] = _minimum_length_csv(records)
        lines += ["", f"{MINIMUM_LENGTH_CSV} written beside this file."]
    return rows, "\n".join(lines) + "\n", files


def _ranking(records: list[dict]) -> str:
    ok = [r for r in records if r.get("summary") and r["direction"] == "S"]
    by_df = sorted(ok, key=lambda r: r["summary"]["dynamic_factor_percent"])
    theirs = " > ".join("/".join(t) for t in ref.RANKING["order"])
    return (
        "Ranking, P-300-S, by dynamic factor (best first): ours "
        + " > ".join(
            f"{r['design']} ({r['summary']['dynamic_factor_percent']:.1f} %)" for r in by_df
        )
        + f"; the dissertation's (from its statements): {theirs}."
    )


def _minimum_length_csv(records: list[dict]) -> str:
    lines = [
        "speed_kmh,settlement_difference_mm,minimum_length_m,dissertation_m,din_en_16432_2_m,ramp"
    ]
    for r in records:
        s = r.get("summary") or {}
        sp = int(round(r["speed_kmh"]))
        dh = s.get("settlement_difference_mm")
        th = ref.TABLE_6_10_MIN_LENGTH_M.get((sp, int(round(dh)))) if dh is not None else None
        lines.append(
            ",".join(
                _fmt(x) if x is not None else ""
                for x in (
                    float(sp),
                    dh,
                    s.get("minimum_length_m"),
                    None if th is None else float(th),
                    s.get("din_en_16432_2_m"),
                    r.get("ramp", "ballast"),
                )
            )
        )
    return "\n".join(lines) + "\n"
