"""Every figure the commands write, checked as it is saved (laid out by ``save``): every
text inside the image, no legend over the data, no legend over a label or a tick label.

The figure tests beside this one check the figures a function returns; most commands'
figures are drawn and saved inside the command, so here ``lay_out`` (which ``save``
calls on each figure before writing it) is wrapped to check each figure as it goes to
its file.
"""

import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

import tracktransition.plots.figure as figure

DESIGN = "tests/data/short-transition.toml"


@pytest.fixture
def saved(monkeypatch):
    """The problems of each figure saved while the fixture is active, by its number."""
    problems: dict[int, list[str]] = {}
    lay_out = figure.lay_out

    def checked(fig):
        lay_out(fig)
        found = texts_outside(fig) + legends_over_data(fig) + texts_under_legends(fig)
        problems[len(problems)] = found

    monkeypatch.setattr(figure, "lay_out", checked)
    return problems


COMMANDS = {
    "static": ("static", DESIGN),
    "train-run": ("train-run", DESIGN, "--speed", "200"),
    "longterm": ("longterm", DESIGN, "--speed", "200", "--traffic", "1 MGT"),
    "receptance": ("receptance", DESIGN, "--seat", "20"),
    "settlement-laws": ("settlement-laws",),
    "fit-law": ("fit-law", "demharter-synthetic"),
}


@pytest.mark.parametrize("name", COMMANDS)
def test_each_saved_figure_keeps_its_texts_and_legends_clear(cli, tmp_path, saved, name):
    r = cli(*COMMANDS[name], "--out", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    assert saved, "no figure was saved"
    assert {k: v for k, v in saved.items() if v} == {}


def test_the_comparison_figures_keep_their_texts_and_legends_clear(cli, tmp_path, saved):
    runs = []
    for speed in ("160", "200"):
        runs.append(tmp_path / speed)
        r = cli("longterm", DESIGN, "--speed", speed, "--traffic", "1 MGT", "--no-plots",
                "--out", runs[-1])  # fmt: skip
        assert r.returncode == 0, r.stderr
    saved.clear()
    r = cli("compare", *runs, "--out", tmp_path / "cmp")
    assert r.returncode == 0, r.stderr
    assert saved, "no figure was saved"
    assert {k: v for k, v in saved.items() if v} == {}
