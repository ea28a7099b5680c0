"""The ranking figure of a line: every text inside the image, the legend off the data,
for a few transitions and for more than one figure shows, by date and by years, with
medians beyond the horizon and a failed transition among them."""

import datetime as dt

import numpy as np
import pytest
from figure_checks import legends_over_data, texts_outside, texts_under_legends

from tracktransition.plots.line import MAX_ROWS, plot_line, ranking_figure
from tracktransition.studies.line import rank


def _records(n: int, dates: bool, seed: int = 0) -> list[dict]:
    """Records of ``n`` transitions, a third with SR_A's median beyond the horizon."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        rate, last, years = 20.0 + k, 8.0, 10.0
        opened = dt.date(2010 + k % 9, 1 + k % 12, 1)
        rec = {
            "name": f"km {10 + 3.7 * k:.1f} Sankt-Wolfgang-Strasse bridge end {k}",
            "status": "done",
            "opened": opened.isoformat() if dates else None,
            "traffic_rate_mgt_per_year": rate,
            "last_survey_mgt": last,
            "horizon_mgt": last + years * rate,
        }
        rec["horizon_date"] = (
            opened + dt.timedelta(days=365.25 * (last / rate + years))
        ).isoformat()
        t = np.sort(rng.uniform(-1.0, 14.0, 3))
        for q, y in zip((10, 50, 90), t):
            within = y <= years
            rec[f"SR_A_P{q}_mgt"] = last + y * rate if within else None
            rec[f"SR_A_P{q}_years"] = y if within else None
            days = 365.25 * (last / rate + y)
            rec[f"SR_A_P{q}_date"] = (
                (opened + dt.timedelta(days=days)).isoformat() if within and dates else None
            )
        rec["SR_A_p_by_horizon"] = float(rng.uniform())
        out.append(rec)
    out.append({"name": "km 99 failed", "status": "failed", "opened": None, "error": "x"})
    return rank(out)


@pytest.mark.parametrize("n", [1, 3, MAX_ROWS + 20])
@pytest.mark.parametrize("dates", [True, False])
def test_texts_inside_and_the_legend_off_the_data(n, dates):
    fig = ranking_figure(_records(n, dates))
    assert texts_outside(fig) == []
    assert legends_over_data(fig) == []
    assert texts_under_legends(fig) == []


def test_one_row_per_transition_up_to_the_most_shown():
    fig = ranking_figure(_records(MAX_ROWS + 20, True))
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert len(labels) == MAX_ROWS and labels[0].startswith("1. ")
    assert f"the first {MAX_ROWS} of {MAX_ROWS + 20}" in fig._suptitle.get_text()


def test_nothing_is_drawn_without_a_calibrated_transition(tmp_path):
    assert plot_line(_records(0, True), tmp_path) == []
    assert [p.name for p in plot_line(_records(2, True), tmp_path)] == ["ranking.png"]
