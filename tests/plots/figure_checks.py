"""What a reader of a figure needs, asked of matplotlib after a draw laid out as the
figure is saved (:func:`tracktransition.plots.figure.lay_out`): every text inside the
image (no clipped title, label or legend), no legend over the data, and no legend over
a label, a tick label or a title."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import Collection
from matplotlib.colors import to_rgb
from matplotlib.patches import Rectangle
from matplotlib.text import Text

from tracktransition.plots.figure import lay_out

#: Pixels a text may reach past the edge (anti-aliasing).
_TOL = 1.0


def _drawn(fig):
    lay_out(fig)  # as save() writes it
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def texts_outside(fig) -> list[str]:
    """The texts that reach past the figure's edges, each as its text (empty: none).

    The figure's tight box (what matplotlib drew: titles, labels, drawn tick labels,
    legends, annotations) must lie inside the figure; the texts past the edge name
    the failure.
    """
    r = _drawn(fig)
    box, edge = fig.get_tightbbox(r), fig.bbox_inches
    tol = _TOL / fig.dpi
    if box.x0 >= -tol and box.y0 >= -tol and box.x1 <= edge.x1 + tol and box.y1 <= edge.y1 + tol:
        return []
    out, hidden = [], _ticks_out_of_view(fig)
    for t in fig.findobj(Text):
        if id(t) in hidden or not (t.get_visible() and t.get_text().strip()):
            continue
        e = t.get_window_extent(r)
        if e.x0 < -_TOL or e.y0 < -_TOL or e.x1 > fig.bbox.x1 + _TOL or e.y1 > fig.bbox.y1 + _TOL:
            out.append(t.get_text())
    return out or [f"something drawn past the edge: {box} of {edge}"]


def _ticks_out_of_view(fig) -> set[int]:
    """The tick labels matplotlib keeps but does not draw (their tick out of view)."""
    out = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                loc = tick.get_loc()
                if loc is None or not lo - 1e-9 * (hi - lo) <= loc <= hi + 1e-9 * (hi - lo):
                    out |= {id(tick.label1), id(tick.label2)}
    return out


def _dense(p: np.ndarray, n: int = 16) -> np.ndarray:
    """A line's display points with ``n`` points on each segment between them."""
    if len(p) < 2:
        return p
    s = np.linspace(0.0, 1.0, n, endpoint=False)
    seg = p[:-1, None, :] + s[None, :, None] * (p[1:] - p[:-1])[:, None, :]
    return np.concatenate([seg.reshape(-1, 2), p[-1:]])


def _legends(fig):
    legs = list(fig.legends)
    legs += [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    return legs


def _data_points(ax) -> np.ndarray:
    """The display positions of the data the axes show: points along the lines, scatter
    offsets, bar corners, each inside the axes."""
    lines = [ln for ln in ax.lines if ln.get_visible() and len(ln.get_xydata())]
    pts = [
        _dense(ln.get_transform().transform(ln.get_xydata()))
        if ln.get_linestyle() != "None"
        else ln.get_transform().transform(ln.get_xydata())
        for ln in lines
    ]
    for c in ax.collections:
        if isinstance(c, Collection) and c.get_visible():
            for p in c.get_paths():
                v = p.vertices
                if len(v):
                    pts.append(c.get_transform().transform(v))
    for p in ax.patches:
        if isinstance(p, Rectangle) and p.get_visible() and p.get_width() and p.get_height():
            e = p.get_window_extent()
            pts.append(np.array([[e.x0, e.y0], [e.x1, e.y1], [e.x0, e.y1], [e.x1, e.y0]]))
    if not pts:
        return np.empty((0, 2))
    pts = np.concatenate(pts)
    pts = pts[np.isfinite(pts).all(axis=1)]
    return pts[_inside(pts, ax.bbox, strict=False)]


def _inside(pts: np.ndarray, b, strict: bool = True) -> np.ndarray:
    x, y = pts[:, 0], pts[:, 1]
    if strict:
        return (x > b.x0) & (x < b.x1) & (y > b.y0) & (y < b.y1)
    return (x >= b.x0) & (x <= b.x1) & (y >= b.y0) & (y <= b.y1)


def legends_over_data(fig) -> list[str]:
    """Each legend that covers a point of the plotted data, by its first entry."""
    r = _drawn(fig)
    out = []
    for leg in _legends(fig):
        box = leg.get_window_extent(r)
        for ax in fig.axes:
            p = _data_points(ax)
            over = _inside(p, box)
            if over.any():
                texts = [t.get_text() for t in leg.get_texts()]
                out.append(f"legend '{texts[0] if texts else ''}' over {int(over.sum())} points")
                break
    return out


def texts_under_legends(fig) -> list[str]:
    """Each text (axis label, drawn tick label, title, annotation) a legend covers, as
    'legend ... over text ...' (empty: none); the legend's own texts aside."""
    r = _drawn(fig)
    hidden = _ticks_out_of_view(fig)
    out = []
    for leg in _legends(fig):
        box = leg.get_window_extent(r)
        own = {id(t) for t in leg.get_texts()} | {id(leg.get_title())}
        for t in fig.findobj(Text):
            if id(t) in own or id(t) in hidden or not (t.get_visible() and t.get_text().strip()):
                continue
            e = t.get_window_extent(r)
            overlap_x = min(e.x1, box.x1) - max(e.x0, box.x0)
            overlap_y = min(e.y1, box.y1) - max(e.y0, box.y0)
            if overlap_x > _TOL and overlap_y > _TOL:
                first = leg.get_texts()[0].get_text() if leg.get_texts() else ""
                out.append(f"legend '{first}' over text '{t.get_text()}'")
    return out


def colours_repeat(ax) -> list[str]:
    """The pairs of the axes' labelled lines that share a colour."""
    seen, out = {}, []
    for line in ax.lines:
        if line.get_label().startswith("_"):
            continue
        c = tuple(np.round(to_rgb(line.get_color()), 3))
        if c in seen:
            out.append(f"{line.get_label()} and {seen[c]}")
        seen[c] = line.get_label()
    return out
