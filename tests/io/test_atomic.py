"""Result files are complete or absent: temporary names of their own per process, a
refused write named with its file and cause and nothing of it left behind, strict JSON."""

import errno
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import tracktransition._atomic as atomic
from tracktransition._atomic import (
    NULL_MEANS,
    WriteError,
    atomic_write_text,
    remove_stale_temporaries,
    strict_json,
    temporary_name,
)
from tracktransition.io.results import write_netcdf
from tracktransition.plots.figure import pyplot, save


def _refuse(monkeypatch, code=errno.ENOSPC):
    """os.write in the atomic writer fails as a full disk (or ``code``) makes it."""

    def write(fd, data):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(atomic.os, "write", write)


def _strict(text):
    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_temporary_names_are_unique_per_process_and_call(tmp_path):
    target = tmp_path / "longterm.nc"
    mine = {temporary_name(target) for _ in range(100)}
    assert len(mine) == 100 and all(f".{os.getpid()}." in p.name for p in mine)
    code = "import sys; from tracktransition._atomic import temporary_name; " \
           "print(temporary_name(sys.argv[1]).name)"  # fmt: skip
    other = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True,
                           text=True, check=True).stdout.strip()  # fmt: skip
    assert other not in {p.name for p in mine} and f".{os.getpid()}." not in other


def test_a_full_disk_keeps_the_old_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    f = tmp_path / "summary.json"
    atomic_write_text(f, "old")
    _refuse(monkeypatch)
    with pytest.raises(WriteError) as e:
        atomic_write_text(f, "new" * 1000)
    assert f.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]
    assert str(e.value) == f"cannot write {f}: No space left on device (ENOSPC)"
    assert e.value.errno == errno.ENOSPC and e.value.filename == str(f)


def test_a_folder_that_cannot_be_made_is_named(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(WriteError, match=f"cannot write {blocker}/x.csv"):
        atomic_write_text(blocker / "x.csv", "a")


def test_only_temporaries_of_processes_that_ended_are_removed(tmp_path):
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    dead = tmp_path / f".study.nc.{p.pid}.00ff00ff.tmp"
    alive = tmp_path / f".study.nc.{os.getppid()}.00ff00ff.tmp"
    mine = tmp_path / f".study.nc.{os.getpid()}.00ff00ff.tmp"
    other = tmp_path / ".notes.txt"
    for f in (dead, alive, mine, other):
        f.write_text("")
    assert remove_stale_temporaries(tmp_path) == [dead]
    assert alive.exists() and mine.exists() and other.exists()


def test_strict_json_writes_null_and_says_what_it_stands_for():
    data = {"rail_pads": [[4.5e7, 25.0], [math.inf, 8.0]], "cv": math.nan, "a": {"b": -math.inf},
            "n": None, "x": 1.5}  # fmt: skip
    back = _strict(strict_json(data))
    assert back["rail_pads"] == [[4.5e7, 25.0], [None, 8.0]] and back["cv"] is None
    assert back["null_means"] == {"rail_pads[1][0]": NULL_MEANS["inf"],
                                  "cv": NULL_MEANS["nan"], "a.b": NULL_MEANS["-inf"]}  # fmt: skip
    assert back["n"] is None and back["x"] == 1.5
    assert "null_means" not in _strict(strict_json({"x": np.float64(2.0)}))


def test_netcdf_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    ds = xr.Dataset({"a": ("x", np.arange(1000.0))})
    f = write_netcdf(ds, tmp_path / "pass.nc")
    with xr.open_dataset(f, engine="h5netcdf") as back:
        assert back["a"].values[-1] == 999.0
    before = f.read_bytes()
    _refuse(monkeypatch)
    with pytest.raises(WriteError, match=r"pass\.nc: No space left on device"):
        write_netcdf(xr.Dataset({"a": ("x", np.zeros(10))}), f)
    assert f.read_bytes() == before and sorted(tmp_path.iterdir()) == [f]


def test_netcdf_larger_than_the_free_space_is_refused_before_writing(tmp_path, monkeypatch):
    import shutil

    usage = shutil.disk_usage(tmp_path)
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage._replace(free=100))
    with pytest.raises(WriteError, match="No space left"):
        write_netcdf(xr.Dataset({"a": ("x", np.zeros(1000))}), tmp_path / "a.nc")
    assert not list(tmp_path.iterdir())


def test_a_figure_is_never_left_truncated(tmp_path, monkeypatch):
    plt = pyplot()
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = tmp_path / "a.png"
    save(fig, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = png.read_bytes()
    _refuse(monkeypatch, errno.EFBIG)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    with pytest.raises(WriteError, match=r"a\.png: File too large"):
        save(fig, png)
    assert png.read_bytes() == before and sorted(tmp_path.iterdir()) == [png]
