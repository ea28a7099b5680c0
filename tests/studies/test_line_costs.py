"""The life-cycle cost of each transition of a line (``tt.line`` with costs): its
tampings priced as a discounted sum in closed form, priced again when a finished
transition is found with other prices, the ranking by cost, the costs column of a
table and its refusals; and (slow) the line's cost of a calibrated transition is that
of ``lifecycle --calibration`` on the transition's own folder, bit for bit."""

import csv
import json
from dataclasses import replace

import numpy as np
import pytest

import tracktransition as tt
from line_twins import DESIGN, failing_for_some, line_table, survey_csv
from tracktransition.assimilation import Settings
from tracktransition.assimilation.decide import calibrated_lifecycle
from tracktransition.io.assimilation_files import read_calibration
from tracktransition.io.line_table import read_line_table
from tracktransition.lcc import LifecycleOptions, read_costs
from tracktransition.longterm.loop import LongTermOptions
from tracktransition.longterm.maintenance import MaintenancePolicy
from tracktransition.studies.line import (
    COST_FIELDS,
    Horizon,
    LifeSetup,
    LineError,
    LineSetup,
    priced,
    rank,
    run_line,
)

EXAMPLE = read_costs("example")
#: A tamping's [year, length in m]: two on the median track, and three members' lives.
LIFE = {
    "years": 10.0,
    "start_mgt": 8.0,
    "tampings": [[0.5, 15.625], [3.25, 10.0]],
    "member_tampings": [[[1.0, 15.625]], [], [[0.25, 15.625], [6.0, 15.625]]],
    "first_tamping": {"mgt": 18.0, "years": 0.5, "date": "2015-12-01"},
    "error": None,
}


def _closed_form(tampings, costs) -> float:
    """The NPV of tampings: each event's prices discounted by (1 + r)^-t."""
    c = costs
    return sum(
        (
            c.tamping_fixed
            + c.tamping_per_metre * length
            + c.possession_hours * c.possession_hour
            + c.speed_restriction
        )
        * (1 + c.discount_rate) ** -t
        for t, length in tampings
    )


def _record(**kw):
    return {"name": "km 1", "status": "done", "life": LIFE} | kw


def test_the_npv_is_each_tamping_priced_and_discounted_to_the_last_survey():
    r = priced(_record(), EXAMPLE)
    assert r["currency"] == "EUR"
    assert r["tamping_npv"] == pytest.approx(_closed_form(LIFE["tampings"], EXAMPLE), rel=1e-12)
    members = [_closed_form(m, EXAMPLE) for m in LIFE["member_tampings"]]
    for q in (10, 50, 90):
        assert r[f"tamping_npv_P{q}"] == pytest.approx(np.quantile(members, q / 100), rel=1e-12)
    assert set(COST_FIELDS) <= set(r)


def test_other_prices_give_another_npv_and_none_give_none():
    dearer = replace(EXAMPLE, tamping_fixed=2 * EXAMPLE.tamping_fixed, discount_rate=0.0)
    a, b = priced(_record(), EXAMPLE)["tamping_npv"], priced(_record(), dearer)["tamping_npv"]
    assert b == pytest.approx(_closed_form(LIFE["tampings"], dearer), rel=1e-12) and b > a
    assert priced(_record(), None)["tamping_npv"] is None
    failed = priced(_record(status="failed"), EXAMPLE)
    assert failed["tamping_npv"] is None and failed["currency"] is None
    broken = priced(_record(life={"error": "NumericalError: x"}, cost_error="x"), EXAMPLE)
    assert broken["tamping_npv"] is None and broken["cost_error"] == "x"


def test_the_cost_ranking_puts_the_dearest_first_and_those_without_a_cost_after():
    base = {"status": "done", "opened": "2020-01-01", "SR_A_p_by_horizon": 0.5}
    recs = [
        base | {"name": "a", "SR_A_P50_date": "2030-01-01", "tamping_npv": 10.0},
        base | {"name": "b", "SR_A_P50_date": "2026-01-01", "tamping_npv": 30.0},
        base | {"name": "c", "SR_A_P50_date": "2024-01-01", "tamping_npv": None},
        {"name": "d", "status": "failed", "opened": "2020-01-01"},
        base
        | {
            "name": "e",
            "SR_A_P50_date": "2028-01-01",
            "tamping_npv": 10.0,
            "tamping_npv_P50": 50.0,
        },
    ]
    by_cost = rank(recs, "cost")
    assert [r["name"] for r in by_cost] == ["e", "b", "a", "c", "d"]
    assert [r["cost_rank"] for r in by_cost] == [1, 2, 3, None, None]
    by_tamping = rank(recs)  # the default order is unchanged
    assert [r["name"] for r in by_tamping] == ["c", "b", "e", "a", "d"]
    assert {r["name"]: r["cost_rank"] for r in by_tamping} == {
        r["name"]: r["cost_rank"] for r in by_cost
    }
    with pytest.raises(LineError, match="rank_by: one of tamping, risk, cost"):
        rank(recs, "soonest")


class _Found:
    """A store that holds one finished transition, and refuses to save."""

    def __init__(self, record):
        self.record = record

    def load(self, t, key):
        return self.record | {"key": key}

    def save(self, t, record, assimilation):
        raise AssertionError("a found transition is not saved again")

    def update(self, t, record):
        self.updated = record


def _never(*args, **kw):
    raise AssertionError("a found transition is not run again")


def test_a_finished_transition_is_priced_again_with_the_prices_of_now(tmp_path):
    table = line_table(tmp_path, n=1, failing=False)
    (t,) = read_line_table(table, Horizon(), EXAMPLE)
    setup = LineSetup(settings=Settings(members=4, iterations=1), forward=_never)
    store = _Found(priced(_record(name=t.name), EXAMPLE))
    dearer = replace(EXAMPLE, tamping_per_metre=10 * EXAMPLE.tamping_per_metre)
    (now,) = run_line([replace(t, costs=dearer)], setup, store)
    assert now["reused"]
    assert now["tamping_npv"] == pytest.approx(_closed_form(LIFE["tampings"], dearer), rel=1e-12)
    assert store.updated["tamping_npv"] == now["tamping_npv"]  # its record and page too


def _costed_table(tmp_path, cells, header="name,design,measurements,speed,traffic_rate,costs"):
    survey_csv(tmp_path / "s.csv", 3, 0.07)
    rows = [f"km {i},{DESIGN},s.csv,200,20 MGT/year,{c}" for i, c in enumerate(cells, 1)]
    (tmp_path / "line.csv").write_text("\n".join([header, *rows]) + "\n")
    return tmp_path / "line.csv"


def test_a_costs_column_prices_its_row_and_an_empty_cell_takes_the_lines(tmp_path):
    cheap = tmp_path / "cheap.toml"
    cheap.write_text('currency = "EUR"\ndiscount_rate = "5 %"\n[tamping]\nfixed = "1000 EUR"\n')
    a, b = read_line_table(_costed_table(tmp_path, ["cheap.toml", ""]), Horizon(), EXAMPLE)
    assert a.costs.tamping_fixed == 1000.0 and a.costs.discount_rate == pytest.approx(0.05)
    assert a.source["costs"] == str(cheap)
    assert b.costs is EXAMPLE and b.source["costs"] == "example"


BAD_COSTS = {
    "missing file": ("nowhere.toml", "line 3 (km 2): column 'costs': no such file"),
    "unknown name": ("no-such-prices", "line 3 (km 2): column 'costs':"),
    "bad field": ("bad.toml", "line 3 (km 2): column 'costs':"),
    "other currency": ("usd.toml", "line 3 (km 2): column 'costs': prices in USD"),
}


@pytest.mark.parametrize("case", list(BAD_COSTS))
def test_bad_cost_input_names_the_row_and_the_column(tmp_path, case):
    (tmp_path / "bad.toml").write_text(
        'currency = "EUR"\ndiscount_rate = "3 %"\n[tamping]\nfixd = "1 EUR"\n'
    )
    (tmp_path / "usd.toml").write_text('currency = "USD"\ndiscount_rate = "3 %"\n')
    cell, words = BAD_COSTS[case]
    with pytest.raises(LineError) as err:
        read_line_table(_costed_table(tmp_path, ["", cell]), Horizon(), EXAMPLE)
    assert words in str(err.value)
    if case == "bad field":
        assert "fixd" in str(err.value)


def test_a_costs_cell_on_a_line_without_costs_is_refused(tmp_path):
    with pytest.raises(LineError, match="line 2 \\(km 1\\): column 'costs': the line is run"):
        read_line_table(_costed_table(tmp_path, ["example"]), Horizon(), None)


def test_the_life_setup_refuses_a_bad_number_of_members():
    with pytest.raises(LineError, match="cost_members"):
        LifeSetup(-1)


def _costed_line(table, out, policy, **kw):
    """``tt.line`` of the cost test: its twins, a two-year horizon, one member's life."""
    kw = {"settings": Settings(members=16, iterations=2), "serial": True,
          "forward": failing_for_some, "plots": False, "horizon": "2 years",
          "cost_members": 1, "maintenance": policy} | kw  # fmt: skip
    return tt.line(table, out, **kw)


@pytest.mark.slow
def test_the_lines_cost_is_that_of_lifecycle_on_the_transitions_own_calibration(tmp_path):
    # a trigger low enough that the real loop tamps the twin within a two-year horizon
    policy = MaintenancePolicy(trigger=1.5e-3)
    table = line_table(tmp_path / "in", n=1, failing=False)
    run = _costed_line(table, tmp_path / "out", policy, rank_by="cost")
    (rec,) = run.records
    assert rec["status"] == "done" and rec["cost_error"] is None and rec["cost_rank"] == 1
    (t,) = read_line_table(table, Horizon(2.0), EXAMPLE)
    cal = read_calibration(run.out / "transitions" / rec["folder"])
    life = LifecycleOptions(t.traffic_rate, 2.0, policy)
    res = calibrated_lifecycle(
        cal,
        t.design,
        t.vehicle,
        t.speed,
        t.direction,
        life,
        EXAMPLE,
        LongTermOptions(tolerance=0.05e-3),
        members=1,
    )
    assert rec["tampings"] == len(res.longterm.events) > 0
    assert rec["tamping_npv"] == res.cost.npv > 0  # bit for bit
    assert rec["tamping_npv_P50"] == res.calibration["npv_spread"]["P50"]
    start = res.calibration["start_mgt"] - res.calibration["last_survey_mgt"]
    first = res.calibration["first_tamping_years"] + start / t.traffic_rate * 1e6 / 19.5
    assert rec["first_tamping_years"] == pytest.approx(first, rel=1e-9)
    row = next(csv.DictReader((run.out / "line.csv").read_text().splitlines()))
    assert float(row["tamping_npv"]) == pytest.approx(rec["tamping_npv"], rel=1e-5)  # 6 digits
    assert row["currency"] == "EUR" and row["costs"] == "example"
    summary = json.loads((run.out / "summary.json").read_text())
    assert summary["rank_by"] == "cost" and summary["by_cost"] == [rec["name"]]
    page = (run.out / "transitions" / rec["folder"] / "report.html").read_text()
    assert "Life-cycle cost" in page and "NPV of tamping alone" in page
    assert "By cost" in (run.out / "report.html").read_text()
    dearer = replace(EXAMPLE, tamping_fixed=3 * EXAMPLE.tamping_fixed, source="dearer")
    again = _costed_line(table, tmp_path / "out", policy, costs=dearer)  # found: priced again
    (now,) = again.records
    assert now["reused"] and now["tamping_npv"] > rec["tamping_npv"]
    kept = json.loads((run.out / "transitions" / rec["folder"] / "record.json").read_text())
    assert kept["tamping_npv"] == now["tamping_npv"] and kept["costs"] == "dearer"
