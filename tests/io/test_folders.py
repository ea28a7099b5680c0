"""The lock of a results folder (held by a real second process), the take-over of a lock
left by a run that no longer runs, and the commit of a run's files."""

import json
import os
import signal
import socket
import subprocess
import sys
import textwrap

import pytest

import tracktransition.io.folders as folders
from tracktransition.io.folders import LOCK, FolderBusy, FolderLock, Holder, commit, snapshot

HOLD = textwrap.dedent(
    """
    import sys
    from tracktransition.io.folders import FolderLock
    lock = FolderLock(sys.argv[1], "tracktransition static standard --out x")
    lock.acquire()
    print("locked", flush=True)
    sys.stdin.read()  # until the test closes it, or kills this process
    lock.release()
    """
)


@pytest.fixture
def holder(tmp_path):
    """A second process that holds the lock of ``tmp_path``."""
    p = subprocess.Popen([sys.executable, "-c", HOLD, str(tmp_path)], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, text=True)  # fmt: skip
    assert p.stdout.readline().strip() == "locked"
    yield p
    if p.poll() is None:
        p.kill()
    p.wait()


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def _lock_file(folder, pid, host=None):
    text = json.dumps({"pid": pid, "host": host or socket.gethostname(),
                       "command": "tracktransition run", "started": "2024-01-01"})  # fmt: skip
    (folder / LOCK).write_text(text)


def test_a_second_process_is_refused_and_told_who_holds_the_folder(tmp_path, holder):
    with pytest.raises(FolderBusy) as e:
        FolderLock(tmp_path, "tracktransition run").acquire()
    h = e.value.holder
    assert h.pid == holder.pid and h.host == socket.gethostname()
    assert h.command == "tracktransition static standard --out x" and h.started[:2] == "20"
    assert f"pid {holder.pid}" in str(e.value)
    holder.stdin.close()  # the holder finishes: the folder is free, the lock file gone
    holder.wait()
    assert not (tmp_path / LOCK).exists()
    with FolderLock(tmp_path, "tracktransition run") as lock:
        assert Holder.parse(lock.path.read_text()).pid == os.getpid()
    assert not (tmp_path / LOCK).exists()


def test_the_lock_of_a_killed_run_is_taken_over_and_said(tmp_path, holder):
    holder.send_signal(signal.SIGKILL)
    holder.wait()
    assert (tmp_path / LOCK).exists()  # killed: no clean-up
    lock = FolderLock(tmp_path, "tracktransition run")
    stale = lock.acquire()
    assert stale is not None and stale.pid == holder.pid
    lock.release()


@pytest.mark.parametrize("flock", [True, False], ids=["flock", "pid-only"])
def test_a_lock_file_left_by_a_dead_process_is_stale(tmp_path, monkeypatch, flock):
    if not flock:  # a file system without flock: the recorded process decides
        monkeypatch.setattr(folders, "fcntl", None)
    pid = _dead_pid()
    _lock_file(tmp_path, pid)
    lock = FolderLock(tmp_path, "tracktransition run")
    assert lock.acquire().pid == pid
    lock.release()


def test_without_flock_a_running_process_keeps_its_lock(tmp_path, monkeypatch):
    monkeypatch.setattr(folders, "fcntl", None)
    _lock_file(tmp_path, os.getppid())
    with pytest.raises(FolderBusy, match=f"pid {os.getppid()}"):
        FolderLock(tmp_path, "tracktransition run").acquire()


def test_a_lock_left_on_another_host_is_not_taken_over(tmp_path):
    _lock_file(tmp_path, 12345, host="elsewhere.invalid")
    with pytest.raises(FolderBusy, match=r"on elsewhere\.invalid"):
        FolderLock(tmp_path, "tracktransition run").acquire()
    assert (tmp_path / LOCK).exists()


def test_commit_moves_everything_or_nothing(tmp_path):
    out, work = tmp_path / "out", tmp_path / "out" / ".work"
    (work / "best").mkdir(parents=True)
    for name in ("summary.json", "best/design.toml", ".summary.json.1.ab.tmp"):
        (work / name).write_text(name)
    (out / "design.toml").write_text("the user's own")
    with pytest.raises(FileExistsError):
        commit(
            work,
            out,
            protected=[out / "best" / "design.toml"],
        )
    assert not (out / "summary.json").exists()  # nothing moved
    files = commit(work, out, protected=[out / "design.toml"])
    assert sorted(f.relative_to(out).as_posix() for f in files) == ["best/design.toml",
                                                                    "summary.json"]  # fmt: skip
    assert not work.exists() and (out / "design.toml").read_text() == "the user's own"
    assert set(snapshot(out)) == {"best/design.toml", "summary.json", "design.toml"}
