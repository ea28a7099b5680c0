"""The assimilation's figures: every text inside, no legend over the data, one line and
one band per survey (drawn from an assimilation with the closed-form forward model)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

from tracktransition.assimilation import Prior, Problem, Settings, assimilate
from tracktransition.assimilation.data import surveys_on
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.twin import twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.plots.assimilation import gamma_figure, plot_assimilation, predictive_figure

MGT = 1e6 / 19.5


@pytest.fixture(scope="module")
def assimilation():
    d = load_design(Path(__file__).parents[1] / "assimilation" / "short.toml")
    p = Problem(d, load_vehicle("P"), 300 / 3.6, "S")
    truth = twin_truth(p, Prior(), seed=1)
    stops = tuple(np.array([0.0, 10, 20]) * MGT)
    run = closed_form(replace(p, stops=stops), truth, stops[-1])
    first = int(np.flatnonzero(p.layout.in_design)[0])
    s = run.at_surveys[:, p.settles - first]
    s = s - s[0]
    seats = p.layout.number[p.settles]
    sv = surveys_on(d, "seat", np.tile(seats, 3), np.repeat(stops, seats.size), s.ravel())
    settings = Settings(members=16, iterations=2, horizon=200 * MGT)
    return assimilate(p, sv, Prior(), settings, forward=closed_form)


@pytest.mark.parametrize("make", [gamma_figure, predictive_figure])
def test_texts_inside_and_legends_off_the_data(assimilation, make):
    fig = make(assimilation)
    assert texts_outside(fig) == []
    assert legends_over_data(fig) == []
    assert texts_under_legends(fig) == []


def test_one_errorbar_series_per_survey_beyond_the_reference(assimilation):
    fig = predictive_figure(assimilation)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["10 MGT", "20 MGT"]


def test_plot_writes_both_images(assimilation, tmp_path):
    files = plot_assimilation(assimilation, tmp_path)
    assert [f.name for f in files] == ["gamma.png", "predictive.png"]
    assert all(f.stat().st_size > 10_000 for f in files)
