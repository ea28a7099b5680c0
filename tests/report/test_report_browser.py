"""The report in a real headless browser (scripts/check_report_browser.py): every image
loads, no table runs off the page without its scrolling wrapper, a screenshot is written.
Skipped where playwright or a Chromium is missing."""

import pytest

from scripts_loader import load_script
from tracktransition.plots.figure import pyplot, save
from tracktransition.report import write_report

pytest.importorskip("playwright.sync_api")
browser = load_script("check_report_browser")
if browser.find_chromium() is None:
    pytest.skip("no chromium on the PATH", allow_module_level=True)


def test_a_report_renders_with_every_image_and_no_table_off_the_page(tmp_path, capsys):
    head = ["case", "speed_kmh", "max_sr_mm", "SR_A_exceeded_at_axle_loads", "error"]
    long_name = "P-300-S-" + "a-very-long-design-name-" * 8
    rows = [",".join(head), f"{long_name},300,2.5,,", f"{long_name}x,300,6.5,1e5,"]
    (tmp_path / "summary.csv").write_text("\n".join(rows) + "\n")
    fig, ax = pyplot().subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1])
    save(fig, tmp_path / "settlement.png", dpi=40)
    shot = tmp_path / "shot.png"
    assert browser.main([str(tmp_path), "--screenshot", str(shot), "--width", "800"]) == 0
    assert "0 problems" in capsys.readouterr().out
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_check_finds_a_broken_image_and_a_table_off_the_page(tmp_path):
    wide = "<td>" + "x" * 400 + "</td>"
    page = tmp_path / "bad.html"
    page.write_text(
        "<!doctype html><html><body><img alt='gone' src='data:image/png;base64,AAAA'>"
        f"<table><tr><th>wide</th>{wide}</tr></table>"
        f"<div style='overflow-x:auto'><table><tr><th>fine</th>{wide}</tr></table></div>"
        "</body></html>"
    )
    checks = browser.check_report(page, tmp_path / "bad.png", width=800)
    found = browser.problems(checks)
    assert checks["broken"] == ["gone"] and checks["overflowing"] == ["wide"]
    assert any("image not loaded" in p for p in found)
    assert any("not in a scrolling wrapper: wide" in p for p in found)


def test_a_study_of_32_cases_shows_its_ranking_on_the_first_screen(study_folder, tmp_path):
    page = write_report(study_folder)
    checks = browser.check_report(page, tmp_path / "study.png", width=1280)
    assert browser.problems(checks) == []
    assert checks["first_screen"][0] == "Ranking"
    assert checks["images"] == 2  # the key-figure bars and the histories of a few cases
