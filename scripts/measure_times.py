"""The times the README and the docs' home page state, measured on this machine and
written into them (never typed by hand).

Run: python scripts/measure_times.py [--skip-tests] [--with-study] [--render-only]

Measures, each in a fresh process of the installed command, wall time and CPU time
(this process's children, from ``resource.getrusage``):

- ``tracktransition run`` with an empty numba cache (``NUMBA_CACHE_DIR`` set to a new
  folder: the kernels compile, as on a new user's first run), then again warm,
- the README's test command, ``python -m pytest`` (the default, not slow-marked tests),
- with ``--with-study``, the example study of docs/studies.md (its first TOML block)
  with ``--workers 2``, as the page runs it (else its last measured time is kept).

It writes docs/data/times.json, then the sentence between the ``<!-- times:... -->``
markers of README.md and docs/index.md from it (``--render-only`` does only that).
tests/test_readme.py checks that the files say what times.json holds.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "times.json"
#: The files with a generated sentence, and the marker around it.
TARGETS = {"README.md": "times:set-up", "docs/index.md": "times:set-up"}
#: The test of tests/test_readme.py that checks the files against times.json.
_OWN_TEST = "test_the_stated_times_are_the_measured_ones"
#: The page whose example study is timed, and its marker.
STUDY_PAGE, STUDY_MARKER = "docs/studies.md", "times:study"


def _timed(cmd: list[str], env: dict | None = None, cwd: Path | None = None) -> dict:
    """Wall and CPU time [s] of a command run to its end (it must succeed)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, cwd=cwd, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": round(wall, 1), "cpu_s": round(cpu, 1)}


def example_study() -> str:
    """The study file of docs/studies.md: its first TOML block."""
    text = (ROOT / STUDY_PAGE).read_text(encoding="utf-8")
    return text.split("```toml\n", 1)[1].split("```", 1)[0]


def measure(skip_tests: bool, with_study: bool = False) -> dict:
    """Every figure, as a dict for times.json."""
    exe = shutil.which("tracktransition") or "tracktransition"
    out: dict = {
        "date": date.today().isoformat(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        results = Path(tmp) / "results"
        out["run_cold"] = _timed([exe, "run", "--out", str(results / "a")], env)
        out["run_warm"] = _timed([exe, "run", "--out", str(results / "b")], env)
        if with_study:
            example = Path(tmp) / "example.toml"
            example.write_text(example_study())
            args = [exe, "study", str(example), "--workers", "2", "--out", str(results / "s")]
            out["study_example"] = _timed(args, env)
    if "study_example" not in out and DATA.is_file():
        out["study_example"] = json.loads(DATA.read_text()).get("study_example")
    if not skip_tests:
        # the one test that reads what this script writes cannot be part of its run
        own = f"tests/test_readme.py::{_OWN_TEST}"
        tests = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--deselect", own]
        out["tests"] = _timed(tests, cwd=ROOT)
    elif DATA.is_file():
        out["tests"] = json.loads(DATA.read_text())["tests"]
    return out


def _minutes(s: float) -> str:
    return f"{s:.0f} s" if s < 90 else f"{s / 60:.1f} min"


def render(data: dict) -> str:
    """The sentence the README and the home page carry, from times.json's figures."""
    cold, warm, tests = data["run_cold"], data["run_warm"], data["tests"]
    return (
        f"Measured on {data['date']} on this project's machine ({data['cores']} cores) "
        f"by `scripts/measure_times.py`: `tracktransition run` took "
        f"{_minutes(cold['wall_s'])} ({_minutes(cold['cpu_s'])} of CPU) the first time, "
        f"when Numba compiles the kernels into its cache, and {_minutes(warm['wall_s'])} "
        f"({_minutes(warm['cpu_s'])} of CPU) after that; the tests took "
        f"{_minutes(tests['wall_s'])} ({_minutes(tests['cpu_s'])} of CPU)."
    )


def render_study(data: dict) -> str:
    """The sentence docs/studies.md carries on its example's time."""
    st = data.get("study_example")
    if not st:
        return "Its time has not been measured yet (`scripts/measure_times.py --with-study`)."
    return (
        f"Run as above with `--workers 2` on this project's machine ({data['cores']} cores), "
        f"it took {_minutes(st['wall_s'])} ({_minutes(st['cpu_s'])} of CPU, the workers' "
        f"start and their first compilation of the kernels included; measured on "
        f"{data['date']} by `scripts/measure_times.py --with-study`)."
    )


def marked(text: str, marker: str, body: str) -> str:
    """``text`` with what stands between ``<!-- marker -->`` and ``<!-- /marker -->``
    replaced by ``body``."""
    start, end = f"<!-- {marker} -->", f"<!-- /{marker} -->"
    i, j = text.index(start) + len(start), text.index(end)
    return text[:i] + "\n" + body + "\n" + text[j:]


def write(data: dict) -> None:
    """Put the sentence into every target file."""
    body = render(data)
    for name, marker in TARGETS.items():
        path = ROOT / name
        path.write_text(marked(path.read_text(encoding="utf-8"), marker, body), encoding="utf-8")
    path = ROOT / STUDY_PAGE
    text = marked(path.read_text(encoding="utf-8"), STUDY_MARKER, render_study(data))
    path.write_text(text, encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--skip-tests", action="store_true", help="keep the tests' last time")
    ap.add_argument("--with-study", action="store_true", help="time the example study too")
    ap.add_argument("--render-only", action="store_true", help="only rewrite the files")
    a = ap.parse_args()
    if a.render_only:
        data = json.loads(DATA.read_text())
    else:
        data = measure(a.skip_tests, a.with_study)
        DATA.write_text(json.dumps(data, indent=2) + "\n")
    write(data)
    print(render(data))


if __name__ == "__main__":
    main()
