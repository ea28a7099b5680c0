"""Every count a user controls has a stated limit, checked before the work starts.

Each case asks for more than its limit and must be refused at once (a time bound of a
few seconds where the work would take minutes or never end), naming what it asked
for and the limit; the environment limits refuse a NaN instead of dropping the limit.
"""

import time

import pytest

from tracktransition import api
from tracktransition.errors import InputError
from tracktransition.inputs import design_from_dict, design_to_dict, load_design
from tracktransition.lcc.run import LifecycleOptions
from tracktransition.longterm.loop import LongTermOptions
from tracktransition.longterm.maintenance import MaintenancePolicy
from tracktransition.model.limits import LIMITS, check_limit, limit
from tracktransition.studies.spec import StudyError, expand


def _fast(seconds=5.0):
    class Clock:
        def __enter__(self):
            self.t0 = time.perf_counter()

        def __exit__(self, *exc):
            assert time.perf_counter() - self.t0 < seconds, "refused only after the work"

    return Clock()


@pytest.mark.parametrize("text", ["nan", "NaN", "inf", "-5", "0", "lots"])
def test_an_environment_limit_must_be_a_positive_number(monkeypatch, text):
    monkeypatch.setenv("TRACKTRANSITION_MAX_STEPS", text)
    with pytest.raises(InputError, match=r"TRACKTRANSITION_MAX_STEPS: .* is not a limit"):
        limit("steps")


def test_an_environment_limit_replaces_the_default(monkeypatch):
    monkeypatch.setenv("TRACKTRANSITION_MAX_CASES", "12")
    assert limit("study_cases") == 12.0
    with pytest.raises(InputError, match=r"study: 13 cases of one study, .* more than the limit"):
        check_limit("study_cases", 13, "study")


def test_a_nan_count_is_over_any_limit():
    with pytest.raises(InputError):
        check_limit("seats", float("nan"), "sections")


def test_every_limit_is_in_the_generated_docs():
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    sys.path.insert(0, str(root / "scripts"))
    try:
        from make_bounds_table import render
    finally:
        sys.path.pop(0)
    text = render()
    for lim in LIMITS.values():
        assert lim.what in text


def test_twenty_thousand_one_bay_sections_are_refused_before_validation():
    d = design_to_dict(load_design("benchmark"))
    one_bay = dict(d["sections"][0], length="0.6 m", name="bay")
    d["sections"] = [one_bay] * 21_000
    with _fast(), pytest.raises(InputError, match="21,000 sections of a design"):
        design_from_dict(d)


def test_a_fastening_curve_of_100_000_points_is_refused_before_validation():
    d = design_to_dict(load_design("benchmark"))
    aux = next(c for c in d["components"] if c["type"] == "auxiliary_rail")
    aux["fastening"] = {"name": "long", "deflection": [f"{i * 1e-3:g} mm" for i in range(100_000)],
                        "force": [f"{i:g} N" for i in range(100_000)]}  # fmt: skip
    with _fast(), pytest.raises(InputError, match="100,000 points of a fastening curve"):
        design_from_dict(d)


def test_a_study_of_810_000_cases_is_refused_before_a_design_is_read():
    study = {"name": "big", "kind": "static", "designs": ["benchmark"] * 90,
             "speeds": list(range(100, 190)), "vehicles": ["P"], "directions": ["S"],
             "parameters": {"design.gravity": [f"{9.7 + i / 1e3:g} m/s^2"
                                               for i in range(100)]}}  # fmt: skip
    with _fast(), pytest.raises(StudyError, match="810,000 cases of one study"):
        expand(study)


def test_design_pads_with_100_000_subsections_is_refused_at_once(cli):
    with _fast(30.0):
        r = cli("design-pads", "--subsections", "100000")
    r.assert_input_error("--subsections: 100,000 transition subsections")
    with pytest.raises(InputError, match="subsections"):
        api.design_pads(100_000, [1e8])


def test_a_life_cycle_beyond_the_traffic_limit_is_refused():
    # 25 Hz of axle loads for 30 years: 2.4e10 axle loads, beyond the 1e8 of longterm
    rate = 25.0 * 365.25 * 86400
    with pytest.raises(InputError, match="axle loads of a long-term run or a life cycle"):
        LifecycleOptions(rate, 30.0, MaintenancePolicy())


def test_a_tamping_every_few_axle_loads_is_refused():
    rate = 25e9 / 19.5e3  # 25 MGT a year
    policy = MaintenancePolicy(interval=rate / (365.25 * 86400))  # every second
    with pytest.raises(InputError, match="tampings of one life cycle"):
        LifecycleOptions(rate, 30.0, policy)


@pytest.mark.parametrize(
    "args, words",
    [(("--maintenance", "1 s"), "--maintenance:"),
     (("--traffic-rate", "25 Hz"), "--traffic-rate x --years:")],
)  # fmt: skip
def test_the_lifecycle_command_names_the_option(cli, tmp_path, args, words):
    with _fast(30.0):
        r = cli("lifecycle", "benchmark", *args, "--out", tmp_path / "out", "--no-plots")
    r.assert_input_error(words)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name, value", [("delta_s", 1e-12), ("tolerance", 1e-12),
                                         ("substep", 1e-9)])  # fmt: skip
def test_a_settlement_step_that_would_never_end_is_refused(name, value):
    with pytest.raises(ValueError, match=rf"{name}: .* below"):
        LongTermOptions(**{name: value})


def test_the_literal_rule_with_a_nanometre_step_is_refused_by_the_command(cli, tmp_path):
    r = cli("longterm", "benchmark", "--rule", "literal", "--delta-s", "1e-9 mm",
            "--out", tmp_path / "out", "--no-plots")  # fmt: skip
    r.assert_input_error("--delta-s: 1e-09 mm is below 0.01 mm")


@pytest.mark.parametrize(
    "reader, name, count, words",
    [("sensitivity", "sensitivity-benchmark", 2**16, "samples: 65536 x (2 x"),
     ("uncertainty", "uncertainty-transition", 20_000, "samples: 20000 x 2 design(s)"),
     ("optimise", "optimise-transition", 100_000, "trials: expected a whole number from 1 to")],
)  # fmt: skip
def test_a_search_beyond_the_case_limit_is_refused_when_it_is_read(reader, name, count, words):
    from tracktransition import catalog
    from tracktransition.studies.optimise import read_optimisation
    from tracktransition.studies.sensitivity import read_sensitivity
    from tracktransition.studies.uncertainty import read_uncertainty

    read = {"sensitivity": read_sensitivity, "uncertainty": read_uncertainty,
            "optimise": read_optimisation}[reader]  # fmt: skip
    with _fast(), pytest.raises(StudyError) as e:
        read(catalog.read("studies", name), count)
    assert words in str(e.value)
