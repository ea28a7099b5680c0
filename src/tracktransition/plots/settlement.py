"""Settlement against load cycles under the laws of §4 for a load path (Fig. 4-1)."""

from __future__ import annotations

from pathlib import Path

from .figure import pyplot, save

__all__ = ["plot_settlement_laws"]


def plot_settlement_laws(curves: dict, title: str, path: Path) -> Path:
    """Settlement against load cycles, one curve per law (Fig. 4-1).

    Parameters
    ----------
    curves : ``"cycles"`` [-] and one settlement curve [m] per law, as
        :func:`~tracktransition.settlement.laws.load_path_curves` returns them
    title : the figure's title
    path : the image file

    Returns
    -------
    path : the file written
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, v in curves.items():
        if k != "cycles":
            ax.plot(curves["cycles"], v * 1e3, label=k.replace("_", " "))
    ax.set(xlabel="load cycles [-]", ylabel="settlement [mm]", title=title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return save(fig, path)
