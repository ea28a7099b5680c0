"""The comparison figure: a colour per folder kept in every panel, the legend below the
axes (never over them), every text inside the image."""

import numpy as np
import pytest

import tracktransition.plots.compare as compare
import tracktransition.plots.figure as figure
from tracktransition.plots.figure import pyplot


class _Keep:
    """pyplot, but close() (which ``save`` calls) keeps the figure for the test."""

    def __init__(self):
        self.figures = []

    def __getattr__(self, name):
        return getattr(pyplot(), name)

    def close(self, fig):
        self.figures.append(fig)


def _curves(n):
    x = np.linspace(0, 148, 200)
    mgt = np.array([0.0, 10, 40, 80])
    return {
        f"design-{i}": {
            "x": x,
            "settlement": (i + 1) * 1e-3 * (x < 96),
            "mgt": mgt,
            "max_sr": mgt * 1e-5 * (i + 1),
            **({"differential_settlement": mgt * 1e-5} if i else {}),
        }
        for i in range(n)
    }


@pytest.mark.parametrize("n", [2, 12])
def test_the_legend_lies_below_the_axes_and_colours_follow_the_folders(tmp_path, monkeypatch, n):
    keep = _Keep()
    monkeypatch.setattr(figure, "pyplot", lambda: keep)
    thr = {"SR_A": 5e-3, "SR_100": 7e-3, "SR_lim": 9e-3}
    assert compare.plot_comparison("longterm", _curves(n), tmp_path, thr).stat().st_size > 5000
    (fig,) = keep.figures
    renderer = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(renderer)
    page = fig.bbox
    for ax in fig.axes:
        assert not legend.overlaps(ax.get_tightbbox(renderer)), ax.get_title()
        for t in [ax.title, ax.xaxis.label, ax.yaxis.label]:
            box = t.get_window_extent(renderer)
            assert page.x0 <= box.x0 and box.x1 <= page.x1 and box.y0 >= page.y0, t.get_text()
    assert page.y0 <= legend.y0 and legend.y1 <= page.y1
    along, diff, _ = fig.axes
    # the folder without a differential settlement leaves no gap in the colours
    assert diff.lines[0].get_color() == along.lines[1].get_color()
    assert len({(ln.get_color(), ln.get_linestyle()) for ln in along.lines}) == n
    pyplot().close(fig)
