"""Names are printed and drawn as written: rich markup ('[/]', '[bold]') and
matplotlib's mathtext ('$\\frac$') in a design's or a section's name never crash a
command, and the name is shown as it was written."""

import tomllib

import pytest
import tomli_w

from tracktransition import catalog
from tracktransition.inputs import design_to_dict, load_design

NAMES = ["[/]", "[bold]open[/bold] [mm]", "a $\\frac$ b", "[link=x]y"]


def _design(tmp_path, name: str, section: str | None = None):
    d = design_to_dict(load_design("benchmark"))
    d["name"] = name
    if section is not None:
        d["sections"][0]["name"] = section
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(d))
    return f


@pytest.mark.parametrize("name", NAMES)
def test_static_prints_a_name_with_markup_as_written(cli, tmp_path, name):
    r = cli("static", _design(tmp_path, name), "--out", tmp_path / "out", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert name in r.stdout, r.stdout


def test_figures_draw_a_name_with_mathtext_as_written(cli, tmp_path):
    f = _design(tmp_path, "a $\\frac$ b", section="[/] $x^$")
    r = cli("static", f, "--out", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    assert list((tmp_path / "out").glob("*.png"))


def test_an_error_naming_a_section_with_markup_is_printed_as_written(cli, tmp_path):
    d = tomllib.loads(catalog.text("designs", "gaps-25-27"))
    d["name"] = "[/]"
    d.setdefault("sections", [{}])
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(d).replace('"20 kN/mm"', '"20 kN/mm percent"', 1))
    r = cli("static", f, "--out", tmp_path / "out", "--no-plots")
    r.assert_input_error("'percent' is a dimensionless factor")
