"""Matplotlib for the figures: the non-interactive backend, imported when a figure is
drawn (matplotlib takes a while to import, and most commands draw nothing)."""

from __future__ import annotations

__all__ = ["pyplot", "save"]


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


def save(fig, path, dpi: int = 120):
    """Lay out, write and close a figure.

    Parameters
    ----------
    fig : the matplotlib figure
    path : the image file
    dpi : resolution [dots per inch]

    Returns
    -------
    path : ``path``, as given
    """
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return path
