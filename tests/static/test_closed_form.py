"""Module I against closed forms: Hetenyi beam, symmetry, hanging sleepers, errors."""

import math
from dataclasses import replace

import numpy as np
import pytest

from tracktransition.model.design import Design, Pad, Sleeper, SpringSupport
from tracktransition.static import (
    StaticConvergenceError,
    loaded_equilibrium,
    self_weight_equilibrium,
    solve_static,
    track_stiffness,
)
from tracktransition.track.assembly import ModelOptions, build_track
from tracktransition.track.components import PrescribedGap
from tracktransition.track.sections import BallastedSection, SpringSection


def hetenyi(x, p, k, ei):
    """Infinite Euler-Bernoulli beam on a Winkler foundation k [N/m^2] under p [N]."""
    beta = (k / (4 * ei)) ** 0.25
    bx = beta * np.abs(x)
    return p * beta / (2 * k) * np.exp(-bx) * (np.cos(bx) + np.sin(bx))


def test_densely_supported_rail_matches_hetenyi():
    a, k_found = 0.05, 50e6  # spacing [m], foundation modulus [N/m^2]
    # Heavy sleepers preload the tensionless supports, so that none lifts off where the
    # beam rises (x > 3 pi / 4 beta): Hetenyi's foundation takes tension.
    sec = SpringSection(
        pad=Pad(1e11),
        length=40.0,
        seat_spacing=a,
        support=SpringSupport(stiffness=k_found * a),
        sleeper=Sleeper(mass=500.0),
    )
    d = Design(sections=[sec], boundary_seats=0)
    system = build_track(d, ModelOptions(elements_per_bay=1))
    lay = system.layout
    mid = lay.n // 2
    base = self_weight_equilibrium(system)
    st = loaded_equilibrium(system, base, [(lay.x[mid], 100e3)])
    w = st.rail - base.rail
    x = lay.x - lay.x[mid]
    ref = hetenyi(x, 100e3, k_found, d.rail.bending_stiffness)
    near = np.abs(x) < 4.0
    assert w[mid] == pytest.approx(ref[mid], rel=2e-4)
    assert np.max(np.abs(w[near] - ref[near])) < 1e-3 * ref[mid]
    # the uplift beyond x = 3 pi / (4 beta) is there too
    beta = (k_found / (4 * d.rail.bending_stiffness)) ** 0.25
    i_up = mid + int(round(3 * math.pi / (4 * beta) / a)) + 10
    assert w[i_up] < 0 and ref[i_up] < 0


def uniform(n_bays=40, **kw):
    return Design(sections=[BallastedSection(pad=Pad(65e6), length=0.6 * n_bays, **kw)])


def test_symmetric_load_gives_symmetric_deflection():
    system = build_track(uniform())
    lay = system.layout
    mid = lay.n // 2
    base = self_weight_equilibrium(system)
    st = loaded_equilibrium(system, base, [(lay.x[mid], 95.6e3)])
    w = st.rail - base.rail
    assert np.allclose(w, w[::-1], rtol=0, atol=1e-12 * w.max() + 1e-15)


def test_mirrored_design_gives_mirrored_stiffness():
    # a seat on a section boundary belongs to the section before it, so the mirror of
    # [a 12 m, b 12 m] is [b 11.4 m, a 12.6 m]
    a = BallastedSection(pad=Pad(65e6), length=12.0, name="a")
    b = BallastedSection(pad=Pad(27e6), length=12.0, name="b")
    r1 = track_stiffness(build_track(Design(sections=[a, b])))
    r2 = track_stiffness(
        build_track(Design(sections=[replace(b, length=11.4), replace(a, length=12.6)]))
    )
    assert np.allclose(r1.deflection, r2.deflection[::-1], rtol=1e-9)


def test_static_results_do_not_depend_on_the_rail_mesh():
    # Cubic elements are exact for nodal loads on a beam between supports.
    d = uniform(20)
    r1 = track_stiffness(build_track(d, ModelOptions(elements_per_bay=1)))
    r3 = track_stiffness(build_track(d, ModelOptions(elements_per_bay=3)))
    assert np.allclose(r1.deflection, r3.deflection, rtol=1e-8)


def test_self_weight_is_carried_by_the_subgrade():
    system = build_track(uniform())
    st = self_weight_equilibrium(system)
    total = system.f_gravity.sum()
    lay = system.layout
    subgrade = (lay.subgrade_k * st.ballast).sum()
    assert subgrade == pytest.approx(total, rel=1e-9)


def test_sleeper_over_a_gap_carries_no_force_and_hangs_from_the_rail():
    d = uniform()
    d = replace(d, components=[PrescribedGap(start=11.4, end=12.0, size=3e-3)])  # seat 21
    system = build_track(d)
    st = self_weight_equilibrium(system)
    i = system.layout.seat_index(21)
    assert st.contact_force[i] == 0.0
    # the prescribed gap is the opening under self-weight (eq. 2)
    assert st.gap[i] == pytest.approx(3e-3, abs=1e-9)
    assert st.gap_input[i] == pytest.approx(3e-3 + st.sleeper[i] - st.ballast[i], rel=1e-9)
    # hanging: the rail pad pulls the sleeper up with exactly its weight
    assert st.pad_force[i] == pytest.approx(-140.0 * 9.81, rel=1e-9)
    assert st.unsupported.sum() == 1


def test_a_wheel_closes_a_small_gap():
    d = replace(uniform(), components=[PrescribedGap(start=11.4, end=12.0, size=0.2e-3)])
    system = build_track(d)
    i = system.layout.seat_index(21)
    base = self_weight_equilibrium(system)
    st = loaded_equilibrium(system, base, [(system.layout.x[i], 95.6e3)])
    assert base.contact_force[i] == 0.0 and st.contact_force[i] > 0.0
    assert st.gap[i] == 0.0


def test_gaps_case_converges_within_a_bounded_number_of_iterations():
    from tracktransition.inputs import load_design

    system = build_track(load_design("gaps-25-27"))
    r = track_stiffness(system)
    assert r.newton_iterations.max() <= 10
    assert r.base.unsupported.sum() == 3


def test_unsupported_track_is_a_clear_error():
    d = Design(
        sections=[BallastedSection(pad=Pad(65e6), length=6.0)],
        boundary_seats=0,
        components=[PrescribedGap(start=0.0, end=6.0, size=0.05)],
    )
    with pytest.raises(StaticConvergenceError, match=r"no support|singular|converge"):
        self_weight_equilibrium(build_track(d))


def test_iteration_limit_is_a_clear_error():
    d = replace(uniform(), components=[PrescribedGap(start=6.0, end=18.0, size=1e-3)])
    system = build_track(d)
    with pytest.raises(StaticConvergenceError, match="did not converge in 1 iterations"):
        solve_static(system, system.f_gravity, system.layout.initial_gap, max_iter=1)
