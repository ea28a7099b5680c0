import tomllib

import pytest

from tracktransition import catalog
from tracktransition.inputs import InputError, design_from_dict, load_design
from tracktransition.io.files import design_to_toml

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
OURS = {"graded"}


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


def test_bare_numbers_are_si():
    d = design_from_dict(
        {"sections": [{"type": "ballasted", "length": 6, "pad": {"stiffness": 6.5e7}}]}
    )
    assert d.sections[0].pad.stiffness == 6.5e7


def test_file_errors(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_design(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("sections = [", encoding="utf-8")
    with pytest.raises(InputError, match="not a valid TOML"):
        load_design(bad)
    with pytest.raises(InputError, match="unknown design 'nope'"):
        load_design("nope")
