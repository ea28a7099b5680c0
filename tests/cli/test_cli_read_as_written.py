"""Numbers read as written, files that cannot be read, results that need a warning:
each example of the reliability issue, with its message and exit code."""

import json

import pytest

from tracktransition.inputs import load_design
from tracktransition.io.files import design_to_toml


@pytest.fixture(scope="module")
def benchmark_toml():
    return design_to_toml(load_design("benchmark"))


def _file(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize(
    "old, new, words",
    [
        ('length = "51 m"', 'length = "(65 kN/mm"', "cannot read '(65 kN/mm'"),
        ('length = "51 m"', 'length = "1,5 m"', "cannot read '1,5 m'"),
        ('length = "51 m"', 'length = "9**9**9 m"', "cannot read '9**9**9 m'"),
        ('length = "51 m"', 'length = "Infinity m"', "cannot read 'Infinity m'"),
        ('length = "51 m"', "length = nan", "finite"),
        ('start = "86 m"', "start = nan", "finite"),
        ('stiffness = "65 kN/mm"', 'stiffness = "65 65 kN/mm"', "cannot read '65 65 kN/mm'"),
        ('seat_spacing = "0.6 m"', 'seat_spacing = "0.6 m; 1"', "cannot read '0.6 m; 1'"),
        ('name = "ballasted track"', 'name = "' + "x" * 100_000 + '"', "at most 200"),
        ('damping = "75 kN*s/m"', "damping = inf", "finite"),
        ('bedding_modulus = "0.1 N/mm^3"', 'bedding_modulus = "nan N/mm^3"', "cannot read"),
        ('width = "1.6 m"', "width = -inf", "finite"),
    ],
)
def test_design_values_are_read_as_written(cli, tmp_path, benchmark_toml, old, new, words):
    assert old in benchmark_toml
    f = _file(tmp_path, "d.toml", benchmark_toml.replace(old, new, 1))
    out = tmp_path / "out"
    cli("static", f, "--out", out).assert_input_error(words)
    assert not out.exists()


@pytest.mark.parametrize(
    "args, words",
    [
        (("--load", "95 kN / 0"), "cannot read '95 kN / 0'"),
        (("--load", "95,6 kN"), "cannot read '95,6 kN'"),
        (("--load", "\u221295 kN"), "cannot read"),
    ],
)
def test_command_line_values_are_read_as_written(cli, tmp_path, args, words):
    cli("static", "benchmark", *args, "--out", tmp_path / "o").assert_input_error(words)


def test_files_that_cannot_be_read(cli, tmp_path):
    deep = _file(tmp_path, "deep.toml", 'name = "x"\nrail = ' + "[" * 5000 + "]" * 5000 + "\n")
    cli("static", deep, "--out", tmp_path / "a").assert_input_error("nested too deeply")
    latin = tmp_path / "s.csv"
    latin.write_bytes("x_m,settlement_mm\n1,0.5\n2,0.3\xe9\n".encode("latin-1"))
    cli("static", "benchmark", "--settlement", latin, "--out", tmp_path / "b").assert_input_error(
        "not UTF-8"
    )
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "summary.json").write_text("{not json")
    cli("report", tmp_path / "c").assert_input_error("not a readable summary")


def test_speeds_and_modal_cut_offs_beyond_the_bounds(cli, tmp_path):
    cli("pass", "benchmark", "--speed", "1e9 km/h", "--out", tmp_path).assert_input_error(
        "beyond 600 km/h"
    )
    r = cli("pass", "benchmark", "--algorithm", "zhai", "--rail-modes", "1 Hz", "--out", tmp_path)
    r.assert_input_error("--rail-modes: must lie in [500, 100000]")


def test_wheel_lift_off_is_reported(cli, tmp_path, benchmark_toml):
    gap = '\n[[components]]\ntype = "gap"\nstart = "30 m"\nend = "36 m"\nsize = "20 mm"\n'
    f = _file(tmp_path, "gap.toml", benchmark_toml + gap)
    r = cli("pass", f, "--no-plots", "--out", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    assert "lost contact" in r.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["contact_lost_ms"] > 0 and 25 < s["contact_lost_from_m"] < 45


def test_a_coarse_step_for_very_stiff_pads_is_reported(cli, tmp_path, benchmark_toml):
    stiff = benchmark_toml.replace('stiffness = "65 kN/mm"', 'stiffness = "1000000 kN/mm"', 1)
    f = _file(tmp_path, "stiff.toml", stiff)
    r = cli("pass", f, "--no-plots", "--out", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    assert "rail-on-pad mode" in r.stderr and "half" in r.stderr
    ok = cli("pass", "benchmark", "--no-plots", "--out", tmp_path / "p")
    assert "warning" not in ok.stderr


@pytest.mark.parametrize(
    "args, words",
    [
        (("--traffic", "inf"), "--traffic"),
        (("--traffic", "nan"), "--traffic"),
        (("--traffic", "1e30"), "beyond"),
        (("--n0", "nan"), "n0"),
        (("--delta-s", "nan mm"), "--delta-s"),
        (("--tolerance", "inf mm"), "--tolerance"),
    ],
)
def test_long_term_options_are_finite(cli, tmp_path, args, words):
    out = tmp_path / "o"
    cli("longterm", "benchmark", *args, "--out", out).assert_input_error(words)
    assert not out.exists()


def test_pass_and_law_options_are_finite(cli, tmp_path):
    cli("pass", "benchmark", "--time-step", "nan ms", "--out", tmp_path / "a").assert_input_error(
        "--time-step"
    )
    cli("settlement-laws", "--gamma", "inf mm", "--out", tmp_path / "b").assert_input_error(
        "--gamma"
    )


def test_numerical_failures_exit_3_without_numpy_noise(cli, tmp_path, monkeypatch):
    import warnings

    import numpy as np

    import tracktransition.dynamics.run as run
    from tracktransition.static.newton import StaticConvergenceError

    def fail(*a, **k):
        np.array([1.0]) / np.array([0.0])  # numpy's "divide by zero" RuntimeWarning
        warnings.warn("invalid value encountered in multiply", RuntimeWarning, stacklevel=1)
        raise StaticConvergenceError("static equilibrium did not converge (test) at seat 12")

    monkeypatch.setattr(run, "build_setup", fail)
    r = cli("pass", "benchmark", "--out", tmp_path / "o")
    assert r.returncode == 3, r.stderr
    text = " ".join(r.stderr.split())
    assert "numerical failure" in text and "seat 12" in text
    assert "RuntimeWarning" not in r.stderr and "invalid value" not in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "o").exists()


def test_a_run_too_long_for_its_step_is_refused_before_it_starts(cli, tmp_path, monkeypatch):
    monkeypatch.setenv("TRACKTRANSITION_MAX_STEPS", "1000")
    r = cli("pass", "benchmark", "--out", tmp_path / "o")
    r.assert_input_error("TRACKTRANSITION_MAX_STEPS")
    assert not (tmp_path / "o").exists()
