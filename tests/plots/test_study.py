"""A study's figures for many cases: key figures per case as ranked bars coloured by
the limits they pass, the SR thresholds drawn, short case keys, histories of a few
cases in distinct colours; every text inside the image, no legend over the data."""

import numpy as np
import pytest
from figure_checks import colours_repeat, legends_over_data, texts_outside, texts_under_legends
from matplotlib.colors import to_rgb
from synthetic_study import study_records

from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.io.study_files import gather
from tracktransition.plots.figure import pyplot
from tracktransition.plots.study import PASS_COLOURS, study_figures
from tracktransition.studies.ranking import case_keys, rank_cases, shown_cases

N = 32


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    records = study_records(N)
    gather(records, out)
    figs = study_figures(out / "study.nc")
    yield records, figs
    for f, _ in figs:
        pyplot().close(f)


def _final(records, key):
    return [r["summary"][key] if r["summary"] else None for r in records]


def test_every_text_inside_and_no_legend_over_the_data(study):
    _, figs = study
    assert len(figs) == 2  # key-figure bars, histories
    for fig, cap in figs:
        assert texts_outside(fig) == [], cap
        assert legends_over_data(fig) == [], cap
        assert texts_under_legends(fig) == [], cap


def test_bars_rank_the_cases_best_first_by_their_keys(study):
    records, figs = study
    bars, _ = figs[0]
    ax = bars.axes[0]
    sr = _final(records, "max_sr_mm")
    order = sorted(range(N), key=lambda i: (sr[i] is None, sr[i] or 0.0))
    keys = case_keys(N)
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels == [keys[i] for i in order]  # C-keys, the smallest SR value first
    assert ax.get_ylim()[0] > ax.get_ylim()[1]  # the first at the top
    widths = [p.get_width() for p in ax.patches]
    ranked = [sr[i] for i in order if sr[i] is not None]
    assert widths[: len(ranked)] == pytest.approx(ranked)


def test_bars_are_coloured_by_the_threshold_they_pass_with_the_thresholds_drawn(study):
    records, figs = study
    ax = figs[0][0].axes[0]
    thr = {k: v * 1e3 for k, v in sr_thresholds(300 / 3.6).items()}
    sr = sorted(v for v in _final(records, "max_sr_mm") if v is not None)
    for v, p in zip(sr, ax.patches):
        passed = [k for k in ("SR_A", "SR_100", "SR_lim") if v > thr[k]]
        want = {0: "pass", 1: "SR_A", 2: "SR_100", 3: "fail"}[len(passed)]
        assert np.allclose(p.get_facecolor()[:3], to_rgb(PASS_COLOURS[want])), (v, want)
    lines = {round(line.get_xdata()[0], 9) for line in ax.lines}
    assert lines == set(thr.values())
    legend = [t.get_text() for t in figs[0][0].legends[0].get_texts()]
    assert {"SR_A = 5 mm", "SR_100 = 7 mm", "SR_lim = 9 mm"} <= set(legend)


def test_histories_show_a_few_cases_in_distinct_colours(study):
    records, figs = study
    hist, cap = figs[1]
    designs = [r["design"] for r in records]
    ranking = rank_cases({"max_sr_mm": _final(records, "max_sr_mm")})
    shown = shown_cases(ranking, designs)
    assert 3 <= len(shown) <= 6
    roles = set(shown.values())
    assert {"best", "worst", "reference"} <= roles
    for ax in hist.axes:
        assert len(ax.get_legend_handles_labels()[0]) == len(shown)
        assert colours_repeat(ax) == []
    texts = [t.get_text() for t in hist.legends[0].get_texts()]
    assert any(t.startswith("C1 (reference)") for t in texts)  # the benchmark, first case
    assert f"{len(shown)} of the {N} cases" in cap


def test_a_study_of_one_speed_band_per_case_ticks_each_case_threshold(tmp_path):
    records = study_records(6)
    for r in records[::2]:
        r["speed_kmh"] = 160.0
    gather(records, tmp_path)
    fig, _ = study_figures(tmp_path / "study.nc")[0]
    ax = fig.axes[0]
    ticks = [line for line in ax.lines if line.get_marker() == "|"]
    assert len(ticks) == 3  # SR_A, SR_100, SR_lim, each at its case's speed
    assert texts_outside(fig) == [] and legends_over_data(fig) == []
    assert texts_under_legends(fig) == []
    pyplot().close(fig)


def test_the_ranking_puts_failed_cases_last_and_breaks_ties_by_the_next_figure():
    r = rank_cases({"max_sr_mm": [3.0, None, 3.0, 1.0], "dynamic_factor_percent": [9, 1, 2, 5]})
    assert r.criterion == "max_sr_mm"
    assert r.order == (3, 2, 0, 1) and r.unranked == (1,)
    assert rank_cases({"npv": ["", "5", "2"], "max_sr_mm": [1, 2, 3]}).order == (2, 1, 0)
    assert rank_cases({"minimum_length_m": [3, 2]}).criterion == ""


def test_a_life_cycle_study_draws_its_cost_per_case_by_keys(tmp_path):
    records = []
    for i in range(8):
        build, maint = 20000.0 + 1000 * i, 30000.0 - 2500 * i
        s = {
            "interventions": 8 - i,
            "mean_interval_years": 3.0 + i,
            "construction_cost": build,
            "maintenance_cost_discounted": maint,
            "npv": build + maint,
        }
        records.append(
            {
                "name": f"P-300-S-case-{i}",
                "design": "benchmark",
                "vehicle": "P",
                "speed_kmh": 300.0,
                "direction": "S",
                "summary": s,
                "error": None,
            }
        )
    gather(records, tmp_path)
    ((fig, cap),) = study_figures(tmp_path / "study.nc")
    ax = fig.axes[0]
    npv = [r["summary"]["npv"] for r in records]
    keys = case_keys(len(records))
    assert [t.get_text() for t in ax.get_yticklabels()] == [keys[i] for i in np.argsort(npv)]
    assert "cheapest at the top" in cap
    assert texts_outside(fig) == [] and legends_over_data(fig) == []
    assert texts_under_legends(fig) == []
    pyplot().close(fig)


def test_the_minimum_length_figure_keeps_its_legend_off_the_curves(tmp_path):
    records = []
    for sp in (160.0, 200.0, 250.0, 300.0):
        for dh in (5.0, 10.0):
            s = {
                "settlement_difference_mm": dh,
                "minimum_length_m": sp / 10 + dh,
                "din_en_16432_2_m": 0.5 * sp / 3.6,
                "evaluations": 6,
            }
            records.append(
                {
                    "name": f"P-{sp:.0f}-{dh:g}",
                    "design": "ideal-transition",
                    "vehicle": "P",
                    "speed_kmh": sp,
                    "direction": "B",
                    "summary": s,
                    "error": None,
                    "ramp": "ballast",
                }
            )
    gather(records, tmp_path)
    ((fig, _),) = study_figures(tmp_path / "study.nc")
    assert texts_outside(fig) == [] and legends_over_data(fig) == []
    assert texts_under_legends(fig) == []
    # one colour per settlement difference: ours (solid) beside the dissertation's (dashed)
    styles = {(line.get_color(), line.get_linestyle()) for line in fig.axes[0].lines}
    assert len(styles) == len(fig.axes[0].lines)
    pyplot().close(fig)
