"""`lifecycle --calibration` and `assimilate` with --mix as a user runs them: a
calibration made under a mix is taken with the same mix, and refused (exit 2, the
difference named, nothing written) with another mix or none; a bad mix file exits 2."""

from pathlib import Path

import numpy as np
import pytest

from tracktransition.assimilation import Prior, Problem, Settings, assimilate
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import write_assimilation_results
from tracktransition.longterm.loop import LongTermOptions
from tracktransition.longterm.traffic import Member, TrafficMix

DESIGN = Path(__file__).parents[1] / "assimilation" / "short.toml"
P = load_vehicle("P")


def _mix_file(folder: Path, share: float = 0.7, name: str = "one") -> Path:
    p = folder / f"{name}-{share}.toml"
    p.write_text(f'name = "{name}"\n[[member]]\nvehicle = "P"\nspeed = "300 km/h"\n'
                 f'direction = "S"\nshare = {share}\n')  # fmt: skip
    return p


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    """A calibration made under the mix of P at 300 km/h, share 0.7 (the closed form as
    the forward model: fast), surveys to 2000 axle loads."""
    mix = TrafficMix((Member(P, 300 / 3.6, "S", 0.7),), "one")
    p = Problem(load_design(DESIGN), P, 300 / 3.6, "S", LongTermOptions(tolerance=0.05e-3),
                mix=mix)  # fmt: skip
    sv = twin_surveys(p, twin_truth(p, Prior(), seed=4), np.array([0.0, 1000.0, 2000.0]),
                      noise=0.05e-3, forward=closed_form)  # fmt: skip
    a = assimilate(p, sv, Prior(), Settings(members=4, iterations=1), forward=closed_form)
    out = tmp_path_factory.mktemp("cal") / "cal"
    write_assimilation_results(out, a)
    return out


LIFE = ("--traffic-rate", "1 MGT/year", "--years", "0.001", "--maintenance", "never")


@pytest.mark.parametrize(
    "share, words",
    [
        (0.5, "--mix: 'one' is not the traffic mix the calibration"),
        (None, "--mix: the calibration"),
    ],
)
def test_another_mix_or_none_is_refused_naming_the_difference(cli, tmp_path, calibration,
                                                              share, words):  # fmt: skip
    mix = () if share is None else ("--mix", _mix_file(tmp_path, share))
    out = tmp_path / "out"
    r = cli("lifecycle", DESIGN, "--calibration", calibration, *mix, *LIFE, "--out", out)
    r.assert_input_error(words)
    text = " ".join(r.stderr.split())
    assert (
        "member[0].share is 0.5, the calibration's 0.7" if share else "give the same mix"
    ) in text
    assert not out.exists()


def test_the_same_mix_runs_the_calibrated_life(cli, tmp_path, calibration):
    import json

    out = tmp_path / "out"
    r = cli("lifecycle", DESIGN, "--calibration", calibration, "--mix", _mix_file(tmp_path),
            *LIFE, "--out", out, "--no-plots")  # fmt: skip
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["calibration"]["start_mgt"] == pytest.approx(2000 * 19.5 / 1e6)
    assert s["provenance"]["traffic_mix"]["members"][0]["share"] == 0.7


def test_assimilate_refuses_a_bad_mix_file_writing_nothing(cli, tmp_path):
    mix = tmp_path / "bad.toml"
    mix.write_text('[[member]]\nvehicle = "P"\nspeed = 300\ndirection = "S"\nshare = 1\n')
    csv = tmp_path / "surveys.csv"
    csv.write_text("seat,traffic_mgt,settlement_mm\n1,0,0\n1,0.02,0.1\n")
    out = tmp_path / "out"
    r = cli("assimilate", DESIGN, csv, "--mix", mix, "--out", out, "--serial")
    r.assert_input_error("--mix: ")
    assert "member[0].speed: 300 has no unit" in " ".join(r.stderr.split())
    assert not out.exists()


@pytest.mark.slow
def test_assimilate_under_a_mix_records_it_for_the_life(cli, tmp_path):
    """The long-term loop as the forward model under the mix (4 members, 1 iteration),
    then a life under the same mix."""
    import json

    rows = [f"{s},{t},{0.02 * s * t / 0.04}" for t in (0, 0.02, 0.04) for s in range(1, 6)]
    csv = tmp_path / "surveys.csv"
    csv.write_text("seat,traffic_mgt,settlement_mm\n" + "\n".join(rows) + "\n")
    mix, cal = _mix_file(tmp_path), tmp_path / "cal"
    r = cli("assimilate", DESIGN, csv, "--mix", mix, "--members", "4", "--iterations", "1",
            "--horizon", "0.05 MGT", "--serial", "--no-plots", "--out", cal)  # fmt: skip
    assert r.returncode == 0, r.stderr
    s = json.loads((cal / "summary.json").read_text())
    assert s["case"] == "one" and s["traffic_mix"]["members"][0]["axle_share"] == 1.0
    out = tmp_path / "out"
    r = cli("lifecycle", DESIGN, "--calibration", cal, "--mix", mix, *LIFE, "--out", out,
            "--no-plots")  # fmt: skip
    assert r.returncode == 0, r.stderr
