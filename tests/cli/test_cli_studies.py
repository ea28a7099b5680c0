"""The study commands: study, reproduce, report."""

import csv

import pytest


def test_report_is_one_self_contained_html(cli, tmp_path):
    assert cli("pass", "standard", "--out", str(tmp_path)).returncode == 0
    r = cli("report", str(tmp_path))
    assert r.returncode == 0, r.stderr
    page = (tmp_path / "report.html").read_text()
    assert page.count("data:image/png;base64,") >= 4  # design drawing and the figures
    assert "Dynamic factor (largest force above the static wheel load) [%]" in page
    assert "[[sections]]" in page
    assert "http://" not in page and "https://" not in page and "<script" not in page
    bad = cli("report", str(tmp_path / "nothing"))
    assert bad.returncode == 2 and "no such folder" in " ".join(bad.stderr.split())


@pytest.mark.parametrize(
    "body, words",
    [
        (
            'designs = ["standard"]\n[parameters]\n"design.sections.0.nope" = [1]\n',
            "unknown field 'nope'",
        ),
        ('designs = ["nowhere"]\n', "unknown design 'nowhere'"),
        ('designs = ["standard"]\nspeeds = []\n', "speeds: empty"),
    ],
)
def test_study_bad_input_writes_nothing(cli, body, words, tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(body, encoding="utf-8")
    out = tmp_path / "out"
    cli("study", str(f), "--out", str(out)).assert_input_error(words)
    assert not out.exists()


def test_study_unreachable_scheduler_and_unknown_reproduction(cli, tmp_path, monkeypatch):
    monkeypatch.setenv("TRACKTRANSITION_SCHEDULER_TIMEOUT", "1")  # not the default 10 s
    f = tmp_path / "s.toml"
    f.write_text('designs = ["standard"]\n', encoding="utf-8")
    r = cli("study", str(f), "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "--scheduler: cannot reach" in " ".join(r.stderr.split())
    assert not (tmp_path / "o").exists()
    r = cli("reproduce", "chapter-9", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "unknown study 'chapter-9'" in r.stderr
    r = cli("reproduce", "scenarios", "--rule", "sometimes", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "--rule: must be 'controlled' or 'literal'" in r.stderr


def test_study_serial_run_writes_dataset_and_table(cli, tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(
        'designs = ["standard"]\nspeeds = [160]\ndirections = ["B", "S"]\n', encoding="utf-8"
    )
    r = cli("study", str(f), "--serial", "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((tmp_path / "o" / "summary.csv").open()))
    assert [x["case"] for x in rows] == ["P-160-B-standard", "P-160-S-standard"]
    assert all(float(x["dynamic_factor_percent"]) > 0 for x in rows)
