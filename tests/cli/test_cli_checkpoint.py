"""A long run is never thrown away: a forgotten --resume or a failed new run leaves the
checkpoint as it was; a killed write leaves no debris; the file follows the umask."""

import os
import stat
import subprocess
import sys

import numpy as np
import pytest

from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.longterm import LongTermOptions, run_longterm

ARGS = ("longterm", "benchmark", "--traffic", "3e4")


@pytest.fixture
def unfinished(tmp_path):
    """A checkpoint of a run stopped after two re-evaluations."""
    store = NpzCheckpoint(tmp_path / "checkpoint.npz")
    opt = LongTermOptions(traffic_axles=3e4, max_reevaluations=2)
    res = run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S", opt,
                       store=store)  # fmt: skip
    assert not res.completed and not store.load().completed
    return tmp_path / "checkpoint.npz"


def test_a_forgotten_resume_is_refused_and_the_checkpoint_kept(cli, unfinished):
    before = unfinished.read_bytes()
    r = cli(*ARGS, "--out", unfinished.parent)
    r.assert_input_error("unfinished run")
    assert "--resume" in r.stderr and "--restart" in r.stderr
    assert unfinished.read_bytes() == before
    cli(*ARGS, "--out", unfinished.parent, "--resume", "--restart").assert_input_error("not both")


def test_a_failed_restart_leaves_the_old_checkpoint(cli, unfinished, monkeypatch):
    import tracktransition.longterm.loop as loop
    from tracktransition.dynamics.setup import DynamicsError

    def fail(*a, **k):
        raise DynamicsError("the train run failed (test)")

    before = unfinished.read_bytes()
    monkeypatch.setattr(loop, "run_pass", fail)
    r = cli(*ARGS, "--out", unfinished.parent, "--restart")
    text = " ".join(r.stderr.split())
    assert r.returncode == 3 and "failed (test)" in text and "Traceback" not in text
    assert "numerical failure" in text
    assert unfinished.read_bytes() == before


def test_restart_and_resume_both_finish(cli, unfinished):
    r = cli(*ARGS, "--out", unfinished.parent, "--resume", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert NpzCheckpoint(unfinished).load().completed
    # over a finished run's checkpoint a new run needs no flag
    again = cli(*ARGS, "--out", unfinished.parent, "--no-plots")
    assert again.returncode == 0, again.stderr


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_no_debris_and_the_umask_is_followed(unfinished):
    # what a process killed during a write leaves; another process's write in progress
    debris = unfinished.parent / f".checkpoint.npz.{_dead_pid()}.0badcafe.tmp"
    busy = unfinished.parent / f".checkpoint.npz.{os.getppid()}.0badcafe.tmp"
    for f in (debris, busy):
        f.write_bytes(b"")
    store = NpzCheckpoint(unfinished)
    old = os.umask(0o022)
    try:
        store.save(store.load())
    finally:
        os.umask(old)
    assert not debris.exists() and busy.exists()
    assert sorted(unfinished.parent.glob(".checkpoint.npz.*.tmp")) == [busy]
    assert stat.S_IMODE(unfinished.stat().st_mode) == 0o644


def _corrupt(path, field, change, digests=True):
    with np.load(path) as z:
        arrays = {k: z[k].copy() for k in z.files}
    arrays[field] = change(arrays[field])
    if not digests:  # as a file written before digests: the fields' own checks
        arrays.pop("digests")
    np.savez(path, **arrays)


def _nan_first(a):
    a = np.array(a, float)
    a.flat[0] = np.nan
    return a


@pytest.mark.parametrize(
    "field, change, digests, words",
    [
        ("step", lambda a: np.array(np.nan), True, "'step' is not as written"),
        ("step", lambda a: a * 2, True, "'step' is not as written"),
        ("step", lambda a: np.array(np.nan), False, "'step' is nan"),
        ("settlement", _nan_first, False, "'settlement' holds nan"),
        ("settlement", lambda a: a[:-1], False, "'settlement' has 306 seats"),
        ("history_traffic", lambda a: a[:-1], False, "history' entries have different lengths"),
    ],
)
def test_a_damaged_checkpoint_is_refused_and_asks_for_restart(cli, unfinished, field, change,
                                                              digests, words):  # fmt: skip
    _corrupt(unfinished, field, change, digests)
    before = unfinished.read_bytes()
    r = cli(*ARGS, "--out", unfinished.parent, "--resume")
    r.assert_input_error(words)
    assert "give --restart to start afresh" in " ".join(r.stderr.split())
    plain = cli(*ARGS, "--out", unfinished.parent)  # no flag: refused as well
    assert plain.returncode == 2 and "--restart" in plain.stderr
    assert unfinished.read_bytes() == before
    assert not (unfinished.parent / "summary.json").exists()


def test_a_damaged_checkpoint_is_replaced_by_restart(cli, unfinished):
    _corrupt(unfinished, "step", lambda a: np.array(np.nan))
    r = cli(*ARGS, "--out", unfinished.parent, "--restart", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert NpzCheckpoint(unfinished).load().completed
