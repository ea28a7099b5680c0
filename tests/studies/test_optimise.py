"""Optimisation: a cheap objective with a known optimum, resuming, and bad input."""

import json
from pathlib import Path

import pytest
import tomli_w

import tracktransition as tt
from tracktransition.studies import runner
from tracktransition.studies.optimise import Constraint, Objective, dominates, read_optimisation
from tracktransition.studies.spec import StudyError

#: Two ballasted sections on the same subgrade: the adjacent-section deflection
#: difference vanishes when section b's pad equals section a's (60 kN/mm), and grows
#: with the distance from it either way; nothing else changes.
TWO_SECTIONS = (Path(__file__).parents[1] / "data" / "two-sections.toml").read_text()


@pytest.fixture
def design_file(tmp_path):
    f = tmp_path / "two.toml"
    f.write_text(TWO_SECTIONS)
    return f


def _table(design_file, trials=20, **extra):
    return {
        "search": "optimise",
        "name": "pad-b",
        "trials": trials,
        "seed": 3,
        "startup_trials": 5,
        "base": {"kind": "static", "design": str(design_file)},
        "variables": {
            "design.sections.b.pad.stiffness": {"low": "20 kN/mm", "high": "200 kN/mm", "log": True}
        },
        "objectives": [{"output": "max_adjacent_deflection_difference_mm"}],
    } | extra


def test_finds_the_known_optimum(design_file, tmp_path):
    r = tt.optimise(_table(design_file), tmp_path / "o", serial=True)
    assert len(r.trials) == 20
    k = r.best.values["design.sections.b.pad.stiffness"]
    assert k == pytest.approx(60.0, rel=0.1)  # the equal pad
    assert r.best.outputs["max_adjacent_deflection_difference_mm"] < 0.02
    # the search started from the design as it is (20 kN/mm)
    assert r.trials[0].values["design.sections.b.pad.stiffness"] == pytest.approx(20.0)
    best = tt.load_design(tmp_path / "o" / "best" / "design.toml")
    assert best.sections[1].pad.stiffness == pytest.approx(k * 1e6, rel=1e-5)
    for f in ("trials.csv", "trials.nc", "summary.json", "convergence.png"):
        assert (tmp_path / "o" / f).exists(), f
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["best_trial"] == r.best.number


@pytest.fixture
def computed(monkeypatch):
    """The keys of the cases computed (not found in the cache), in order."""
    keys = []
    real = runner.run_case

    def counting(case):
        keys.append(case.key)
        return real(case)

    monkeypatch.setattr(runner, "run_case", counting)
    return keys


def test_an_interrupted_optimisation_resumes_without_repeating_trials(
    design_file, tmp_path, computed
):
    out = tmp_path / "o"

    def interrupt(rec):
        if len(computed) == 4:
            raise KeyboardInterrupt  # after the 4th trial's case was written

    with pytest.raises(KeyboardInterrupt):
        tt.optimise(_table(design_file, trials=6), out, serial=True, progress=interrupt)
    assert len(computed) == 4
    r = tt.optimise(_table(design_file, trials=6), out, serial=True)
    assert [t.number for t in r.trials] == list(range(6))
    # nothing computed twice (the interrupted trial's case came from the cache), and
    # every trial's case is one that was computed (two trials at one point share it)
    assert len(computed) == len(set(computed))
    assert {t.case for t in r.trials} == set(computed)
    before = {t.number: t.values for t in r.trials}
    r2 = tt.optimise(_table(design_file, trials=8), out, serial=True)
    assert len(r2.trials) == 8 and len(computed) == len(set(computed))
    assert {t.number: t.values for t in r2.trials[:6]} == before


def test_constraints_and_dominance():
    c = Constraint("max_sr_mm", max=5.0)
    assert c.violation(4.0) == 0.0 and c.violation(6.5) == 1.5 and c.violation(None) > 1e300
    objs = (Objective("a"), Objective("b", "maximize"))
    assert dominates({"a": 1, "b": 2}, {"a": 2, "b": 2}, objs)
    assert not dominates({"a": 1, "b": 1}, {"a": 2, "b": 2}, objs)
    assert not dominates({"a": 1, "b": 2}, {"a": 1, "b": 2}, objs)


def test_a_component_can_be_left_out(design_file, tmp_path):
    t = _table(design_file, trials=1, start_from_base=False)
    t["base"]["components"] = [
        {
            "type": "under_sleeper_pad",
            "name": "usp",
            "start": "9 m",
            "end": "18 m",
            "bedding_modulus": "0.2 N/mm^3",
        }
    ]
    t["variables"] = {
        "design.components.usp.present": {"choices": [False]},
        "design.components.usp.bedding_modulus": {"low": "0.1 N/mm^3", "high": "0.3 N/mm^3"},
    }
    r = tt.optimise(t, tmp_path / "o", serial=True)
    assert len(r.design(r.trials[0]).components) == 0


@pytest.mark.parametrize(
    "change, words",
    [
        (
            {
                "variables": {
                    "design.sections.b.pad.stiffness": {"low": "90 kN/mm", "high": "20 kN/mm"}
                }
            },
            "low (90 kN/mm) must be below high",
        ),
        (
            {
                "variables": {
                    "design.sections.c.pad.stiffness": {"low": "20 kN/mm", "high": "90 kN/mm"}
                }
            },
            "no single entry named 'c'",
        ),
        ({"variables": {"wheel.radius": {"low": 1, "high": 2}}}, "a path starts with"),
        ({"objectives": [{"output": "comfort"}]}, "unknown output 'comfort'"),
        ({"constraints": [{"output": "max_srr_mm", "max": 5}]}, "constraints[0].output"),
        ({"trials": 0}, "trials: expected a whole number from 1"),
        ({"sampler": "bayes"}, "sampler: expected one of"),
        (
            {"variables": {"design.sections.b.pad.stiffness": {"low": "20 kN/mm", "high": "9 m"}}},
            "same unit",
        ),
    ],
)
def test_bad_input_names_the_field(design_file, change, words):
    with pytest.raises(StudyError, match=None) as e:
        read_optimisation(_table(design_file) | change)
    assert words in str(e.value)


def test_cli_bad_input_exits_2(design_file, tmp_path, cli):
    t = _table(design_file)
    t["variables"]["design.sections.b.pad.stiffness"]["low"] = "500 kN/mm"
    f = tmp_path / "o.toml"
    f.write_text(tomli_w.dumps(t))
    cli("optimise", f, "--out", tmp_path / "o", "--serial").assert_input_error("must be below high")
    assert not (tmp_path / "o").exists()
    cli("optimise", f, "--trials", "0").assert_input_error("--trials: must be at least 1")


def test_cli_runs_and_continues(design_file, tmp_path, cli):
    f = tmp_path / "o.toml"
    f.write_text(tomli_w.dumps(_table(design_file, trials=3)))
    r = cli("optimise", f, "--out", tmp_path / "o", "--serial")
    assert r.returncode == 0, r.stderr
    assert "3 trials (0 failed, 3 feasible)" in " ".join(r.stdout.split())
    r = cli("optimise", f, "--out", tmp_path / "o", "--serial", "--trials", "4")
    assert "4 trials" in r.stdout and "searches" not in r.stdout
    assert cli("report", tmp_path / "o").returncode == 0
    html = Path(tmp_path / "o" / "report.html").read_text()
    assert "Trials" in html and "convergence" in html


def test_the_shipped_optimisation_file_reads():
    from tracktransition.studies.search import load_search

    spec = read_optimisation(load_search("optimise-transition", "optimise"))
    assert spec.references == ("L123_U2",)
    assert [o.output for o in spec.objectives] == ["dynamic_factor_percent", "max_sr_mm"]
    assert len(spec.variables) == 10


def test_achievement_is_below_one_only_when_better_in_every_objective():
    from tracktransition.studies.optimise import achievement

    objs = (Objective("a"), Objective("b", "maximize"))
    ref = {"a": 2.0, "b": 4.0}
    assert achievement({"a": 1.0, "b": 8.0}, ref, objs) == pytest.approx(0.5)
    assert achievement({"a": 1.0, "b": 2.0}, ref, objs) == pytest.approx(2.0)
    assert achievement(ref, ref, objs) == pytest.approx(1.0)


def test_reference_point_search_with_a_sobol_start(design_file, tmp_path):
    ref = tmp_path / "ref.toml"
    ref.write_text(TWO_SECTIONS.replace('name = "two-sections"', 'name = "ref"').replace(
        '"20 kN/mm", damping', '"40 kN/mm", damping'))  # fmt: skip
    t = _table(design_file, trials=8, startup="qmc", startup_trials=4, scalarise="reference",
               references=[str(ref)])  # fmt: skip
    t["objectives"].append({"output": "max_gap_mm"})  # 0 in both: the ratio falls back
    r = tt.optimise(t, tmp_path / "o", serial=True)
    assert len(r.trials) == 8
    d_ref = r.references[str(ref)]["max_adjacent_deflection_difference_mm"]
    assert r.best.outputs["max_adjacent_deflection_difference_mm"] < d_ref
    with pytest.raises(StudyError, match="needs a design in references"):
        read_optimisation(_table(design_file, scalarise="reference"))


def test_trials_nc_takes_labels_with_slashes(design_file, tmp_path):
    import xarray as xr

    t = _table(design_file, trials=2)
    t["variables"] = {"pad b [kN/mm]": {"paths": ["design.sections.b.pad.stiffness"],
                                        "low": "20 kN/mm", "high": "200 kN/mm"}}  # fmt: skip
    tt.optimise(t, tmp_path / "o", serial=True)
    with xr.open_dataset(tmp_path / "o" / "trials.nc") as ds:
        assert ds["pad b [kN per mm]"].attrs["label"] == "pad b [kN/mm]"


@pytest.mark.slow
def test_the_static_screen_skips_infeasible_trials_and_proposes_the_same(
    design_file, tmp_path, monkeypatch
):
    computed = []
    real = runner.run_case

    def counting(case):
        computed.append(case.kind)
        return real(case)

    monkeypatch.setattr(runner, "run_case", counting)
    t = _table(design_file, trials=6, startup_trials=3)
    t["base"] = {
        "kind": "pass",
        "design": str(design_file),
        "vehicle": "P",
        "speed": 300,
        "direction": "S",
    }
    t["objectives"] = [{"output": "dynamic_factor_percent"}]
    t["constraints"] = [{"output": "max_adjacent_deflection_difference_mm", "max": 0.1}]
    plain = tt.optimise(t, tmp_path / "plain", serial=True)
    passes = computed.count("pass")
    computed.clear()
    screened = tt.optimise(t | {"screen": True}, tmp_path / "screened", serial=True)
    # the same trials proposed: the samplers rank infeasible trials by violation alone
    assert [x.values for x in screened.trials] == [x.values for x in plain.trials]
    assert [x.violation for x in screened.trials] == [x.violation for x in plain.trials]
    feasible = [x for x in plain.trials if x.feasible]
    assert 0 < len(feasible) < len(plain.trials)
    for a, b in zip(plain.trials, screened.trials):
        if a.feasible:
            assert b.outputs == a.outputs
        else:
            assert b.outputs == {"dynamic_factor_percent": None}
    # a pass only for the trials that meet the rule
    assert computed.count("pass") == len(feasible) < passes
    assert screened.best.number == plain.best.number


def test_the_screen_needs_static_constraints(design_file):
    with pytest.raises(StudyError, match="screen: needs constraints on static outputs"):
        read_optimisation(
            _table(design_file, screen=True, base={"kind": "pass", "design": str(design_file)})
        )
    with pytest.raises(StudyError, match="screen: expected true or false"):
        read_optimisation(_table(design_file, screen="yes"))


def test_the_penalty_adds_the_relative_violation():
    from tracktransition.studies.optimise import penalised

    rule = Constraint("max_adjacent_deflection_difference_mm", max=0.5)
    floor = Constraint("mgt_to_SR_lim", min=40.0)
    assert penalised(0.9, (rule,), [0.0], 2.0) == 0.9  # feasible: the value as it is
    assert penalised(0.9, (rule, floor), [0.05, 10.0], 2.0) == pytest.approx(
        0.9 + 2.0 * (0.05 / 0.5 + 10.0 / 40.0)
    )


def test_a_penalised_search_still_reports_feasibility(design_file, tmp_path):
    ref = tmp_path / "ref.toml"
    ref.write_text(TWO_SECTIONS.replace('name = "two-sections"', 'name = "ref"'))
    scalar = {"scalarise": "reference", "references": [str(ref)], "penalty": 1.0}
    t = _table(design_file, trials=4, startup_trials=2, **scalar)
    t["objectives"] = [{"output": "max_adjacent_deflection_difference_mm"}]
    t["constraints"] = [{"output": "max_adjacent_deflection_difference_mm", "max": 0.1}]
    r = tt.optimise(t, tmp_path / "o", serial=True)
    for x in r.trials:
        d = x.outputs["max_adjacent_deflection_difference_mm"]
        assert x.feasible == (d <= 0.1)
        assert x.violation == pytest.approx(max(d - 0.1, 0.0))
    for change, words in [
        ({"penalty": 0}, "penalty: must be positive"),
        ({"scalarise": None}, "penalty: needs scalarise"),
        ({"constraints": []}, "no [[constraints]]"),
    ]:
        with pytest.raises(StudyError, match=None) as e:
            read_optimisation({k: v for k, v in (t | change).items() if v is not None})
        assert words in str(e.value)


def test_restarts_spend_the_budget_in_independent_searches(design_file, tmp_path):
    from tracktransition.studies.optimise import finished_trials, restart_seed

    t = _table(design_file, trials=10, startup_trials=2, startup="qmc")
    one = tt.optimise(t | {"trials": 4}, tmp_path / "one", serial=True)
    r = tt.optimise(t | {"restart_after": 4}, tmp_path / "r", serial=True)
    spec = read_optimisation(t | {"restart_after": 4})
    assert spec.searches() == [4, 4, 2]
    assert [x.number for x in r.trials] == list(range(10))
    # the first search is the search without restarts, trial for trial
    assert [x.values for x in r.trials[:4]] == [x.values for x in one.trials]
    k = [x.values["design.sections.b.pad.stiffness"] for x in r.trials]
    # a later search starts afresh: not from the base design (20 kN/mm), and its start
    # trials are not the first search's
    assert k[0] == pytest.approx(20.0) and k[4] != pytest.approx(20.0)
    assert len({round(v, 9) for v in k[1:3] + k[4:6] + k[8:10]}) == 6
    assert finished_trials(spec, tmp_path / "r") == 10
    # run again with a smaller budget: the later searches' trials are kept, not hidden
    again = tt.optimise(t | {"restart_after": 4, "trials": 5}, tmp_path / "r", serial=True)
    assert [x.number for x in again.trials] == list(range(10))
    assert [x.values for x in again.trials] == [x.values for x in r.trials]
    assert finished_trials(read_optimisation(t | {"restart_after": 4, "trials": 5}),
                           tmp_path / "r") == 10  # fmt: skip
    assert json.loads((tmp_path / "r" / "summary.json").read_text())["searches"] == [4, 4, 2]
    assert "searches" not in json.loads((tmp_path / "one" / "summary.json").read_text())
    assert r.best.outputs["max_adjacent_deflection_difference_mm"] == min(
        x.outputs["max_adjacent_deflection_difference_mm"] for x in r.trials
    )
    # a search's seed: the file's for the first, independent ones after it (not seed + 1,
    # which is the next seed's first search)
    seeds = [restart_seed(3, i) for i in range(4)]
    assert seeds[0] == 3 and len(set(seeds)) == 4 and 4 not in seeds
    assert seeds == [restart_seed(3, i) for i in range(4)]


def test_an_interrupted_restarted_search_resumes(design_file, tmp_path, computed):
    t = _table(design_file, trials=7, startup_trials=2, restart_after=3)
    whole = tt.optimise(t, tmp_path / "whole", serial=True)
    computed.clear()

    def interrupt(rec):
        if len(computed) == 5:
            raise KeyboardInterrupt  # in the second search

    out = tmp_path / "o"
    with pytest.raises(KeyboardInterrupt):
        tt.optimise(t, out, serial=True, progress=interrupt)
    r = tt.optimise(t, out, serial=True)
    assert [x.number for x in r.trials] == list(range(7))
    assert len(computed) == len(set(computed))  # nothing computed twice
    # the trials finished before the interruption (and the one it caught running) are
    # the uninterrupted run's; after it, the samplers start again from their seeds
    assert [x.values for x in r.trials[:5]] == [x.values for x in whole.trials[:5]]


def test_restarts_need_more_trials_than_the_start(design_file):
    with pytest.raises(StudyError) as e:
        read_optimisation(_table(design_file, restart_after=5))
    assert "restart_after: 5 trials per search" in str(e.value)
    assert "startup_trials" in str(e.value)
    with pytest.raises(StudyError) as e:
        read_optimisation(_table(design_file, restart_after=1))
    assert "restart_after: expected a whole number from 2" in str(e.value)


def test_cli_says_the_searches(design_file, tmp_path, cli):
    f = tmp_path / "o.toml"
    f.write_text(tomli_w.dumps(_table(design_file, trials=5, startup_trials=1, restart_after=2)))
    r = cli("optimise", f, "--out", tmp_path / "o", "--serial")
    assert r.returncode == 0, r.stderr
    assert "5 trials (0 failed, 5 feasible) in 3 searches of 2" in " ".join(r.stdout.split())
