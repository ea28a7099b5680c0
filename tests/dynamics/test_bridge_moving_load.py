"""A constant force crossing a simply supported bridge deck against Fryba's modal solution.

The force runs along the rail from one bearing to the other at constant speed and
leaves the span there; the deck (undamped, stiff bearings, the ballast's shear springs
off so that the deck is a plain beam, see tests/track/test_bridge.py) carries ballasted
track. The tool's side: Newmark's average-acceleration scheme (eqs. 4-5,
:func:`~tracktransition.dynamics.linear.newmark_linear`) on the assembled track
linearised about its self-weight state. The closed form: the modal series of a
simply supported beam under a moving force (Fryba 1999, §1.3), with the deck's mass and
the track's on it, before and after the force leaves the span. Compared: the dynamic
amplification of the midspan deflection (its largest value over the static one), at
speed parameters alpha = v / (2 f1 L) of 0.25 and 0.5 and at the critical speed
alpha = 1, where the first mode is in resonance with the force's passage.
"""

import math

import numpy as np
import pytest
from scipy.sparse.linalg import spsolve

from tracktransition.dynamics.linear import newmark_linear
from tracktransition.dynamics.system import linearised
from tracktransition.model.design import Ballast, Design, Pad, Subgrade
from tracktransition.static import self_weight_equilibrium
from tracktransition.track.assembly import build_track
from tracktransition.track.bridge import BridgeDeck, simply_supported_frequency
from tracktransition.track.sections import BallastedSection

EI, MASS, START, END = 4.0e10, 1.0e4, 19.5, 40.5  # per track [N m^2], [kg/m]; [m]
SPAN, MID = END - START, 0.5 * (START + END)
P = 1.0e5  # [N]


def fryba_midspan(t, v, span, ei, m, p=P, modes=40):
    """Midspan deflection under a force p entering a simply supported beam at t = 0 [m].

    Mode j: q'' + w_j^2 q = (2 p / (m L)) sin(W_j t) while the force is on the span
    (t <= L / v), free vibration after; w_j = (j pi / L)^2 sqrt(EI / m), W_j = j pi v / L.
    """
    t = np.asarray(t, float)
    tl = span / v
    w = np.zeros_like(t)
    for j in range(1, modes + 1, 2):  # even modes have a node at midspan
        om = (j * math.pi / span) ** 2 * math.sqrt(ei / m)
        Om = j * math.pi * v / span
        a = 2.0 * p / (m * span)

        def q_and_rate(s, om=om, Om=Om, a=a):
            if abs(om - Om) < 1e-9 * om:
                return (
                    a / (2 * om**2) * (np.sin(om * s) - om * s * np.cos(om * s)),
                    a / 2 * s * np.sin(om * s),
                )
            c = a / (om**2 - Om**2)
            return (
                c * (np.sin(Om * s) - Om / om * np.sin(om * s)),
                c * Om * (np.cos(Om * s) - np.cos(om * s)),
            )

        q_on, _ = q_and_rate(np.minimum(t, tl))
        q1, r1 = q_and_rate(tl)
        after = q1 * np.cos(om * (t - tl)) + r1 / om * np.sin(om * (t - tl))
        w += np.where(t <= tl, q_on, after) * math.sin(j * math.pi / 2)
    return w


def test_fryba_static_limit():
    """The modal series at a crawling speed gives P L^3 / (48 EI) at midspan."""
    v = 1e-3
    t = np.array([0.5 * SPAN / v])
    w0 = P * SPAN**3 / (48 * 0.5 * EI)
    assert fryba_midspan(t, v, SPAN, 0.5 * EI, 0.5 * MASS, modes=201)[0] == pytest.approx(
        w0, rel=1e-4
    )


def deck_track(track_damping=True):
    """The deck under ballasted track; without ``track_damping`` the pads, ballast and
    subgrade have no dampers either."""
    if track_damping:
        pad, ballast, subgrade = Pad(65e6), Ballast(shear_stiffness=0.0), Subgrade()
    else:
        pad = Pad(65e6, damping=0.0)
        ballast = Ballast(shear_stiffness=0.0, damping=0.0, shear_damping=0.0)
        subgrade = Subgrade(damping=0.0)
    sec = BallastedSection(pad=pad, length=60.0, ballast=ballast, subgrade=subgrade)
    deck = BridgeDeck(
        start=START,
        end=END,
        bending_stiffness=EI,
        mass_per_length=MASS,
        bearing_stiffness=1e13,
        damping_ratio=0.0,
    )
    return build_track(Design(sections=[sec], components=[deck]))


@pytest.mark.parametrize("alpha", [0.25, 0.5, 1.0])
def test_moving_force_amplification_matches_fryba(alpha):
    track = deck_track()
    K, C, M = linearised(track, self_weight_equilibrium(track))
    lay = track.layout
    on = lay.decks[0].seats
    m = 0.5 * MASS + 60.21 + float(np.mean(lay.sleeper_mass[on] + lay.ballast_mass[on])) / 0.6
    f1 = simply_supported_frequency(SPAN, 0.5 * EI, m)
    v = alpha * 2 * f1 * SPAN
    tl = SPAN / v
    n = 1000
    dt = (tl + 1.0 / f1) / n  # the passage and one period of free vibration after it
    mid = track.deck_dof0[0] + 2 * int(np.argmin(np.abs(track.deck_x[0] - MID)))

    def force(t):
        return track.rail_load(START + v * t, P) if t <= tl else np.zeros(track.n_dof)

    zero = np.zeros(track.n_dof)
    w = newmark_linear(M, C, K, force, zero, zero, dt, n)[:, mid]
    w_static = spsolve(K.tocsc(), track.rail_load(MID, P))[mid]
    t = dt * np.arange(n + 1)
    closed = fryba_midspan(t, v, SPAN, 0.5 * EI, m)
    daf_closed = closed.max() / (P * SPAN**3 / (48 * 0.5 * EI))
    assert w.max() / w_static == pytest.approx(
        daf_closed, rel=0.01
    )  # 0.05-0.5 %: the rail spreads the force over a few seats
    # the amplification itself: above 1 and, at the critical speed, about pi / 2 in mode 1
    assert daf_closed > 1.0


def test_a_row_of_forces_at_the_resonance_speed():
    """Four equal forces 8 m apart at v = f1 d, the speed at which each force arrives
    one period of the first mode after the one before it (the resonance of railway
    bridges, EN 1991-2 §6.4.4): the superposition of Fryba's solution for each force,
    against Newmark's scheme on the assembled track; the amplification grows from force
    to force. The track's dampers are off here: at resonance even their small share of
    the deck's damping shows (1.6 % less amplification with them)."""
    track = deck_track(track_damping=False)
    K, C, M = linearised(track, self_weight_equilibrium(track))
    lay = track.layout
    on = lay.decks[0].seats
    m = 0.5 * MASS + 60.21 + float(np.mean(lay.sleeper_mass[on] + lay.ballast_mass[on])) / 0.6
    f1 = simply_supported_frequency(SPAN, 0.5 * EI, m)
    d, n_forces = 8.0, 4
    v = f1 * d
    t_end = (SPAN + (n_forces - 1) * d) / v + 0.5 / f1
    n = 1500
    dt = t_end / n
    mid = track.deck_dof0[0] + 2 * int(np.argmin(np.abs(track.deck_x[0] - MID)))

    def force(t):
        f = np.zeros(track.n_dof)
        for k in range(n_forces):
            x = START + v * t - k * d
            if START <= x <= END:
                f += track.rail_load(x, P)
        return f

    zero = np.zeros(track.n_dof)
    w = newmark_linear(M, C, K, force, zero, zero, dt, n)[:, mid]
    w_static = spsolve(K.tocsc(), track.rail_load(MID, P))[mid]
    t = dt * np.arange(n + 1)
    closed = sum(
        np.where(
            t >= k * d / v, fryba_midspan(np.maximum(t - k * d / v, 0.0), v, SPAN, 0.5 * EI, m), 0.0
        )
        for k in range(n_forces)
    )
    w0 = P * SPAN**3 / (48 * 0.5 * EI)
    assert w.max() / w_static == pytest.approx(closed.max() / w0, rel=0.01)
    # resonance: far above what one force gives at this speed
    assert closed.max() / w0 > 1.5 * fryba_midspan(t, v, SPAN, 0.5 * EI, m).max() / w0


@pytest.mark.parametrize("direction", ["B", "S"])
def test_train_run_over_a_deck_solves_the_whole_ringing_deck(direction):
    """Newmark solves only the stretch of track that moves; behind the train the deck
    still rings, so it must not be held at rest: the run's wheel-rail forces are those of
    the solve over the whole track every step (rest_tolerance 0)."""
    from tracktransition.dynamics.run import PassOptions, PassScenario, run_pass
    from tracktransition.inputs import load_design, load_vehicle

    sc = PassScenario(load_design("bridge"), load_vehicle("P"), 300 / 3.6, direction)
    local = run_pass(sc, PassOptions())
    whole = run_pass(sc, PassOptions(rest_tolerance=0.0))
    np.testing.assert_allclose(local.force, whole.force, rtol=1e-3)
