"""A line run's report: one page for the line (the rankings by tamping date, by risk
and by cost, the ranking figure, the failed transitions) and one per transition (its
inputs, its forecast, its life-cycle cost, what the data cannot identify, its
figures), each self-contained HTML."""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

from .._atomic import atomic_write_text
from .._version import __version__
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..io.line_files import TRANSITIONS
from ..io.names import GAMMA_PNG, LINE_MD, PREDICTIVE_PNG, RANKING_PNG, REPORT_HTML, SUMMARY_JSON
from ..plots.captions import caption
from ..studies.line import TAMPING_LEVEL, cost_value, in_order, ranked_by
from .markup import Cell, figure, page, table

__all__ = ["write_transition_page", "write_line_report", "line_markdown", "PAGE", "MARKDOWN"]

#: The report page of the line and of each transition, in its folder.
PAGE = REPORT_HTML
#: The line's ranking as Markdown (for a ticket or a wiki), beside its page.
MARKDOWN = LINE_MD


def _v(x, fmt: str = "{:.4g}") -> str:
    if x is None:
        return "-"
    return fmt.format(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else str(x)


def _when(r: dict, name: str, q: int, dates: bool) -> str:
    mgt = r.get(f"{name}_P{q}_mgt")
    if mgt is None:
        return "beyond horizon"
    if dates:
        return str(r.get(f"{name}_P{q}_date"))
    return f"{_v(r.get(f'{name}_P{q}_years'), '{:.3g}')} y ({_v(mgt)} MGT)"


def _inputs(r: dict) -> str:
    rows: list[tuple[str, object]] = [
        ("design", r.get("design")),
        (
            "overrides",
            "; ".join(f"{k} = {v}" for k, v in (r.get("overrides") or {}).items()) or "-",
        ),
        ("measurements", r.get("measurements")),
        (
            "vehicle, speed, start side",
            f"{r.get('vehicle')}, {_v(r.get('speed_kmh'), '{:.0f}')} km/h, {r.get('direction')}",
        ),
        ("traffic rate [MGT/year]", _v(r.get("traffic_rate_mgt_per_year"))),
        ("opened", _v(r.get("opened"))),
        (
            "surveys; the last [MGT]",
            f"{r.get('surveys')}; {_v(r.get('last_survey_mgt'))}"
            + (f" ({r['last_survey_date']})" if r.get("last_survey_date") else ""),
        ),
        (
            "horizon [MGT]",
            _v(r.get("horizon_mgt")) + (f" ({r['horizon_date']})" if r.get("horizon_date") else ""),
        ),
    ]
    return "<h2>Transition</h2>" + table([[a, Cell(str(b), "wrap")] for a, b in rows], ["", ""])


def _forecast(r: dict) -> str:
    dates = bool(r.get("opened"))
    rows = []
    for name in SR_THRESHOLD_NAMES:
        rows.append(
            [
                name,
                Cell(_v(r.get(f"{name}_threshold_mm"), "{:g}"), "num"),
                *(_when(r, name, q, dates) for q in (10, 50, 90)),
                Cell(_v(r.get(f"{name}_p_by_horizon"), "{:.2f}"), "num"),
            ]
        )
    head = ["level", "threshold [mm]", "P10", "P50", "P90", "P(exceeded by the horizon)"]
    unit = "date" if dates else "years after the last survey (MGT)"
    lead = (
        f"<p class='note'>First exceedance of each SR level (Table 6-3 at the line "
        f"speed) over the posterior's {r.get('members')} members, as {unit}; tamping is "
        f"due at {TAMPING_LEVEL}.</p>"
    )
    return "<h2>Forecast</h2>" + lead + table(rows, head)


def _money(r: dict, key: str) -> str:
    v = r.get(key)
    return "-" if v is None else f"{v:,.0f} {r.get('currency')}"


def _first_tamping(r: dict, dates: bool) -> str:
    if r.get("first_tamping_mgt") is None:
        return "none by the horizon"
    if dates:
        return str(r.get("first_tamping_date"))
    return f"{_v(r.get('first_tamping_years'), '{:.3g}')} y ({_v(r.get('first_tamping_mgt'))} MGT)"


def _has_costs(records: list[dict]) -> bool:
    return any(r.get("life") for r in records)


def _cost(r: dict) -> str:
    """A transition's life-cycle cost section (none without a life)."""
    if not r.get("life"):
        return ""
    if r.get("cost_error"):
        return (
            "<h2>Life-cycle cost</h2><div class='warn'><p>Its life cycle failed (the "
            f"forecast stands):</p><pre>{html.escape(str(r['cost_error']))}</pre></div>"
        )
    dates = bool(r.get("opened"))
    rows = [
        ["prices", Cell(str(r.get("costs")), "wrap")],
        ["NPV of tamping alone, posterior median track", Cell(_money(r, "tamping_npv"), "num")],
        ["first tamping", _first_tamping(r, dates)],
        ["tampings by the horizon", Cell(_v(r.get("tampings")), "num")],
    ]
    if r.get("cost_members"):
        rows += [
            [f"NPV {q} over {r['cost_members']} posterior members", Cell(_money(r, k), "num")]
            for q, k in ((q, f"tamping_npv_{q}") for q in ("P10", "P50", "P90"))
        ]
    policy = html.escape(str(r["life"].get("maintenance") or f"tamping at {TAMPING_LEVEL}"))
    lead = (
        f"<p class='note'>Its life from the last survey to the horizon, as <code>lifecycle "
        f"--calibration</code> runs it ({policy}), no construction cost (the track is in "
        "service), each tamping discounted to the last survey.</p>"
    )
    return "<h2>Life-cycle cost</h2>" + lead + table(rows, ["", ""])


def _fit(folder: Path) -> str:
    try:
        s = json.loads((folder / SUMMARY_JSON).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return ""
    f = s.get("fit") or {}
    g = s.get("gamma") or {}
    rows = [
        ["posterior median gamma, mean over the sleepers [mm]", _v(g.get("mean_P50_mm"))],
        ["rms residual [mm]", _v(f.get("rms_residual_mm"))],
        ["points inside the predictive band", _v(f.get("predictive_coverage"), "{:.0%}")],
    ]
    return "<h2>Fit to the surveys</h2>" + table(rows, ["", ""])


def _warnings(r: dict) -> str:
    lines = r.get("not_identified") or []
    if not lines:
        return ""
    items = "".join(f"<li>{html.escape(str(x))}</li>" for x in lines)
    return f"<div class='warn'><p>Not identified by the surveys:</p><ul>{items}</ul></div>"


def write_transition_page(folder: str | Path, record: dict) -> Path:
    """report.html of one transition, in its folder.

    Parameters
    ----------
    folder : the transition's folder (its summary.json and figures are read)
    record : its record (:func:`~tracktransition.studies.line.transition_record`)

    Returns
    -------
    path : the file written
    """
    folder = Path(folder)
    back = f"<p><a href='../../{PAGE}'>the line</a></p>"
    if record.get("status") != "done":
        body = (
            f"<div class='warn'><p>The calibration failed:</p><pre>"
            f"{html.escape(str(record.get('error')))}</pre></div>" + _inputs(record)
        )
    else:
        figs = [
            figure((folder / n).read_bytes(), caption(n))
            for n in (GAMMA_PNG, PREDICTIVE_PNG)
            if (folder / n).is_file()
        ]
        body = (
            _warnings(record)
            + _inputs(record)
            + _forecast(record)
            + _cost(record)
            + _fit(folder)
            + ("<h2>Figures</h2>" + "".join(figs) if figs else "")
        )
    lead = f"A transition of a line, calibrated to its surveys; tracktransition {__version__}"
    target = folder / PAGE
    atomic_write_text(target, page(str(record.get("name")), lead, back + body))
    return target


def _link(r: dict, base: str = "") -> str:
    return f"{base}{TRANSITIONS}/{r['folder']}/{PAGE}"


#: The heading of each ranking's table, and its rank column.
_TITLES = {"tamping": "By tamping date", "risk": "By risk", "cost": "By cost"}


def _cost_cells(r: dict, dates: bool) -> list:
    value = cost_value(r)
    spread = "-"
    if r.get("tamping_npv_P10") is not None:
        spread = f"{r['tamping_npv_P10']:,.0f} - {r['tamping_npv_P90']:,.0f}"
    return [
        Cell("-" if value is None else f"{value:,.0f} {r.get('currency')}", "num"),
        Cell(spread, "num"),
        _first_tamping(r, dates) if r.get("life") and not r.get("cost_error") else "-",
    ]


def _ranking_rows(ranked: list[dict], dates: bool, order: str, costs: bool, base: str):
    others = _others(order, costs)
    rows = []
    for r in ranked:
        rows.append(
            [
                Cell(_v(r.get(f"{order}_rank")), "num"),
                *(Cell(_v(r.get(f"{k}_rank")), "num") for k in others),
                r["name"],
                *(_when(r, TAMPING_LEVEL, q, dates) for q in (10, 50, 90)),
                *(
                    Cell(_v(r.get(f"{n}_p_by_horizon"), "{:.2f}"), "num")
                    for n in SR_THRESHOLD_NAMES
                ),
                *(_cost_cells(r, dates) if costs else []),
                _link(r, base),
            ]
        )
    return rows


def _ranking_table(ranked: list[dict], dates: bool, order: str, costs: bool, base: str) -> str:
    others = _others(order, costs)
    head = [
        f"{order} rank",
        *(f"{k} rank" for k in others),
        "transition",
        *(f"{TAMPING_LEVEL} {q}" for q in ("P10", "P50", "P90")),
        *(f"P({n} by horizon)" for n in SR_THRESHOLD_NAMES),
        *(["tamping NPV (P50)", "NPV P10 - P90", "first tamping"] if costs else []),
        "page",
    ]
    text = table(_ranking_rows(ranked, dates, order, costs, base), head)
    return _linked(text, ranked, base)


def _linked(text: str, records: list[dict], base: str = "") -> str:
    """The page column of a table as links (the table escapes its cells)."""
    for r in records:
        link = html.escape(_link(r, base))
        text = text.replace(f"<td>{link}</td>", f"<td><a href='{link}'>page</a></td>", 1)
    return text


def _failed(ranked: list[dict], base: str = "") -> str:
    bad = [r for r in ranked if r.get("status") != "done"]
    if not bad:
        return ""
    rows = [[r["name"], Cell(str(r.get("error")), "wrap"), _link(r, base)] for r in bad]
    return (
        f"<h2>Failed ({len(bad)})</h2><p class='note'>Recorded with their error; the "
        "others went on. A run again tries them again.</p>"
        + _linked(table(rows, ["transition", "error", "page"]), bad, base)
    )


def _others(order: str, costs: bool) -> list[str]:
    """The rankings other than ``order`` that a table shows."""
    return [k for k in _TITLES if k != order and (costs or k != "cost")]


def line_markdown(ranked: list[dict], horizon: str, rank_by: str = "tamping") -> str:
    """The line's ranking as a Markdown document, the failed ones after.

    Parameters
    ----------
    ranked : the records, ranked
    horizon : the horizon, as text
    rank_by : the ranking it lists them by
    """
    done = in_order([r for r in ranked if r.get("status") == "done"], rank_by)
    dates = bool(done) and ranked_by(done) == "date"
    costs = _has_costs(done)
    second, *rest = _others(rank_by, costs)
    head = [
        "rank",
        f"{second} rank",
        "transition",
        *(f"{TAMPING_LEVEL} P{q}" for q in (10, 50, 90)),
        f"P({TAMPING_LEVEL} by horizon)",
        *(f"{k} rank" for k in rest),
        *(["tamping NPV (P50)", "first tamping"] if costs else []),
    ]
    lines = [
        f"# Line: {len(ranked)} transitions {_TITLES[rank_by].lower()}",
        "",
        f"Tamping due: {TAMPING_LEVEL} first exceeded (P50 ranks); horizon: {horizon}.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + " --- |" * len(head),
    ]
    for r in done:
        cells = [
            _v(r.get(f"{rank_by}_rank")),
            _v(r.get(f"{second}_rank")),
            r["name"],
            *(_when(r, TAMPING_LEVEL, q, dates) for q in (10, 50, 90)),
            _v(r.get(f"{TAMPING_LEVEL}_p_by_horizon"), "{:.2f}"),
            *(_v(r.get(f"{k}_rank")) for k in rest),
            *(_cost_cells(r, dates)[::2] if costs else []),
        ]
        lines.append("| " + " | ".join(str(c).replace("|", "/") for c in cells) + " |")
    bad = [r for r in ranked if r.get("status") != "done"]
    if bad:
        lines += ["", f"Failed ({len(bad)}):", ""]
        lines += [f"- {r['name']}: {r.get('error')}" for r in bad]
    return "\n".join(lines) + "\n"


def _explained(by: str, horizon: str, costs: bool) -> str:
    text = (
        f"<p class='note'>Tamping is due when the largest SR value first exceeds "
        f"{TAMPING_LEVEL} (Table 6-3 at each line speed). Ranked by the P50 of that "
        f"first exceedance ({by}), earliest first, a P50 beyond the horizon after "
        f"those within it; risk: P({TAMPING_LEVEL} exceeded by the horizon, {horizon}),"
        " highest first"
    )
    if costs:
        text += (
            "; cost: the net present value of tamping alone from the last survey to the "
            "horizon on the calibrated track (the P50 over the cost members where they "
            "ran, else the posterior median track's), highest first"
        )
    return text + ".</p>"


def write_line_report(
    out: str | Path,
    ranked: list[dict],
    horizon: str,
    rank_by: str = "tamping",
    target: str | Path | None = None,
) -> Path:
    """report.html of the line (the rankings, the figure, the failed transitions), and
    its ranking as Markdown (line.md).

    Parameters
    ----------
    out : the line run's folder (its ranking.png is inlined)
    ranked : the records, ranked (:func:`~tracktransition.studies.line.rank`)
    horizon : the horizon, as text
    rank_by : the ranking shown first (and line.md's)
    target : the page to write instead (its links to the transitions' pages lead
        into ``out``), and line.md not written; None: ``out/report.html`` and
        ``out/line.md``

    Returns
    -------
    path : the page written
    """
    out = Path(out)
    page_at = Path(target) if target is not None else out / PAGE
    base = os.path.relpath(out, page_at.parent).replace(os.sep, "/") + "/"
    base = "" if base == "./" else base
    done = [r for r in ranked if r.get("status") == "done"]
    by = ranked_by(done) if done else "date"
    dates = by == "date"
    costs = _has_costs(done)
    body = _explained(by, horizon, costs)
    shown = [rank_by, *_others(rank_by, costs)]
    for k, what in enumerate(shown):
        body += f"<h2>{_TITLES[what]}</h2>"
        body += _ranking_table(in_order(done, what), dates, what, costs, base)
        if k == 0 and (out / RANKING_PNG).is_file():
            body += figure((out / RANKING_PNG).read_bytes(), caption(RANKING_PNG))
    body += _failed(ranked, base)
    lead = (
        f"{len(ranked)} transitions of a line, each calibrated to its level surveys "
        f"({len(done)} done); tracktransition {__version__}"
    )
    title = "Line: transitions by tamping date, risk" + (" and cost" if costs else "")
    atomic_write_text(page_at, page(title, lead, body))
    if target is None:
        atomic_write_text(out / MARKDOWN, line_markdown(ranked, horizon, rank_by))
    return page_at
