"""A design with no ballast that settles has no long-term behaviour: refused up front.

The long-term loop settles ballast only (§4). ``step-20-200`` (§3.3: sleepers on one
spring support) and any slab-only design have no such seat; a long-term run,
a life cycle, a long-term study or an uncertainty analysis of one is refused before
any train run, with exit code 2 and nothing written.
"""

import pytest

from tracktransition import api
from tracktransition.errors import InputError
from tracktransition.longterm.loop import require_settling_seats
from tracktransition.studies.spec import StudyError, expand
from tracktransition.studies.uncertainty import read_uncertainty


def test_the_built_in_spring_design_has_no_settling_seat():
    with pytest.raises(InputError, match="no rail seat has ballast that settles"):
        require_settling_seats(api.load_design("step-20-200"))


def test_a_design_with_ballast_has_settling_seats():
    assert require_settling_seats(api.load_design("benchmark")).size > 0


def test_the_long_term_api_refuses_before_any_train_run():
    with pytest.raises(InputError, match="step-20-200"):
        api.long_term("step-20-200", traffic="1 MGT", progress=pytest.fail)


@pytest.mark.parametrize("command", ["longterm", "lifecycle"])
def test_the_commands_refuse_with_exit_2_and_write_nothing(cli, tmp_path, command):
    out = tmp_path / "out"
    r = cli(command, "step-20-200", "--out", out, "--no-plots")
    r.assert_input_error("no rail seat has ballast that settles")
    assert not out.exists()


def test_a_long_term_study_of_it_is_refused_when_it_is_read():
    study = {"name": "s", "kind": "longterm", "designs": ["benchmark", "step-20-200"],
             "vehicles": ["P"], "speeds": [300], "directions": ["S"],
             "traffic": "1 MGT"}  # fmt: skip
    with pytest.raises(StudyError, match="step-20-200"):
        expand(study)


def test_a_static_study_of_it_is_fine():
    study = {"name": "s", "kind": "static", "designs": ["step-20-200"], "vehicles": ["P"],
             "speeds": [300], "directions": ["S"]}  # fmt: skip
    assert len(expand(study)) == 1


def test_an_uncertainty_analysis_of_it_is_refused_not_a_table_of_nan():
    table = {"designs": ["step-20-200"], "samples": 2,
             "base": {"kind": "longterm", "vehicle": "P", "speed": 300, "direction": "S",
                      "traffic": "1 MGT"},
             "settlement": {"gamma_cv": 0.2}}  # fmt: skip
    with pytest.raises(InputError, match="no rail seat has ballast that settles"):
        read_uncertainty(table)
