"""Registries: a taken name is refused unless replacing is explicit, registrations can
be scoped, and plug-ins come from entry points, among them the example package of
tests/plugin_example installed as pip would install it."""

import json
import os
import shutil
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path
from typing import Literal

import pytest
from pydantic.dataclasses import dataclass

import tracktransition as tt
from tracktransition.inputs import design_from_dict, design_to_dict, load_design
from tracktransition.longterm.rules import REEVALUATION_RULES
from tracktransition.model.design import COMPONENTS, CONFIG, SETTLEMENT_LAWS, Component
from tracktransition.registry import Registry, RegistryError, scoped_registrations

EXAMPLE = Path(__file__).parent / "plugin_example"
SRC = Path(tt.__file__).resolve().parents[1]


@dataclass(frozen=True, config=CONFIG)
class _Toy(Component):
    type: Literal["toy"] = "toy"
    name: str = "toy"

    def apply(self, seats, mask):
        pass


def _with_toy(design):
    data = design_to_dict(design)
    data["components"] = [
        *data.get("components", []),
        {"type": "toy", "start": "0 m", "end": "5 m"},
    ]
    return design_from_dict(data, "a design with a toy")


def test_a_taken_name_is_refused_unless_replacing_is_explicit():
    r = Registry("thing")
    a, b = object(), object()
    r.register(a, name="x")
    r.register(a, name="x")  # the same entry again: nothing happens
    with pytest.raises(RegistryError, match=r"'x' is already registered.*replace=True"):
        r.register(b, name="x")
    assert r.get("x") is a
    r.register(b, name="x", replace=True)
    assert r.get("x") is b and r.names() == ["x"]


def test_a_builtin_cannot_be_replaced_unseen():
    @dataclass(frozen=True, config=CONFIG)
    class Other(tt.VarandasLaw):
        pass

    with pytest.raises(RegistryError, match="settlement law 'varandas' is already registered"):
        SETTLEMENT_LAWS.register(Other)
    assert SETTLEMENT_LAWS.get("varandas") is tt.VarandasLaw


def test_scoped_registrations_are_undone_and_the_schema_forgets_them():
    base = load_design("no-intervention")
    with scoped_registrations():
        COMPONENTS.register(_Toy)
        assert "toy" in COMPONENTS
        assert _with_toy(base).components[-1] == _Toy(start=0.0, end=5.0)
    assert "toy" not in COMPONENTS
    with pytest.raises(tt.InputError, match="toy"):
        _with_toy(base)


def test_the_fixture_scopes_one_test(registries):
    COMPONENTS.register(_Toy)
    assert "toy" in COMPONENTS


def test_nothing_leaked_from_the_test_before():
    assert "toy" not in COMPONENTS


def _install(site: Path, name: str, version: str, entry_points: dict, package: Path) -> None:
    """Install ``package`` into ``site`` as pip --target does: the package and a
    .dist-info with its metadata and entry points."""
    shutil.copytree(package, site / package.name)
    info = site / f"{name.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: {version}\n")
    text = "".join(
        f"[{group}]\n" + "".join(f"{k} = {v}\n" for k, v in eps.items()) + "\n"
        for group, eps in entry_points.items()
    )
    (info / "entry_points.txt").write_text(text)
    (info / "RECORD").write_text("")


def _toy_package(tmp_path, body: str) -> Path:
    pkg = tmp_path / "pkgs" / "toy_plugin"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(textwrap.dedent(body))
    return pkg


def test_a_registry_loads_its_entry_points_once(tmp_path, monkeypatch):
    pkg = _toy_package(tmp_path, "THING = object()\n")
    eps = {"tt.test.things": {"thing": "toy_plugin:THING"}}
    _install(tmp_path / "site", "toy-plugin", "1.0", eps, pkg)
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    r = Registry("thing", group="tt.test.things")
    r.load_plugins()
    r.load_plugins()
    import toy_plugin

    assert r.names() == ["thing"] and r.get("thing") is toy_plugin.THING


def test_a_plugin_that_takes_a_name_is_refused_with_its_package(tmp_path, monkeypatch):
    pkg = _toy_package(tmp_path, "THING = object()\n")
    eps = {"tt.test.clash": {"x": "toy_plugin:THING"}}
    _install(tmp_path / "site", "toy-plugin", "1.0", eps, pkg)
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    r = Registry("thing", group="tt.test.clash")
    r.register(object(), name="x")
    with pytest.raises(RegistryError, match=r"plug-in 'x'.*toy-plugin.*already registered"):
        r.load_plugins()


def test_the_example_plugin_is_used_from_a_design(tmp_path):
    """The package of tests/plugin_example, installed, in a fresh interpreter: its
    component and its law are chosen by name from a design file."""
    project = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())["project"]
    pkg = EXAMPLE / "src" / "tracktransition_plugin_example"
    _install(tmp_path / "site", project["name"], project["version"], project["entry-points"], pkg)
    data = design_to_dict(load_design("no-intervention"))
    data["components"] = [*data.get("components", []), {"type": "seat_spring_example",
                          "start": "10 m", "end": "20 m", "stiffness": "35 kN/mm"}]  # fmt: skip
    data["settlement"] = {"law": "linear_example", "rate": "1e-6 mm"}
    (tmp_path / "design.json").write_text(json.dumps(data))
    script = textwrap.dedent(
        """
        import json, sys
        import numpy as np
        import tracktransition as tt
        from tracktransition.inputs import design_from_dict
        from tracktransition.track.assembly import build_track

        data = json.load(open(sys.argv[1]))
        d = design_from_dict(data, "plug-in design")
        base = build_track(tt.load_design("no-intervention")).layout
        lay = build_track(d).layout
        law = d.settlement
        state = law.start(np.ones(3), np.ones(3))
        law.add(state, [np.array([law.f0])] * 3, 10)  # 10 times one cycle of f0 per seat
        print(json.dumps({
            "component": type(d.components[-1]).__module__,
            "law": type(law).__module__,
            "extra_k": sorted(set(np.round(lay.pad_k - base.pad_k, 3).tolist())),
            "settlement": state["settlement"].tolist(),
            "laws": tt.SETTLEMENT_LAWS.names(),
        }))
        """
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path / "site"), str(SRC)]))
    cmd = [sys.executable, "-c", script, str(tmp_path / "design.json")]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300, check=False)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["component"] == got["law"] == "tracktransition_plugin_example"
    assert got["extra_k"] == [0.0, 35e6]  # the spring, over its range only
    assert got["settlement"] == pytest.approx([10 * 1e-9] * 3, rel=1e-12)  # rate 1e-6 mm per cycle
    assert got["laws"][-1] == "linear_example" and "varandas" in got["laws"]


def test_a_plugin_reevaluation_rule_is_run_by_name(tmp_path):
    """A package naming a rule in tracktransition.reevaluation_rules, installed: a
    fresh interpreter's registry, LongTermOptions and reproduce --rule take it."""
    pkg = _toy_package(
        tmp_path,
        """
        from tracktransition.longterm.rules import LiteralRule

        class StepRule(LiteralRule):
            pass
        """,
    )
    eps = {"tracktransition.reevaluation_rules": {"step": "toy_plugin:StepRule"}}
    _install(tmp_path / "site", "toy-plugin", "1.0", eps, pkg)
    script = textwrap.dedent(
        """
        import json
        import tracktransition
        from tracktransition.cli.app import Fail
        from tracktransition.cli.studies import _check_rule
        from tracktransition.longterm import LongTermOptions
        from tracktransition.longterm.rules import REEVALUATION_RULES

        _check_rule("step")
        try:
            _check_rule("stpe")
        except Fail as exc:
            refused = str(exc)
        print(json.dumps({
            "rules": REEVALUATION_RULES.names(),
            "module": REEVALUATION_RULES.get("step").__module__,
            "options": LongTermOptions(traffic_axles=1e6, reevaluation="step").reevaluation,
            "refused": refused,
        }))
        """
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path / "site"), str(SRC)]))
    cmd = [sys.executable, "-c", script]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300, check=False)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["rules"] == ["controlled", "literal", "step"]
    assert got["module"] == "toy_plugin" and got["options"] == "step"
    assert got["refused"] == "--rule: must be 'controlled', 'literal' or 'step'"


def test_plugins_are_not_loaded_here():
    """The example plug-in is not installed in this interpreter: nothing of it leaks."""
    assert "linear_example" not in SETTLEMENT_LAWS
    assert REEVALUATION_RULES.names() == ["controlled", "literal"]
