"""The figures of a search readable on their own: axes labelled by the outputs' labels
with units, each parallel-coordinate axis by its own variable, a constant output's
panel saying why it has no indices; every text inside the image, no legend over the
data."""

import tomllib
from pathlib import Path

import numpy as np
import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

import tracktransition.plots.search as plots_search
from tracktransition.plots.figure import pyplot
from tracktransition.plots.labels import field_label
from tracktransition.studies.optimise import Trial, pareto, read_optimisation
from tracktransition.studies.sensitivity import Indices

SPEC = """
search = "optimise"
name = "figures"
trials = 12
references = ["L123_U2"]
[base]
kind = "static"
design = "benchmark"
[variables]
"design.sections.subsection 3.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }
"design.sections.subsection 2.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }
"design.sections.subsection 1.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }
"design.components.auxiliary rail.start" = { low = "51 m", high = "81 m" }
[[objectives]]
output = "max_adjacent_deflection_difference_mm"
[[objectives]]
output = "max_gap_mm"
"""


@pytest.fixture
def drawn(monkeypatch):
    figs = {}

    def keep(fig, path, dpi=120):
        fig.tight_layout()
        figs[Path(path).name] = fig
        return path

    monkeypatch.setattr(plots_search, "save", keep)
    yield figs
    for f in figs.values():
        pyplot().close(f)


def _trials(spec, n=12):
    rng = np.random.default_rng(3)
    out = []
    for i in range(n):
        values = {v.label: v.low + (v.high - v.low) * rng.random() for v in spec.variables}
        outputs = {
            "max_adjacent_deflection_difference_mm": 0.2 + 0.5 * rng.random(),
            "max_gap_mm": 0.3 * rng.random(),
        }
        out.append(Trial(i, values, outputs, 0.0, "COMPLETE", f"case-{i}"))
    return out


def test_optimisation_figures_label_each_axis_by_its_variable_and_output(drawn, tmp_path):
    spec = read_optimisation(tomllib.loads(SPEC))
    trials = _trials(spec)
    front = pareto(trials, spec.objectives)
    refs = {"L123_U2": {"max_adjacent_deflection_difference_mm": 0.4, "max_gap_mm": 0.0}}
    plots_search.plot_optimisation(tmp_path, spec, trials, front, refs)
    assert set(drawn) == {"convergence.png", "pareto_front.png", "parallel_coordinates.png"}
    for name, fig in drawn.items():
        assert texts_outside(fig) == [], name
        assert legends_over_data(fig) == [], name
        assert texts_under_legends(fig) == [], name
    par = drawn["parallel_coordinates.png"].axes[0]
    ticks = [t.get_text() for t in par.get_xticklabels()]
    assert len(set(ticks)) == len(ticks) == 4  # not three alike 'pad [20, 80] kN/mm'
    assert ticks[0].replace("\n", " ").startswith("subsection 3 pad stiffness")
    assert ticks[3].endswith("51 to 81 m")
    pf = drawn["pareto_front.png"].axes[0]
    want = field_label("max_adjacent_deflection_difference_mm")
    assert (
        pf.get_xlabel().replace("\n", " ")
        == want
        == ("Largest deflection difference of adjacent sections [mm]")
    )
    assert pf.get_ylabel().replace("\n", " ") == field_label("max_gap_mm")
    conv = drawn["convergence.png"].axes[0]
    assert conv.get_ylabel().replace("\n", " ") == want


def test_a_search_of_one_variable_draws_a_dot_per_trial(drawn, tmp_path):
    """A line through a single point draws nothing: the figure was an empty frame."""
    one = SPEC.replace(
        '"design.sections.subsection 2.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }\n'
        '"design.sections.subsection 1.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }\n'
        '"design.components.auxiliary rail.start" = { low = "51 m", high = "81 m" }\n',
        "",
    )
    spec = read_optimisation(tomllib.loads(one))
    assert len(spec.variables) == 1
    trials = _trials(spec)
    plots_search.plot_optimisation(tmp_path, spec, trials, pareto(trials, spec.objectives), {})
    fig = drawn["parallel_coordinates.png"]
    assert texts_outside(fig) == [] and legends_over_data(fig) == []
    ax = fig.axes[0]
    assert len(ax.lines) == len(trials)
    for line in ax.lines:  # each trial visible: a marker of some size at its position
        assert line.get_marker() not in ("None", "", None) and line.get_markersize() >= 3
        (x,), (y,) = line.get_data()
        assert x == 0 and 0.0 <= y <= 1.0
    positions = sorted(line.get_ydata()[0] for line in ax.lines)
    lo, hi = ax.get_ylim()
    assert lo <= positions[0] and positions[-1] <= hi  # none outside the frame


def test_a_constant_output_says_why_it_has_no_indices(drawn, tmp_path):
    nan = np.full(2, np.nan)
    indices = [
        Indices(
            "max_sr_mm",
            ("subsection 1 pads", "gamma"),
            np.array([0.6, 0.3]),
            np.array([0.1, 0.1]),
            np.array([0.7, 0.35]),
            np.array([0.1, 0.1]),
        ),
        Indices("max_gap_mm", ("subsection 1 pads", "gamma"), nan, nan, nan, nan),
    ]
    plots_search.plot_sensitivity(tmp_path, indices)
    fig = drawn["sobol_indices.png"]
    assert texts_outside(fig) == [] and legends_over_data(fig) == []
    assert texts_under_legends(fig) == []
    top, bottom = fig.axes
    assert top.get_title() == "Largest SR value [mm]"
    assert "no indices: the output is the same at every point" in [
        t.get_text() for t in bottom.texts
    ]
