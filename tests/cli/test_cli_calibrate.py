"""The calibrate command (§3.4)."""

import csv
import json

import pytest


def test_calibrate_recovers_a_soft_patch_and_writes_a_usable_design(cli, tmp_path):
    design = cli("show", "standard").stdout
    soft = tmp_path / "soft.toml"
    soft.write_text(
        design + '\n[[components]]\ntype = "subgrade"\nname = "soft patch"\n'
        'start = "17.5 m"\nend = "24.5 m"\nbedding_modulus = "0.05 N/mm^3"\n',
        encoding="utf-8",
    )
    assert (
        cli(
            "static", str(soft), "--load", "95 kN", "--no-plots", "--out", str(tmp_path / "truth")
        ).returncode
        == 0
    )
    rows = list(csv.DictReader((tmp_path / "truth" / "static.csv").open()))
    meas = tmp_path / "m.csv"
    meas.write_text(
        "seat,deflection_mm\n"
        + "".join(f"{r['seat']},{r['deflection_mm']}\n" for r in rows if int(r["seat"]) <= 80),
        encoding="utf-8",
    )
    out = tmp_path / "cal"
    r = cli(
        "calibrate",
        "standard",
        str(meas),
        "--load",
        "95 kN",
        "--regularization",
        "0",
        "--out",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    cal = {int(x["seat"]): x for x in csv.DictReader((out / "calibrated.csv").open())}
    assert list(next(iter(cal.values()))) == [
        "seat",
        "x_m",
        "bedding_modulus_N_per_mm3",
        "measured_mm",
        "computed_mm",
        "hanging_suspected",
    ]
    for seat in range(32, 40):  # inside the patch (x = 18.6 .. 23.4 m)
        assert float(cal[seat]["bedding_modulus_N_per_mm3"]) == pytest.approx(0.05, rel=0.05)
    assert float(cal[60]["bedding_modulus_N_per_mm3"]) == pytest.approx(0.10, rel=0.05)
    s = json.loads((out / "summary.json").read_text())
    assert s["converged"] and s["residual_rms_mm"] < 1e-3
    assert (out / "calibration_modulus.png").stat().st_size > 1000
    again = cli(
        "static",
        str(out / "calibrated.toml"),
        "--load",
        "95 kN",
        "--no-plots",
        "--out",
        str(tmp_path / "check"),
    )
    assert again.returncode == 0, again.stderr
    back = {
        int(x["seat"]): float(x["deflection_mm"])
        for x in csv.DictReader((tmp_path / "check" / "static.csv").open())
    }
    assert back[35] == pytest.approx(float(cal[35]["measured_mm"]), rel=1e-3)


@pytest.mark.parametrize(
    "content, words",
    [
        ("seat,defl\n1,1.0\n", "deflection_mm"),
        ("seat,deflection_mm\n1,abc\n", "line 2"),
        ("seat,deflection_mm\n999,1.0\n", "999"),
    ],
)
def test_calibrate_bad_measurement(cli, content, words, tmp_path):
    f = tmp_path / "m.csv"
    f.write_text(content, encoding="utf-8")
    cli("calibrate", "standard", str(f), "--out", str(tmp_path / "o")).assert_input_error(words)
