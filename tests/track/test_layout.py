import numpy as np

from tracktransition.inputs import load_design
from tracktransition.track.layout import resolve_layout


def seats_where(lay, mask):
    return lay.number[mask]


def test_standard_layout_follows_the_dissertation(standard_design):
    lay = resolve_layout(standard_design)
    d = lay.in_design
    assert d.sum() == 241 and lay.number[d][0] == 1 and lay.number[d][-1] == 241
    x = dict(zip(lay.number, lay.x))
    assert x[1] == 0.0 and x[161] == 96.0
    assert np.isclose(x[162], 96.65) and np.isclose(x[241], 148.0)
    assert lay.number[0] == -19 and lay.number[-1] == 261  # 20 boundary seats each end
    pad = dict(zip(lay.number, lay.pad_k))
    # discontinuities at seats 87, 112 and 137 (§5.3, SPEC-NOTES)
    assert pad[86] == 65e6 and pad[87] == 60e6 and pad[111] == 60e6 and pad[112] == 40e6
    assert pad[136] == 40e6 and pad[137] == 27e6 and pad[161] == 27e6 and pad[162] == 22.5e6
    ballast = dict(zip(lay.number, lay.has_ballast))
    slab = dict(zip(lay.number, lay.slab_area > 0))
    assert ballast[161] and not slab[161] and slab[162] and not ballast[162]
    hbl = lay.support_bedding > 1.2e8
    assert list(seats_where(lay, hbl & lay.has_ballast)) == list(range(145, 162))
    aux = lay.aux_rails[0]
    assert list(lay.number[aux.seats]) == list(range(137, 169))
    glued = lay.settlement_factor == 0.0
    assert list(seats_where(lay, glued)) == list(range(87, 162))


def test_boundary_seats_continue_the_end_sections(standard_design):
    lay = resolve_layout(standard_design)
    assert (lay.pad_k[:20] == 65e6).all() and (lay.pad_k[-20:] == 22.5e6).all()
    assert np.allclose(np.diff(lay.x[:21]), 0.6) and np.allclose(np.diff(lay.x[-21:]), 0.65)


def test_usp_in_series_and_settlement_load_factor():
    lay = resolve_layout(load_design("L123_U2"))
    no = resolve_layout(load_design("L123"))
    i2, i1 = lay.seat_index(124), lay.seat_index(150)
    k_usp2 = 0.2e9 * 1.04 * 0.285
    assert np.isclose(1 / lay.contact_k[i2], 1 / no.contact_k[i2] + 1 / k_usp2)
    assert np.isclose(1 / lay.contact_k[i1], 1 / no.contact_k[i1] + 1 / (k_usp2 / 2))
    assert lay.settlement_load_factor[i2] == 0.75 and no.settlement_load_factor[i2] == 1.0
    assert lay.contact_k[lay.seat_index(111)] == no.contact_k[no.seat_index(111)]


def test_gaps_design_places_gaps_under_seats_25_to_27():
    lay = resolve_layout(load_design("gaps-25-27"))
    g = dict(zip(lay.number, lay.initial_gap))
    assert (g[24], g[25], g[26], g[27], g[28]) == (0.0, 1e-3, 2e-3, 1e-3, 0.0)


def test_step_design_changes_support_at_seat_41():
    lay = resolve_layout(load_design("step-20-200"))
    k = dict(zip(lay.number, lay.contact_k))
    assert k[40] == 20e6 and k[41] == 200e6
