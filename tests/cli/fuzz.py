"""The input fuzzing harness: mutated design files, study files and command lines.

Each case mutates a built-in design (or a small study, or one option of a command
line) as a user might get it wrong: wrong types and units, extreme or non-finite
values, broken quantities, missing or unknown fields. It runs the command in-process
under a time limit and sorts the outcome into one class:

- ``ok``: exit 0 and every written number finite and physical;
- ``refused``: exit 2 (bad input) or 3 (numerical failure), a one-line message, no
  traceback and nothing written in ``--out``;
- a defect: ``traceback``, ``hang`` (past the time limit), ``accepted-nonfinite`` (a
  NaN or inf in the input and exit 0), ``nonphysical-written`` (exit 0 with a number
  that is not finite or not physical), ``bad-exit`` (another exit code, or a refusal
  without a message), ``written-on-failure`` (a refusal that left files in ``--out``).

The kinds of the results folder (a second writer, a damaged checkpoint, a file system
that refuses a write) and their defect classes are in fuzz_files.py; they are drawn
once in every :data:`FILE_SHARE` cases (each takes a run or two of a command).

tests/cli/test_fuzz.py runs 200 cases by default; benchmarks/bench_fuzz.py
runs ten thousand and counts the classes.
"""

from __future__ import annotations

import copy
import csv
import json
import math
import re
import signal
import tempfile
import tomllib
from contextlib import contextmanager
from pathlib import Path

import tomli_w
from fuzz_files import FILE_CASES, FILE_DEFECTS, RUNNERS
from hypothesis import strategies as st

from conftest import run_cli
from tracktransition import catalog

DESIGNS = ("standard", "benchmark", "ideal-transition", "L123_U2", "gaps-25-27")
DEFECTS = ("traceback", "hang", "accepted-nonfinite", "nonphysical-written", "bad-exit",
           "written-on-failure") + FILE_DEFECTS  # fmt: skip
#: Seconds a case may take (a valid static run takes about half a second).
TIME_LIMIT = 60

NONFINITE = [float("nan"), float("inf"), -float("inf"), "nan", "inf", "Infinity m",
             "NaN kN/mm", "-inf m", "1e400 m"]  # fmt: skip
BAD = [0, -1, 1e300, -1e300, 1e-300, 10**30, True, False, "", " ", "abc", "(65 kN/mm",
       "65 kN/mm)", "1,5 m", "--3 m", "\u22123 m", "65 kg", "65", "0 m", "-0.6 m", "1e7 m",
       "1e-6 m", "1e-300 m", "6 m / 0", "9**9**9 m", "65 kN/mm 3", "0.6 m; 1", "65 kN/mm^",
       [], {}, [1, 2], {"a": 1}, "1e300 kN/mm", "6.5e-08 kN/mm", "1e30 kg/m^3", "350 km",
       "0.0000001 N/mm^3", "1e9 N/mm^3"]  # fmt: skip
SCALES = [1e-9, 1e-3, 0.5, 2.0, 1e3, 1e9]


def _leaves(node, path=()):
    """Every (path, value) below a table, lists and tables included as nodes."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield path + (k,), v
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield path + (i,), v
            yield from _leaves(v, path + (i,))


def _scaled(value, factor):
    """A quantity as written, its number times ``factor`` (None if it is not one)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return None
    if isinstance(value, (int, float)):
        return value * factor
    head, _, unit = value.strip().partition(" ")
    try:
        return f"{float(head) * factor:g} {unit}".strip()
    except ValueError:
        return None


@st.composite
def mutation(draw, table: dict):
    """A copy of ``table`` with one to three of its entries replaced, removed or added,
    and whether a non-finite value was put in."""
    data = copy.deepcopy(table)
    nonfinite = False
    for _ in range(draw(st.integers(1, 3))):
        leaves = list(_leaves(data))
        if not leaves:
            break
        path, value = draw(st.sampled_from(leaves))
        parent = data
        for p in path[:-1]:
            parent = parent[p]
        kind = draw(st.sampled_from(["bad", "bad", "scale", "nonfinite", "drop", "extra"]))
        if kind == "nonfinite":
            parent[path[-1]] = draw(st.sampled_from(NONFINITE))
            nonfinite = True
        elif kind == "scale" and _scaled(value, 1.0) is not None:
            parent[path[-1]] = _scaled(value, draw(st.sampled_from(SCALES)))
        elif kind == "drop":
            if isinstance(parent, dict):
                del parent[path[-1]]
            else:
                parent.pop(path[-1])
        elif kind == "extra" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["colour", "lenght", "stifness"]))] = 1
        else:
            parent[path[-1]] = draw(st.sampled_from(BAD))
    return data, nonfinite


@contextmanager
def time_limit(seconds: int):
    """Raise TimeoutError in this process after ``seconds`` (SIGALRM)."""

    def stop(signum, frame):
        raise TimeoutError

    old = signal.signal(signal.SIGALRM, stop)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


_NONFINITE_TEXT = re.compile(r"\s*[+-]?(nan|inf(inity)?)\b", re.I)


def has_nonfinite(data) -> bool:
    """Whether a NaN or an infinity (as a number, or written in a string) is left in."""
    for path, v in _leaves({"": data}):
        if path[-1] in ("name", "description", "type"):  # free text, not a number
            continue
        if isinstance(v, float) and not math.isfinite(v):
            return True
        if isinstance(v, str) and (_NONFINITE_TEXT.match(v) or "e400" in v):
            return True
    return False


def _toml(data) -> str | None:
    try:
        return tomli_w.dumps(data)
    except (TypeError, ValueError):
        return None  # not representable in TOML (a NaN key, a None): a user cannot write it


def _finite_numbers(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _finite_numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _finite_numbers(v)
    elif isinstance(obj, float):
        yield obj


def _physical(out: Path) -> bool:
    """Every number written is finite; static deflections are positive and below 100 mm."""
    s = out / "summary.json"
    if s.exists():
        data = json.loads(s.read_text())
        if not all(math.isfinite(x) for x in _finite_numbers(data)):
            return False
    f = out / "static.csv"
    if f.exists():
        with f.open() as fh:
            for row in csv.DictReader(fh):
                d = float(row["deflection_mm"])
                if not (math.isfinite(d) and 0 < d < 100.0):
                    return False
    return True


def classify(args: list, nonfinite: bool, out: Path) -> tuple[str, str]:
    """Run the command line and sort its outcome; returns (class, detail)."""
    try:
        with time_limit(TIME_LIMIT):
            r = run_cli(*args)
    except TimeoutError:
        return "hang", " ".join(map(str, args))
    if "Traceback" in r.stderr or "Traceback" in r.stdout:
        return "traceback", r.stderr[-600:]
    if r.returncode == 0:
        if nonfinite:
            return "accepted-nonfinite", " ".join(map(str, args))
        return ("ok", "") if _physical(out) else ("nonphysical-written", str(out))
    if r.returncode not in (2, 3) or "error:" not in r.stderr:
        return "bad-exit", f"{r.returncode}: {r.stderr[-300:]}"
    if out.exists() and any(out.iterdir()):
        return "written-on-failure", f"{sorted(p.name for p in out.iterdir())}: {r.stderr[-200:]}"
    return "refused", ""


def _design_table(name: str) -> dict:
    return tomllib.loads(catalog.text("designs", name))


@st.composite
def design_case(draw):
    """``static FILE`` on a mutated built-in design."""
    table = _design_table(draw(st.sampled_from(DESIGNS)))
    data, nonfinite = draw(mutation(table))
    return "design", data, nonfinite


STUDY = {
    "name": "fuzz",
    "kind": "static",
    "designs": ["benchmark"],
    "vehicles": ["P"],
    "speeds": [300],
    "directions": ["S"],
    "load": "95.6 kN",
    "parameters": {"design.sections.subsection 1.pad.stiffness": ["27 kN/mm", "40 kN/mm"]},
}


@st.composite
def study_case(draw):
    """``study FILE --serial`` on a mutated small static study."""
    data, nonfinite = draw(mutation(STUDY))
    return "study", data, nonfinite


OPTIONS = {
    "static": ("--load", ["95.6 kN", "0 kN", "-5 kN", "1e30 kN", "nan kN", "inf", "95,6 kN",
                          "(95 kN", "95 m", "", "1e-30 kN"]),
    "pass": ("--speed", ["300", "0", "-300", "1e9", "nan", "inf", "300 km", "3,00", "--300",
                         "(300", "83.3 m/s", "1e-9", "700"]),
    "longterm": ("--traffic", ["200", "0", "-5", "1e30", "nan", "inf", "80 MGT)", "8,0 MGT",
                               "(80 MGT", "1e-3 MGT", "2e3 kg", "1e9 MGT"]),
}  # fmt: skip


@st.composite
def command_case(draw):
    """A command line with one option given a bad (or sometimes good) value."""
    command = draw(st.sampled_from(sorted(OPTIONS)))
    option, values = OPTIONS[command]
    value = draw(st.sampled_from(values))
    nonfinite = any(w in value.lower() for w in ("nan", "inf"))
    return "command", (command, option, value), nonfinite


INPUT_CASES = st.one_of(design_case(), design_case(), study_case(), command_case())
#: One case in this many is of the results folder (fuzz_files.py).
FILE_SHARE = 25
CASES = st.integers(1, FILE_SHARE).flatmap(lambda i: FILE_CASES if i == 1 else INPUT_CASES)


def run_case(case) -> tuple[str, str]:
    """Write the case's file into a fresh folder, run it, classify the outcome."""
    what, data, _ = case
    nonfinite = what not in RUNNERS and has_nonfinite(data)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        out = tmp / "out"
        if what in RUNNERS:
            with time_limit(TIME_LIMIT * 4):
                try:
                    return RUNNERS[what](data, out)
                except TimeoutError:
                    return "hang", repr(data)
        if what == "command":
            command, option, value = data
            args = [command, "benchmark" if command != "pass" else "ideal-transition",
                    option, value, "--out", out]  # fmt: skip
            if command != "static":
                args += ["--no-plots"]
            if command == "pass":
                args += ["--time-step", "1 ms"]
            return classify(args, nonfinite, out)
        text = _toml(data)
        if text is None:
            return "unwritable", ""
        f = tmp / "case.toml"
        f.write_text(text)
        if what == "design":
            return classify(["static", f, "--out", out, "--no-plots"], nonfinite, out)
        return classify(["study", f, "--serial", "--out", out], nonfinite, out)
