"""Profiles along the track: x in metres, the design's sections shaded and named, the
direction of travel as an arrow."""

from __future__ import annotations

import numpy as np

from ..track.layout import SeatLayout, travel_sign

__all__ = ["section_spans", "along_track", "TRAVEL_TEXT"]

#: Shading of ballasted and other sections (as the design figure's colours).
_BALLASTED, _OTHER = "#c8b48c", "#9aa4ad"
#: The start sides in words, as the command line names them.
TRAVEL_TEXT = {"B": "from the ballasted side (B)", "S": "from the ballastless side (S)"}


def section_spans(layout: SeatLayout) -> list[tuple[str, float, float, bool]]:
    """The design's sections along x: name, start and end [m], whether ballasted.

    Parameters
    ----------
    layout : the laid-out design

    Returns
    -------
    spans : (name, x0, x1, ballasted) per section, in order; a section ends at its
        last seat and the next starts there (the first at the first seat)
    """
    d = layout.in_design
    x, sec, ballast = layout.x[d], layout.section[d], layout.has_ballast[d]
    spans, start = [], float(x[0])
    for i in np.unique(sec):
        m = sec == i
        end = float(x[m][-1])
        spans.append((layout.section_names[i], start, end, bool(ballast[m].mean() >= 0.5)))
        start = end
    return spans


def _shade(ax, layout: SeatLayout) -> None:
    """Each section a band (ballasted brown, others grey), its name above the axes; names
    too long for their band alternate between two rows."""
    trans = ax.get_xaxis_transform()
    width_in = ax.figure.get_figwidth() * ax.get_position().width
    spans = section_spans(layout)
    total = spans[-1][2] - spans[0][1]
    narrow = 0
    for k, (name, x0, x1, ballasted) in enumerate(spans):
        colour = _BALLASTED if ballasted else _OTHER
        ax.axvspan(x0, x1, color=colour, alpha=0.35 if k % 2 else 0.22, lw=0, zorder=0)
        fits = (x1 - x0) / total * width_in > 0.055 * len(name)
        y = 1.01 if fits else (1.01, 1.075)[narrow % 2]
        narrow += not fits
        ax.text(0.5 * (x0 + x1), y, name, transform=trans, ha="center", va="bottom",
                fontsize=7 if fits else 6, clip_on=False)  # fmt: skip


def _arrow(ax, layout: SeatLayout, sign: int) -> None:
    """An arrow below the x axis pointing the way the vehicle travels, with the start side."""
    side = next((t for k, t in TRAVEL_TEXT.items() if travel_sign(layout, k) == sign), "")
    tail, head = (0.02, 0.16) if sign > 0 else (0.98, 0.84)
    ax.annotate("", xy=(head, -0.2), xytext=(tail, -0.2), xycoords="axes fraction",
                arrowprops={"arrowstyle": "-|>", "color": "C3", "lw": 1.6},
                annotation_clip=False)  # fmt: skip
    ax.text(head + 0.01 * sign, -0.2, f"direction of travel, {side}", transform=ax.transAxes,
            ha="left" if sign > 0 else "right", va="center", fontsize=8, color="C3")  # fmt: skip


def along_track(ax, layout: SeatLayout | None, sign: int | None = None) -> None:
    """Make ``ax`` a profile along the track: x label, sections, direction of travel.

    Parameters
    ----------
    ax : matplotlib axes whose x data are positions along the track [m]
    layout : the laid-out design; None: no sections drawn
    sign : +1 when the vehicle travels towards +x, -1 towards -x; None: no arrow
    """
    ax.set_xlabel("x [m]")
    if layout is None:
        return
    _shade(ax, layout)
    if sign is not None:
        _arrow(ax, layout, int(sign))
