"""Every JSON file a command writes is strict JSON (no NaN, no Infinity), and so is the
JSON in the NetCDF attributes; a value that does not exist is null, and the file says
what each such null stands for (``null_means``)."""

import json

import pytest
import tomli_w
import xarray as xr

from tracktransition._atomic import NULL_MEANS

TWO_SECTIONS = """
name = "two"
boundary_seats = 10
[[sections]]
type = "ballasted"
name = "a"
length = "6 m"
pad = { stiffness = "60 kN/mm", damping = "75 kN*s/m" }
[[sections]]
type = "ballasted"
name = "b"
length = "6 m"
pad = { stiffness = "20 kN/mm", damping = "75 kN*s/m" }
"""


LIFE = ["--traffic-rate", "0.2 MGT/year", "--years", "2", "--maintenance", "1 year"]


def _files(tmp_path):
    """(name, args) of one command per kind of result, each writing a summary.json."""
    design = tmp_path / "two.toml"
    design.write_text(TWO_SECTIONS)
    study = tmp_path / "study.toml"
    study.write_text('name = "s"\nkind = "static"\ndesigns = ["standard", "benchmark"]\n')
    search = tmp_path / "optimise.toml"
    search.write_text(tomli_w.dumps({
        "search": "optimise", "name": "pad-b", "trials": 3, "seed": 3, "startup_trials": 2,
        "base": {"kind": "static", "design": str(design)},
        "variables": {"design.sections.b.pad.stiffness": {"low": "20 kN/mm", "high": "80 kN/mm"}},
        "objectives": [{"output": "max_adjacent_deflection_difference_mm"}]}))  # fmt: skip
    measured = tmp_path / "m.csv"
    measured.write_text("seat,deflection_mm\n" + "".join(f"{s},1.1\n" for s in range(10, 40)))
    return {
        "static": ["static", "standard"],
        "pass": ["pass", "standard", "--time-step", "1 ms"],
        "longterm": ["longterm", "benchmark", "--traffic", "2e4"],
        "lifecycle": ["lifecycle", "benchmark", *LIFE],
        "calibrate": ["calibrate", "standard", str(measured)],
        "receptance": ["receptance", "standard", "--seat", "30"],
        "study": ["study", str(study), "--serial"],
        "optimise": ["optimise", str(search), "--serial"],
    }


def _refuse(name):
    raise ValueError(f"not strict JSON: {name}")


def _strict(text: str, where) -> dict:
    try:
        return json.loads(text, parse_constant=_refuse)
    except ValueError as exc:
        raise AssertionError(f"{where}: {exc}") from None


KINDS = ("static", "pass", "longterm", "lifecycle", "calibrate", "receptance", "study",
         "optimise")  # fmt: skip


@pytest.mark.parametrize("kind", KINDS)
def test_every_json_written_is_strict(cli, tmp_path, kind):
    args = _files(tmp_path)[kind]
    out = tmp_path / "out"
    plots = [] if kind in ("study", "optimise") else ["--no-plots"]
    r = cli(*args, "--out", out, *plots)
    assert r.returncode == 0, r.stderr
    found = sorted(out.rglob("*.json"))
    assert out / "summary.json" in found or kind == "study"
    for f in found:
        data = _strict(f.read_text(encoding="utf-8"), f)
        for path, meaning in (data.get("null_means") or {}).items():
            assert meaning in NULL_MEANS.values(), f"{f}: {path}"
    for nc in out.glob("*.nc"):
        with xr.open_dataset(nc, engine="h5netcdf") as ds:
            for k, v in ds.attrs.items():
                if k.endswith("_json") or k in ("study", "optimisation", "resonances"):
                    _strict(v, f"{nc}:{k}")
    if kind == "lifecycle":  # the stiffest rail-pad class has no upper bound (was Infinity)
        s = _strict((out / "summary.json").read_text(), "summary.json")
        pads = s["provenance"]["costs"]["rail_pads"]
        assert pads[-1][0] is None
        key = f"provenance.costs.rail_pads[{len(pads) - 1}][0]"
        assert s["null_means"][key] == NULL_MEANS["inf"]
