"""Progress displays: the time left of a long-term run whose steps grow geometrically,
counts clamped to the total, lines that are never wrapped, the elapsed time and the
time left kept at 80 columns, and a note while numba compiles."""

import importlib
import io
import json
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from tracktransition.cli import eta
from tracktransition.cli.eta import COMPILING, Estimate, hms

app = importlib.import_module("tracktransition.cli.app")  # the module, not the Typer app
ROOT = Path(__file__).resolve().parents[2]


def _benchmark_traffic():
    """The axle loads of each train run of the validated 80 MGT benchmark run."""
    data = json.loads((ROOT / "docs/data/chapter6.json").read_text())
    return np.asarray(data["benchmark N0=1e6"]["traffic"], float)


def test_the_time_left_of_a_geometric_step_plan_is_right_within_a_factor_3():
    t = _benchmark_traffic()
    n = len(t) - 1  # train runs after the first, one time unit each
    geometric, linear = Estimate(t[-1], "geometric"), Estimate(t[-1], "linear")
    for k in range(1, n):
        for e in (geometric, linear):
            e.update(t[k], worked=k + 1.0)
        truth = n - k
        assert truth / 3 <= geometric.left() <= 3 * truth, (k, geometric.left(), truth)
    first = Estimate(t[-1], "linear")
    first.update(t[1], worked=2.0)
    assert first.left() > 1e5 * (n - 1)  # what the bar said before: hours for minutes


def test_counts_beyond_the_total_are_clamped_and_no_time_left_is_negative():
    e = Estimate(38_461_538, "linear")
    e.update(38_461_540, worked=60.0)
    assert e.done == 38_461_538 and e.share(e.done) == 1.0 and e.left() == 0.0
    assert Estimate(None).left() is None and hms(None) == "-:--:--"
    assert hms(3725.4) == "1:02:05"
    with pytest.raises(ValueError, match="growth"):
        Estimate(1.0, "quadratic")


@pytest.fixture
def stderr(monkeypatch):
    """The progress console, captured, 80 columns wide, not a terminal."""
    console = Console(file=io.StringIO(), width=80, color_system=None)
    monkeypatch.setattr(app, "err_console", console)
    return console


def test_plain_lines_are_not_wrapped_clamped_and_one_per_tenth(stderr, monkeypatch):
    now = iter(float(s) for s in range(0, 1000, 6))
    monkeypatch.setattr(app, "clock", lambda: next(now))
    name = "a-long-design-name-from-a-file: SIMPACK-coach at 300 km/h, 30 years"
    total = 38_461_538
    with app.progress(name, total, "axle loads") as bar:
        for done in [*np.linspace(0, total, 41)[1:-1], total + 2]:
            bar.update(done)
    lines = stderr.file.getvalue().splitlines()
    assert len(lines) == 10 and all(line.startswith(name) for line in lines)
    assert f"{total:,} of {total:,} axle loads" in lines[-1]
    assert lines[-1].endswith("min elapsed, about 0.0 min left")
    assert "-0.0" not in stderr.file.getvalue()


def test_a_geometric_run_says_its_lines_at_tenths_of_its_log(stderr, monkeypatch):
    t = _benchmark_traffic()
    now = iter(float(s) for s in range(0, 1000, 10))
    monkeypatch.setattr(app, "clock", lambda: next(now))
    with app.progress("benchmark", t[-1], "axle loads", growth="geometric") as bar:
        for done in t:
            bar.update(done)
    lines = stderr.file.getvalue().splitlines()
    assert 5 <= len(lines) <= 10  # spread over the run, not all at its end
    assert "of 4,095" not in lines[0]  # the first comes after a few runs, not at the end


def test_the_bar_keeps_the_elapsed_time_and_the_time_left_at_80_columns(monkeypatch):
    console = Console(file=io.StringIO(), width=80, force_terminal=True, color_system=None)
    monkeypatch.setattr(app, "err_console", console)
    name = "a-very-long-design-name-from-a-file: SIMPACK-coach at 300 km/h"
    with app.progress(name, 4.1e6, "axle loads", "geometric") as bar:
        bar.update(4)
        bar.update(12345)
    shown = [s for s in console.file.getvalue().replace("\r", "\n").split("\n") if "left" in s]
    last = shown[-1].replace("\x1b[2K", "")
    assert len(last) <= 80 and last.rstrip().endswith("left")
    assert "12,345 / 4,100,000 axle loads 0:00:0" in last


def test_a_note_while_numba_compiles_said_once(stderr):
    numba = pytest.importorskip("numba")
    if numba.config.DISABLE_JIT:
        pytest.skip("nothing is compiled with NUMBA_DISABLE_JIT=1")

    @numba.njit
    def add(a, b):
        return a + b

    with app.progress("benchmark", 10, "axle loads") as bar:
        add(1, 2)
        add(1.0, 2.0)  # a second signature: compiled too, said once
        bar.update(10)
    text = stderr.file.getvalue()
    assert text.count(COMPILING) == 1 and text.startswith(f"benchmark: {COMPILING}")


def test_the_compile_time_is_no_work(monkeypatch):
    w = eta.CompileWatch(lambda note: None)
    clock = iter([10.0, 14.0])
    monkeypatch.setattr(eta, "clock", lambda: next(clock))
    w.started()
    w.started()  # nested: only the outer compile is timed
    w.ended()
    w.ended()
    assert w.seconds == pytest.approx(4.0)
