"""A file system that refuses a write (a full disk, a read-only folder, a file-size
limit) ends the command with exit 4 and a message naming the file and the cause: no
traceback, no crash, no temporary file and no truncated file left, and the results
that were there before stay as they were."""

import errno
import os
import signal
import subprocess
import sys
import textwrap
import types

import pytest

import tracktransition._atomic as atomic
import tracktransition.io.folders as folders


def _refusing(monkeypatch, module, code, when=lambda path: True):
    """``module``'s os fails with ``code`` where it writes (``os.write``) or makes a
    file (``os.open`` for writing) at a path for which ``when`` holds."""
    real = os
    fake = types.ModuleType("os_refusing")
    fake.__dict__.update(real.__dict__)
    paths = {}

    def open_(path, flags, *a, **k):
        if flags & (real.O_WRONLY | real.O_RDWR) and when(str(path)) and code != errno.ENOSPC:
            raise OSError(code, real.strerror(code), str(path))
        fd = real.open(path, flags, *a, **k)
        paths[fd] = str(path)
        return fd

    def write(fd, data):
        if when(paths.get(fd, "")):
            raise OSError(code, real.strerror(code))
        return real.write(fd, data)

    fake.open, fake.write = open_, write
    monkeypatch.setattr(module, "os", fake)


def _debris(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")
                  if p.name.startswith(".") or p.name.endswith(".tmp"))  # fmt: skip


def _files(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


def _refused(r, words):
    text = " ".join(r.stderr.split())
    assert r.returncode == 4, r.stderr
    assert words in text and "nothing half-written was left" in text, r.stderr
    assert "Traceback" not in r.stderr


def test_a_full_disk_names_the_file_and_leaves_nothing(cli, tmp_path, monkeypatch):
    out = tmp_path / "new"
    _refusing(monkeypatch, atomic, errno.ENOSPC)
    r = cli("static", "standard", "--out", out, "--no-plots")
    _refused(r, "No space left on device (ENOSPC)")
    assert f"cannot write {out}/" in " ".join(r.stderr.split())
    assert ".tracktransition-stage" not in r.stderr  # the file it was to be, in --out
    assert not out.exists()  # made for this run, removed with what it held


def test_a_disk_that_fills_at_a_figure_keeps_the_finished_results(cli, tmp_path, monkeypatch):
    out = tmp_path / "o"
    assert cli("static", "standard", "--out", out).returncode == 0
    before = _files(out)
    assert "static_stiffness.png" in before
    _refusing(monkeypatch, atomic, errno.ENOSPC, when=lambda p: ".png." in p)
    r = cli("static", "standard", "--out", out)
    _refused(r, ".png: No space left on device")
    assert _files(out) == before  # no truncated PNG, no new CSV beside the old figures
    assert _debris(out) == [".tracktransition-run.json"]


def test_a_read_only_folder_is_refused_before_anything_is_computed(cli, tmp_path,
                                                                   monkeypatch):  # fmt: skip
    import tracktransition.api as api

    out = tmp_path / "ro"
    out.mkdir()
    _refusing(monkeypatch, folders, errno.EROFS, when=lambda p: p.startswith(str(out)))
    monkeypatch.setattr(api, "static_analysis", lambda *a, **k: pytest.fail("computed"))
    r = cli("static", "standard", "--out", out)
    _refused(r, f"cannot write {out}/.tracktransition.lock: Read-only file system (EROFS)")
    assert list(out.iterdir()) == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root may write anywhere")
def test_a_folder_without_write_permission(cli, tmp_path):
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o555)
    try:
        r = cli("static", "standard", "--out", out)
    finally:
        out.chmod(0o755)
    _refused(r, "Permission denied (EACCES)")
    assert list(out.iterdir()) == []


#: Runs the command line under a file-size limit (RLIMIT_FSIZE) in a real process: a
#: write past it fails with EFBIG (SIGXFSZ ignored), as on a disk that is full.
LIMITED = textwrap.dedent(
    """
    import resource, signal, sys
    limit = int(sys.argv[1])
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    from tracktransition.cli import main
    main(sys.argv[2:])
    """
)


@pytest.mark.skipif(not hasattr(signal, "SIGXFSZ"), reason="needs RLIMIT_FSIZE")
@pytest.mark.parametrize(
    "args, words",
    [
        (["pass", "standard", "--time-step", "1 ms", "--no-plots"], "pass.nc: File too large"),
        (["longterm", "benchmark", "--traffic", "2e4", "--no-plots"],
         "checkpoint.npz: File too large"),
    ],
)  # fmt: skip
def test_a_file_size_limit_in_a_real_process_is_no_crash(tmp_path, args, words):
    """h5py writing a NetCDF file onto a full disk crashed the process (SIGSEGV)."""
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-c", LIMITED, "60000", *args, "--out", str(out)],
                       capture_output=True, text=True, timeout=600, check=False)  # fmt: skip
    _refused(r, words)
    assert not out.exists() or _debris(out) == []
