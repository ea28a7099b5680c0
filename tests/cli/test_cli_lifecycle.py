"""The lifecycle command: files, figures, the summary, and bad input."""

import json

import pytest

FAST = ["--traffic-rate", "0.2 MGT/year", "--years", "2", "--maintenance", "1 year"]


def test_lifecycle_writes_history_summary_and_figures(cli, tmp_path):
    import xarray as xr

    r = cli("lifecycle", "benchmark", *FAST, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["interventions"] == 1 and s["currency"] == "EUR"
    assert s["npv"] > s["construction_cost"] > 0
    assert s["events"][0]["year"] == pytest.approx(1.0, rel=1e-3)
    for f in ("lifecycle.nc", "design.toml", "lifecycle_sr.png", "lifecycle_cost.png",
              "checkpoint.npz"):  # fmt: skip
        assert (tmp_path / f).exists(), f
    with xr.open_dataset(tmp_path / "lifecycle.nc", engine="h5netcdf") as ds:
        assert ds.sizes["event"] == 1 and "years" in ds
    assert "NPV" in r.stdout
    # over a finished run's checkpoint a new run needs no flag; --resume returns at once
    again = cli("lifecycle", "benchmark", *FAST, "--out", tmp_path, "--no-plots")
    assert again.returncode == 0, again.stderr
    resumed = cli("lifecycle", "benchmark", *FAST, "--out", tmp_path, "--no-plots", "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((tmp_path / "summary.json").read_text())["npv"] == pytest.approx(s["npv"])


def _costs(tmp_path, text):
    p = tmp_path / "costs.toml"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize(
    "args, words",
    [
        (["--years", "0"], "--years"),
        (["--traffic-rate", "25 MGT"], "--traffic-rate"),
        (["--maintenance", "sometimes"], "maintenance"),
        (["--maintenance", "0.001 mm"], "maintenance.trigger"),
        (["--tamp-start", "140 m", "--tamp-end", "148 m"], "no settling"),
        (["--costs", "nonesuch"], "nonesuch"),
    ],
)
def test_bad_lifecycle_input_names_the_field(cli, tmp_path, args, words):
    out = tmp_path / "out"
    r = cli("lifecycle", "benchmark", *FAST, *args, "--out", out, "--no-plots")
    r.assert_input_error(words)
    assert not out.exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ('discount_rate = "3 %"\n[tamping]\nfixed = "1 EUR"\n', "currency"),
        ('currency = "EUR"\ndiscount_rate = "-150 %"\n', "discount_rate"),
        ('currency = "EUR"\n[construction]\nmarble = "1 EUR/m"\n', "construction.marble"),
        ('currency = "EUR"\n[tamping]\nfixed = "100"\n', "tamping.fixed"),
    ],
)
def test_bad_cost_files_are_refused_before_any_work(cli, tmp_path, text, words):
    out = tmp_path / "out"
    r = cli("lifecycle", "benchmark", *FAST, "--costs", _costs(tmp_path, text), "--out", out)
    r.assert_input_error(words)
    assert not out.exists()
