"""The results folder (--out): one run writes it at a time (two real processes on one
folder), it holds one run (another run's results are refused without --overwrite, the
same run replaces its own wholly), an input inside it is never replaced, and an
interrupted second long-term run leaves the finished one as it was."""

import json
import socket
import subprocess
import sys
import textwrap
import time

import pytest
import xarray as xr

import tracktransition as tt
from tracktransition.cli.outfolder import identity, resolve
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.io.files import design_to_toml, vehicle_to_toml
from tracktransition.io.folders import LOCK, MANIFEST, WORK

#: A writer process: imports, says "ready", waits for the file GO, then runs the command
#: line with the static analysis slowed by DELAY seconds (so that the runs overlap).
WRITER = textwrap.dedent(
    """
    import os, sys, time
    go, delay = sys.argv[1], float(sys.argv[2])
    import tracktransition.api as api
    real = api.static_analysis
    def slow(*a, **k):
        time.sleep(delay)
        return real(*a, **k)
    api.static_analysis = slow
    from tracktransition.cli import main
    print("ready", flush=True)
    while not os.path.exists(go):
        time.sleep(0.005)
    main(sys.argv[3:])
    """
)


def _leftovers(folder):
    """Hidden files and folders a run leaves (the manifest is meant to stay)."""
    return sorted(p.name for p in folder.rglob(".*") if p.name != MANIFEST)


def test_two_writers_on_one_folder_one_writes_the_other_is_refused(tmp_path):
    out, go = tmp_path / "out", tmp_path / "go"
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, str(go), "2", "static", "standard",
                               "--out", str(out), "--no-plots"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(3)]  # fmt: skip
    for p in procs:
        assert p.stdout.readline().strip() == "ready"
    go.write_text("")
    results = [(p, *p.communicate(timeout=120)) for p in procs]
    ok = [p for p, _, _ in results if p.returncode == 0]
    refused = [(p, err) for p, _, err in results if p.returncode != 0]
    assert len(ok) == 1 and len(refused) == 2, [(p.returncode, e[-400:]) for p, _, e in results]
    for p, err in refused:
        text = " ".join(err.split())
        assert p.returncode == 2 and "Traceback" not in err
        assert "is being written by another run" in text
        assert f"pid {ok[0].pid} on host {socket.gethostname()}, started 20" in text
        assert f"tracktransition static standard --out {out} --no-plots" in text
    # the folder holds the one run, whole, and nothing else
    summary = json.loads((out / "summary.json").read_text())
    assert summary["provenance"]["kind"] == "static"
    assert len((out / "static.csv").read_text().splitlines()) > 100
    assert not (out / LOCK).exists() and _leftovers(out) == []


@pytest.mark.slow
def test_two_long_term_runs_on_one_folder(tmp_path):
    """The defect as found: two long-term runs on one --out both 'succeeded' and left a
    longterm.nc of zeros."""
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tracktransition", "longterm", "benchmark", "--traffic", "2e4",
           "--no-plots", "--out", str(out)]  # fmt: skip
    first = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (out / LOCK).exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    second = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=300)
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert second.returncode == 2 and f"pid {first.pid}" in " ".join(second.stderr.split())
    with xr.open_dataset(out / "longterm.nc", engine="h5netcdf") as ds:
        assert float(ds["max_settlement"][-1]) > 0
    assert NpzCheckpoint(out / "checkpoint.npz").load().completed


@pytest.mark.parametrize(
    "name, args",
    [
        ("design.toml", ["static", "design.toml"]),
        ("vehicle.toml", ["pass", "standard", "--vehicle", "vehicle.toml", "--time-step", "1 ms"]),
        ("study.toml", ["study", "study.toml", "--serial"]),
        ("calibrated.csv", ["calibrate", "standard", "calibrated.csv"]),
        ("settlement.csv", ["static", "standard", "--settlement", "settlement.csv"]),
    ],
)
def test_an_input_inside_out_is_never_replaced(cli, tmp_path, name, args):
    if name == "design.toml":
        text = design_to_toml(tt.load_design("standard")) + "# my notes\n"
    elif name == "vehicle.toml":
        text = vehicle_to_toml(tt.load_vehicle("P")) + "# my notes\n"
    elif name == "study.toml":
        text = 'name = "s"\nkind = "static"\ndesigns = ["standard"]\n'
    else:
        text = "seat,deflection_mm\n30,1.2\n" if name == "calibrated.csv" else \
            "seat,settlement_mm\n30,1.0\n"  # fmt: skip
    (tmp_path / name).write_text(text)
    r = cli(*args, "--out", ".", "--no-plots" if args[0] != "study" else "--serial",
            cwd=tmp_path)  # fmt: skip
    r.assert_input_error(f"holds the input file {name}")
    assert (tmp_path / name).read_text() == text
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]  # nothing written


def test_an_input_of_another_name_may_lie_in_out(cli, tmp_path):
    text = design_to_toml(tt.load_design("standard")) + "# mine\n"
    (tmp_path / "mine.toml").write_text(text)
    r = cli("static", "mine.toml", "--out", ".", "--no-plots", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "mine.toml").read_text() == text and (tmp_path / "design.toml").exists()


def test_another_runs_results_are_refused_unless_overwrite(cli, tmp_path):
    out = tmp_path / "o"
    (out).mkdir()
    (out / "notes.txt").write_text("mine")
    assert cli("static", "standard", "--out", out).returncode == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert "static_deflection.png" in before
    r = cli("static", "benchmark", "--out", out, "--no-plots")
    r.assert_input_error(f"holds the results of another run (tracktransition static standard "
                         f"--out {out})")  # fmt: skip
    assert "--overwrite" in r.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    r = cli("static", "benchmark", "--out", out, "--no-plots", "--overwrite")
    assert r.returncode == 0, r.stderr
    # the earlier run's figures went with it; the user's own file stayed
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == [
        "design.toml", "notes.txt", "static.csv", "summary.json"]  # fmt: skip
    assert json.loads((out / "summary.json").read_text())["design"] == "benchmark"
    assert json.loads((out / MANIFEST).read_text())["identity"]["design"] == "benchmark"


def test_the_same_run_replaces_its_own_results_wholly(cli, tmp_path):
    out = tmp_path / "o"
    assert cli("static", "standard", "--out", out).returncode == 0
    assert cli("report", out).returncode == 0
    r = cli("static", "standard", "--load", "95.6 kN", "--out", out, "--no-plots")
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert names == ["design.toml", "static.csv", "summary.json"]  # no old figure, no report


def test_runs_are_the_same_whatever_the_folder_and_flags():
    assert identity(*resolve(["run"])) == identity(*resolve(["run", "--resume", "--out", "x"]))
    a = identity(*resolve(["longterm", "--traffic", "3e4", "--no-plots"]))
    assert a == identity(*resolve(["longterm", "--traffic", "3e4", "--restart", "--plots"]))
    assert a != identity(*resolve(["longterm", "--traffic", "4e4"]))
    assert identity(*resolve(["optimise", "f.toml", "--trials", "5"])) == identity(
        *resolve(["optimise", "f.toml", "--trials", "50", "--serial"]))  # fmt: skip


def test_results_without_a_recorded_command_are_not_replaced_unasked(cli, tmp_path):
    py = tmp_path / "py"
    tt.static_analysis("standard").save(py, plots=False)  # from Python: no command line
    cli("static", "standard", "--out", py, "--no-plots").assert_input_error(
        "recorded no command line")  # fmt: skip
    assert cli("static", "standard", "--out", py, "--no-plots", "--overwrite").returncode == 0


def test_a_finished_folder_is_written_before_manifests_is_recognised(cli, tmp_path):
    out = tmp_path / "o"
    assert cli("static", "standard", "--out", out, "--no-plots").returncode == 0
    (out / MANIFEST).unlink()  # as a folder of an earlier version
    assert cli("static", "standard", "--out", out, "--no-plots").returncode == 0
    (out / MANIFEST).unlink()
    cli("static", "benchmark", "--out", out, "--no-plots").assert_input_error("another run")


def test_report_out_file_works_again_and_a_folder_takes_report_html(cli, tmp_path):
    out = tmp_path / "o"
    assert cli("static", "standard", "--out", out, "--no-plots").returncode == 0
    html = tmp_path / "r.html"
    for _ in range(2):
        r = cli("report", out, "--out", html)
        assert r.returncode == 0, r.stderr
    assert html.read_text().lower().startswith("<!doctype html>")
    (tmp_path / "pages").mkdir()
    r = cli("report", out, "--out", tmp_path / "pages")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "pages" / "report.html").is_file()


def test_receptance_writes_a_summary_that_report_and_rerun_accept(cli, tmp_path):
    out = tmp_path / "rec"
    r = cli("receptance", "standard", "--seat", "30", "--out", out, "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["provenance"]["kind"] == "receptance" and s["provenance"]["seat"] == 30
    assert [x["resonance"] for x in s["resonances"]][-1] == "pinned-pinned"
    assert s["pinned_pinned_hz"] == pytest.approx(1421, abs=1)
    assert tt.load_design(out / "design.toml") == tt.load_design("standard")
    assert cli("report", out).returncode == 0
    assert "a rail receptance" in (out / "report.html").read_text(encoding="utf-8").lower()
    again = cli("rerun", out)
    assert again.returncode == 0 and "reproduced: all" in again.stdout, again.stderr


LONG = ("longterm", "benchmark", "--traffic", "2e4", "--no-plots")


def test_an_interrupted_second_run_leaves_the_finished_folder_as_it_was(cli, tmp_path,
                                                                         monkeypatch):  # fmt: skip
    out = tmp_path / "lt"
    assert cli(*LONG, "--out", out).returncode == 0
    finished = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert {"summary.json", "longterm.nc", "checkpoint.npz"} <= set(finished)
    real = NpzCheckpoint.save

    def save_then_interrupt(self, cp):
        real(self, cp)
        raise KeyboardInterrupt

    monkeypatch.setattr(NpzCheckpoint, "save", save_then_interrupt)
    r = cli(*LONG, "--out", out)
    assert r.returncode == 130 and "still those of the run before" in " ".join(r.stderr.split())
    monkeypatch.undo()
    # the finished run's files, byte for byte, and the new run's checkpoint apart
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == finished
    assert [p.name for p in (out / WORK).iterdir()] == ["checkpoint.npz"]
    assert not NpzCheckpoint(out / WORK / "checkpoint.npz").load().completed
    cli(*LONG, "--out", out).assert_input_error("unfinished run")
    r = cli(*LONG, "--out", out, "--resume")
    assert r.returncode == 0, r.stderr
    assert not (out / WORK).exists() and NpzCheckpoint(out / "checkpoint.npz").load().completed
    old = json.loads(finished["summary.json"])
    new = json.loads((out / "summary.json").read_text())
    assert new["max_settlement_mm"] == old["max_settlement_mm"]


def test_a_refused_folder_is_left_as_it_was(cli, tmp_path):
    """A run refused before it starts leaves no folder, lock or work folder behind."""
    out = tmp_path / "new" / "deeper"
    cli("static", "standard", "--load", "-5 kN", "--out", out).assert_input_error("--load")
    assert not (tmp_path / "new").exists()
