"""Figures of a study from its ``study.nc``: histories against traffic, the minimum
length against speed beside Table 6-10 and DIN EN 16432-2, or the dynamic factor per
case."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..evaluation.summaries import LongTermSummary, label
from ..studies.reference import TABLE_6_10_MIN_LENGTH_M
from .figure import pyplot

__all__ = ["study_figures"]


def _histories(ds, names, plt):
    out = []
    for var, key in (
        ("history_max_settlement_mm", "max_settlement_mm"),
        ("history_max_gap_mm", "max_gap_mm"),
        ("history_max_sr_mm", "max_sr_mm"),
        ("history_dynamic_factor_percent", "dynamic_factor_percent"),
    ):
        fig, ax = plt.subplots(figsize=(9, 4))
        for i, n in enumerate(names):
            ax.plot(ds["history_axle_loads"].values[i] / 1e6, ds[var].values[i], label=n)
        text = label(LongTermSummary, key)
        ax.set(xlabel="axle loads [million]", ylabel=text)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        out.append((fig, f"{text} of each case (legend) against traffic [million axle loads],"
                         " one point per train run."))  # fmt: skip
    return out


def _minimum_length(ds, plt):
    fig, ax = plt.subplots(figsize=(7, 4))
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
    ax.legend(fontsize=7)
    fig.tight_layout()
    cap = (
        "Minimum transition length [m] against speed [km/h] for each settlement difference"
        " dH and ramp (solid: in the ballast, dotted: in the rail), beside Table 6-10 of the"
        " dissertation (crosses) and DIN EN 16432-2's L = 0.5 V (black dashed)."
    )
    return [(fig, cap)]


def _lifecycle(ds, names, plt):
    """Life-cycle cost per case, ranked: construction and discounted maintenance."""
    npv = ds["npv"].values
    order = [i for i in np.argsort(npv) if np.isfinite(npv[i])][::-1]
    if not order:
        return []
    build = ds["construction_cost"].values[order]
    maint = ds["maintenance_cost_discounted"].values[order]
    labels = [names[i] for i in order]
    fig, ax = plt.subplots(figsize=(9, 0.35 * len(order) + 1.6))
    ax.barh(labels, build, label="construction")
    ax.barh(labels, maint, left=build, label="maintenance (discounted)")
    for y, (b, m, n) in enumerate(zip(build, maint, ds["interventions"].values[order])):
        ax.text(b + m, y, f" {b + m:,.0f} ({n:.0f} tampings)", va="center", fontsize=7)
    ax.set(xlabel="life-cycle cost, net present value")
    ax.legend(fontsize=8, loc="lower right")
    ax.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    return [
        (
            fig,
            "The life-cycle cost per case (net present value): construction and discounted"
            " maintenance stacked, the number of tampings beside; the cheapest at the top.",
        )
    ]


def study_figures(path: Path) -> list[tuple[object, str]]:
    """(figure, caption) pairs for a study; close the figures after use.

    Parameters
    ----------
    path : the study's ``study.nc``

    Returns
    -------
    figures : (matplotlib figure, caption) pairs: histories against traffic, the
        minimum length against speed, or the dynamic factor per case
    """
    import xarray as xr  # heavy: imported when a study is drawn

    plt = pyplot()
    out = []
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        names = [str(c) for c in ds["case"].values]
        if "history_axle_loads" in ds:
            out += _histories(ds, names, plt)
        if "npv" in ds:
            out += _lifecycle(ds, names, plt)
        if "minimum_length_m" in ds:
            out += _minimum_length(ds, plt)
        elif "dynamic_factor_percent" in ds and "history_axle_loads" not in ds:
            fig, ax = plt.subplots(figsize=(9, 0.3 * len(names) + 1.5))
            ax.barh(names, ds["dynamic_factor_percent"].values)
            ax.set(xlabel="dynamic factor [%]")
            ax.tick_params(axis="y", labelsize=7)
            fig.tight_layout()
            out.append(
                (
                    fig,
                    "Dynamic factor [%] (largest wheel-rail force above the static"
                    " wheel load) of each case.",
                )
            )
    return out
