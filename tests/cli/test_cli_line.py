"""`tracktransition line` as a user runs it: a bad row is refused up front with its row
and column named, exit 2 and nothing written; a small real line (the long-term loop as
the forward model) writes its ranking, its pages and a folder per transition, and a
second run finds every transition finished."""

import csv
import json

import pytest

from line_twins import DESIGN, survey_csv

HEADER = "name,design,measurements,speed,traffic_rate,opened"


def _table(tmp_path, *rows, header=HEADER, name="line.csv"):
    survey_csv(tmp_path / "s.csv", 3, 0.07)
    p = tmp_path / name
    p.write_text("\n".join([header, *rows]) + "\n")
    return p


GOOD = f"km 1,{DESIGN},s.csv,200,20 MGT/year,2015-03-01"

CASES = {
    "unknown design": (
        ["km 2,no-such-design,s.csv,200,20 MGT/year,2015-03-01"],
        "line.csv, line 3 (km 2): column 'design':",
    ),
    "missing measurements": (
        [f"km 2,{DESIGN},missing.csv,200,20 MGT/year,2015-03-01"],
        "line.csv, line 3 (km 2): column 'measurements': no such file",
    ),
    "bad speed unit": (
        [f"km 2,{DESIGN},s.csv,200 kmh,20 MGT/year,2015-03-01"],
        "line.csv, line 3 (km 2): column 'speed':",
    ),
    "bad rate": (
        [f"km 2,{DESIGN},s.csv,200,20,2015-03-01"],
        "line.csv, line 3 (km 2): column 'traffic_rate':",
    ),
    "bad date": (
        [f"km 2,{DESIGN},s.csv,200,20 MGT/year,2015-13-01"],
        "line.csv, line 3 (km 2): column 'opened': '2015-13-01' is not a date",
    ),
    "same name": ([GOOD], "line.csv, line 3 (km 1): column 'name': 'km 1' again"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_bad_row_is_refused_naming_row_and_column_and_nothing_is_written(cli, tmp_path, case):
    rows, words = CASES[case]
    out = tmp_path / "out"
    r = cli("line", _table(tmp_path, GOOD, *rows), "--out", out, "--serial")
    r.assert_input_error(words)
    assert not out.exists()


@pytest.mark.parametrize(
    "args, words",
    [
        (("--costs", "nowhere.toml"), "--costs:"),
        (("--costs", "no-such-prices"), "--costs:"),
        (("--rank-by", "soonest"), "--rank-by: one of tamping, risk, cost"),
        (("--rank-by", "cost", "--costs", "none"), "--rank-by: 'cost' needs costs"),
        (("--cost-members", "-1"), "--cost-members:"),
    ],
)
def test_bad_cost_options_are_refused_and_nothing_is_written(cli, tmp_path, args, words):
    out = tmp_path / "out"
    r = cli("line", _table(tmp_path, GOOD), *args, "--out", out, "--serial")
    r.assert_input_error(words)
    assert not out.exists()


def test_a_bad_costs_cell_names_its_row_and_column_and_nothing_is_written(cli, tmp_path):
    (tmp_path / "bad.toml").write_text('currency = "EUR"\ndiscount_rate = "lots"\n')
    t = _table(
        tmp_path,
        f"{GOOD},",
        f"km 2,{DESIGN},s.csv,200,20 MGT/year,2015-03-01,bad.toml",
        header=f"{HEADER},costs",
    )
    out = tmp_path / "out"
    r = cli("line", t, "--out", out)
    r.assert_input_error("line.csv, line 3 (km 2): column 'costs':")
    assert "discount_rate" in r.stderr
    assert not out.exists()


def test_report_out_writes_a_line_folders_page_where_it_is_told(cli, tmp_path):
    import tracktransition as tt
    from line_twins import failing_for_some, line_table
    from tracktransition.assimilation import Settings

    out = tmp_path / "out"
    tt.line(
        line_table(tmp_path / "in", n=2, failing=False),
        out,
        serial=True,
        costs=None,
        settings=Settings(members=8, iterations=1),
        forward=failing_for_some,
        plots=False,
    )
    own = (out / "report.html").read_text()
    (tmp_path / "pages").mkdir()
    r = cli("report", out, "--out", tmp_path / "pages")
    assert r.returncode == 0, r.stderr
    page = tmp_path / "pages" / "report.html"
    assert str(page) in "".join(r.stdout.split())  # the terminal may wrap the path
    text = page.read_text()
    for folder in ("km-12.4", "km-17.9"):
        assert f"href='../out/transitions/{folder}/report.html'" in text
    assert (out / "report.html").read_text() == own


def test_bad_measurements_are_named_with_their_own_line(cli, tmp_path):
    (tmp_path / "bad.csv").write_text("seat,traffic_mgt,settlement_mm\n1,0,0\n1,4,nan\n")
    t = _table(tmp_path, GOOD, f"km 2,{DESIGN},bad.csv,200,20 MGT/year,2015-03-01")
    r = cli("line", t, "--out", tmp_path / "out")
    r.assert_input_error("line 3 (km 2): column 'measurements':")
    assert "bad.csv, line 3: column 'settlement_mm'" in " ".join(r.stderr.split())
    assert not (tmp_path / "out").exists()


def test_an_override_that_names_no_field(cli, tmp_path):
    t = _table(tmp_path, f"{GOOD},9 m", header=f"{HEADER},design.sections.nowhere.length")
    r = cli("line", t, "--out", tmp_path / "out")
    r.assert_input_error("line 2 (km 1): column 'design.sections.nowhere.length':")
    assert not (tmp_path / "out").exists()


def test_unknown_column_and_a_date_horizon_without_an_opening_date(cli, tmp_path):
    r = cli(
        "line", _table(tmp_path, f"{GOOD},x", header=f"{HEADER},colour"), "--out", tmp_path / "o"
    )
    r.assert_input_error("unknown column 'colour'")
    t = _table(tmp_path, f"km 1,{DESIGN},s.csv,200,20 MGT/year,", name="b.csv")
    r = cli("line", t, "--horizon", "2030-01-01", "--out", tmp_path / "o")
    r.assert_input_error("b.csv, line 2 (km 1): column 'opened': the horizon is a date")
    r = cli("line", _table(tmp_path, GOOD), "--horizon", "2015-04-01", "--out", tmp_path / "o")
    r.assert_input_error("line 2 (km 1): column 'measurements': the last survey is not before")
    r = cli("line", t, "--horizon", "10", "--out", tmp_path / "o")
    r.assert_input_error("--horizon:")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("value", ["-1 year", "0 years", "nan years", "10 dB", "2030-02-30"])
def test_a_bad_horizon_is_refused(cli, tmp_path, value):
    r = cli("line", _table(tmp_path, GOOD), "--horizon", value, "--out", tmp_path / "o")
    r.assert_input_error("--horizon:")
    assert not (tmp_path / "o").exists()


def test_a_toml_table_with_defaults_is_read_as_the_csv(tmp_path):
    from tracktransition.io.line_table import read_line_table

    survey_csv(tmp_path / "s.csv", 3, 0.07)
    (tmp_path / "line.toml").write_text(
        '[defaults]\ntraffic_rate = "20 MGT/year"\nopened = "2015-03-01"\n'
        f'[[transitions]]\nname = "km 1"\ndesign = "{DESIGN}"\nmeasurements = "s.csv"\n'
        'speed = 200\n"design.sections.subsection.length" = "4.8 m"\n'
    )
    (t,) = read_line_table(tmp_path / "line.toml")
    (c,) = read_line_table(_table(tmp_path, GOOD))
    assert t.traffic_rate == c.traffic_rate and t.speed == c.speed and t.opened == c.opened
    assert t.design.sections[1].length == pytest.approx(4.8)
    assert t.source["overrides"] == {"design.sections.subsection.length": "4.8 m"}
    bad = tmp_path / "bad.toml"
    bad.write_text('[[transitions]]\nname = "km 1"\n')
    with pytest.raises(ValueError, match="transition 1: missing column 'design'"):
        read_line_table(bad)


@pytest.mark.slow
def test_a_small_real_line_writes_its_ranking_and_a_folder_per_transition(cli, tmp_path):
    survey_csv(tmp_path / "t.csv", 5, 0.5)
    t = _table(tmp_path, GOOD, f"km 2,{DESIGN},t.csv,230 km/h,30 MGT/year,2016-09-15")
    out = tmp_path / "out"
    args = (
        "line",
        t,
        "--members",
        "4",
        "--iterations",
        "1",
        "--horizon",
        "1 year",
        "--tolerance",
        "0.5 mm",
        "--serial",
        "--out",
        out,
    )
    r = cli(*args)
    assert r.returncode == 0, r.stderr
    for f in ("line.csv", "summary.json", "ranking.png", "report.html"):
        assert (out / f).is_file(), f
    rows = list(csv.DictReader((out / "line.csv").open()))
    assert sorted(int(x["tamping_rank"]) for x in rows) == [1, 2]
    assert sorted(int(x["cost_rank"]) for x in rows) == [1, 2]  # the example's prices
    assert all(x["currency"] == "EUR" and float(x["tamping_npv"]) >= 0 for x in rows)
    assert "cost: NPV of tamping alone to the horizon" in " ".join(r.stdout.split())
    for x in rows:
        folder = out / "transitions" / x["folder"]
        s = json.loads((folder / "summary.json").read_text())
        assert s["forecast"]["SR_A"]["p_exceeded_by"] == pytest.approx(
            float(x["SR_A_p_by_horizon"])
        )
        assert (folder / "report.html").is_file() and (folder / "assimilation.nc").is_file()
    again = cli(*args)
    assert again.returncode == 0, again.stderr
    assert "2 found finished" in " ".join(again.stdout.split())
