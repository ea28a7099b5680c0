"""The bridge and culvert designs of the catalogue, run as a user runs them."""

import csv
import json
import math

import pytest

from tracktransition.inputs import load_design

STATIC_LOAD = 95.6e3  # the static command's default point load [N]


def tensioned_beam_midspan(p, span, ei, t):
    """Midspan deflection of a simply supported beam under axial tension t and a
    midspan point load p [m]: EI w'''' - T w'' = P delta(x - L/2)."""
    lam = math.sqrt(t / ei)
    z = 0.5 * lam * span
    return p / (2.0 * t * lam) * (z - math.tanh(z))


@pytest.mark.parametrize(
    "name",
    [
        "bridge-approach-slab",
        pytest.param("bridge", marks=pytest.mark.slow),
    ],
)
def test_static_shows_the_deck_deflection(cli, tmp_path, name):
    """The deck under the point load over its middle: the tensioned beam (the ballast
    shear springs as a string, tests/track/test_bridge.py) on its two bearings, within
    the 2 % the rail's spreading of the load over a few seats leaves."""
    r = cli("static", name, "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    assert "21 m concrete deck" in r.stdout and "under the load [mm]" in r.stdout
    s = json.loads((tmp_path / "summary.json").read_text())
    deck = next(c for c in load_design(name).components if c.type == "bridge_deck")
    span = deck.end - deck.start
    t = 7.84e7 * 0.6  # Appendix 3-3's ballast shear spring over the seat spacing
    closed = tensioned_beam_midspan(STATIC_LOAD, span, 0.5 * deck.bending_stiffness, t)
    closed += STATIC_LOAD / (2 * 0.5 * deck.bearing_stiffness)
    assert s["deck_load_deflection_mm"] == pytest.approx(closed * 1e3, rel=0.02)
    # the precambered deck: level under self-weight but for its bearings' compression
    assert s["deck_self_weight_deflection_mm"] < 0.3
    rows = {sec["name"]: sec for sec in s["sections"]}
    assert rows["bridge"]["deflection_mm"] > 1.5 * rows["abutment"]["deflection_mm"]


def test_static_of_the_culvert_shows_the_stiff_zone(cli, tmp_path):
    r = cli("static", "culvert", "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    rows = {sec["name"]: sec for sec in s["sections"]}
    assert (
        rows["culvert"]["track_stiffness_kN_per_mm"]
        > 1.3 * (rows["embankment"]["track_stiffness_kN_per_mm"])
    )
    assert s["deck_self_weight_deflection_mm"] is None  # a stiff zone, no deck


@pytest.mark.slow
@pytest.mark.parametrize("name", ["bridge", "bridge-approach-slab", "culvert"])
def test_train_run(cli, tmp_path, name):
    r = cli("pass", name, "--direction", "S", "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert 0.0 < s["dynamic_factor_percent"] < 20.0


@pytest.mark.slow
def test_train_run_over_the_bridge_with_an_approach_slab(cli, tmp_path):
    r = cli("pass", "bridge-approach-slab", "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert 0.0 < s["dynamic_factor_percent"] < 20.0
    assert s["max_wrc_force_kN"] > s["static_wheel_load_kN"]


def test_a_two_span_continuous_deck_from_a_file(cli, tmp_path):
    text = tmp_path / "d.toml"
    text.write_text(
        """
name = "two spans"
[[sections]]
type = "ballasted"
length = "60 m"
pad = { stiffness = "65 kN/mm" }
[[components]]
type = "bridge_deck"
start = "19.5 m"
end = "40.5 m"
spans = ["10.5 m", "10.5 m"]
continuous = true
bending_stiffness = "40000 MN*m^2"
mass_per_length = "10 t/m"
"""
    )
    d = load_design(str(text))
    assert d.components[0].span_bounds == [(19.5, 30.0), (30.0, 40.5)]
    bad = text.read_text().replace('"10.5 m", "10.5 m"', '"10 m", "10.5 m"')
    text.write_text(bad)
    r = cli("static", text, "--out", tmp_path / "out")
    r.assert_input_error("spans: they add up to 20.5 m")
    assert not (tmp_path / "out").exists()


DECK = """
name = "bad"
[[sections]]
type = "ballasted"
length = "30 m"
pad = { stiffness = "65 kN/mm" }
[[components]]
type = "bridge_deck"
start = "10 m"
end = "END"
bending_stiffness = "40000 MN*m^2"
mass_per_length = "10 t/m"
"""


@pytest.mark.parametrize(
    "end, extra, words",
    [
        ("10.5 m", "", "the span from 10 to 10.5 m carries fewer than two rail seats"),
        (
            "20.3 m",
            '[[components]]\ntype = "approach_slab"\nstart = "15.3 m"\nend = "25.3 m"\n',
            "components[1] 'approach slab': the rail seat at 15.6 m already rests on another",
        ),
    ],
)
def test_a_deck_that_cannot_be_laid_out_is_refused(cli, tmp_path, end, extra, words):
    f = tmp_path / "bad.toml"
    f.write_text(DECK.replace("END", end) + extra)
    r = cli("static", f, "--out", tmp_path / "out")
    r.assert_input_error(words)
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_long_term_over_the_bridge(cli, tmp_path):
    """The long-term loop over a deck: the ballast on the deck settles too (on its stiff
    bedding class, less than on the embankment)."""
    r = cli("longterm", "bridge", "--traffic", "5 MGT", "--out", tmp_path, "--no-plots")
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["completed"] and s["max_settlement_mm"] > 0
    rows = list(csv.DictReader((tmp_path / "settlement.csv").open()))
    at = {round(float(r["x_m"]), 1): float(r["settlement_mm"]) for r in rows}
    assert 0 < at[55.2] < at[15.0]  # middle of the deck, and of the embankment
