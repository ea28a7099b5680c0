"""The moving-load critical speed: the closed form, the seat's single-layer estimate,
the static summary, and the warning of a run near it."""

import math
import warnings

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.track.assembly import build_track
from tracktransition.track.critical_speed import beam_critical_speed, critical_speed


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
