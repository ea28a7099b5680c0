"""Each integrator owns its options (dynamics/setup.PassOptions, dynamics/algorithms):
the flat keyword form of before, refusals that name the field, the description that
keys and files are made of, a plug-in with options of its own, and the rail
irregularity as an input of the run."""

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.digest import canonical, content_fields
from tracktransition.dynamics import INTEGRATORS
from tracktransition.dynamics.algorithms import options_type, takes
from tracktransition.dynamics.newmark import Newmark, NewmarkOptions
from tracktransition.dynamics.run import _integrator, run_pass
from tracktransition.dynamics.setup import (
    FLAT_ORDER,
    PassInputError,
    PassOptions,
    PassScenario,
    with_irregularity,
)
from tracktransition.dynamics.zhai import Zhai, ZhaiModal, ZhaiOptions
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.studies.spec import StudyError, expand


def test_the_flat_keys_build_the_integrators_own_options():
    assert PassOptions(rest_tolerance=1e-4).method == NewmarkOptions(rest_tolerance=1e-4)
    assert PassOptions(rest_tolerance=1e-4) == PassOptions(method=NewmarkOptions(1e-4))
    zhai = PassOptions(algorithm="zhai", safety=0.5, rail_modes_hz=1000.0)
    assert zhai.method == ZhaiOptions(safety=0.5, rail_modes_hz=1000.0)
    assert (zhai.safety, zhai.rail_modes_hz, zhai.rest_tolerance) == (0.5, 1000.0, 1e-3)
    # the defaults are no options of their own: one object whatever the form
    assert PassOptions(rest_tolerance=1e-3).method is None
    assert PassOptions(method=NewmarkOptions()) == PassOptions()
    assert PassOptions().integrator_options == NewmarkOptions()
    assert options_type("zhai") is ZhaiOptions


def test_each_factory_takes_its_own_options():
    assert _integrator(PassOptions(rest_tolerance=0.0, wake_length=5.0)) == Newmark(0.0, 5.0)
    assert _integrator(PassOptions(algorithm="zhai", safety=0.4)) == Zhai(safety=0.4)
    modal = _integrator(PassOptions(algorithm="zhai", rail_modes_hz=800.0))
    assert modal == ZhaiModal(safety=0.7, cutoff_hz=800.0)


@pytest.mark.parametrize(
    "kw, words",
    [
        (
            {"algorithm": "zhai", "rest_tolerance": 1e-4},
            "rest_tolerance: an option of algorithm 'newmark', not of 'zhai'",
        ),
        (
            {"algorithm": "zhai", "wake_length": 5.0},
            "wake_length: an option of algorithm 'newmark'",
        ),
        (
            {"rail_modes_hz": 1000.0},
            "rail_modes_hz: an option of algorithm 'zhai', not of 'newmark'",
        ),
        ({"safety": 0.5}, "safety: an option of algorithm 'zhai'"),
        ({"stiffness": 1.0}, "stiffness: not an option of algorithm 'newmark'"),
        ({"rest_tolerance": -1.0}, "rest_tolerance: must lie in [0, 0.5]"),
        ({"wake_length": 0.0}, "wake_length: must lie in (0, 10000]"),
        ({"algorithm": "zhai", "safety": 1.5}, "safety: must lie in (0, 1]"),
        ({"algorithm": "zhai", "rail_modes_hz": 100.0}, "rail_modes_hz: must lie in [500,"),
        ({"algorithm": "leapfrog", "safety": 0.5}, "algorithm: unknown 'leapfrog'"),
        ({"method": {"rest_tolerance": 1e-4}}, "method: must be the integrator's options"),
    ],
)
def test_an_option_the_algorithm_does_not_have_is_refused_by_name(kw, words):
    with pytest.raises(PassInputError) as exc:
        PassOptions(**kw)
    assert words in str(exc.value)


def test_another_algorithms_option_at_its_default_is_taken_as_not_given():
    # a table written before carries all four; Zhai's run never read Newmark's
    assert PassOptions(algorithm="zhai", rest_tolerance=1e-3, wake_length=20.0).method is None


def test_replace_keeps_or_refuses_the_integrators_options():
    opts = PassOptions(rest_tolerance=1e-4)
    assert replace(opts, time_step=1e-4).method == opts.method
    assert replace(opts, wake_length=5.0).method == NewmarkOptions(1e-4, 5.0)
    assert replace(PassOptions(), algorithm="zhai") == PassOptions(algorithm="zhai")
    with pytest.raises(PassInputError, match="rest_tolerance: an option of algorithm 'newmark'"):
        replace(opts, algorithm="zhai")


def test_the_options_describe_themselves_flat_as_before():
    x = np.linspace(0.0, 1.0, 3)
    with pytest.warns(DeprecationWarning, match="irregularity"):  # as they held it
        opts = PassOptions(rest_tolerance=1e-4, irregularity=(x, x))
    flat = content_fields(opts)
    assert tuple(flat) == FLAT_ORDER
    assert (flat["rest_tolerance"], flat["wake_length"], flat["safety"]) == (1e-4, 20.0, 0.7)
    assert flat["irregularity"][0] is x
    # the cache and checkpoint keys hash this description, the type's name included
    c = canonical(opts)
    assert c["__type__"] == "tracktransition.dynamics.setup.PassOptions"
    assert "method" not in c and c["rest_tolerance"] == 1e-4
    assert canonical(PassOptions(method=NewmarkOptions(1e-4))) == canonical(
        PassOptions(rest_tolerance=1e-4)
    )


@dataclass(frozen=True)
class ToyOptions:
    """A plug-in's own options: a factor on Newmark's rest tolerance."""

    factor: float = 1.0

    def __post_init__(self):
        if not self.factor > 0:
            raise PassInputError(f"factor: must be positive (got {self.factor!r})")


@pytest.fixture(scope="module")
def scenario():
    return PassScenario(load_design("no-intervention"), load_vehicle("P"), 300 / 3.6, "B")


def test_a_plug_in_integrator_with_its_own_options_runs(registries, scenario):
    got = []

    @takes(ToyOptions)
    def toy(options: ToyOptions) -> Newmark:
        got.append(options)
        return Newmark(rest_tolerance=1e-3 * options.factor)

    INTEGRATORS.register(toy, name="toy")
    opts = PassOptions(algorithm="toy", factor=0.1)
    assert opts.method == ToyOptions(0.1) and content_fields(opts)["factor"] == 0.1
    with pytest.raises(PassInputError, match="factor: must be positive"):
        PassOptions(algorithm="toy", factor=0.0)
    with pytest.raises(PassInputError, match="rest_tolerance: an option of algorithm 'newmark'"):
        PassOptions(algorithm="toy", rest_tolerance=1e-4)
    r = run_pass(scenario, opts)
    assert got == [ToyOptions(0.1)] and r.algorithm == "newmark"
    ref = run_pass(scenario, PassOptions(rest_tolerance=1e-3 * 0.1))
    assert np.array_equal(r.force, ref.force)  # the same integrator, bit for bit


def test_a_study_pass_table_takes_a_plug_in_integrators_options(registries):
    study = {"name": "x", "kind": "pass", "designs": ["benchmark"], "vehicles": ["P"],
             "speeds": [300], "directions": ["S"]}  # fmt: skip

    @takes(ToyOptions)
    def toy(options: ToyOptions) -> Newmark:
        return Newmark(rest_tolerance=1e-3 * options.factor)

    INTEGRATORS.register(toy, name="toy")
    (case,) = expand(study | {"pass": {"algorithm": "toy", "factor": 0.5}})
    assert case.pass_options.method == ToyOptions(0.5)
    (case,) = expand(study | {"pass": {"algorithm": "toy"}, "parameters": {"pass.factor": [2]}})
    assert case.pass_options.method == ToyOptions(2.0)
    with pytest.raises(StudyError) as info:
        expand(study | {"pass": {"algorithm": "toy", "factr": 0.5}})
    line = str(info.value).split("\n")[1]
    assert line.startswith("  pass.factr: is not a field of the pass options")
    assert line.endswith(", factor (did you mean 'factor'?)")  # the plug-in's among the fields
    with pytest.raises(StudyError, match="factor: must be positive"):
        expand(study | {"pass": {"algorithm": "toy", "factor": 0}})
    with pytest.raises(StudyError, match="factor: an option of algorithm 'toy', not of 'newmark'"):
        expand(study | {"pass": {"factor": 0.5}})


def test_a_plug_in_option_of_the_wrong_type_is_refused_naming_it(registries):
    """A value the plug-in's class cannot even compare (a text for a number) raises a
    TypeError inside the plug-in; it comes back as bad input naming the field."""

    @takes(ToyOptions)
    def toy(options: ToyOptions) -> Newmark:
        return Newmark(rest_tolerance=1e-3 * options.factor)

    INTEGRATORS.register(toy, name="toy")
    with pytest.raises(PassInputError) as info:
        PassOptions(algorithm="toy", factor="fast")
    text = str(info.value)
    assert text.startswith("factor: not taken by the options of algorithm 'toy' (ToyOptions")
    assert "factor = 'fast'" in text and "'>' not supported" in text
    study = {"name": "x", "kind": "pass", "designs": ["benchmark"], "vehicles": ["P"],
             "speeds": [300], "directions": ["S"]}  # fmt: skip
    with pytest.raises(StudyError, match="factor: not taken by the options of algorithm 'toy'"):
        expand(study | {"pass": {"algorithm": "toy", "factor": "fast"}})


def test_a_factory_that_declares_no_options_gets_the_pass_options(registries):
    seen = []

    def old_style(options: PassOptions) -> Newmark:
        seen.append(options)
        return Newmark()

    INTEGRATORS.register(old_style, name="old-style")
    opts = PassOptions(algorithm="old-style", time_step=2e-4)
    assert _integrator(opts) == Newmark() and seen == [opts]
    with pytest.raises(PassInputError, match="not an option of algorithm 'old-style'"):
        PassOptions(algorithm="old-style", factor=2.0)


def test_an_irregularity_given_the_old_way_runs_as_the_new(scenario):
    x, eta = tt.rail_irregularity(scenario.design, spectrum="german-high", seed=3)
    new = run_pass(replace(scenario, irregularity=(x, eta)))
    with pytest.warns(
        DeprecationWarning, match=r"PassOptions\(irregularity=\.\.\.\) is deprecated"
    ):
        held = PassOptions(irregularity=(x, eta))
    old = run_pass(scenario, held)
    for name in ("force", "wheel_displacement", "sleeper_displacement", "peak_contact_force"):
        assert np.array_equal(getattr(new, name), getattr(old, name)), name
    smooth = run_pass(scenario)
    assert not np.array_equal(new.force, smooth.force)  # the profile did enter the run
    with pytest.raises(PassInputError, match="irregularity: given twice"):
        with_irregularity(replace(scenario, irregularity=(x, eta)), held)


def test_the_plugins_page_example_registers_an_integrator_with_its_options(registries):
    page = (Path(__file__).parents[2] / "docs" / "plugins.md").read_text()
    section = page.split("## Integrators", 1)[1]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    ns: dict = {}
    exec(compile(code, "docs/plugins.md", "exec"), ns)
    opts = PassOptions(algorithm="toy", scale=0.5)
    assert opts == PassOptions(algorithm="toy", method=ns["ToyOptions"](scale=0.5))
    assert _integrator(opts) == Newmark(rest_tolerance=0.5e-3)
