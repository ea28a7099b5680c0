"""tracktransition fit-law: the law fitted to a settlement test, as a user runs it."""

import json
import tomllib

import numpy as np
import pytest
import xarray as xr

from conftest import run_cli
from tracktransition import api, catalog
from tracktransition.studies.uncertainty import read_uncertainty


def _strict(text: str) -> dict:
    def refuse(name):
        raise AssertionError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def _true_gammas() -> list[float]:
    """The truth the example was made from, stated in its CSV's head [mm]."""
    head = catalog.companion("settlement_tests", "demharter-synthetic.csv").splitlines()
    line = next(ln for ln in head if ln.startswith("# true gamma [mm]:"))
    return [float(v) for v in line.split(":")[1].split(",")]


@pytest.fixture(scope="module")
def shipped(tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "out"
    res = run_cli("fit-law", "demharter-synthetic", "--out", out)
    return res, out


def test_the_shipped_example_gives_back_the_gamma_it_was_made_from(shipped):
    res, out = shipped
    assert res.returncode == 0, res.stderr
    assert {p.name for p in out.iterdir() if not p.name.startswith(".")} == {
        "summary.json",
        "fit.nc",
        "fit.png",
        "gamma_scatter.toml",
    }
    s = _strict((out / "summary.json").read_text())
    assert s["free"] == ["gamma", "alpha", "beta"] and s["fixed"]["n0"]["value"] == 1e5
    for c, truth in zip(s["curves"], _true_gammas()):
        g = c["parameters"]["gamma"]
        assert g["unit"] == "mm" and g["lower"] <= truth <= g["upper"], (c["name"], g, truth)
        for name, true in (("alpha", 0.6), ("beta", 0.82)):
            p = c["parameters"][name]
            assert p["lower"] <= true <= p["upper"], (c["name"], name, p)
    assert "gamma [mm]" in res.stdout and "log-normal CV" in res.stdout
    assert s["provenance"]["command_line"][:2] == ["fit-law", "demharter-synthetic"]


def test_the_console_table_and_files_say_what_the_api_says(shipped):
    _, out = shipped
    s = _strict((out / "summary.json").read_text())
    fit = api.fit_law("demharter-synthetic")
    assert [c["parameters"]["gamma"]["value"] for c in s["curves"]] == pytest.approx(
        [c.get("gamma") * 1e3 for c in fit.fit.curves], rel=1e-9
    )
    with xr.open_dataset(out / "fit.nc", engine="h5netcdf") as ds:
        assert list(ds.parameter.values) == ["gamma", "alpha", "beta"]
        assert ds["value"].sel(parameter="gamma").values == pytest.approx(
            [c.get("gamma") for c in fit.fit.curves], rel=1e-9
        )
        k = np.isfinite(ds.residual.values)
        assert ds.residual.values[k] == pytest.approx(
            (ds.fitted.values - ds.measured.values)[k], abs=1e-15
        )
        assert json.loads(ds.attrs["provenance_json"])["kind"] == "fit-law"


def test_the_gamma_scatter_is_a_settlement_table_an_uncertainty_file_takes(shipped):
    _, out = shipped
    table = tomllib.loads((out / "gamma_scatter.toml").read_text())
    s = _strict((out / "summary.json").read_text())["scatter"]["gamma"]
    assert table == {"settlement": {"gamma_cv": pytest.approx(s["cv_lognormal"], rel=1e-5)}}
    study = catalog.read("studies", "uncertainty-transition") | table
    assert read_uncertainty(study).gamma_cv == table["settlement"]["gamma_cv"]


def test_shared_exponents_and_a_csv_with_its_phases_on_the_command_line(cli, tmp_path):
    csv = tmp_path / "curves.csv"
    csv.write_text(catalog.companion("settlement_tests", "demharter-synthetic.csv"))
    res = cli(
        "fit-law",
        csv,
        "--phase",
        "500000:0.2 N/mm^2",
        "--phase",
        "300000:84.78 kN",
        "--contact-area",
        "2826 cm^2",
        "--set",
        "n0=1e5",
        "--set",
        "f0=50 kN",
        "--shared",
        "alpha,beta",
        "--no-plots",
        "--out",
        tmp_path / "out",
    )
    assert res.returncode == 0, res.stderr
    s = _strict((tmp_path / "out" / "summary.json").read_text())
    assert s["shared"] == ["alpha", "beta"]
    alpha = {c["parameters"]["alpha"]["value"] for c in s["curves"]}
    assert len(alpha) == 1 and all(c["parameters"]["alpha"]["shared"] for c in s["curves"])
    assert s["scatter"]["gamma"]["n"] == 6 and "alpha" not in s["scatter"]


def test_gamma_with_n0_is_reported_not_identified(cli, tmp_path):
    res = cli(
        "fit-law", "demharter-synthetic", "--free", "gamma,n0", "--no-plots", "--out", tmp_path
    )
    assert res.returncode == 0, res.stderr
    assert "not identified" in res.stderr
    s = _strict((tmp_path / "summary.json").read_text())
    p = s["curves"][0]["parameters"]["gamma"]
    assert p["identified"] is False and p["lower"] is None and p["standard_error"] is None
    assert len(s["not_identified"]) == 6


def test_a_short_posterior_reports_its_diagnostics(cli, tmp_path):
    csv = tmp_path / "one.csv"
    rows = catalog.companion("settlement_tests", "demharter-synthetic.csv").splitlines()
    rows = [ln for ln in rows if not ln.startswith("#")]
    csv.write_text("\n".join(",".join(r.split(",")[:2]) for r in rows[::2]) + "\n")
    res = cli(
        "fit-law",
        csv,
        "--phase",
        "500000:56.52 kN",
        "--phase",
        "300000:84.78 kN",
        "--set",
        "n0=1e5",
        "--posterior",
        "--walkers",
        "8",
        "--steps",
        "60",
        "--out",
        tmp_path / "out",
    )
    assert res.returncode == 0, res.stderr
    s = _strict((tmp_path / "out" / "summary.json").read_text())
    post = s["curves"][0]["posterior"]
    assert set(post) == {"gamma", "alpha", "beta", "sigma"}
    for q in post.values():
        assert {"mean", "r_hat", "ess_bulk", "ess_tail", "tau", "lower", "upper"} <= set(q)
        assert q["lower"] <= q["median"] <= q["upper"]
    assert s["posterior"][0]["walkers"] == 8 and s["posterior"][0]["burn"] == 15
    assert "posterior of" in res.stdout
    with xr.open_dataset(tmp_path / "out" / "fit.nc", engine="h5netcdf") as ds:
        assert ds.posterior_samples.shape == (1, 8 * 45, 3)
        assert np.all(ds.posterior_lower.values <= ds.posterior_upper.values)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--free", "gamma,delta"], "free: 'delta' is not a parameter"),
        (["--shared", "n0"], "shared: 'n0' is not among the free"),
        (["--set", "f0=50"], "50 has no unit"),
        (["--set", "gamma"], "--set: write NAME=VALUE"),
        (["--law", "nosuch"], "law: unknown settlement law"),
        (["--level", "1.5"], "level: must lie between 0 and 1"),
        (["--posterior", "--walkers", "3"], "walkers: at least 8"),
    ],
)
def test_bad_options_exit_2_and_write_nothing(cli, tmp_path, args, words):
    out = tmp_path / "out"
    res = cli("fit-law", "demharter-synthetic", *args, "--out", out)
    res.assert_input_error(words)
    assert not out.exists()


@pytest.mark.parametrize(
    ("csv", "phases", "words"),
    [
        ("cycles,s [mm]\n0,0\n10,1\n5,2\n", ["100:1 kN"], "line 4: column 'cycles': 5 after 10"),
        ("cycles,s [mm]\n0,0\n10,NaN\n", ["100:1 kN"], "line 3: column 's [mm]': 'NaN' is not"),
        ("cycles,s\n0,0\n", ["100:1 kN"], "column 's' has no unit"),
        ("cycles,s [mm]\n0,0\n10,1\n20,2\n", ["100:1 kN"], "2 points after the start for 3"),
        ("cycles,s [mm]\n0,0\n", ["100:-1 kN"], "phases[0].force: must be positive"),
        ("cycles,s [mm]\n0,0\n", ["100:1 kN/mm"], "must be a force"),
        ("cycles,s [mm]\n0,0\n200,1\n", ["100:1 kN"], "line 3: column 'cycles': 200 cycles"),
    ],
)
def test_bad_curves_exit_2_naming_row_and_column(cli, tmp_path, csv, phases, words):
    f = tmp_path / "t.csv"
    f.write_text(csv)
    out = tmp_path / "out"
    args = [a for p in phases for a in ("--phase", p)]
    res = cli("fit-law", f, *args, "--out", out)
    res.assert_input_error(words)
    assert not out.exists()


def test_the_figure_keeps_its_legend_off_the_data_and_nothing_clipped():
    from tracktransition.plots.fit import fit_figure

    fit = api.fit_law("demharter-synthetic")
    fig = fit_figure(fit.fit, *fit.model)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    box = fig.bbox
    tight = fig.get_tightbbox(r).transformed(fig.dpi_scale_trans)
    assert box.x0 - 1 <= tight.x0 and tight.x1 <= box.x1 + 1
    assert box.y0 - 1 <= tight.y0 and tight.y1 <= box.y1 + 1
    (legend,) = [a.get_legend() for a in fig.axes if a.get_legend() is not None]
    lb = legend.get_window_extent(r)
    for ax in fig.axes:
        assert not lb.overlaps(ax.get_window_extent(r)), "the legend lies on the axes"
    for t in fig.findobj(lambda a: hasattr(a, "get_text") and a.get_text()):
        e = t.get_window_extent(r)
        if e.width > 0:
            assert box.x0 - 1 <= e.x0 and e.x1 <= box.x1 + 1, t.get_text()


def test_rerun_repeats_a_fit_from_its_provenance(cli, tmp_path):
    out = tmp_path / "fit"
    assert (
        cli(
            "fit-law", "demharter-synthetic", "--free", "gamma,beta", "--no-plots", "--out", out
        ).returncode
        == 0
    )
    res = cli("rerun", out)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "reproduced" in res.stdout
