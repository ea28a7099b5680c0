"""Physical bounds: impossible values refused, unusual ones warned of, size limited."""

import sys
import warnings
from pathlib import Path

import pytest
from pydantic import ValidationError

from tracktransition import catalog
from tracktransition.inputs import design_from_dict, design_to_dict, load_design
from tracktransition.model.bounds import BoundsWarning

ROOT = Path(__file__).resolve().parents[2]


def _edit(path, value):
    d = design_to_dict(load_design("benchmark"))
    node = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return d


def test_no_built_in_design_is_unusual():
    with warnings.catch_warnings():
        warnings.simplefilter("error", BoundsWarning)
        for name in catalog.names("designs"):
            load_design(name)


@pytest.mark.parametrize(
    "path, value, words",
    [
        (("rail", "density"), "1e30 kg/m^3", "rail.density"),
        (("sections", 0, "pad", "stiffness"), "6.5e-08 kN/mm", "sections['ballasted track'].pad.stiffness"),
        (("sections", 0, "ballast", "thickness"), "350 km", "sections['ballasted track'].ballast.thickness"),
        (("sections", 0, "length"), "1e7 m", "sections['ballasted track'].length"),
        (("sections", 0, "seat_spacing"), "1e-6 m", "sections['ballasted track'].seat_spacing"),
        (("sections", 0, "seat_spacing"), "1e-300 m", "sections['ballasted track'].seat_spacing"),
    ],
)
def test_impossible_values_are_refused_at_once(path, value, words):
    with pytest.raises((ValidationError, ValueError), match=words.replace("[", r"\[")):
        design_from_dict(_edit(path, value))


def test_unusual_values_are_warned_of():
    with pytest.warns(BoundsWarning, match=r"sections\['ballasted track'\].pad.stiffness: 3000 kN/mm"):
        design_from_dict(_edit(("sections", 0, "pad", "stiffness"), "3000 kN/mm"))


def test_too_many_seats_are_refused(monkeypatch):
    monkeypatch.setenv("TRACKTRANSITION_MAX_SEATS", "100")
    from tracktransition.errors import InputError

    with pytest.raises(InputError, match="TRACKTRANSITION_MAX_SEATS"):
        load_design("benchmark")


def test_strict_makes_a_warning_an_error(cli, tmp_path):
    f = tmp_path / "d.toml"
    from tracktransition.io.files import design_to_toml

    f.write_text(design_to_toml(load_design("benchmark")).replace('"65 kN/mm"', '"3000 kN/mm"', 1))
    ok = cli("static", f, "--out", tmp_path / "a")
    assert ok.returncode == 0 and "usual range" in ok.stderr
    cli("--strict", "static", f, "--out", tmp_path / "b").assert_input_error("--strict")
    assert not (tmp_path / "b").exists()


def test_the_bounds_table_in_the_docs_is_current():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        from make_bounds_table import render
    finally:
        sys.path.pop(0)
    assert (ROOT / "docs" / "bounds.md").read_text(encoding="utf-8") == render()
