"""Figures of a study from its ``study.nc``, readable for any number of cases: the key
figures per case as bars (ranked best first, coloured pass/fail against the limits,
the SR thresholds drawn), the histories against traffic of a few cases only (the best,
the worst, the reference), the life-cycle cost per case, and the minimum length
against speed beside Table 6-10 and DIN EN 16432-2.

Cases are named by short keys (C1, C2, ... in the study's order, as the report's key
table lists them); legends sit outside the axes.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np

from ..evaluation.limits import (
    DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE,
    SR_THRESHOLD_NAMES,
    sr_thresholds,
)
from ..evaluation.summaries import LongTermSummary, label
from ..studies.ranking import Ranking, case_keys, rank_cases, shown_cases
from ..studies.reference import TABLE_6_10_MIN_LENGTH_M
from ..units import AXLE_LOAD_TONNES
from .figure import pyplot
from .labels import field_label

__all__ = ["study_figures", "KEY_FIGURE_BARS", "PASS_COLOURS"]

#: Study columns that are no key figure to draw as bars: bookkeeping, traffic at a
#: threshold (empty where never reached), and figures with a figure of their own.
_NOT_BARS = {
    "axle_loads",
    "reevaluations",
    "evaluations",
    "wall_s",
    "unsupported_sleepers",
    "cv_percent",
    "dynamic_loss_factor_percent",
    "min_wrc_force_kN",
    "mean_wrc_force_kN",
    "SR_A_exceeded_at_axle_loads",
    "SR_100_exceeded_at_axle_loads",
    "SR_lim_exceeded_at_axle_loads",
    "settlement_difference_mm",
    "minimum_length_m",
    "din_en_16432_2_m",
    "interventions",
    "mean_interval_years",
    "construction_cost",
    "maintenance_cost_discounted",
    "npv",
}
#: Key figures in one bar figure (more go to a second one).
KEY_FIGURE_BARS = 4
#: Bar colours: within every limit, past SR_A, past SR_100, past SR_lim (or past the
#: DIN EN 16432-2 rule), and no limit to judge by.
PASS_COLOURS = {
    "pass": "#3a8a3a",
    "SR_A": "#e3b505",
    "SR_100": "#e07b00",
    "fail": "#b3141b",
    "none": "#4a78a8",
}
_HISTORIES = (
    ("history_max_sr_mm", "max_sr_mm"),
    ("history_max_settlement_mm", "max_settlement_mm"),
    ("history_max_gap_mm", "max_gap_mm"),
    ("history_dynamic_factor_percent", "dynamic_factor_percent"),
)


def _wrapped(text: str, width: int = 26) -> str:
    return "\n".join(textwrap.wrap(text, width))


def _sr_class(sr: float, thr: dict) -> str:
    if sr > thr["SR_lim"] * 1e3:
        return "fail"
    if sr > thr["SR_100"] * 1e3:
        return "SR_100"
    return "SR_A" if sr > thr["SR_A"] * 1e3 else "pass"


def _bar_columns(ds, ranking: Ranking) -> list[str]:
    cols = [
        str(k)
        for k, v in ds.data_vars.items()
        if v.dims == ("case",)
        and k not in _NOT_BARS
        and v.dtype.kind == "f"
        and np.isfinite(v.values).any()
    ]
    if ranking.criterion in cols:
        cols.remove(ranking.criterion)
        cols.insert(0, ranking.criterion)
    return cols


def _thresholds_drawn(ax, speeds: np.ndarray, y: np.ndarray) -> list[tuple]:
    """The SR thresholds: lines where every case has one speed, else a tick per bar at
    its own; returns (handle, text) for the legend."""
    uniq = np.unique(speeds)
    out: list = []
    for j, name in enumerate(SR_THRESHOLD_NAMES):
        colour = list(PASS_COLOURS.values())[j + 1]
        if len(uniq) == 1:
            v = sr_thresholds(float(uniq[0]) / 3.6)[name] * 1e3
            out.append((ax.axvline(v, color=colour, ls="--", lw=1.2), f"{name} = {v:g} mm"))
        else:
            each = [sr_thresholds(float(s) / 3.6)[name] * 1e3 for s in speeds]
            (h,) = ax.plot(each, y, "|", color=colour, ms=9, mew=1.5)
            out.append((h, f"{name} at the case's speed"))
    return out


def _bar_panel(ax, ds, col: str, order: list[int], speeds) -> tuple[set[str], list]:
    """One key figure per case, ranked; returns the colour classes used and the limit
    lines drawn, (handle, text) for the legend."""
    vals = ds[col].values[order]
    y = np.arange(len(order))
    lines = []
    if col == "max_sr_mm":
        cls = [
            "none" if not math.isfinite(v) else _sr_class(v, sr_thresholds(s / 3.6))
            for v, s in zip(vals, speeds)
        ]
    elif col == "max_adjacent_deflection_difference_mm":
        din = DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE * 1e3
        cls = [
            "none" if not math.isfinite(v) else ("pass" if v <= din + 1e-9 else "fail")
            for v in vals
        ]
        lines = [(ax.axvline(din, color="k", ls="--", lw=1.2), f"DIN EN 16432-2: {din:g} mm")]
    else:
        cls = ["none"] * len(vals)
    ax.barh(y, np.nan_to_num(vals), color=[PASS_COLOURS[c] for c in cls], height=0.7)
    for yi, v in zip(y, vals):
        if not math.isfinite(v):
            ax.text(0, yi, " failed", va="center", fontsize=7, color="0.4")
    if col == "max_sr_mm":
        lines = _thresholds_drawn(ax, speeds, y)
    ax.set_title(_wrapped(field_label(col)), fontsize=9)
    ax.grid(axis="x", alpha=0.3)
    ax.tick_params(axis="x", labelsize=8)
    return {c for c in cls if c != "none"}, lines


def _key_figure_bars(ds, ranking: Ranking, keys: list[str], plt) -> list:
    cols = _bar_columns(ds, ranking)
    order = list(ranking.order)
    speeds = ds["speed_kmh"].values[order].astype(float)
    out = []
    for start in range(0, len(cols), KEY_FIGURE_BARS):
        part = cols[start : start + KEY_FIGURE_BARS]
        fig, axes = plt.subplots(
            1,
            len(part),
            sharey=True,
            squeeze=False,
            layout="constrained",
            figsize=(1.0 + 2.6 * len(part), 0.21 * len(order) + 1.9),
        )
        used: set = set()
        lines: list = []
        for ax, col in zip(axes[0], part):
            u, ln = _bar_panel(ax, ds, col, order, speeds)
            used, lines = used | u, lines + ln
        ax0 = axes[0, 0]
        ax0.set_yticks(np.arange(len(order)), [keys[i] for i in order], fontsize=8)
        ax0.set_ylim(len(order) - 0.5, -0.5)  # the best at the top
        ax0.set_ylabel("case, best first")
        _legend(fig, used, lines, din="max_adjacent_deflection_difference_mm" in part)
        out.append((fig, _bars_caption(ranking, part, used)))
    return out


def _legend(fig, used: set[str], lines: list, din: bool) -> None:
    """The colour classes and the limit lines, below the panels."""
    words = {
        "pass": "within every limit",
        "SR_A": "largest SR value past SR_A",
        "SR_100": "past SR_100",
        "fail": "past SR_lim" + (" or DIN EN 16432-2" if din else ""),
    }
    shown = [c for c in words if c in used]
    handles = [pyplot().Rectangle((0, 0), 1, 1, color=PASS_COLOURS[c]) for c in shown]
    handles += [h for h, _ in lines]
    texts = [words[c] for c in shown] + [s for _, s in lines]
    if handles:
        fig.legend(handles, texts, loc="outside lower center", ncol=4, fontsize=8, frameon=False)


def _bars_caption(ranking: Ranking, cols: list[str], used: set[str]) -> str:
    by = f"ranked by {field_label(ranking.criterion)}, " if ranking.criterion else ""
    text = (
        f"Key figures per case ({by}best at the top; case keys as in the key table): "
        + "; ".join(field_label(c) for c in cols)
        + "."
    )
    if "max_sr_mm" in cols:
        text += (
            " Bars of the largest SR value coloured by the Table 6-3 threshold they pass"
            " (green: below SR_A); dashed: the thresholds at the line speed."
        )
    if "max_adjacent_deflection_difference_mm" in cols:
        text += " Dashed red: the 0.5 mm rule of DIN EN 16432-2."
    return text


def _histories(ds, ranking: Ranking, keys: list[str], plt) -> list:
    names = [str(c) for c in ds["case"].values]
    shown = shown_cases(ranking, [str(d) for d in ds["design"].values])
    if not shown:
        return []
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), layout="constrained", sharex=True)
    mgt = ds["history_axle_loads"].values * AXLE_LOAD_TONNES / 1e6
    for ax, (var, key) in zip(axes.flat, _HISTORIES):
        for k, (i, role) in enumerate(shown.items()):
            ax.plot(
                mgt[i],
                ds[var].values[i],
                "-",
                marker=".",
                ms=3,
                color=f"C{k}",
                label=f"{keys[i]} ({role}): {names[i]}",
            )
        ax.set_ylabel(_wrapped(label(LongTermSummary, key), 32))
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("traffic [MGT]")
    speeds = {float(ds["speed_kmh"].values[i]) for i in shown}
    if len(speeds) == 1:
        for name, v in sr_thresholds(speeds.pop() / 3.6).items():
            axes[0, 0].axhline(v * 1e3, color="0.35", ls=":", lw=1)
            axes[0, 0].annotate(
                name,
                (1.0, v * 1e3),
                xycoords=("axes fraction", "data"),
                xytext=(2, 0),
                textcoords="offset points",
                va="center",
                fontsize=7,
                color="0.35",
            )
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    cap = (
        f"Histories against traffic [MGT] of {len(shown)} of the {len(names)} cases "
        "(legend: key, role, name), one point per train run: the largest SR value "
        "(dotted: the Table 6-3 thresholds), settlement, gap and the dynamic factor."
    )
    return [(fig, cap)]


def _minimum_length(ds, plt):
    fig, ax = plt.subplots(figsize=(10, 4.5), layout="constrained")
    sp = ds["speed_kmh"].values
    dh = ds["settlement_difference_mm"].values
    ramp = ds["ramp"].values if "ramp" in ds.coords else np.full(sp.shape, "ballast")
    for j, h in enumerate(np.unique(dh)):
        for r, style in (("ballast", "o-"), ("rail", "s:")):
            m = (dh == h) & (ramp == r)
            if not m.any():
                continue
            o = np.argsort(sp[m])
            ax.plot(
                sp[m][o],
                ds["minimum_length_m"].values[m][o],
                style,
                color=f"C{j}",
                label=f"dH = {h:g} mm, ramp in the {r}",
            )
        ref = sorted((s_, v) for (s_, h_), v in TABLE_6_10_MIN_LENGTH_M.items() if h_ == round(h))
        if ref:
            ax.plot(
                *zip(*ref),
                "x--",
                color=f"C{j}",
                alpha=0.6,
                label=f"dH = {h:g} mm, dissertation (Table 6-10)",
            )
    o = np.argsort(sp)
    ax.plot(sp[o], ds["din_en_16432_2_m"].values[o], "k--", label="DIN EN 16432-2: 0.5 V")
    ax.set(xlabel="speed [km/h]", ylabel="minimum length [m]")
    ax.grid(alpha=0.3)
    fig.legend(loc="outside right upper", fontsize=7, frameon=False)
    cap = (
        "Minimum transition length [m] against speed [km/h] for each settlement difference"
        " dH and ramp (solid: in the ballast, dotted: in the rail), beside Table 6-10 of the"
        " dissertation (crosses) and DIN EN 16432-2's L = 0.5 V (black dashed)."
    )
    return [(fig, cap)]


def _lifecycle(ds, ranking: Ranking, keys: list[str], plt):
    """Life-cycle cost per case, ranked: construction and discounted maintenance."""
    npv = ds["npv"].values
    order = [i for i in ranking.order if np.isfinite(npv[i])]
    if not order:
        return []
    build = ds["construction_cost"].values[order]
    maint = ds["maintenance_cost_discounted"].values[order]
    fig, ax = plt.subplots(figsize=(10, 0.3 * len(order) + 1.8), layout="constrained")
    y = np.arange(len(order))
    ax.barh(y, build, color="C0", label="construction")
    ax.barh(y, maint, left=build, color="C1", label="maintenance (discounted)")
    for yi, b, m, n in zip(y, build, maint, ds["interventions"].values[order]):
        ax.text(b + m, yi, f" {b + m:,.0f} ({n:.0f} tampings)", va="center", fontsize=7)
    ax.set_yticks(y, [keys[i] for i in order], fontsize=8)
    ax.set_ylim(len(order) - 0.5, -0.5)
    ax.margins(x=0.25)
    ax.set(xlabel="life-cycle cost, net present value", ylabel="case, cheapest first")
    fig.legend(loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    cap = (
        "The life-cycle cost per case (net present value; case keys as in the key table):"
        " construction and discounted maintenance stacked, the number of tampings beside;"
        " the cheapest at the top."
    )
    return [(fig, cap)]


def study_figures(path: Path, ranking: Ranking | None = None) -> list[tuple[object, str]]:
    """(figure, caption) pairs for a study; close the figures after use.

    Parameters
    ----------
    path : the study's ``study.nc``
    ranking : the cases' order, best first; None: :func:`~..studies.ranking.rank_cases`
        of the study's key figures

    Returns
    -------
    figures : (matplotlib figure, caption) pairs: the key figures per case as bars,
        histories against traffic of a few cases, the life-cycle cost per case, the
        minimum length against speed
    """
    import xarray as xr  # heavy: imported when a study is drawn

    plt = pyplot()
    out = []
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        keys = case_keys(ds.sizes["case"])
        if ranking is None:
            columns = {str(k): ds[k].values for k in ds.data_vars if ds[k].dims == ("case",)}
            ranking = rank_cases(columns)
        if "minimum_length_m" in ds:
            return _minimum_length(ds, plt)
        out += _key_figure_bars(ds, ranking, keys, plt)
        if "npv" in ds:
            out += _lifecycle(ds, ranking, keys, plt)
        if "history_axle_loads" in ds:
            out += _histories(ds, ranking, keys, plt)
    return out
