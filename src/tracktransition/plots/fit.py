"""A settlement law fitted to a settlement test: the fit over the data, and the residuals."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..settlement.fit import LawFit
from .figure import pyplot, save

__all__ = ["fit_figure", "plot_fit"]


def _title(fit: LawFit) -> str:
    phases = ", then ".join(
        f"{p.cycles:,.0f} cycles at {p.force / 1e3:.3g} kN" for p in fit.test.phases
    )
    return f"{fit.test.name}: {fit.law_name} law, free {', '.join(fit.free)}\n{phases}"


def fit_figure(fit: LawFit, grid: np.ndarray, model: np.ndarray, band=None):
    """The figure of a fit: settlement and fitted law above, residuals below.

    Parameters
    ----------
    fit : the fit
    grid : cycles of the fitted curves [-]
    model : the fitted law of each curve on ``grid``, (curves, grid) [m]
    band : the posterior credible band on ``grid``, (curves, 2, grid) [m]; None: none

    Returns
    -------
    figure : the matplotlib figure, laid out, the legend right of the axes
    """
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(
        2, 1, sharex=True, figsize=(8.5, 6), gridspec_kw={"height_ratios": (3, 1.3)}
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, c in enumerate(fit.curves):
        col = colours[k % len(colours)]
        if band is not None:
            top.fill_between(
                grid / 1e6, band[k][0] * 1e3, band[k][1] * 1e3, color=col, alpha=0.2, lw=0
            )
        top.plot(grid / 1e6, model[k] * 1e3, color=col, lw=1.2)
        top.plot(c.cycles / 1e6, c.measured * 1e3, "o", ms=3.5, color=col, label=c.curve)
        bottom.plot(c.cycles / 1e6, c.residual * 1e3, "o", ms=3, color=col)
    for end in fit.test.phase_ends[:-1]:
        for ax in (top, bottom):
            ax.axvline(end / 1e6, color="0.5", ls="--", lw=0.8)
    top.plot([], [], color="0.2", lw=1.2, label="fitted law")
    if band is not None:
        top.fill_between(
            [],
            [],
            [],
            color="0.2",
            alpha=0.2,
            lw=0,
            label=f"{100 * fit.curves[0].level:.0f} % credible band",
        )
    top.plot([], [], color="0.5", ls="--", lw=0.8, label="change of load")
    bottom.axhline(0.0, color="0.2", lw=0.8)
    top.set(ylabel="settlement [mm]", title=_title(fit))
    bottom.set(xlabel="load cycles [million]", ylabel="fitted - measured [mm]")
    top.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_fit(fit: LawFit, grid: np.ndarray, model: np.ndarray, path: Path, band=None) -> Path:
    """Write the figure of a fit (:func:`fit_figure`).

    Parameters
    ----------
    fit : the fit
    grid : cycles of the fitted curves [-]
    model : the fitted law of each curve on ``grid``, (curves, grid) [m]
    path : the image file
    band : the posterior credible band on ``grid``, (curves, 2, grid) [m]; None: none

    Returns
    -------
    path : the file written
    """
    return save(fit_figure(fit, grid, model, band), path)
