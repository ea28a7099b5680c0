"""Messages in the words the user typed: a close name suggested, the option as written
(--direction, not direction:), a section by its name."""

import pytest
import tomli_w

from tracktransition.catalog import did_you_mean
from tracktransition.inputs import design_to_dict, load_design


@pytest.mark.parametrize(
    "args, words",
    [(("static", "standrad"), "unknown design 'standrad' (did you mean 'standard'?)"),
     (("static", "Benchmark"), "(did you mean 'benchmark'?)"),
     (("pass", "standard", "--vehicle", "SIMPACK"), "(did you mean 'SIMPACK-coach'?)"),
     (("study", "chapter6"), "(did you mean 'chapter-6'?)")],
)  # fmt: skip
def test_an_unknown_name_gets_the_closest_known_one(cli, tmp_path, args, words):
    cli(*args, "--out", tmp_path / "out").assert_input_error(words)


def test_no_suggestion_when_nothing_is_close():
    assert did_you_mean("zzzzzz", ["standard", "benchmark"]) == ""


@pytest.mark.parametrize(
    "args, words",
    [(("pass", "benchmark", "--direction", "X"), "--direction: must be B"),
     (("pass", "benchmark", "--monitor", "-5"), "--monitor: seat -5 is not a seat of the design"),
     (("pass", "benchmark", "--monitor", "100000"), "--monitor: seat 100000"),
     (("pass", "benchmark", "--time-step", "1 s"), "--time-step:"),
     (("longterm", "benchmark", "--n0", "inf"), "--n0: must be a finite number, not inf"),
     (("longterm", "benchmark", "--n0", "0.5"), "--n0: must be at least 1"),
     (("settlement-laws", "--n0", "1e-300"), "--n0: 1e-300 cycles is outside [1, 1e+12]")],
)  # fmt: skip
def test_a_library_field_is_shown_as_the_option_typed(cli, tmp_path, args, words):
    r = cli(*args, "--out", tmp_path / "out", *(["--no-plots"] if args[0] != "settlement-laws"
                                               else []))  # fmt: skip
    r.assert_input_error(words)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("n0", ["0", "-5", "nan", "1e-300", "inf"])
def test_settlement_laws_refuses_every_bad_n0(cli, tmp_path, n0):
    cli("settlement-laws", "--n0", n0, "--out", tmp_path / "out").assert_input_error("--n0:")


def test_a_design_error_names_the_section_by_its_name(cli, tmp_path):
    d = design_to_dict(load_design("benchmark"))
    d["sections"][1]["pad"]["stiffness"] = "60 kN"
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(d))
    r = cli("static", f, "--out", tmp_path / "out", "--no-plots")
    r.assert_input_error("sections['subsection 3'].pad.stiffness: '60 kN' is not a stiffness")


def test_two_sections_of_one_name_are_named_by_index(cli, tmp_path):
    d = design_to_dict(load_design("benchmark"))
    d["sections"][1]["name"] = d["sections"][0]["name"]
    d["sections"][1]["pad"]["stiffness"] = "60 kN"
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(d))
    r = cli("static", f, "--out", tmp_path / "out", "--no-plots")
    r.assert_input_error("sections[1].pad.stiffness")
