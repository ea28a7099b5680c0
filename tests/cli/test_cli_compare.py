"""compare: result folders of one kind side by side, in 80 columns, as a report and a
figure; folders of different kinds or without a summary refused (exit 2)."""

import csv
import json

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.evaluation.limits import sr_thresholds
from tracktransition.inputs import load_design
from tracktransition.longterm.loop import LongTermResult
from tracktransition.track.layout import resolve_layout

DESIGN = load_design("benchmark")


def _longterm(out, s_far: float, sr_end: float):
    """A long-term folder of the benchmark with a settlement known in closed form: the
    open track at ``s_far``, falling linearly over the last 30 m before the slab."""
    lay = resolve_layout(DESIGN)
    d = lay.in_design
    x = lay.x[d]
    settles = (lay.has_ballast & (lay.settlement_factor > 0))[d]
    x_b = x[settles].max()
    s = np.where(settles, s_far * np.clip((x_b + 0.6 - x) / 30.0, 0, 1), 0.0)
    zero = np.zeros_like(x)
    versine = np.where((x > 10) & (x < 130), 0.0, np.nan)
    traffic = [0.0, 1e6, 2e6]
    res = LongTermResult(
        case=out.name,
        seat_number=lay.number[d],
        seat_x=x,
        direction="S",
        traffic=traffic,
        max_settlement=[0.0, s_far / 2, s_far],
        max_gap=[0.0] * 3,
        unsupported=[0] * 3,
        dynamic_factor=[0.0] * 3,
        cv=[0.0] * 3,
        max_sr=[0.0, sr_end / 2, sr_end],
        settlement=[0 * s, s / 2, s],
        gap=[zero] * 3,
        force=[zero + 1e5] * 3,
        level=[zero] * 3,
        versine=[versine] * 3,
        thresholds=sr_thresholds(300 / 3.6),
        completed=True,
        settles=settles,
    )
    tt.LongTerm(DESIGN, res).save(out, plots=False)
    return out


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("runs")
    return [
        _longterm(root / f"design-{i}", s, sr)
        for i, (s, sr) in enumerate([(3e-3, 2e-3), (2e-3, 6e-3), (1e-3, 1e-3)])
    ]


def _rows(stdout: str) -> dict[str, list[str]]:
    """The tables' rows as printed: quantity (its wrapped lines joined) to values."""
    rows, label = {}, None
    for line in stdout.splitlines():
        if not line.startswith("│"):
            continue
        cells = [c.strip() for c in line.split("│")[1:-1]]
        if any(cells[1:]):
            label = cells[0]
            rows[label] = rows.get(label, []) + cells[1:]
        elif label is not None:  # a wrapped quantity
            values = rows.pop(label)
            label = f"{label} {cells[0]}"
            rows[label] = values
    return rows


def test_the_key_figures_side_by_side(cli, folders, tmp_path):
    r = cli("compare", *folders, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert max(map(len, r.stdout.splitlines())) <= 80 and "…" not in r.stdout
    assert all(f.name in r.stdout for f in folders)
    rows = _rows(r.stdout)
    assert rows["Largest SR value [mm]"] == ["2", "6", "1"]
    assert rows["Differential settlement across the transition [mm]"] == ["3", "2", "1"]
    assert rows["SR_A first exceeded at [MGT]"][0] == "not reached"
    for f, text in zip(folders, rows["Largest settlement gradient [mm/m]"]):
        s = json.loads((f / "summary.json").read_text())
        assert text == f"{s['max_settlement_gradient_mm_per_m']:.4g}"


def test_the_csv_holds_the_summaries_values(cli, folders, tmp_path):
    assert cli("compare", *folders, "--out", tmp_path).returncode == 0
    rows = {r["quantity"]: r for r in csv.DictReader((tmp_path / "compare.csv").open())}
    for f in folders:
        s = json.loads((f / "summary.json").read_text())
        for name in ("differential_settlement_mm", "max_settlement_gradient_mm_per_m"):
            assert float(rows[name][f.name]) == pytest.approx(s[name], rel=1e-5)
    assert float(rows["differential_settlement_mm"][folders[0].name]) == pytest.approx(3.0)


def test_many_folders_wrap_into_tables_that_fit_80_columns(cli, folders, tmp_path):
    many = folders * 3  # the same folders again: the names repeat, the parents tell them apart
    r = cli("compare", *many, "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    assert max(map(len, r.stdout.splitlines())) <= 80
    assert r.stdout.count("┃ quantity") >= 2
    assert all(f"{i}: " in r.stdout for i in range(1, len(many) + 1))


def test_the_report_and_the_figure(cli, folders, tmp_path):
    r = cli("compare", *folders, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    page = (tmp_path / "compare.html").read_text(encoding="utf-8")
    assert page.count("data:image/png;base64,") == 1
    assert "Differential settlement across the transition [mm]" in page
    assert all(f.name in page for f in folders)
    assert (tmp_path / "compare.png").stat().st_size > 10_000


def test_folders_of_different_kinds_are_refused(cli, folders, tmp_path):
    static = tmp_path / "static"
    tt.static_analysis("standard").save(static, plots=False)
    r = cli("compare", folders[0], static, "--out", tmp_path / "out")
    r.assert_input_error("different kinds")
    assert "a static analysis" in " ".join(r.stderr.split())
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("case", ["empty", "missing", "one"])
def test_a_folder_without_summary_or_a_single_one_is_refused(cli, folders, tmp_path, case):
    (tmp_path / "empty").mkdir()
    other = {"empty": [tmp_path / "empty"], "missing": [tmp_path / "nope"], "one": []}[case]
    words = {"empty": "no summary.json", "missing": "no such folder", "one": "two or more"}
    cli("compare", folders[0], *other, "--out", tmp_path / "out").assert_input_error(words[case])
    assert not (tmp_path / "out").exists()
