"""The extension test of run kinds: a toy kind, defined in this one module and registered
in a scoped registry, reaches the command line, a study and ``rerun``.

The toy is a point load on a linear spring, so that every number has a closed form:
deflection = load / stiffness.
"""

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import pytest

import tracktransition as tt
from tracktransition.io.results import write_summary_json
from tracktransition.runkind import RUN_KINDS, RunContext, RunKind, Spec
from tracktransition.runs.fields import positive_quantity
from tracktransition.runs.provenance import kind_provenance
from tracktransition.studies.spec import StudyError


class SpringSpec(Spec):
    load: positive_quantity("N", "kN", "load") = 10e3
    stiffness: positive_quantity("N/m", "kN/mm", "stiffness") = 50e6


@dataclass(frozen=True)
class SpringSummary:
    deflection_mm: float
    load_kN: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class SpringResult:
    deflection: float  # [m]
    load: float  # [N]
    provenance: dict = field(default_factory=dict)

    @property
    def summary(self) -> SpringSummary:
        return SpringSummary(self.deflection * 1e3, self.load / 1e3)

    def to_xarray(self):
        import xarray as xr

        return xr.Dataset({"deflection": self.deflection}, attrs={"units": "m"})

    def save(self, out, plots: bool = True) -> list[Path]:
        Path(out).mkdir(parents=True, exist_ok=True)
        write_summary_json(Path(out) / "summary.json", self.summary.to_dict(), self.provenance)
        return [Path(out) / "summary.json"]


class Spring(RunKind):
    name = "toy-spring"
    spec = SpringSpec
    result = SpringResult
    help = "a point load on a linear spring"

    def run(self, spec: SpringSpec, context: RunContext = RunContext()) -> SpringResult:
        prov = kind_provenance(self, spec, load_N=spec.load)
        return SpringResult(spec.load / spec.stiffness, spec.load, prov)


@pytest.fixture
def spring(registries):
    RUN_KINDS.register(Spring)
    return Spring


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def test_a_registered_kind_runs_from_the_command_line(cli, spring, tmp_path):
    r = cli("kind", "toy-spring", "--set", "load=12 kN", "--set", "stiffness=60 kN/mm",
            "--out", tmp_path / "k")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert _summary(tmp_path / "k")["deflection_mm"] == pytest.approx(12e3 / 60e6 * 1e3, rel=1e-15)
    assert "toy-spring" in cli("kind", "--list").stdout
    cli(
        "kind", "toy-spring", "--set", "stiffness=60", "--out", tmp_path / "bad"
    ).assert_input_error("stiffness: 60 has no unit")


def test_a_registered_kind_is_rerun_from_its_spec(cli, spring, tmp_path):
    assert cli("kind", "toy-spring", "--set", "load=8 kN", "--out", tmp_path / "k").returncode == 0
    r = cli("rerun", tmp_path / "k")
    assert r.returncode == 0, r.stderr
    assert "reproduced" in r.stdout
    assert _summary(tmp_path / "k" / "rerun")["load_kN"] == 8.0
    Spring().run(SpringSpec.build(load=5e3)).save(tmp_path / "py")  # a run from Python
    r = cli("rerun", tmp_path / "py")
    assert r.returncode == 0 and _summary(tmp_path / "py" / "rerun")["load_kN"] == 5.0


def test_a_registered_kind_is_a_study(cli, spring, tmp_path):
    study = {
        "name": "springs",
        "kind": "toy-spring",
        "spec": {"load": "10 kN"},
        "parameters": {"spec.stiffness": ["50 kN/mm", "100 kN/mm"]},
    }
    s = tt.study(study, tmp_path / "api", serial=True)
    assert [r["summary"]["deflection_mm"] for r in s.records] == pytest.approx(
        [0.2, 0.1], rel=1e-15
    )
    assert "deflection_mm" in (tmp_path / "api" / "summary.csv").read_text().splitlines()[0]
    f = tmp_path / "springs.toml"
    f.write_text('name = "springs"\nkind = "toy-spring"\n[spec]\nload = "10 kN"\n'
                 '[parameters]\n"spec.stiffness" = ["50 kN/mm", "100 kN/mm"]\n')  # fmt: skip
    r = cli("study", f, "--serial", "--out", tmp_path / "cli")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli" / "summary.csv").read_text() == (
        tmp_path / "api" / "summary.csv"
    ).read_text()


def test_a_study_value_is_refused_by_the_kinds_spec(spring, tmp_path):
    study = {"kind": "toy-spring", "parameters": {"spec.stiffness": ["50 kN/mm", 50]}}
    with pytest.raises(StudyError, match="stiffness: 50 has no unit"):
        tt.study(study, tmp_path, serial=True)
    with pytest.raises(StudyError, match="speeds: is not a field of the study"):
        tt.study({"kind": "toy-spring", "speeds": [300]}, tmp_path, serial=True)


def test_the_kind_is_gone_after_the_test():
    assert "toy-spring" not in RUN_KINDS


@pytest.mark.parametrize(("key", "closest"), [("stifness", "stiffness"), ("LOAD", "load")])
def test_an_unknown_spec_field_is_named_with_the_closest_one(key, closest):
    with pytest.raises(tt.InputError) as info:
        SpringSpec.from_text({key: "1 kN"}, "--set")
    header, line = str(info.value).split("\n")
    assert header == "invalid input in --set:"
    assert line.startswith(f"  {key}: is not a field")
    assert line.endswith(f"(did you mean '{closest}'?)")


def test_a_field_is_named_once_among_several_problems():
    with pytest.raises(tt.InputError) as info:
        SpringSpec.from_text({"load": "-5 kN", "stifness": "1 kN/mm"}, "--set")
    lines = str(info.value).split("\n")
    assert lines[1].startswith("  load: ") and not lines[1].startswith("  load: load:")
    assert lines[2].startswith("  stifness: is not a field")
