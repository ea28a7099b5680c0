"""The moving-load critical speed: the closed form, the seat's single-layer estimate,
the static summary, and the warning of a run near it."""

import math
import warnings

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.track.assembly import build_track
from tracktransition.track.critical_speed import (
    beam_critical_speed,
    beam_decay_length,
    critical_speed,
    critical_speeds,
    decay_length,
    seat_beams,
)


def test_closed_form():
    # UIC60-like rail on a 100 MN/m^2 foundation, 300 kg/m moving mass
    ei, m, k = 6.4e6, 300.0, 1e8
    v = beam_critical_speed(k, ei, m)
    assert v == pytest.approx((4 * k * ei / m**2) ** 0.25)
    # the speed where the smallest phase velocity of the beam's waves, min over the
    # wavenumber of sqrt((EI q^4 + k) / m) / q, is reached
    q = np.linspace(0.05, 10, 200001)
    assert v == pytest.approx(np.min(np.sqrt((ei * q**4 + k) / m) / q), rel=1e-6)


def test_seat_estimate_from_its_springs_and_masses():
    d = tt.load_design("benchmark")
    sys = build_track(d)
    lay = sys.layout
    i = int(np.flatnonzero(lay.in_design & lay.has_ballast)[10])
    k = 1 / (1 / lay.pad_k[i] + 1 / lay.contact_k[i] + 1 / lay.subgrade_k[i]) / 0.6
    m = d.rail.mass_per_length + (lay.sleeper_mass[i] + lay.ballast_mass[i]) / 0.6
    want = (4 * k * sys.rail_ei / m**2) ** 0.25
    assert critical_speed(lay, i, sys.rail_ei, d.rail.mass_per_length) == pytest.approx(want)
    s = tt.static_analysis("benchmark").summary
    assert 400 < s.min_critical_speed_kmh < 1500  # ballasted track structures: 500-1000 km/h
    # softer pads lower it: L123_U2's subsection 1 (38 kN/mm and a USP) against benchmark's
    soft = {x.name: x.critical_speed_kmh for x in tt.static_analysis("L123_U2").summary.sections}
    base = {x.name: x.critical_speed_kmh for x in s.sections}
    assert soft["subsection 1"] < base["subsection 1"]
    assert soft["ballasted track"] == pytest.approx(base["ballasted track"])
    assert math.isfinite(s.sections[-1].critical_speed_kmh)  # ballastless too


def _scalar_seat_beam(lay, i, rail_mass):
    # one seat's sums in Python floats, in the order the vectorised form keeps
    pairs = [(lay.pad_k[i], lay.pad_c[i]), (lay.contact_k[i], lay.contact_c[i])]
    if lay.has_ballast[i]:
        pairs.append((lay.subgrade_k[i], lay.subgrade_c[i]))
    pairs = [(float(k), float(c)) for k, c in pairs if k > 0 and math.isfinite(k)]
    k_seat = 1.0 / sum(1.0 / k for k, _ in pairs)
    c_seat = k_seat**2 * sum(c / k**2 for k, c in pairs)
    spacing = float(np.mean(np.diff(lay.x[max(i - 1, 0) : i + 2])))
    m = rail_mass + (lay.sleeper_mass[i] + lay.ballast_mass[i]) / spacing
    return k_seat / spacing, float(m), c_seat / spacing


@pytest.mark.parametrize("name", ["benchmark", "standard", "L123_U2", "graded", "bridge"])
def test_every_seat_at_once_gives_each_seats_floats(name):
    d = tt.load_design(name)
    sys = build_track(d)
    lay, mass = sys.layout, d.rail.mass_per_length
    k, m, c = seat_beams(lay, mass)
    v = critical_speeds(lay, sys.rail_ei, mass)
    for i in range(lay.n):
        want = _scalar_seat_beam(lay, i, mass)
        assert (float(k[i]), float(m[i]), float(c[i])) == want  # bit for bit
        assert float(v[i]) == beam_critical_speed(want[0], sys.rail_ei, want[1])
        assert critical_speed(lay, i, sys.rail_ei, mass) == float(v[i])
    # the decay length of all seats in one eigenvalue call: each seat's, the slowest
    beams = [_scalar_seat_beam(lay, i, mass) for i in range(lay.n)]
    for speed in (10.0, 83.3, 1.1 * float(np.min(v))):
        slowest = max(beam_decay_length(kb, sys.rail_ei, mb, cb, speed) for kb, mb, cb in beams)
        assert decay_length(lay, np.arange(lay.n), sys.rail_ei, mass, speed) == slowest


def test_a_run_near_the_critical_speed_warns():
    from tracktransition.dynamics.run import CriticalSpeedWarning

    v = tt.static_analysis("ideal-transition").summary.min_critical_speed_kmh
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        tt.train_run("ideal-transition", "P", f"{0.75 * v:.0f} km/h", "B")
    assert any(issubclass(w.category, CriticalSpeedWarning) for w in seen)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        tt.train_run("ideal-transition", "P", "200 km/h", "B")
    assert not any(issubclass(w.category, CriticalSpeedWarning) for w in seen)
