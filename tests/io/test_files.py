import tomllib

import pytest

from tracktransition import catalog
from tracktransition.inputs import InputError, design_from_dict, load_design
from tracktransition.io.files import design_to_toml
from tracktransition.model.design import Design, Pad
from tracktransition.track.sections import BallastedSection

EXPECTED = {
    "no-intervention",
    "standard",
    "benchmark",
    "SS",
    "SL",
    "FS",
    "L12",
    "L123",
    "L1234",
    "L123_U",
    "L123_U2",
    "scenario-1",
    "scenario-2",
    "scenario-3",
    "step-20-200",
    "gaps-25-27",
    "ideal-transition",
}


#: Designs of this tool beyond the dissertation.
OURS = {"graded", "bridge", "bridge-approach-slab", "culvert"}


def test_catalogue_holds_the_dissertation_designs():
    assert set(catalog.names("designs")) == EXPECTED | OURS
    assert catalog.names("rails") == ["60E1"]


@pytest.mark.parametrize("name", sorted(EXPECTED | OURS))
def test_show_round_trips(name):
    d = load_design(name)
    assert design_from_dict(tomllib.loads(design_to_toml(d))) == d


def test_written_design_carries_units():
    text = design_to_toml(load_design("standard"))
    assert 'stiffness = "65 kN/mm"' in text and 'bedding_modulus = "0.1 N/mm^3"' in text


def test_bare_numbers_are_refused_in_files_and_si_in_python():
    section = {"type": "ballasted", "length": "6 m", "pad": {"stiffness": 65}}
    with pytest.raises(InputError) as e:
        design_from_dict({"sections": [section]})
    assert (
        "sections[0].pad.stiffness: 65 has no unit; write a stiffness with its unit, such as "
        "'65 kN/mm' (as SI, 65 would be 65 N/m)" in str(e.value)
    )
    # zero is zero in every unit; a Design built in Python takes SI floats
    section["pad"]["stiffness"] = "65 kN/mm"
    d = design_from_dict(
        {"sections": [section], "rail": {"rayleigh_alpha": 0, "rayleigh_beta": "0"}}
    )
    assert Design(sections=[BallastedSection(pad=Pad(stiffness=6.5e7), length=6.0)]) == d


def test_file_errors(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_design(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("sections = [", encoding="utf-8")
    with pytest.raises(InputError, match="not a valid TOML"):
        load_design(bad)
    with pytest.raises(InputError, match="unknown design 'nope'"):
        load_design("nope")
