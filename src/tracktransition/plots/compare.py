"""The figure of a comparison of result folders: their curves overlaid, one colour each,
the legend below the axes (never over them)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.names import COMPARE_PNG
from .figure import pyplot as _plt
from .figure import save

__all__ = ["plot_comparison"]


def _styles(n: int) -> list[dict]:
    """A colour of its own per folder (and a dash pattern beyond 10 of them), so that a
    folder keeps its colour in every panel."""
    dashes = ("-", "--", ":", "-.")
    return [{"color": f"C{i % 10}", "ls": dashes[(i // 10) % 4], "lw": 1.2} for i in range(n)]


def _legend(fig, axes, n: int) -> None:
    """One legend for the figure, below the axes (constrained layout makes room)."""
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(
        handles, labels, loc="outside lower center", ncol=min(n, 3), fontsize=8, frameon=False
    )


def _longterm(curves: dict, thresholds: dict | None):
    fig = _plt().figure(figsize=(10, 7.4), layout="constrained")
    grid = fig.add_gridspec(2, 2)
    along = fig.add_subplot(grid[0, :])
    diff, sr = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    for (label, c), style in zip(curves.items(), _styles(len(curves))):
        along.plot(c["x"], np.asarray(c["settlement"]) * 1e3, label=label, **style)
        if "differential_settlement" in c:  # not in the files of older versions
            diff.plot(c["mgt"], np.asarray(c["differential_settlement"]) * 1e3, marker=".", **style)
        sr.plot(c["mgt"], np.asarray(c["max_sr"]) * 1e3, marker=".", **style)
    along.invert_yaxis()
    along.set(
        xlabel="x [m]",
        ylabel="ballast settlement [mm]",
        title="ballast settlement after the traffic",
    )
    diff.set(
        xlabel="traffic [MGT]",
        ylabel="differential settlement [mm]",
        title="across the transition",
        xlim=(0, None),
    )
    for name, value in (thresholds or {}).items():
        sr.axhline(value * 1e3, ls="--", lw=0.8, color="0.4")
        sr.text(0, value * 1e3, f" {name}", fontsize=8, va="bottom", color="0.3")
    sr.set(
        xlabel="traffic [MGT]",
        ylabel="largest SR value [mm]",
        title="track geometry (SR) against traffic",
        xlim=(0, None),
        ylim=(0, None),
    )
    return fig, [along, diff, sr]


def _single(curves: dict, key: str, factor: float, ylabel: str, title: str, down: bool):
    fig, ax = _plt().subplots(figsize=(10, 4.4), layout="constrained")
    for (label, c), style in zip(curves.items(), _styles(len(curves))):
        ax.plot(c["x"], np.asarray(c[key]) * factor, label=label, **style | {"lw": 1})
    if down:
        ax.invert_yaxis()
    ax.set(xlabel="x [m]", ylabel=ylabel, title=title)
    return fig, [ax]


def plot_comparison(
    kind: str, curves: dict[str, dict], out: Path, thresholds: dict | None = None
) -> Path | None:
    """Overlay the curves of several result folders in compare.png.

    Long-term and life-cycle runs: the ballast settlement along the track after the
    traffic, the differential settlement across the transition and the largest SR
    value against traffic [MGT] (with the SR thresholds); train runs: the leading
    wheelset's wheel-rail force along the track; static analyses: the deflection.

    Parameters
    ----------
    kind : the folders' kind ("longterm", "lifecycle", "pass", "static")
    curves : label to the folder's curves (:func:`~tracktransition.io.readback.read_curves`)
    out : output folder
    thresholds : SR thresholds to draw [m], by name; None: none

    Returns
    -------
    path : the PNG written; None for a kind without curves
    """
    if kind in ("longterm", "lifecycle"):
        fig, axes = _longterm(curves, thresholds)
    elif kind == "pass":
        fig, axes = _single(
            curves,
            "force",
            1e-3,
            "wheel-rail force [kN]",
            "wheel-rail force of the leading wheelset",
            False,
        )
    elif kind == "static":
        fig, axes = _single(
            curves,
            "deflection",
            1e3,
            "rail deflection [mm]",
            "static deflection under the point load",
            True,
        )
    else:
        return None
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.title.set_fontsize(10)
    _legend(fig, axes, len(curves))
    return save(fig, Path(out) / COMPARE_PNG)  # keeps the constrained layout
