"""Profiles along the track: x in metres, the sections shaded and named, the direction of
travel as an arrow; every figure file the plots write has a caption."""

import itertools
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

import tracktransition.plots.longterm as plots_longterm
from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.inputs import load_design
from tracktransition.io import names
from tracktransition.longterm.loop import LongTermResult
from tracktransition.plots.along import TRAVEL_TEXT, along_track, section_spans
from tracktransition.plots.captions import CAPTIONS
from tracktransition.plots.figure import pyplot
from tracktransition.track.layout import resolve_layout, travel_sign

PLOTS = Path(__file__).resolve().parents[2] / "src" / "tracktransition" / "plots"


@pytest.fixture(scope="module")
def layout():
    return resolve_layout(load_design("standard"))


def test_sections_span_the_design_end_to_end(layout):
    design = load_design("standard")
    spans = section_spans(layout)
    assert [s[0] for s in spans] == [s.name for s in design.sections]
    assert [s[2] - s[1] for s in spans] == pytest.approx([s.length for s in design.sections])
    assert all(a[2] == b[1] for a, b in itertools.pairwise(spans))  # no gap, no overlap
    assert [s[3] for s in spans] == [s.type == "ballasted" for s in design.sections]


def test_the_start_sides_run_opposite_ways_and_follow_a_mirrored_design(layout):
    assert travel_sign(layout, "B") == -travel_sign(layout, "S")
    design = load_design("standard")
    mirrored = resolve_layout(replace(design, sections=design.sections[::-1], components=()))
    assert travel_sign(mirrored, "B") == -travel_sign(layout, "B")


@pytest.mark.parametrize("side", ["B", "S"])
def test_the_arrow_points_the_way_of_travel(layout, side):
    fig, ax = pyplot().subplots()
    sign = travel_sign(layout, side)
    along_track(ax, layout, sign)
    assert ax.get_xlabel() == "x [m]"
    texts = [t.get_text() for t in ax.texts]
    assert {s[0] for s in section_spans(layout)} <= set(texts)
    assert f"direction of travel, {TRAVEL_TEXT[side]}" in texts
    (arrow,) = [t for t in ax.texts if getattr(t, "arrow_patch", None) is not None]
    assert np.sign(arrow.xy[0] - arrow.xyann[0]) == sign
    pyplot().close(fig)


def test_long_term_profiles_are_drawn_against_x(layout, tmp_path, monkeypatch):
    d = layout.in_design
    n = int(d.sum())
    prof = [np.linspace(0, 1e-3, n)] * 2
    res = LongTermResult(case="c", seat_number=layout.number[d], seat_x=layout.x[d],
                         direction="S", traffic=[0.0, 1e5], max_sr=[0.0, 1e-3],
                         settlement=prof, gap=prof, force=prof, level=prof, versine=prof,
                         thresholds=sr_thresholds(300 / 3.6))  # fmt: skip
    drawn = {}

    def keep(fig, path, dpi=120):
        drawn[Path(path).name] = fig
        return path

    monkeypatch.setattr(plots_longterm, "save", keep)
    plots_longterm.plot_longterm(res, tmp_path, layout)
    assert travel_sign(layout, "S") == -1  # standard: the ballastless side at the larger x
    for name in ("settlement.png", "gap.png", "loaded_level.png", "versine.png", "wrc_force.png"):
        ax = drawn[name].axes[0]
        assert ax.get_xlabel() == "x [m]", name
        assert np.array_equal(ax.lines[0].get_xdata(), layout.x[d]), name
        assert f"direction of travel, {TRAVEL_TEXT['S']}" in [t.get_text() for t in ax.texts]
    for name, fig in drawn.items():
        fig.tight_layout()  # as save() lays them out
        assert texts_outside(fig) == [], name
        assert legends_over_data(fig) == [], name
        assert texts_under_legends(fig) == [], name
        pyplot().close(fig)


def test_every_figure_file_the_plots_write_has_a_caption():
    written = set()  # the figure names the plots write, as io.names constants (no literals)
    for f in PLOTS.glob("*.py"):
        if f.name != "captions.py":
            text = f.read_text(encoding="utf-8")
            assert not re.findall(r'"(\w+\.png)"', text), f.name
            written |= {getattr(names, k) for k in re.findall(r"\b([A-Z_]+_PNG)\b", text)}
    assert len(written) > 15
    missing = written - set(CAPTIONS)
    assert not missing, missing
    assert all(c.endswith(".") and len(c) > 40 for c in CAPTIONS.values())
