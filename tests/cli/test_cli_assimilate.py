"""`tracktransition assimilate` as a user runs it: bad measurements are refused with the
line and column named, exit 2 and nothing written; a small real run writes its files."""

import json
from pathlib import Path

import pytest
import xarray as xr

DESIGN = Path(__file__).parents[1] / "assimilation" / "short.toml"
HEADER = "seat,traffic_mgt,settlement_mm"


def _csv(tmp_path, *lines, header=HEADER):
    p = tmp_path / "surveys.csv"
    p.write_text("\n".join([header, *lines]) + "\n")
    return p


def _good():
    rows = [f"{s},0,0" for s in range(1, 6)]
    rows += [f"{s},10,{1.0 + 0.1 * s}" for s in range(1, 6)]
    rows += [f"{s},20,{1.5 + 0.1 * s}" for s in range(1, 6)]
    return rows


CASES = {
    "unsorted": (["1,0,0", "2,0,0", "1,20,1.5", "2,10,1.2"], "line 5: column 'traffic_mgt'"),
    "duplicate": (["1,0,0", "2,0,0", "1,10,1.0", "1,10,1.1"], "line 5: column 'seat'"),
    "outside": (["1,0,0", "99,0,0", "1,10,1.0"], "line 3: column 'seat': 99 is not a rail seat"),
    "nan": (
        ["1,0,0", "2,0,0", "1,10,nan"],
        "line 4: column 'settlement_mm': 'nan' is not a number",
    ),
    "before traffic": (
        ["1,-1,0", "1,10,1.0"],
        "line 2: column 'traffic_mgt': '-1' is a survey before any traffic",
    ),
    "first not zero": (
        ["1,0,0.4", "1,10,1.0"],
        "line 2: column 'settlement_mm': the first survey is the reference",
    ),
    "one survey": (["1,5,0", "2,5,0"], "one survey only"),
    "x off a seat": (["1,0,0", "1,10,1"], "line 2: column 'x_m': no rail seat"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_measurements_are_refused_and_nothing_is_written(cli, tmp_path, name):
    rows, words = CASES[name]
    out = tmp_path / "out"
    header = "x_m,traffic_mgt,settlement_mm" if name == "x off a seat" else HEADER
    rows = [f"0.3{r[1:]}" for r in rows] if name == "x off a seat" else rows
    r = cli("assimilate", DESIGN, _csv(tmp_path, *rows, header=header), "--out", out, "--serial")
    r.assert_input_error(words)
    assert not out.exists()


def test_a_recording_cars_level_without_its_filter_is_refused(cli, tmp_path):
    p = _csv(tmp_path, "1,0,0.0", header="seat,traffic_mgt,level_mm")
    r = cli("assimilate", DESIGN, p, "--out", tmp_path / "out", "--serial")
    r.assert_input_error(
        "column 'level_mm': the loaded longitudinal level of a recording car "
        "needs its filter or chord"
    )
    assert not (tmp_path / "out").exists()


def test_too_few_points_for_what_is_freed(cli, tmp_path):
    p = _csv(tmp_path, "1,0,0", "1,10,1.0")
    r = cli("assimilate", DESIGN, p, "--free", "gamma,n0,beta", "--out", tmp_path / "o")
    r.assert_input_error("1 measured point(s) beyond the reference, too few for what is freed")


def test_a_freed_subgrade_counts_one_parameter_per_section(cli, tmp_path):
    # two-sections.toml has two ballasted sections: gamma and two moduli need three
    # points; two are refused, naming what is freed
    design = Path(__file__).parents[1] / "data" / "two-sections.toml"
    p = _csv(tmp_path, "1,0,0", "2,0,0", "1,10,1.0", "2,10,1.1")
    out = tmp_path / "o"
    r = cli("assimilate", design, p, "--free", "gamma,subgrade", "--out", out)
    r.assert_input_error(
        "2 measured point(s) beyond the reference, too few for what is freed (gamma and "
        "2 further parameter(s)"
    )
    assert not out.exists()


def test_dates_need_a_rate_and_an_opening_date(cli, tmp_path):
    p = _csv(tmp_path, "1,2020-01-01,0", "1,2021-01-01,1.0", header="seat,date,settlement_mm")
    r = cli("assimilate", DESIGN, p, "--out", tmp_path / "o")
    r.assert_input_error("column 'date': surveys by date need a traffic rate and the opening date")


def test_an_unknown_freed_parameter(cli, tmp_path):
    r = cli(
        "assimilate", DESIGN, _csv(tmp_path, *_good()), "--free", "delta", "--out", tmp_path / "o"
    )
    r.assert_input_error("--free: unknown 'delta'")


@pytest.mark.slow
def test_a_small_assimilation_writes_its_files(cli, tmp_path):
    out = tmp_path / "out"
    r = cli("assimilate", DESIGN, _csv(tmp_path, *_good()), "--members", "4", "--iterations",
            "1", "--horizon", "40 MGT", "--serial", "--out", out)  # fmt: skip
    assert r.returncode == 0, r.stderr
    for f in ("assimilation.nc", "summary.json", "predictive.csv", "gamma.png", "predictive.png"):
        assert (out / f).is_file(), f
    assert "first exceedance" in r.stdout


@pytest.mark.parametrize(
    ("option", "value", "words"),
    [
        ("--members", "2", "--members: a whole number from 4 to 10000"),
        ("--gamma-cv", "-1", "--gamma-cv: must be >= 0"),
        ("--localisation", "-3 m", "--localisation"),
        ("--opened", "2020-02-30", "--opened: '2020-02-30' is not a date"),
        ("--by", "2030-01-01", "--by: a date needs --traffic-rate and --opened"),
        (
            "--free",
            "subgrade,ground",
            "--free: unknown 'ground'; gamma and any of n0, beta, alpha, subgrade",
        ),
    ],
)
def test_bad_options_are_named(cli, tmp_path, option, value, words):
    out = tmp_path / "o"
    r = cli("assimilate", DESIGN, _csv(tmp_path, *_good()), option, value, "--out", out)
    r.assert_input_error(words)
    assert not out.exists()


def test_prior_fit_needs_a_fit_with_a_spread_of_gamma(cli, tmp_path):
    fit = tmp_path / "fit"
    fit.mkdir()
    (fit / "summary.json").write_text('{"scatter": {}}')
    out = tmp_path / "o"
    p = _csv(tmp_path, *_good())
    r = cli("assimilate", DESIGN, p, "--prior-fit", fit, "--out", out)
    r.assert_input_error("--prior-fit:")
    assert "not the summary of a fit-law run with a spread of gamma" in r.stderr
    assert not out.exists()


def test_prior_fit_takes_the_spread_of_a_real_fit(tmp_path):
    from tracktransition import api
    from tracktransition.cli.assimilate import _fitted_cv

    fit = api.fit_law(
        "demharter-synthetic", free=("gamma", "alpha", "beta"), shared=("alpha", "beta")
    )
    fit.save(tmp_path, plots=False)
    assert _fitted_cv(tmp_path, 0.3) == pytest.approx(fit.fit.scatter["gamma"].cv_lognormal)


@pytest.fixture(scope="module")
def gamma_fit(tmp_path_factory):
    """A fit-law result of gamma alone (f0 50 kN and N0 1e5, the test's law)."""
    from tracktransition import api

    out = tmp_path_factory.mktemp("fit")
    api.fit_law("demharter-synthetic", free=("gamma",)).save(out, plots=False)
    return out


@pytest.mark.parametrize(
    ("options", "words"),
    [
        (("--prior-level", "fit"), "--prior-level: 'fit' takes the level from a fit-law"),
        (("--prior-level", "lab"), "--prior-level: 'lab' is not one of design, fit"),
        (("--prior-level", "fit", "--prior-fit", "FIT"), "--prior-level: the fit's n0 is 100000"),
    ],
)
def test_a_fitted_level_of_another_law_is_refused(cli, tmp_path, gamma_fit, options, words):
    """The design's law (the package's N0 of 1e6) is not the fit's (1e5): its gamma is
    the settlement at another N0."""
    out = tmp_path / "o"
    opts = [str(gamma_fit) if o == "FIT" else o for o in options]
    r = cli("assimilate", DESIGN, _csv(tmp_path, *_good()), *opts, "--out", out)
    r.assert_input_error(words)
    assert not out.exists()


def test_a_fit_without_gamma_gives_no_level(cli, tmp_path, gamma_fit):
    s = json.loads((gamma_fit / "summary.json").read_text())
    fit = tmp_path / "fit"
    fit.mkdir()
    (fit / "summary.json").write_text(json.dumps(s | {"free": ["alpha"]}))
    out = tmp_path / "o"
    r = cli("assimilate", DESIGN, _csv(tmp_path, *_good()), "--prior-fit", fit,
            "--prior-level", "fit", "--out", out)  # fmt: skip
    r.assert_input_error("--prior-level: the fit did not fit gamma (free: alpha)")
    assert not out.exists()


LEVEL_CASES = {
    "no filter": (
        "x_m,traffic_mgt,level_mm\n6,0,0\n6,10,0.4\n",
        (),
        "line 1: column 'level_mm': the loaded longitudinal level of a recording car needs "
        "its filter or chord",
    ),
    "unknown filter": (
        "# level_filter: wavelet\nx_m,traffic_mgt,level_mm\n6,0,0\n6,10,0.4\n",
        (),
        "line 1: level_filter: 'wavelet' is not a filter of the level",
    ),
    "unknown option": (
        "x_m,traffic_mgt,level_mm\n6,0,0\n6,10,0.4\n",
        ("--level-filter", "wavelet"),
        "--level-filter: 'wavelet' is not a filter of the level",
    ),
    "mixed row": (
        "# level_filter: chord\nx_m,traffic_mgt,settlement_mm,level_mm\n6,0,0,\n6,0,,0\n"
        "6,10,1.0,0.4\n",
        (),
        "line 5: columns 'settlement_mm' and 'level_mm': one measurement per row",
    ),
    "chord off the design": (
        "x_m,traffic_mgt,level_mm\n1.2,0,0\n1.2,10,0.4\n",
        ("--level-filter", "chord"),
        "line 2: column 'x_m': the level at 1.2 m is filtered by Ril 821.2001's chord",
    ),
    "d1 on a short design": (
        "x_m,traffic_mgt,level_mm\n6,0,0\n6,10,0.4\n",
        ("--level-filter", "d1"),
        "column 'level_mm': level: 28.0 m of track is too short for the band's filter",
    ),
}


@pytest.mark.parametrize("name", list(LEVEL_CASES))
def test_bad_level_data_are_refused_and_nothing_is_written(cli, tmp_path, name):
    text, options, words = LEVEL_CASES[name]
    p = tmp_path / "level.csv"
    p.write_text(text)
    out = tmp_path / "out"
    r = cli("assimilate", DESIGN, p, *options, "--out", out, "--serial")
    r.assert_input_error(words)
    assert not out.exists()


@pytest.mark.slow
def test_a_small_assimilation_from_a_recording_cars_chord(cli, tmp_path):
    """The long-term loop's loaded level through the chord, beside a level survey of two
    sleepers: the files are written, the filter recorded and the level rows placed
    where they were measured."""
    rows = ["# level_filter: chord", "x_m,traffic_mgt,settlement_mm,level_mm"]
    for t, v in ((0, 0.0), (5, 1.0), (10, 1.5)):
        rows += [f"{x:.1f},{t},{v * (1 + 0.1 * k)}," for k, x in enumerate((9.0, 12.0))]
        rows += [f"{x:.2f},{t},,{v * 0.2 * (-1) ** k}" for k, x in enumerate((6.3, 10.05))]
    p = tmp_path / "level.csv"
    p.write_text("\n".join(rows) + "\n")
    out = tmp_path / "out"
    r = cli("assimilate", DESIGN, p, "--members", "4", "--iterations", "1", "--horizon",
            "15 MGT", "--serial", "--no-plots", "--out", out)  # fmt: skip
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["level_filter"] == "chord" and s["level_observations"] == 4
    assert s["observations"] == 8
    xs = [line.split(",")[1] for line in (out / "predictive.csv").read_text().splitlines()[1:]]
    assert "10.05" in xs and "6.3" in xs
    ds = xr.open_dataset(out / "assimilation.nc")
    assert ds.attrs["level_filter"] == "chord" and int(ds["observation_is_level"].sum()) == 4
