"""Matplotlib for the figures: the non-interactive backend, imported when a figure is
drawn (matplotlib takes a while to import, and most commands draw nothing)."""

from __future__ import annotations

import io
from pathlib import Path

from .._atomic import atomic_write_bytes

__all__ = ["lay_out", "pyplot", "save"]


def pyplot():
    """matplotlib.pyplot with the Agg backend, text drawn as written.

    Titles and legends carry names from the user's files ('a $\\frac$ b'): matplotlib
    would read text between dollar signs as mathtext and fail at saving; no figure
    here uses mathtext.
    """
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["text.parse_math"] = False
    import matplotlib.pyplot as plt

    return plt


def lay_out(fig) -> None:
    """Lay a figure out as :func:`save` writes it: a figure made with a layout engine
    (``layout="constrained"``, whose ``"outside ..."`` legends take room of their own)
    keeps it; any other gets matplotlib's tight layout.

    Running the tight layout over a constrained figure would replace its engine and put
    its legend back over the axes' labels.

    Parameters
    ----------
    fig : the matplotlib figure
    """
    from matplotlib.layout_engine import ConstrainedLayoutEngine, TightLayoutEngine

    if not isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine | TightLayoutEngine):
        fig.tight_layout()


def save(fig, path, dpi: int = 120):
    """Lay out, write and close a figure; the image file is complete or absent (drawn
    in memory, then written atomically: a full disk leaves no truncated image).

    Parameters
    ----------
    fig : the matplotlib figure
    path : the image file
    dpi : resolution [dots per inch]

    Returns
    -------
    path : ``path``, as given

    Raises
    ------
    WriteError
        When the file system refuses the image.
    """
    try:
        lay_out(fig)
        buf = io.BytesIO()
        fig.savefig(buf, dpi=dpi, format=Path(path).suffix.lstrip(".") or "png")
    finally:
        pyplot().close(fig)
    atomic_write_bytes(path, buf.getbuffer())
    return path
