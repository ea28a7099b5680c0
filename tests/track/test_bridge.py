"""A bridge deck under the track against the closed forms of a simply supported beam.

The deck is a 21 m span under ballasted track. The track on it moves with the deck and
adds, besides its mass, two small stiffnesses: the rail (EI 6.4 MN m^2 against the
deck's 20 000 MN m^2 half-track share, 3e-4 of it) and the ballast shear springs
between neighbouring ballast masses, which on a bending deck act as a string of tension
T = k_s l_s (the spring k_s over the seat spacing l_s). The closed forms here are those
of the beam alone (shear springs off) and of the beam with that string (shear springs
on); the rail's share is inside the tolerances.
"""

import math

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.inputs import design_from_dict
from tracktransition.model.design import Ballast, Design, Pad, Subgrade
from tracktransition.static import self_weight_equilibrium
from tracktransition.static.newton import solve_static
from tracktransition.track.assembly import build_track
from tracktransition.track.bridge import ApproachSlab, BridgeDeck, simply_supported_frequency
from tracktransition.track.layout import LayoutError, resolve_layout
from tracktransition.track.sections import BallastedSection, BallastlessSection

EI, MASS, START, END = 4.0e10, 1.0e4, 19.5, 40.5  # per track [N m^2], [kg/m]; [m]
SPAN, MID = END - START, 0.5 * (START + END)
P = 1.0e5  # [N]


def deck_design(shear=0.0, bearing=1e13, mass=MASS, section=None, camber=False, **deck):
    sec = section or BallastedSection(
        pad=Pad(65e6), length=60.0, ballast=Ballast(shear_stiffness=shear)
    )
    d = BridgeDeck(
        start=START,
        end=END,
        bending_stiffness=EI,
        mass_per_length=mass,
        bearing_stiffness=bearing,
        camber=camber,
        **deck,
    )
    return Design(sections=[sec], components=[d])


def deck_response(design, load_at=MID):
    """Deck deflection [m] at its nodes under self-weight, and the increment of a point
    load P on the deck node at ``load_at``; and the node positions [m]."""
    track = build_track(design)
    base = self_weight_equilibrium(track)
    x = track.deck_x[0]
    node = int(np.argmin(np.abs(x - load_at)))
    f = track.f_gravity.copy()
    f[track.deck_dof0[0] + 2 * node] += P
    loaded = solve_static(track, f, base.gap_input, u0=base.u)
    w0 = track.deck_deflection(base.u)[0]
    return x, w0, track.deck_deflection(loaded.u)[0] - w0, track


def string_beam_point(p, span, ei, t):
    """Midspan deflection of a simply supported beam with axial tension t under a
    midspan point load [m]: EI w'''' - T w'' = P delta(x - L/2)."""
    lam = math.sqrt(t / ei)
    z = 0.5 * lam * span
    return p / (2.0 * t * lam) * (z - math.tanh(z))


def string_beam_uniform(q, span, ei, t):
    """Midspan deflection of the same beam under a uniform load q [m]."""
    lam = math.sqrt(t / ei)
    return q / t * (span**2 / 8.0 - (1.0 - 1.0 / math.cosh(0.5 * lam * span)) / lam**2)


def test_point_load_on_bearings_is_the_simply_supported_beam():
    """w = P L^3 / (48 EI) + P / (2 k_b) with the half-track shares of EI and k_b."""
    kb = 5e9
    x, _, dw, _ = deck_response(deck_design(bearing=kb))
    closed = P * SPAN**3 / (48.0 * 0.5 * EI) + P / (2.0 * 0.5 * kb)
    assert dw.max() == pytest.approx(closed, rel=5e-3)
    assert x[np.argmax(dw)] == pytest.approx(MID)
    # the bearings: the span's ends go down by the reaction over the bearing stiffness
    assert dw[0] == pytest.approx(0.5 * P / (0.5 * kb), rel=5e-3)


def test_deck_self_weight_is_five_q_l4_over_384_ei():
    """The deck's own weight, isolated as the difference of two deck masses: a uniform
    load q = m g (half track) gives 5 q L^4 / (384 EI)."""
    x, w1, _, _ = deck_response(deck_design(mass=MASS))
    _, w2, _, _ = deck_response(deck_design(mass=2 * MASS))
    q = 0.5 * MASS * 9.81
    closed = 5.0 * q * SPAN**4 / (384.0 * 0.5 * EI)
    assert (w2 - w1)[np.argmin(np.abs(x - MID))] == pytest.approx(closed, rel=5e-3)


def test_ballast_shear_springs_act_as_a_string_on_the_deck():
    """With the ballast shear springs of Appendix 3-3 the deck is a beam under the
    tension T = k_s l_s: the closed form of the tensioned beam, for a point load and for
    the deck's own weight."""
    ks, ls = 7.84e7, 0.6
    t = ks * ls
    x, w1, dw, _ = deck_response(deck_design(shear=ks))
    assert dw.max() == pytest.approx(string_beam_point(P, SPAN, 0.5 * EI, t), rel=5e-3)
    # the string stiffens the deck by several per cent here: it is not negligible
    assert dw.max() < 0.95 * P * SPAN**3 / (48.0 * 0.5 * EI)
    _, w2, _, _ = deck_response(deck_design(shear=ks, mass=2 * MASS))
    mid = np.argmin(np.abs(x - MID))
    q = 0.5 * MASS * 9.81
    assert (w2 - w1)[mid] == pytest.approx(string_beam_uniform(q, SPAN, 0.5 * EI, t), rel=5e-3)


def test_a_cambered_deck_is_level_under_self_weight():
    """With its precamber the deck does not bend under the dead load: it goes down by
    the compression of its bearings, R / k_b with R = q L / 2 (q the deck's and the
    track's weight), less what the rail and the ballast shear springs at its ends carry
    to the abutments (a few per cent)."""
    kb = 5e9
    _, w, _, track = deck_response(deck_design(bearing=kb, shear=7.84e7, camber=True))
    q = (0.5 * MASS + track_mass_per_length(track)) * 9.81
    settle = 0.5 * q * SPAN / (0.5 * kb)
    assert w[0] == pytest.approx(settle, rel=0.03)
    _, w0, _, _ = deck_response(deck_design(bearing=kb, shear=7.84e7))
    sag = w0.max() - w0[0]  # built straight, it sags under the same load
    assert sag > 5e-3
    assert np.abs(w - w[0]).max() < 0.01 * sag


def track_mass_per_length(track):
    """Mass of the track on the deck per length, half track [kg/m]: rail, sleepers and
    ballast masses of the seats on it over the seat spacing."""
    lay = track.layout
    on = lay.decks[0].seats
    return 60.21 + float(np.mean(lay.sleeper_mass[on] + lay.ballast_mass[on])) / 0.6


def test_first_natural_frequency():
    """f1 = pi / (2 L^2) sqrt(EI / m), m the deck's mass and the track's on it."""
    from scipy.sparse.linalg import eigsh

    from tracktransition.dynamics.system import linearised

    track = build_track(deck_design())
    K, _, M = linearised(track, self_weight_equilibrium(track))
    lam = eigsh(K.tocsc(), k=1, M=M.tocsc(), sigma=0.0, which="LM")[0][0]
    f_model = math.sqrt(lam) / (2 * math.pi)
    m = 0.5 * MASS + track_mass_per_length(track)
    assert f_model == pytest.approx(simply_supported_frequency(SPAN, 0.5 * EI, m), rel=5e-3)
    # the bare deck's own value, which the component states
    deck = deck_design().components[0]
    assert deck.first_frequency() == pytest.approx(math.pi / (2 * SPAN**2) * math.sqrt(EI / MASS))


def test_continuous_deck_over_two_spans():
    """Two equal spans, a point load in the first: simply supported spans give
    P a^2 b^2 / (3 EI L) under it; one continuous beam gives less by the hogging moment
    over the middle bearing (three-moment equation)."""
    half = 0.5 * SPAN
    at = 25.2  # the seat nearest the middle of the first span
    ws = {}
    for cont in (True, False):
        d = deck_design(spans=(half, half), continuous=cont)
        x, _, dw, _ = deck_response(d, load_at=at)
        ws[cont] = dw[np.argmin(np.abs(x - at))]
    assert np.isclose(x, at).any()
    a = at - START
    b = half - a
    # simply supported span: P a^2 b^2 / (3 EI L); continuous: minus the hogging moment's share
    ss = P * a**2 * b**2 / (3 * 0.5 * EI * half)
    assert ws[False] == pytest.approx(ss, rel=5e-3)
    m_support = P * a * b * (half + a) / (4 * half**2)  # three-moment equation, two equal spans
    cont = ss - m_support * a * (half**2 - a**2) / (6 * 0.5 * EI * half)
    assert ws[True] == pytest.approx(cont, rel=5e-3)


def test_designs_without_a_deck_have_no_deck_dofs(standard_system):
    assert standard_system.deck_x == () and standard_system.deck_dof0 == ()


def test_ballastless_track_rests_on_the_deck():
    """A slab's support contact joins the slab to the deck node under it."""
    sec = BallastlessSection(pad=Pad(22.5e6), length=65.0)
    d = Design(
        sections=[sec],
        components=[
            BridgeDeck(start=19.825, end=40.625, bending_stiffness=EI, mass_per_length=MASS)
        ],
    )
    track = build_track(d)
    on = track.layout.decks[0].seats
    assert np.all(track.elements.c_b[on] >= track.deck_dof0[0])
    assert np.all(track.elements.c_b[~np.isin(np.arange(track.layout.n), on)] == -1)
    base = self_weight_equilibrium(track)
    assert track.deck_deflection(base.u)[0].max() > 0


def test_bad_input():
    with pytest.raises(ValueError, match="spans: they add up to 20 m"):
        BridgeDeck(start=0.0, end=21.0, bending_stiffness=EI, mass_per_length=MASS, spans=(20.0,))
    with pytest.raises(LayoutError, match="fewer than two rail seats"):
        resolve_layout(
            Design(
                sections=[BallastedSection(pad=Pad(65e6), length=30.0)],
                components=[
                    BridgeDeck(start=10.0, end=10.5, bending_stiffness=EI, mass_per_length=MASS)
                ],
            )
        )
    table = {
        "sections": [{"type": "ballasted", "length": "30 m", "pad": {"stiffness": "65 kN/mm"}}],
        "components": [
            {
                "type": "bridge_deck",
                "start": "5 m",
                "end": "25 m",
                "bending_stiffness": 40000,
                "mass_per_length": "10 t/m",
            }
        ],
    }
    with pytest.raises(InputError, match="bending_stiffness"):
        design_from_dict(table, "test")
    table["components"][0]["bending_stiffness"] = "-4e4 MN*m^2"
    with pytest.raises(InputError, match="bending_stiffness"):
        design_from_dict(table, "test")


def slab_response(at_node):
    """Deflection increment of a 12 m approach slab under P on its node ``at_node`` [m],
    and the slab's foundation k [N/m^2] and beta [1/m], half track. The track around the
    slab stands on an all but vanishing subgrade (1e-4 N/mm^3) and has no ballast shear
    springs, so that the slab alone carries the load."""
    ei, width, kf = 3.3e8, 4.0, 0.25e9
    sec = BallastedSection(
        pad=Pad(65e6),
        length=60.0,
        ballast=Ballast(shear_stiffness=0.0),
        subgrade=Subgrade(bedding_modulus=1e5),
    )
    slab = ApproachSlab(
        start=18.3, end=30.3, bending_stiffness=ei, width=width, backfill_bedding=kf
    )
    track = build_track(Design(sections=[sec], components=[slab]))
    base = self_weight_equilibrium(track)
    f = track.f_gravity.copy()
    f[track.deck_dof0[0] + 2 * at_node] += P
    loaded = solve_static(track, f, base.gap_input, u0=base.u)
    dw = track.deck_deflection(loaded.u)[0] - track.deck_deflection(base.u)[0]
    k = kf * 0.5 * width
    return dw, track.deck_x[0], k, (k / (4 * 0.5 * ei)) ** 0.25


def test_approach_slab_is_a_beam_on_the_backfill():
    """Hetenyi's beam on an elastic foundation: P beta / (2 k) under a load far from both
    ends (beta x of about 6 from each), 2 P beta / k under a load at the free end."""
    dw, x, k, beta = slab_response(10)
    assert beta * min(x[10] - x[0], x[-1] - x[10]) > 5
    assert dw[10] == pytest.approx(P * beta / (2 * k), rel=5e-3)
    dw, _, k, beta = slab_response(0)
    assert dw[0] == pytest.approx(2 * P * beta / k, rel=5e-3)
    assert dw[-1] < 0.01 * dw[0]  # the hinge on the abutment hardly moves
