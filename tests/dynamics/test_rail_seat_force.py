"""The rail-seat (rail pad) force against closed forms of a rail on discrete supports.

An infinite rail on springs k at spacing a under a static load Q over a seat
(:func:`~tracktransition.evaluation.components.discrete_support_seat_force`; the track
is :func:`~tracktransition.validation.seat_track`, as docs/validation.md's): the seat
forces sum to Q. The model's rail (cubic elements between seats) is exact under loads at
its nodes, and the 36 m of boundary track beyond the design are over fifty
characteristic lengths L: the static seat forces match the closed form to rounding
(1e-9). Zimmermann's Q a / (2 L) smears the seats into a continuous foundation and is
the limit of the closed form for a bay short against L; the two differ by a term of
order (a/L)^4: within 1 % at the 0.6 m bay (a / L = 0.87 here) and falling about
sixteenfold per halving of a (at least twelvefold is asserted, the higher-order terms
still there at the longest bay).

A train run at a low speed gives the static seat forces: its peaks differ from them by
the wheel force's own deviation from Q and a speed effect of order (v / v_cr)^2.
"""

import math

import numpy as np
import pytest

from tracktransition.dynamics.run import PassOptions, PassScenario, run_pass
from tracktransition.evaluation.components import (
    characteristic_length,
    component_loads,
    discrete_support_seat_force,
    zimmermann_seat_force,
)
from tracktransition.track.assembly import build_track
from tracktransition.validation import (
    SEAT_Q,
    SEAT_SLEEPER,
    constant_force_vehicle,
    seat_stiffness,
    seat_track,
    static_seat_forces,
)

Q = SEAT_Q  # wheel load [N]: the supports' preload (self-weight) keeps them closed


@pytest.mark.parametrize("a", [0.6, 0.3, 0.15])
def test_static_seat_forces_are_the_discrete_support_closed_form(a):
    design = seat_track(a)
    f, _, loaded = static_seat_forces(design)
    assert not loaded.unsupported.any()  # no sleeper lifts off: the foundation is linear
    ei = design.rail.bending_stiffness
    assert f.sum() == pytest.approx(Q, rel=1e-9)  # equilibrium of the rail
    closed = discrete_support_seat_force(Q, a, seat_stiffness(a), ei)
    assert f.max() == pytest.approx(closed, rel=1e-9)


def test_zimmermann_is_the_limit_of_a_short_bay():
    ei = seat_track(0.6).rail.bending_stiffness
    errors = [
        discrete_support_seat_force(Q, a, seat_stiffness(a), ei)
        / zimmermann_seat_force(Q, a, seat_stiffness(a), ei)
        - 1
        for a in (0.6, 0.3, 0.15)
    ]
    assert abs(errors[0]) < 0.01
    assert abs(errors[1]) * 12 < abs(errors[0]) and abs(errors[2]) * 12 < abs(errors[1])
    # the bays keep L: the same foundation per length, a / L halves with a
    L = [characteristic_length(a, seat_stiffness(a), ei) for a in (0.6, 0.3)]
    assert L[0] == pytest.approx(L[1], rel=1e-12)


@pytest.mark.parametrize("algorithm", ["newmark", "zhai"])
def test_a_slow_train_run_gives_the_static_seat_force(algorithm):
    a, speed = 0.6, 10.0
    design = seat_track(a)
    f, base, loaded = static_seat_forces(design)
    assert not loaded.unsupported.any()
    step = 2.5e-4 if algorithm == "newmark" else None  # resolves the pad mode; Zhai's own
    r = run_pass(
        PassScenario(design, constant_force_vehicle(Q), speed, "B"),
        PassOptions(algorithm=algorithm, time_step=step, full_passage=True),
    )
    lay = build_track(design).layout
    peak = r.peak_seat_force - base.pad_force[lay.in_design][:, None]  # every seat, wheel
    ei = design.rail.bending_stiffness
    k_f = seat_stiffness(a) / a
    m = design.rail.mass_per_length + SEAT_SLEEPER / a
    v_cr = (4 * k_f * ei / m**2) ** 0.25
    wheel = np.abs(r.force / Q - 1).max()
    assert np.abs(peak / f.max() - 1).max() <= wheel + (speed / v_cr) ** 2
    loads = component_loads(r, design)  # the largest of them, where it is
    i, _ = np.unravel_index(np.argmax(r.peak_seat_force), r.peak_seat_force.shape)
    assert loads.rail_seat_force_kN == r.peak_seat_force.max() / 1e3
    assert loads.rail_seat_force_at_m == r.seat_x[i]


def test_the_modal_rail_records_no_seat_force():
    design = seat_track(0.6)
    r = run_pass(
        PassScenario(design, constant_force_vehicle(Q), 10.0, "B"),
        PassOptions(algorithm="zhai", rail_modes_hz=1000.0),
    )
    assert r.peak_seat_force.shape == r.peak_contact_force.shape
    assert np.isnan(r.peak_seat_force).all()
    loads = component_loads(r, design)
    assert math.isnan(loads.rail_seat_force_kN)
