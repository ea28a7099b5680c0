"""The static commands as a user meets them: static, design-pads, bad input."""

import csv
import json

import pytest


def test_static_writes_csv_summary_and_figures(cli, tmp_path):
    r = cli("static", "standard", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((tmp_path / "static.csv").open()))
    assert list(rows[0]) == [
        "seat",
        "x_m",
        "section",
        "deflection_mm",
        "track_stiffness_kN_per_mm",
        "gap_mm",
    ]
    assert rows[0]["seat"] == "1" and rows[-1]["seat"] == "241" and len(rows) == 241
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["sections"][0]["name"] == "ballasted track"
    assert s["din_en_16432_2_met"] is True
    assert 0 < s["max_adjacent_deflection_difference_mm"] < 0.5
    assert (tmp_path / "static_stiffness.png").stat().st_size > 1000
    assert (tmp_path / "design.toml").exists()


def test_static_with_settlement_reports_gaps(cli, tmp_path):
    f = tmp_path / "s.csv"
    f.write_text("seat,settlement_mm\n150,2.0\n151,2.0\n", encoding="utf-8")
    r = cli(
        "static", "no-intervention", "--settlement", str(f), "--out", str(tmp_path), "--no-plots"
    )
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["unsupported_sleepers"] >= 1 and 0 < s["max_gap_mm"] < 2.0


@pytest.mark.parametrize("depth_mm, verdict", [(0.3, "met"), (3.0, "NOT met")])
def test_static_with_settlement_judges_the_hanging_sleepers(cli, tmp_path, depth_mm, verdict):
    f = tmp_path / "s.csv"
    rows = "".join(f"{n},{depth_mm}\n" for n in (40, 41, 42))
    f.write_text("seat,settlement_mm\n" + rows, encoding="utf-8")
    r = cli("static", "standard", "--settlement", f, "--out", tmp_path / "o", "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    text = " ".join(r.stdout.split())
    assert f"largest deflection {s['max_deflection_mm']:.3f} mm" in text
    assert f"deflection step {s['hanging_deflection_step_mm']:.3f} mm" in text
    assert text.count(f"limit 0.5 mm {verdict}") == 1 + (verdict == "met")  # sections met too
    assert s["din_en_16432_2_met_at_hanging_sleepers"] is (verdict == "met")


@pytest.mark.parametrize(
    "args, words",
    [
        (("static", "nope"), "unknown design"),
        (("static", "standard", "--load", "5 kg"), "--load"),
        (("static", "standard", "--load", "-3 kN"), "--load: the static point load must lie"),
        (("static", "standard", "--load", "1e-300 kN"), "within 100 N and 10 MN"),
        (("pass", "standard", "--speed", "1e-300"), "below 1 km/h"),
        (("design-pads", "--bedding", "1 m"), "--bedding"),
        (("design-pads", "--subsections", "0"), "--subsections"),
        (("show", "missing.toml"), "no such file"),
    ],
)
def test_bad_input_exit_code_2_without_traceback(cli, args, words):
    r = cli(*args)
    assert r.returncode == 2
    assert words in r.stderr
    assert "Traceback" not in r.stderr


def test_bad_design_file_names_the_field(cli, tmp_path):
    f = tmp_path / "d.toml"
    f.write_text(
        '[[sections]]\ntype = "ballasted"\nlength = "6 m"\npad = { stiffness = "65 kN" }\n',
        encoding="utf-8",
    )
    r = cli("static", str(f), "--out", str(tmp_path))
    assert r.returncode == 2 and "sections[0].pad.stiffness" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "static.csv").exists()


def test_design_pads_reproduces_table_6_6(cli, tmp_path):
    r = cli(
        "design-pads",
        "--bedding",
        "0.10 N/mm^3",
        "--bedding",
        "0.10 N/mm^3",
        "--bedding",
        "0.16 N/mm^3",
        "--out",
        str(tmp_path),
    )
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((tmp_path / "pad_design.csv").open()))
    pads = [float(x["pad_stiffness_kN_per_mm"]) for x in rows]
    assert pads == pytest.approx([48, 38, 28], rel=0.05)
    assert (tmp_path / "pad_curves.png").exists()
