"""Long work survives a kill: a long-term run killed while it writes its checkpoint or
its final results resumes to the uninterrupted result and leaves no debris; a study
whose driver process is killed finishes on the next run and recomputes nothing that
had finished. Real processes, killed with SIGKILL."""

import json
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import xarray as xr

from tracktransition.io.folders import LOCK, WORK

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL"),
]

LONGTERM = ["longterm", "benchmark", "--traffic", "3e4"]

#: Runs the command line in a process that kills itself (SIGKILL, no clean-up) at a
#: chosen moment of writing: "checkpoint" after the N-th checkpoint's temporary file is
#: written and before it replaces the old one; "final" after longterm.nc and before
#: summary.json.
HOOK = textwrap.dedent(
    """
    import os, signal, sys
    mode, n = sys.argv[1], int(sys.argv[2])
    seen = [0]
    if mode == "checkpoint":
        import tracktransition._atomic as ck
        real = os.replace
        def replace(src, dst):
            if ".checkpoint.npz." in str(src):
                seen[0] += 1
                if seen[0] == n:
                    os.kill(os.getpid(), signal.SIGKILL)
            return real(src, dst)
        ck.os = type(os)("os_patched")
        ck.os.__dict__.update(os.__dict__)
        ck.os.replace = replace
    elif mode == "final":
        import tracktransition.io.longterm_files as lf
        def kill(*a, **k):
            os.kill(os.getpid(), signal.SIGKILL)
        lf.write_summary_json = kill
    from tracktransition.cli import main
    main(sys.argv[3:])
    """
)


def _run(*args, hook=None, cwd=None):
    cmd = (
        [sys.executable, "-c", HOOK, *hook, *args]
        if hook
        else [sys.executable, "-m", "tracktransition", *args]
    )
    return subprocess.run(cmd, check=False, capture_output=True, text=True, cwd=cwd, timeout=300)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    r = _run(*LONGTERM, "--out", out, "--no-plots")
    assert r.returncode == 0, r.stderr
    return out


def _same(a, b):
    sa = json.loads((a / "summary.json").read_text())
    sb = json.loads((b / "summary.json").read_text())
    pa, pb = sa.pop("provenance"), sb.pop("provenance")
    assert sa == sb
    # the provenance differs in the command line (--out, --resume) and nothing else
    for p in (pa, pb):
        for k in ("command_line", "command", "resumed"):
            p.pop(k)
    assert pa == pb
    with xr.open_dataset(a / "longterm.nc") as x, xr.open_dataset(b / "longterm.nc") as y:
        np.testing.assert_array_equal(x["settlement"].values, y["settlement"].values)


@pytest.mark.parametrize("n", [1, 3])
def test_killed_while_writing_a_checkpoint(tmp_path, uninterrupted, n):
    r = _run(*LONGTERM, "--out", tmp_path, "--no-plots", hook=("checkpoint", str(n)))
    assert r.returncode == -signal.SIGKILL
    assert list(tmp_path.rglob(".checkpoint.npz.*.tmp")), "the kill left its temporary file"
    assert not (tmp_path / "summary.json").exists()
    r = _run(*LONGTERM, "--out", tmp_path, "--no-plots", "--resume")
    assert r.returncode == 0, r.stderr
    assert "took over the lock of a run that no longer runs" in " ".join(r.stderr.split())
    assert not list(tmp_path.rglob(".checkpoint.npz.*.tmp"))  # cleaned up on resume
    assert not (tmp_path / WORK).exists() and not (tmp_path / LOCK).exists()
    _same(uninterrupted, tmp_path)


def test_killed_while_writing_the_final_results(tmp_path, uninterrupted):
    r = _run(*LONGTERM, "--out", tmp_path, "--no-plots", hook=("final", "0"))
    assert r.returncode == -signal.SIGKILL
    # the new files are kept apart until all are written: none is in the folder yet
    assert (tmp_path / WORK / "longterm.nc").exists()
    assert not (tmp_path / "longterm.nc").exists() and not (tmp_path / "summary.json").exists()
    r = _run(*LONGTERM, "--out", tmp_path, "--no-plots", "--resume")
    assert r.returncode == 0, r.stderr
    _same(uninterrupted, tmp_path)


STUDY = """
name = "killed"
kind = "pass"
designs = ["benchmark"]
speeds = [160, 200, 230, 260, 300, 330]
"""


def test_a_study_whose_driver_was_killed_recomputes_nothing_finished(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "tracktransition", "study", str(f), "--serial",
                          "--out", str(out)], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)  # fmt: skip
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        if len(list((out / "cases").glob("*.json"))) >= 2 or p.poll() is not None:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    done = {c: c.stat().st_mtime_ns for c in (out / "cases").glob("*.json")}
    assert 2 <= len(done) < 6, "killed before the study finished"
    assert not (out / "summary.csv").exists()
    r = _run("study", f, "--serial", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "6 of 6 cases" in r.stdout
    for c, t in done.items():
        assert c.stat().st_mtime_ns == t, f"{c.name} was computed again"
    assert len(list((out / "cases").glob("*.json"))) == 6
    assert len((out / "summary.csv").read_text().splitlines()) == 7
