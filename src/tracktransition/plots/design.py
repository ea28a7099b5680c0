"""A design along the track: sections, components, rail-pad stiffness."""

from __future__ import annotations

from ..model.design import Design
from ..track.layout import resolve_layout
from .figure import pyplot

__all__ = ["design_figure"]

#: Colour of a section by its type tag (others: grey).
_COLOURS = {"ballasted": "#c8b48c", "ballastless": "#9aa4ad", "spring": "#8fb996"}


def design_figure(design: Design):
    """The figure of a design (sections as bands, components as bars, pads below).

    Close it after use.

    Parameters
    ----------
    design : the design

    Returns
    -------
    fig : the matplotlib figure
    """
    plt = pyplot()
    lay = resolve_layout(design)
    d = lay.in_design
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(10, 4), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    x0 = 0.0
    for s in design.sections:
        ax.axvspan(x0, x0 + s.length, 0.0, 0.35, color=_COLOURS.get(s.type, "#ddd"))
        ax.text(x0 + s.length / 2, 0.17, s.name, ha="center", va="center", fontsize=7)
        x0 += s.length
    for i, c in enumerate(design.components):
        y = 0.45 + 0.12 * (i % 4)
        ax.plot([c.start, c.end], [y, y], lw=5, solid_capstyle="butt")
        ax.text(0.5 * (c.start + c.end), y + 0.05, c.name, ha="center", fontsize=7)
    ax.set(ylim=(0, 1), yticks=[], title=design.name)
    ax2.step(lay.x[d], lay.pad_k[d] / 1e6, where="mid")
    ax2.set(xlabel="x [m]", ylabel="pad [kN/mm]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    return fig
