"""A command imports what it runs: the command line starts without the plotting, the
NetCDF-to-xarray, the cluster, the search, the assimilation and the long-term stacks,
and a train run loads its own run kind only (the start-up time of issue 23; its CPU is measured in
benchmarks/bench_speed.py --startup, never here)."""

import json
import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"

#: Packages that no command needs to start, nor a train run to finish.
NOT_AT_START = (
    "matplotlib",
    "xarray",
    "dask",
    "distributed",
    "pandas",
    "optuna",
    "SALib",
    "scipy.integrate",
    "scipy.optimize",
    "scipy.stats",
    "scipy.signal",
)
#: Our modules of other commands: the other run kinds, the studies, searches and
#: report pages, the plots drawn with matplotlib.
OTHER_COMMANDS = (
    "tracktransition.runs.longterm",
    "tracktransition.runs.lifecycle",
    "tracktransition.runs.optimise",
    "tracktransition.runs.sensitivity",
    "tracktransition.runs.uncertainty",
    "tracktransition.runs.minimum_length",
    "tracktransition.runs.static",
    "tracktransition.runs.receptance",
    "tracktransition.studies.spec",
    "tracktransition.studies.search",
    "tracktransition.studies.runner",
    "tracktransition.report.study",
    "tracktransition.report.line",
    "tracktransition.report.search",
    "tracktransition.plots.static",
    "tracktransition.plots.dynamics",
    "tracktransition.calibration",
    # the assimilation, the line, the life-cycle run and the long-term loop: a train run
    # and the help of every command name their choices from tracktransition.choices
    "tracktransition.assimilation",
    "tracktransition.studies.line",
    "tracktransition.studies.compare",
    "tracktransition.io.line_table",
    "tracktransition.lcc.run",
    "tracktransition.longterm.loop",
    "tracktransition.settlement.measured",
)


def _env() -> dict:
    return dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")])
    )


def _loaded(names, prefixes) -> list[str]:
    return sorted(n for n in names if any(n == p or n.startswith(p + ".") for p in prefixes))


def test_importing_the_command_line_loads_no_other_command():
    code = "import json, sys, tracktransition.cli; print(json.dumps(sorted(sys.modules)))"
    r = subprocess.run([sys.executable, "-c", code], env=_env(), capture_output=True,
                       text=True, check=True)  # fmt: skip
    modules = json.loads(r.stdout)
    assert "tracktransition.cli.dynamics" in modules  # the commands are all registered
    assert _loaded(modules, NOT_AT_START) == []
    assert _loaded(modules, OTHER_COMMANDS) == []


def test_a_train_run_imports_its_own_kind_only(tmp_path):
    cmd = [sys.executable, "-X", "importtime", "-m", "tracktransition", "train-run",
           "standard", "--no-plots", "--out", str(tmp_path / "o")]  # fmt: skip
    r = subprocess.run(cmd, env=_env(), capture_output=True, text=True, cwd=tmp_path, check=False)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (tmp_path / "o" / "pass.nc").is_file()
    # -X importtime writes one line per module imported: "import time: self | cumulative | name"
    modules = {
        line.rsplit("|", 1)[1].strip()
        for line in r.stderr.splitlines()
        if line.startswith("import time:") and line.count("|") == 2
    }
    assert "tracktransition.runs.train_run" in modules
    assert _loaded(modules, NOT_AT_START) == []
    assert _loaded(modules, OTHER_COMMANDS) == []
