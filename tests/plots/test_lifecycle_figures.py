"""The figures of a service life: the construction at year 0 of the cost curve, the
running total at each year's end the sum of the years' costs; every text inside the
image, no legend over the data."""

import numpy as np
import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

import tracktransition.plots.lifecycle as plots_lifecycle
from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.lcc.costs import CostBreakdown
from tracktransition.lcc.run import LifecycleOptions, LifecycleResult
from tracktransition.longterm.loop import LongTermResult
from tracktransition.longterm.maintenance import MaintenanceEvent, MaintenancePolicy
from tracktransition.plots.figure import pyplot

RATE = 1.282e6  # axle loads a year (25 MGT)


def _life(years: int = 6) -> LifecycleResult:
    t = np.linspace(0, years * RATE, 40)
    sr = 3e-3 * (t / RATE % 2) / 2  # tamped every two years
    events = [
        MaintenanceEvent(2 * k * RATE, "interval", np.nan, 3e-3, 0.3e-3, 7e-3, 0.0, 96.0, 161, 96.6)
        for k in range(1, years // 2)
    ]
    lt = LongTermResult(
        case="P-300-S-benchmark",
        seat_number=np.arange(3),
        seat_x=np.zeros(3),
        traffic=list(t),
        max_sr=list(sr),
        max_settlement=list(2 * sr),
        thresholds=sr_thresholds(300 / 3.6),
        events=events,
    )
    by_year = np.array([20000.0] + [0.0, 9000.0] * (years // 2))[:years]
    cost = CostBreakdown(
        "EUR", {"rail pads": 20000.0}, {"tamping": 18000.0}, by_year, by_year, float(by_year.sum())
    )
    return LifecycleResult(lt, LifecycleOptions(RATE, float(years), MaintenancePolicy()), cost)


@pytest.fixture
def drawn(monkeypatch):
    figs = {}

    def keep(fig, path, dpi=120):
        fig.tight_layout()
        figs[path.name] = fig
        return path

    monkeypatch.setattr(plots_lifecycle, "save", keep)
    yield figs
    for f in figs.values():
        pyplot().close(f)


def test_the_cost_starts_with_the_construction_at_year_0(drawn, tmp_path):
    lc = _life()
    plots_lifecycle.plot_lifecycle(lc, tmp_path)
    fig = drawn["lifecycle_cost.png"]
    ax = fig.axes[0]
    step = ax.lines[0]
    x, y = step.get_xdata(), step.get_ydata()
    assert x[0] == 0 and y[0] == 20000.0  # the construction, at year 0
    assert y[-1] == pytest.approx(lc.cost.by_year.sum()) == pytest.approx(lc.cost.npv)
    assert x[-1] == lc.options.years
    assert "EUR" in ax.get_ylabel() and "currency" not in ax.get_ylabel()
    for name, f in drawn.items():
        assert texts_outside(f) == [], name
        assert legends_over_data(f) == [], name
        assert texts_under_legends(f) == [], name
