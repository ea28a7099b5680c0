"""Many transitions at once (``tt.line``) on twins of the short transition with the
closed-form law as the members' forward model: the ranking follows each transition's
own forecast, a failing transition is recorded while the others go on, a killed run
resumes without running the finished transitions again, and Dask gives the serial
run's result."""

import csv
import json
import re
import warnings
from dataclasses import replace
from types import SimpleNamespace

import pytest

import tracktransition as tt
from line_twins import (
    DESIGN,
    FAIL_AFTER,
    KILL,
    TWINS,
    failing_after,
    failing_for_some,
    line_table,
)
from tracktransition.assimilation import Settings
from tracktransition.assimilation.calibrated import pass_options_sha1
from tracktransition.dynamics.setup import PassOptions
from tracktransition.io.assimilation_files import read_calibration
from tracktransition.io.line_table import read_line_table
from tracktransition.report import write_report
from tracktransition.studies.line import (
    Horizon,
    LineSetup,
    calibrate_transition,
    rank,
    run_line,
    transition_key,
)

SETTINGS = Settings(members=16, iterations=2)
#: Fields that differ between two runs of the same inputs (in other folders).
VOLATILE = ("wall_s", "reused", "measurements")


def _line(table, out, **kw):
    # no life cycles (their real long-term runs are tests/studies/test_line_costs.py's)
    kw = {"settings": SETTINGS, "serial": True, "forward": failing_for_some, "costs": None} | kw
    return tt.line(table, out, **kw)


def _same(records):
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in records]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("line")
    return _line(line_table(folder / "in"), folder / "out", plots=False)


def _own(run, r):
    """The transition's own forecast, from its folder's summary.json."""
    f = run.out / "transitions" / r["folder"] / "summary.json"
    return json.loads(f.read_text())["forecast"]["SR_A"]


def test_the_tamping_ranking_follows_each_transitions_own_forecast(run):
    done = [r for r in run.records if r["status"] == "done"]
    assert [r["tamping_rank"] for r in done] == [1, 2, 3]
    dates = [_own(run, r)["P50_date"] for r in done]
    within = [d for d in dates if d is not None]
    assert within == sorted(within) and len(within) >= 2  # twins made to differ
    assert dates[: len(within)] == within  # a median beyond the horizon comes after
    assert [r["SR_A_P50_date"] for r in done] == dates


def test_the_risk_ranking_follows_each_transitions_probability(run):
    done = sorted((r for r in run.records if r["status"] == "done"), key=lambda r: r["risk_rank"])
    p = [_own(run, r)["p_exceeded_by"] for r in done]
    assert p == sorted(p, reverse=True) and p[0] > p[-1]
    summary = json.loads((run.out / "summary.json").read_text())
    assert summary["by_risk"] == [r["name"] for r in done]
    assert summary["ranked_by"] == "date"


def test_a_failing_transition_is_recorded_and_the_others_go_on(run):
    failed = run.failed
    assert [r["name"] for r in failed] == ["km 30.0"] and run.records[-1] is failed[0]
    assert "NumericalError" in failed[0]["error"] and "no static equilibrium" in failed[0]["error"]
    assert failed[0]["tamping_rank"] is None and failed[0]["risk_rank"] is None
    assert sum(r["status"] == "done" for r in run.records) == len(TWINS)
    line_csv = (run.out / "line.csv").read_text().splitlines()
    assert len(line_csv) == 1 + len(TWINS) + 1 and "no static equilibrium" in line_csv[-1]
    page = (run.out / "transitions" / failed[0]["folder"] / "report.html").read_text()
    assert "The calibration failed" in page


def test_the_line_report_links_a_page_per_transition(run):
    text = (run.out / "report.html").read_text()
    for r in run.records:
        link = f"transitions/{r['folder']}/report.html"
        assert f"href='{link}'" in text
        assert (run.out / link).is_file()
    assert "Failed (1)" in text
    md = (run.out / "line.md").read_text().splitlines()
    rows = [ln for ln in md if ln.startswith("| ") and not ln.startswith(("| rank", "| ---"))]
    assert [ln.split(" | ")[2] for ln in rows] == [r["name"] for r in run.records[:-1]]
    assert any(ln.startswith("- km 30.0: NumericalError") for ln in md)


def test_report_writes_the_line_pages_again(run):
    (run.out / "line.md").unlink()
    assert write_report(run.out) == run.out / "report.html"
    assert (run.out / "line.md").read_text().startswith("# Line: 4 transitions")


def test_report_out_writes_the_line_page_elsewhere_with_links_that_lead_back(run, tmp_path):
    own = (run.out / "report.html").read_text()
    target = tmp_path / "pages" / "line.html"
    target.parent.mkdir()
    assert write_report(run.out, target) == target
    text = target.read_text()
    links = re.findall(r"href='([^']+)'", text)
    assert len(links) == 2 * 3 + 1  # the done ones in both rankings, the failed one
    assert all((target.parent / link).resolve().is_file() for link in links)
    assert all(link.startswith("../") for link in links)
    assert (run.out / "report.html").read_text() == own  # the line's own page untouched
    assert not (target.parent / "line.md").exists()


def test_the_order_asked_for_orders_line_csv_and_the_summary(run, tmp_path):
    by_risk = _line(line_table(tmp_path / "in"), tmp_path / "out", plots=False, rank_by="risk")
    rows = list(csv.DictReader((by_risk.out / "line.csv").read_text().splitlines()))
    ranks = [int(r["risk_rank"]) for r in rows if r["status"] == "done"]
    assert ranks == [1, 2, 3] and rows[-1]["status"] == "failed"
    summary = json.loads((by_risk.out / "summary.json").read_text())
    assert summary["rank_by"] == "risk" and summary["by_risk"] == [r["name"] for r in rows[:3]]
    assert summary["by_tamping"] == [r["name"] for r in run.records[:3]]
    assert summary["by_cost"] == []  # no costs asked for
    md = (by_risk.out / "line.md").read_text()
    assert md.startswith("# Line: 4 transitions by risk")
    with pytest.raises(tt.InputError, match="rank_by: 'cost' needs costs"):
        _line(line_table(tmp_path / "in"), tmp_path / "o2", rank_by="cost")
    assert not (tmp_path / "o2" / "transitions").exists()  # refused before any ran


def test_the_summary_is_strict_json(run):
    text = (run.out / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    json.loads(text)


def test_a_killed_run_resumes_without_rerunning_finished_transitions(tmp_path, run):
    table = line_table(tmp_path / "in")
    per = SETTINGS.members * (SETTINGS.iterations + 1)
    KILL.update(calls=0, at=per + 5)  # in the second transition
    try:
        with pytest.raises(KeyboardInterrupt):
            _line(table, tmp_path / "out", plots=False)
    finally:
        KILL["at"] = None
    finished = [p for p in (tmp_path / "out" / "transitions").iterdir() if p.is_dir()]
    assert len(finished) == 1
    stamp = (finished[0] / "record.json").stat().st_mtime_ns
    again = _line(table, tmp_path / "out", plots=False)
    reused = [r["name"] for r in again.records if r["reused"]]
    assert reused == [json.loads((finished[0] / "record.json").read_text())["name"]]
    assert (finished[0] / "record.json").stat().st_mtime_ns == stamp
    assert _same(again.records) == _same(run.records)  # as if never killed
    third = _line(table, tmp_path / "out", plots=False)  # all but the failed one found
    assert [r["reused"] for r in third.records] == [True] * len(TWINS) + [False]


def test_other_inputs_are_not_taken_for_a_finished_transition(tmp_path):
    table = line_table(tmp_path / "in", n=1, failing=False)
    _line(table, tmp_path / "out", plots=False)
    other = _line(table, tmp_path / "out", plots=False, horizon="5 years")
    assert [r["reused"] for r in other.records] == [False]


def test_a_posterior_that_fails_to_the_horizon_is_recorded_failed(tmp_path):
    table = line_table(tmp_path / "in", n=1, failing=False)
    per = SETTINGS.members * SETTINGS.iterations  # the calls before the posterior's
    (t,) = read_line_table(table, Horizon())
    setup = LineSetup(settings=SETTINGS, forward=failing_after)
    FAIL_AFTER.update(calls=0, at=per)
    try:
        (rec,) = run_line([t], setup)
    finally:
        FAIL_AFTER["at"] = None
    assert rec["status"] == "failed" and "16 of 16 posterior members failed" in rec["error"]


def test_rank_puts_beyond_the_horizon_after_and_orders_them_by_risk():
    base = {"status": "done", "opened": "2020-01-01"}
    recs = [
        base | {"name": "a", "SR_A_P50_date": None, "SR_A_p_by_horizon": 0.2},
        base | {"name": "b", "SR_A_P50_date": "2030-01-01", "SR_A_p_by_horizon": 0.6},
        base | {"name": "c", "SR_A_P50_date": None, "SR_A_p_by_horizon": 0.4},
        {"name": "d", "status": "failed", "opened": "2020-01-01"},
        base | {"name": "e", "SR_A_P50_date": "2024-06-01", "SR_A_p_by_horizon": 0.9},
    ]
    out = rank(recs)
    assert [r["name"] for r in out] == ["e", "b", "c", "a", "d"]
    assert [r["risk_rank"] for r in out] == [1, 2, 3, 4, None]


def test_horizon_text():
    assert Horizon.parse("10 years").years == pytest.approx(10.0)
    assert Horizon.parse("2035-12-31").date == "2035-12-31"
    with pytest.raises(tt.InputError, match="horizon"):
        Horizon.parse("10")


@pytest.mark.slow
def test_dask_gives_the_serial_result(tmp_path, run):
    pytest.importorskip("distributed")
    table = line_table(tmp_path / "in")
    par = _line(table, tmp_path / "out", serial=False, workers=2, plots=False)
    assert _same(par.records) == _same(run.records)
    assert par.records[-1]["status"] == "failed"


def test_a_lines_profile_is_its_runs_and_keys_as_the_options_holding_it(tmp_path, monkeypatch):
    """The rail irregularity of a line is the runs' (``irregularity=``), not the train-run
    options': no DeprecationWarning, and the transitions' keys and calibrations' digests
    are those of the options holding it, as they were."""
    table = line_table(tmp_path / "in", n=1, failing=False)
    profile = tt.rail_irregularity(DESIGN, spectrum="german-low", seed=7)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        run = _line(table, tmp_path / "out", plots=False, irregularity=profile)
    (rec,) = run.records
    assert rec["status"] == "done"
    with pytest.warns(DeprecationWarning):
        held = PassOptions(irregularity=profile)
    (t,) = read_line_table(table, Horizon())
    new, old = LineSetup(irregularity=profile), LineSetup(pass_options=held)
    assert old.pass_options == PassOptions() and old.irregularity[1] is profile[1]
    assert transition_key(t, new) == transition_key(t, old) != transition_key(t, LineSetup())
    cal = read_calibration(run.out / "transitions" / rec["folder"])
    assert cal.pass_options_sha1 == pass_options_sha1(held)
    # the life of a calibrated transition runs over the profile (its real runs are
    # tests/studies/test_line_costs.py's: here what it is given, then a stop)
    given = {}

    def state(problem, params):
        given["problem"] = problem
        return problem.design, problem.law, SimpleNamespace(traffic=t.last)

    def life(*args, **kw):
        given["args"], given["kw"] = args, kw
        raise RuntimeError("stopped here")

    monkeypatch.setattr("tracktransition.studies.line.survey_state", state)
    monkeypatch.setattr("tracktransition.studies.line.run_lifecycle", life)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        out = calibrate_transition(t, replace(new, settings=SETTINGS, forward=failing_for_some))
    assert out.life == {"error": "RuntimeError: stopped here"}
    assert given["problem"].irregularity[1] is profile[1]
    assert given["kw"]["irregularity"][1] is profile[1]
    assert given["args"][7] == PassOptions()  # the options hold no profile
