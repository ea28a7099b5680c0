"""A study on a real Dask cluster started from the command line, as a user on a cluster
starts one: ``dask scheduler`` and two ``dask worker`` processes. The results equal the
serial run's, and a worker killed in the middle of the study costs nothing but time.

Slow-marked: it starts five processes and runs six long-term cases.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")

pytestmark = pytest.mark.slow

STUDY = """
name = "cluster"
kind = "longterm"
designs = ["benchmark", "standard"]
vehicles = ["P"]
speeds = [300, 250, 200]
directions = ["S"]
traffic = "0.5 MGT"
"""
N_CASES = 6


def _dask(*args, log: Path) -> subprocess.Popen:
    """``dask ARGS`` in its own process group, its output in ``log``."""
    exe = Path(sys.executable).with_name("dask")
    return subprocess.Popen(
        [str(exe), *args],
        stdout=log.open("w"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def _wait_for(predicate, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers without nannies (a killed worker
    stays dead); yields (address, [worker processes])."""
    sched_file = tmp_path / "scheduler.json"
    procs = [
        _dask(
            "scheduler",
            "--scheduler-file",
            str(sched_file),
            "--port",
            "0",
            "--host",
            "127.0.0.1",
            "--no-dashboard",
            log=tmp_path / "scheduler.log",
        )
    ]
    try:
        _wait_for(sched_file.is_file, 60, "the scheduler's file")
        _wait_for(lambda: "address" in sched_file.read_text(), 10, "the scheduler's address")
        address = json.loads(sched_file.read_text())["address"]
        workers = [
            _dask(
                "worker",
                "--scheduler-file",
                str(sched_file),
                "--nthreads",
                "1",
                "--no-nanny",
                "--host",
                "127.0.0.1",
                "--no-dashboard",
                log=tmp_path / f"worker-{i}.log",
            )
            for i in range(2)
        ]
        procs += workers
        from distributed import Client

        with Client(address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        yield address, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def _study(args, cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tracktransition", "study", *map(str, args)],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _rows(folder: Path) -> list[tuple]:
    """The study's table of key figures, a row per case, in a fixed order."""
    with (folder / "summary.csv").open() as f:
        return sorted(tuple(r.items()) for r in csv.DictReader(f))


def test_a_study_on_a_command_line_cluster_equals_the_serial_run_despite_a_killed_worker(
    cluster, tmp_path
):
    address, workers = cluster
    spec = tmp_path / "cluster.toml"
    spec.write_text(STUDY)

    serial = _study([spec, "--serial", "--out", tmp_path / "serial"], tmp_path)
    assert serial.wait(timeout=900) == 0, serial.stderr.read()

    run = _study([spec, "--scheduler", address, "--out", tmp_path / "cluster"], tmp_path)
    cases = tmp_path / "cluster" / "cases"
    _wait_for(lambda: cases.is_dir() and any(cases.glob("*.json")), 600, "the first case")
    finished_at_kill = len(list(cases.glob("*.json")))
    os.killpg(workers[1].pid, signal.SIGKILL)  # a worker lost in the middle of the study
    _, err = run.communicate(timeout=900)
    assert run.returncode == 0, err
    assert finished_at_kill < N_CASES  # the kill fell in the middle of the study
    assert workers[1].wait(timeout=10) == -signal.SIGKILL

    records = [json.loads(p.read_text()) for p in cases.glob("*.json")]
    assert len(records) == N_CASES and not any(r.get("error") for r in records)
    assert _rows(tmp_path / "cluster") == _rows(tmp_path / "serial")  # bit for bit, as text
