"""Physical bounds: impossible values refused, unusual ones warned of, size limited."""

import sys
import tomllib
import warnings
from pathlib import Path

import pytest
import tomli_w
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
        (
            ("sections", 0, "pad", "stiffness"),
            "6.5e-08 kN/mm",
            "sections['ballasted track'].pad.stiffness",
        ),
        (
            ("sections", 0, "ballast", "thickness"),
            "350 km",
            "sections['ballasted track'].ballast.thickness",
        ),
        (("sections", 0, "length"), "1e7 m", "sections['ballasted track'].length"),
        (("sections", 0, "seat_spacing"), "1e-6 m", "sections['ballasted track'].seat_spacing"),
        (("sections", 0, "seat_spacing"), "1e-300 m", "sections['ballasted track'].seat_spacing"),
    ],
)
def test_impossible_values_are_refused_at_once(path, value, words):
    with pytest.raises((ValidationError, ValueError), match=words.replace("[", r"\[")):
        design_from_dict(_edit(path, value))


def test_unusual_values_are_warned_of():
    with pytest.warns(
        BoundsWarning, match=r"sections\['ballasted track'\].pad.stiffness: 3000 kN/mm"
    ):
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


#: Fields that are positions along the track: the layout checks them, not a range.
POSITIONS = {"start", "end", "x"}


def _quantity_fields():
    from tracktransition.messages import _strip
    from tracktransition.model import design as m
    from tracktransition.model.vehicle import Vehicle
    from tracktransition.units import quantity_spec

    classes = [m.Design, m.Rail, m.Pad, m.Sleeper, m.Ballast, m.Subgrade, m.SlabSupport,
               m.SpringSupport, Vehicle, *(c for _, c in m.SECTIONS.items()),
               *(c for _, c in m.COMPONENTS.items())]  # fmt: skip
    for cls in classes:
        for name, info in cls.__pydantic_fields__.items():
            tp, meta = _strip(info.annotation, tuple(info.metadata))
            if quantity_spec(meta) is not None and tp is float and name not in POSITIONS:
                yield cls.__name__, name


def test_every_physical_field_of_the_built_in_types_has_bounds():
    from tracktransition.model.bounds import BOUNDS

    missing = [f"{c}.{n}" for c, n in _quantity_fields() if (c, n) not in BOUNDS]
    assert not missing, f"add them to model.bounds.BOUNDS: {missing}"


def test_no_built_in_vehicle_is_unusual():
    from tracktransition.inputs import load_vehicle

    with warnings.catch_warnings():
        warnings.simplefilter("error", BoundsWarning)
        for name in catalog.names("vehicles"):
            load_vehicle(name)


@pytest.mark.parametrize(
    "path, value, words",
    [(("sections", 0, "ballast", "thickness"), "1e-320 m", "ballast.thickness"),
     (("sections", 0, "seat_spacing"), "1e-320 m", "seat_spacing: .* infinitely many"),
     (("sections", 3, "seat_spacing"), "5e-324 m", "seat_spacing"),
     (("sections", 0, "sleeper", "width"), "1e-320 m", "sleeper.width"),
     (("sections", 0, "ballast", "angle"), "1e-300 degree", "ballast.angle"),
     (("sections", 0, "subgrade", "damping"), "1e30 kN*s/m", "subgrade.damping")],
)  # fmt: skip
def test_a_subnormal_or_absurd_value_is_refused_by_its_bound(path, value, words):
    with pytest.raises(ValueError, match=words):
        design_from_dict(_edit(path, value))


def test_a_component_field_beyond_its_hard_bound_is_refused():
    d = design_to_dict(load_design("graded"))
    i = next(i for i, c in enumerate(d["components"]) if c["type"] == "graded_subgrade")
    d["components"][i]["bedding_end"] = "1e5 N/mm^3"
    with pytest.raises(ValueError, match=r"components\['[^']+'\].bedding_end: 1e\+05 N/mm\^3"):
        design_from_dict(d)


def test_a_vehicle_field_beyond_its_hard_bound_is_refused():
    from tracktransition.inputs import vehicle_from_dict

    v = tomllib.loads(catalog.text("vehicles", "P"))
    v["wheelset_mass"] = "1e-320 kg"
    with pytest.raises(ValueError, match="wheelset_mass"):
        vehicle_from_dict(v)


@pytest.mark.parametrize(
    "edits, words",
    [({"width": "0.7 m"}, "is not less than the seat spacing 0.6 m"),
     ({"width": "0.6 m"}, "is not less than the seat spacing 0.6 m"),
     ({"width": "0.4 m", "effective_length": "0.35 m"}, "effective length 0.35 m")],
)  # fmt: skip
def test_a_sleeper_impossible_with_its_spacing_or_length_is_refused(edits, words):
    d = design_to_dict(load_design("benchmark"))
    d["sections"][0]["sleeper"].update(edits)
    with pytest.raises(ValueError) as e:
        design_from_dict(d)
    assert "sections['ballasted track'].sleeper.width" in str(e.value)
    assert words in str(e.value)


def test_thin_ballast_under_a_wide_sleeper_is_an_input_error_not_a_math_error(cli, tmp_path):
    d = design_to_dict(load_design("benchmark"))
    for s in d["sections"]:
        if s["type"] == "ballasted":
            s["ballast"]["thickness"], s["sleeper"]["width"] = "1e-6 m", "1.9 m"
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(d))
    r = cli("static", f, "--out", tmp_path / "out", "--no-plots")
    r.assert_input_error("ballast.thickness: 1e-06 m is impossible here")
