"""The case-building step the searches share, the static kind, drawn irregularity in
studies, and the seat_scatter component."""

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.studies.runner import run_case
from tracktransition.studies.search import OUTPUTS, output_value
from tracktransition.studies.spec import StudyError, expand, single_case
from tracktransition.track.layout import resolve_layout


def test_single_case_sets_values_and_leaves_out_components():
    c = single_case(
        {"kind": "static", "designs": ["standard"]},
        {
            "design.sections.subsection 1.pad.stiffness": "30 kN/mm",
            "design.components.auxiliary rail.present": False,
            "design.components.auxiliary rail.end": "not even read",
        },
    )
    assert c.design.sections[3].pad.stiffness == pytest.approx(30e6)
    assert "auxiliary rail" not in [x.name for x in c.design.components]
    plain = single_case({"kind": "static", "designs": ["standard"]}, {})
    assert plain.design == tt.load_design("standard")  # no edit: the design as it is


@pytest.mark.parametrize(
    "base, words",
    [
        ({"designs": ["standard", "benchmark"]}, "designs: give exactly one"),
        ({"designs": ["standard"], "kind": "static", "load": "-3 kN"}, "load"),
    ],
)
def test_single_case_refuses(base, words):
    with pytest.raises(StudyError, match=words):
        single_case(base, {})


def test_static_kind_gives_the_static_summary():
    rec = run_case(single_case({"kind": "static", "designs": ["standard"]}, {}))
    assert rec["error"] is None
    ref = tt.static_analysis("standard").summary
    got = output_value(rec, "max_adjacent_deflection_difference_mm")
    assert got == pytest.approx(ref.max_adjacent_deflection_difference_mm, rel=1e-9)


def test_a_study_draws_its_irregularity_per_seed():
    study = {
        "kind": "pass",
        "designs": ["benchmark"],
        "irregularity": {"spectrum": "german-low"},
        "parameters": {"irregularity.seed": [1, 2]},
    }
    a, b = expand(study)
    assert a.key != b.key
    assert a.pass_options == b.pass_options  # the profile is the case's, not an option
    xa, ea = a.profile
    _, eb = b.profile
    lay = resolve_layout(a.design)
    # the profile reaches beyond the outer seats, where the train's wheels start
    assert xa[0] <= lay.x[0] - 50 and xa[-1] >= lay.x[-1] + 50
    assert not np.allclose(ea, eb)
    with pytest.raises(StudyError, match="needs an \\[irregularity\\] table"):
        expand({"designs": ["benchmark"], "parameters": {"irregularity.seed": [1]}})


def test_api_profile_covers_a_long_term_run():
    x, _ = tt.rail_irregularity("benchmark", spectrum="german-low", seed=1)
    lay = resolve_layout(tt.load_design("benchmark"))
    assert x[0] <= lay.x[0] - 50 and x[-1] >= lay.x[-1] + 50


def test_seat_scatter_multiplies_bedding_and_settlement_factor():
    d = tt.load_design("benchmark")
    lay = resolve_layout(d)
    x = lay.x[lay.in_design]
    comp = {
        "type": "seat_scatter",
        "start": f"{x[0]} m",
        "end": f"{x[-1]} m",
        "x": [f"{v} m" for v in x],
        "bedding_factor": [2.0] * x.size,
        "settlement_factor": [0.5] * x.size,
    }
    c = single_case({"kind": "static", "designs": ["benchmark"]}, {}, (comp,))
    new = resolve_layout(c.design)
    ball = lay.has_ballast & lay.in_design
    np.testing.assert_allclose(new.support_bedding[ball], 2.0 * lay.support_bedding[ball])
    np.testing.assert_allclose(new.settlement_factor[ball], 0.5 * lay.settlement_factor[ball])
    slab = ~lay.has_ballast
    np.testing.assert_allclose(new.support_bedding[slab], lay.support_bedding[slab])
    with pytest.raises(StudyError, match="one value per position"):
        single_case(
            {"kind": "static", "designs": ["benchmark"]}, {}, (dict(comp, bedding_factor=[1.0]),)
        )


def test_outputs_cover_the_summaries_and_the_thresholds():
    names = OUTPUTS.names()
    for n in (
        "max_sr_mm",
        "dynamic_factor_percent",
        "npv",
        "construction_cost",
        "max_adjacent_deflection_difference_mm",
        "mgt_to_SR_100",
    ):
        assert n in names
    rec = {"summary": {"mgt": 80.0, "SR_100_exceeded_at_mgt": None}}
    assert output_value(rec, "mgt_to_SR_100") == 80.0  # censored at the run's traffic
    assert output_value({"error": "x"}, "max_sr_mm") is None


def test_a_name_with_dots_is_addressed_in_brackets():
    from tracktransition.studies.spec import split_path

    assert split_path("design.components.[USP 0.2 N/mm^3].present") == [
        "design", "components", "USP 0.2 N/mm^3", "present"]  # fmt: skip
    c = single_case({"kind": "static", "designs": ["L123_U2"]},
                    {"design.components.[USP 0.2 N/mm^3].bedding_modulus": "0.3 N/mm^3",
                     "design.components.[USP 0.1 N/mm^3].present": False})  # fmt: skip
    names = {x.name: x for x in c.design.components}
    assert "USP 0.1 N/mm^3" not in names
    assert names["USP 0.2 N/mm^3"].bedding_modulus == pytest.approx(0.3e9)
    with pytest.raises(StudyError, match="without its"):
        split_path("design.components.[USP.present")


@pytest.mark.parametrize(
    "field, value, words",
    [
        ("load", "1e-300 kN", "within 100 N and 10 MN"),  # found by the fuzzing benchmark
        ("speeds", 1e-300, "below 1 km/h"),  # it overflowed the step count
        ("load", 95600, "95600 has no unit; write a force with its unit, such as '95.6 kN'"),
    ],
)
def test_fuzz_findings_are_refused_before_anything_runs(field, value, words):
    study = {"name": "s", "kind": "static", "designs": ["benchmark"], field: value}
    with pytest.raises(StudyError, match=words):
        expand(study)
