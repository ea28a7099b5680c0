"""`lifecycle`, `uncertainty` and `optimise` with --calibration as a user runs them: a
folder that is not a finished assimilation, or one of another design, exits 2 naming
the problem and writes nothing; a small calibrated life writes its files."""

from pathlib import Path

import numpy as np
import pytest

from tracktransition.assimilation import Prior, Problem, Settings, assimilate, run_member
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import assimilation_contents, write_assimilation_results
from tracktransition.io.results import write_netcdf

MGT = 1e6 / 19.5
DESIGN = Path(__file__).parents[1] / "assimilation" / "short.toml"


def _assimilation(forward=closed_form, members=8, subgrade=()):
    p = Problem(load_design(DESIGN), load_vehicle("P"), 300 / 3.6, "S", subgrade=subgrade)
    truth = twin_truth(p, Prior(), seed=4)
    sv = twin_surveys(p, truth, np.array([0.0, 0.5, 1.0]) * MGT, noise=0.3e-3, forward=forward)
    return assimilate(p, sv, Prior(), Settings(members=members, iterations=1), forward=forward)


@pytest.fixture(scope="module")
def assimilation():
    return _assimilation()


@pytest.fixture
def folder(tmp_path, assimilation):
    write_assimilation_results(tmp_path / "cal", assimilation)
    return tmp_path / "cal"


def _older(tmp_path, a) -> Path:
    """An assimilation.nc without what a decision needs (as an older version wrote it)."""
    c = assimilation_contents(a)
    del c.data_vars["settlement_posterior"]
    out = tmp_path / "old"
    out.mkdir()
    write_netcdf(c, out / "assimilation.nc")
    return out


@pytest.mark.parametrize("command", ["lifecycle", "uncertainty", "optimise"])
@pytest.mark.parametrize("kind", ["missing", "empty", "stopped", "older"])
def test_a_folder_that_is_not_a_finished_assimilation_exits_2(cli, tmp_path, assimilation,
                                                             command, kind):  # fmt: skip
    cal = tmp_path / "cal"
    if kind == "older":
        cal = _older(tmp_path, assimilation)
    elif kind != "missing":
        cal.mkdir()
        if kind == "stopped":
            (cal / "ensemble").mkdir()
    words = {
        "missing": "no such folder",
        "empty": "not the output folder of an assimilation (no assimilation.nc",
        "stopped": "an assimilation that did not finish",
        "older": "without 'settlement_posterior' that a decision needs",
    }[kind]
    out = tmp_path / "out"
    first = DESIGN if command == "lifecycle" else "uncertainty-transition"
    if command == "optimise":
        first = "optimise-robust"
    r = cli(command, first, "--calibration", cal, "--out", out)
    r.assert_input_error(words)
    assert not out.exists()


def test_lifecycle_of_another_design_names_both(cli, tmp_path, folder):
    out = tmp_path / "out"
    r = cli("lifecycle", "benchmark", "--calibration", folder, "--out", out)
    r.assert_input_error("DESIGN: 'benchmark' (sha1")
    r.assert_input_error("is not the design the calibration")
    assert "'short-transition' (sha1" in " ".join(r.stderr.split())
    assert not out.exists()


def test_lifecycle_with_another_train_is_refused(cli, tmp_path, folder):
    out = tmp_path / "out"
    r = cli("lifecycle", DESIGN, "--calibration", folder, "--speed", "200", "--out", out)
    r.assert_input_error("--speed: 200 km/h is not the speed the calibration")
    assert not out.exists()


def test_members_need_a_calibration(cli, tmp_path):
    r = cli("lifecycle", DESIGN, "--calibration-members", "3", "--out", tmp_path / "o")
    r.assert_input_error("--calibration-members: needs --calibration")


def test_uncertainty_of_another_design_is_refused(cli, tmp_path, folder):
    out = tmp_path / "out"
    r = cli("uncertainty", "uncertainty-transition", "--calibration", folder, "--out", out)
    r.assert_input_error("settlement.gamma_cv: not with a calibration")
    f = tmp_path / "u.toml"
    f.write_text(
        'search = "uncertainty"\nsamples = 4\ndesigns = ["benchmark"]\n[base]\n'
        'kind = "longterm"\nvehicle = "P"\nspeed = 300\ndirection = "S"\ntraffic = "2 MGT"\n'
    )
    r = cli("uncertainty", f, "--calibration", folder, "--out", out, "--serial")
    r.assert_input_error("base.designs: 'benchmark' (sha1")
    assert not out.exists()


def test_optimise_refuses_an_assumed_gamma_scatter_or_another_design(cli, tmp_path, folder):
    out = tmp_path / "out"
    r = cli("optimise", "optimise-robust", "--calibration", folder, "--out", out)
    r.assert_input_error("scatter: with a calibration, a table of samples, seed and subgrade")
    f = tmp_path / "o.toml"
    f.write_text(
        'search = "optimise"\ntrials = 2\n[base]\nkind = "longterm"\ndesign = "benchmark"\n'
        'vehicle = "P"\nspeed = 300\ndirection = "S"\ntraffic = "2 MGT"\n[variables]\n'
        '"design.sections.subsection 1.pad.stiffness" = { low = "20 kN/mm", high = "80 kN/mm" }'
        '\n[[objectives]]\noutput = "max_sr_mm"\npercentile = 90\n'
    )
    r = cli("optimise", f, "--calibration", folder, "--out", out, "--serial")
    r.assert_input_error("base.designs: 'benchmark' (sha1")
    assert not out.exists()


@pytest.mark.slow
def test_a_calibrated_life_writes_its_files(cli, tmp_path):
    """The long-term loop as the forward model (4 members to 1 MGT), then the life."""
    cal = tmp_path / "cal"
    write_assimilation_results(cal, _assimilation(forward=run_member, members=4))
    out = tmp_path / "out"
    r = cli("lifecycle", DESIGN, "--calibration", cal, "--traffic-rate", "1 MGT/year",
            "--years", "0.5", "--maintenance", "never", "--out", out, "--no-plots")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "starts at (last survey)" in r.stdout
    for f in ("lifecycle.nc", "summary.json", "design.toml"):
        assert (out / f).is_file(), f


@pytest.mark.slow
def test_a_calibration_with_a_freed_subgrade_decides_end_to_end(cli, tmp_path):
    """The moduli by section learnt too (the long-term loop, 4 members to 1 MGT): the
    life starts from the members' state, and an uncertainty analysis's samples carry
    each member's moduli (recorded in each case's parameters)."""
    import json

    cal = tmp_path / "cal"
    a = _assimilation(forward=run_member, members=4, subgrade=(0, 1))
    write_assimilation_results(cal, a)
    out = tmp_path / "life"
    r = cli("lifecycle", DESIGN, "--calibration", cal, "--traffic-rate", "1 MGT/year",
            "--years", "0.5", "--maintenance", "never", "--out", out, "--no-plots")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "starts at (last survey)" in r.stdout
    assert json.loads((out / "summary.json").read_text())
    f = tmp_path / "u.toml"
    f.write_text(
        f'search = "uncertainty"\nsamples = 2\ndesigns = ["{DESIGN.as_posix()}"]\n[base]\n'
        'kind = "longterm"\nvehicle = "P"\nspeed = 300\ndirection = "S"\ntraffic = "2 MGT"\n'
    )
    out = tmp_path / "unc"
    r = cli("uncertainty", f, "--calibration", cal, "--out", out, "--serial")
    assert r.returncode == 0, r.stderr
    moduli = a.subgrade_modulus(-1)
    records = [json.loads(c.read_text()) for c in sorted((out / "cases").glob("*.json"))]
    assert len(records) == 2
    for rec in records:
        assert rec["error"] is None
        k = [float(rec["params"][f"design.sections.{j}.subgrade.bedding_modulus"].split()[0])
             for j in (0, 1)]  # fmt: skip
        assert any(np.allclose(k, m, rtol=1e-12) for m in moduli), (k, moduli)
