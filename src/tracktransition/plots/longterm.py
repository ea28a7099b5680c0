"""Figures of a long-term run, like Figs. 6-3, 6-4 and 6-6 to 6-9."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..longterm.loop import LongTermResult
from ..units import AXLE_LOAD_TONNES
from .figure import pyplot as _plt
from .figure import save

__all__ = ["plot_longterm"]


def plot_longterm(res: LongTermResult, out: Path) -> list[Path]:
    """Figures of a long-term run, like Figs. 6-3, 6-4 and 6-6 to 6-9.

    Settlement profiles at four stages of the traffic, the final gap, loaded level,
    chord measurement and wheel-rail force profiles, and the largest SR value against
    traffic with the thresholds of Table 6-3.

    Parameters
    ----------
    res : the result of the long-term loop
    out : output folder

    Returns
    -------
    files : the paths of the PNG files written
    """
    plt = _plt()
    out = Path(out)
    seat = res.seat_number
    files = []

    def keep(fig, name):
        files.append(save(fig, out / name))

    fig, ax = plt.subplots(figsize=(9, 3.8))
    t = np.asarray(res.traffic)
    for target in (0.1, 0.25, 0.5, 1.0):
        k = int(np.searchsorted(t, target * t[-1]))
        k = min(k, len(t) - 1)
        ax.plot(
            seat, np.asarray(res.settlement[k]) * 1e3, lw=1, label=f"{t[k] / 1e6:.2f} M axle loads"
        )
    ax.invert_yaxis()
    ax.set(xlabel="rail seat [-]", ylabel="ballast settlement [mm]", title=res.case)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    keep(fig, "settlement.png")
    for name, values, label in (
        ("gap.png", np.asarray(res.gap[-1]) * 1e3, "under-sleeper gap [mm]"),
        (
            "loaded_level.png",
            np.asarray(res.level[-1]) * 1e3,
            "loaded longitudinal level [mm] (down +)",
        ),
        ("versine.png", np.asarray(res.versine[-1]) * 1e3, "chord measurement m(x) [mm]"),
        ("wrc_force.png", np.asarray(res.force[-1]) / 1e3, "largest wheel-rail force [kN]"),
    ):
        fig, ax = plt.subplots(figsize=(9, 3.4))
        ax.plot(seat, values, lw=1)
        if name == "loaded_level.png":
            ax.invert_yaxis()
        ax.set(
            xlabel="rail seat [-]",
            ylabel=label,
            title=f"{res.case} after {t[-1] / 1e6:.2f} M axle loads",
        )
        ax.grid(alpha=0.3)
        keep(fig, name)
    fig, ax = plt.subplots(figsize=(6, 4))
    tt = np.maximum(t, 1.0)
    ax.semilogx(tt, np.asarray(res.max_sr) * 1e3, marker=".", lw=1)
    for k, v in res.thresholds.items():
        ax.axhline(v * 1e3, ls="--", lw=0.8, color="0.4")
        ax.text(tt[0], v * 1e3, k, fontsize=8, va="bottom")
    ax.set(
        xlabel="axle loads [-]",
        ylabel="largest SR value [mm]",
        title=f"{res.case} ({t[-1] * AXLE_LOAD_TONNES / 1e6:.0f} MGT)",
    )
    ax.grid(alpha=0.3, which="both")
    keep(fig, "sr_development.png")
    return files
