"""The ranking of a line's transitions as one figure: when each first needs tamping
(SR_A's first exceedance, P10-P90 and P50) beside its risk within the horizon."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

from ..io.names import RANKING_PNG
from ..studies.line import TAMPING_LEVEL, ranked_by
from .figure import pyplot, save

__all__ = ["ranking_figure", "plot_line", "MAX_ROWS"]

#: Most transitions one figure shows (the first by tamping rank); the tables list all.
MAX_ROWS = 40


def _x(r: dict, q: int, dates: bool):
    """A record's P``q`` on the figure's scale (None: beyond the horizon)."""
    if dates:
        d = r.get(f"{TAMPING_LEVEL}_P{q}_date")
        return None if d is None else dt.date.fromisoformat(d).toordinal()
    return r.get(f"{TAMPING_LEVEL}_P{q}_years")


def _horizon_x(r: dict, dates: bool):
    if dates:
        return dt.date.fromisoformat(r["horizon_date"]).toordinal()
    return (r["horizon_mgt"] - r["last_survey_mgt"]) / r["traffic_rate_mgt_per_year"]


def _draw_row(ax, y: int, r: dict, dates: bool) -> None:
    """One transition: P10-P90 line, P50 dot, '>' at the horizon for what is beyond."""
    h = _horizon_x(r, dates)
    lo, mid, hi = (_x(r, q, dates) for q in (10, 50, 90))
    if lo is not None:
        ax.plot(
            [lo, h if hi is None else hi],
            [y, y],
            color="C0",
            lw=2.5,
            alpha=0.6,
        )
    if mid is not None:
        ax.plot([mid], [y], "o", color="C0", ms=6)
    else:
        ax.plot([h], [y], ">", color="C3", ms=7)
    ax.plot([h], [y], "|", color="0.3", ms=12, mew=1.5)


def _key(plt) -> list:
    """The legend's entries, every kind whether drawn or not."""
    line = plt.matplotlib.lines.Line2D
    return [
        line([], [], color="C0", lw=2.5, alpha=0.6, label="P10 - P90"),
        line([], [], marker="o", ls="", color="C0", ms=6, label="P50 (the ranking)"),
        line([], [], marker=">", ls="", color="C3", ms=7, label="P50 beyond the horizon"),
        line([], [], marker="|", ls="", color="0.3", ms=12, mew=1.5, label="horizon"),
    ]


def ranking_figure(ranked: list[dict]):
    """The ranking: SR_A's first exceedance of each transition beside P(SR_A by the horizon).

    Parameters
    ----------
    ranked : the records by tamping rank (failed ones are not drawn)

    Returns
    -------
    figure : the matplotlib figure
    """
    plt = pyplot()
    done = [r for r in ranked if r.get("status") == "done"][:MAX_ROWS]
    n_done = sum(r.get("status") == "done" for r in ranked)
    dates = ranked_by(done) == "date"
    height = 2.2 + 0.32 * max(len(done), 1)
    fig, (ax, bx) = plt.subplots(
        1,
        2,
        figsize=(10, height),
        sharey=True,
        gridspec_kw={"width_ratios": (3, 1)},
        layout="constrained",
    )
    for k, r in enumerate(done):
        _draw_row(ax, k, r, dates)
        bx.barh(k, r.get(f"{TAMPING_LEVEL}_p_by_horizon") or 0.0, color="C1", height=0.6)
    ax.set_yticks(range(len(done)), [f"{r['tamping_rank']}. {r['name']}" for r in done])
    ax.set_ylim(len(done) - 0.5, -0.5)  # rank 1 on top
    ax.set_xlabel("date" if dates else "years after the last survey")
    if dates:
        ax.xaxis.set_major_formatter(
            plt.FuncFormatter(lambda v, _: dt.date.fromordinal(max(1, int(v))).isoformat()[:7])
        )
        ax.tick_params(axis="x", labelrotation=30)
    ax.set_title(f"{TAMPING_LEVEL} first exceeded (tamping due)", fontsize=10)
    bx.set_xlim(0, 1)
    bx.set_xlabel(f"P({TAMPING_LEVEL} by the horizon)")
    bx.set_title("risk", fontsize=10)
    for a in (ax, bx):
        a.grid(axis="x", alpha=0.3)
    shown = f"the first {len(done)} of {n_done}" if n_done > len(done) else f"{n_done}"
    fig.suptitle(f"Transitions by tamping date ({shown} calibrated)", fontsize=11)
    # the key below the axes and their labels (constrained layout makes room)
    fig.legend(handles=_key(plt), loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    return fig


def plot_line(ranked: list[dict], out: str | Path) -> list[Path]:
    """Write ranking.png into ``out``.

    Parameters
    ----------
    ranked : the records by tamping rank
    out : output folder

    Returns
    -------
    files : the paths written (none without a calibrated transition)
    """
    if not any(r.get("status") == "done" for r in ranked):
        return []
    return [save(ranking_figure(ranked), Path(out) / RANKING_PNG)]
