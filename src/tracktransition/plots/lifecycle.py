"""Figures of a life-cycle run: SR and settlement through the maintenance, the cost."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..lcc.run import LifecycleResult
from ..units import AXLE_LOAD_TONNES
from .figure import pyplot as _plt
from .figure import save

__all__ = ["plot_lifecycle"]


def plot_lifecycle(lc: LifecycleResult, out: Path) -> list[Path]:
    """The largest SR value and settlement against traffic and years, the tampings
    marked, and the cumulative discounted cost.

    Parameters
    ----------
    lc : the life-cycle result
    out : output folder

    Returns
    -------
    files : the paths of the PNG files written
    """
    plt = _plt()
    out = Path(out)
    res = lc.longterm
    mgt = np.asarray(res.traffic) * AXLE_LOAD_TONNES / 1e6
    files = []
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(mgt, np.asarray(res.max_sr) * 1e3, "-", lw=1.2)
    for name, thr in res.thresholds.items():
        axes[0].axhline(thr * 1e3, ls=":", lw=0.8, color="grey")
        axes[0].text(mgt[-1], thr * 1e3, f" {name}", va="center", fontsize=7)
    axes[0].set_ylabel("largest SR [mm]")
    axes[1].plot(mgt, np.asarray(res.max_settlement) * 1e3, "-", lw=1.2)
    axes[1].set_ylabel("largest settlement [mm]")
    axes[1].set_xlabel("traffic [MGT]")
    for e in res.events:
        for ax in axes:
            ax.axvline(e.axle_loads * AXLE_LOAD_TONNES / 1e6, color="tab:red", lw=0.6, alpha=0.6)
    top = axes[0].secondary_xaxis(
        "top",
        functions=(lambda m: m * 1e6 / AXLE_LOAD_TONNES / lc.options.rate,
                   lambda y: y * lc.options.rate * AXLE_LOAD_TONNES / 1e6),
    )  # fmt: skip
    top.set_xlabel("years")
    axes[0].set_title(f"{res.case}: {len(res.events)} tampings (red) in {lc.options.years:g} years")
    files.append(save(fig, out / "lifecycle_sr.png"))
    if lc.cost is not None:
        fig, ax = plt.subplots(figsize=(8, 4))
        years = np.arange(len(lc.cost.by_year) + 1)
        ax.step(years, np.concatenate([[0.0], np.cumsum(lc.cost.by_year)]), where="post")
        ax.set_xlabel("year")
        ax.set_ylabel(f"cumulative discounted cost [{lc.cost.currency}]")
        ax.set_title(f"{res.case}: NPV {lc.cost.npv:,.0f} {lc.cost.currency}")
        files.append(save(fig, out / "lifecycle_cost.png"))
    return files
