"""The ``subgrade`` component: per-seat subgrade bedding modulus (§3.4 calibration output)."""

import tomllib

import numpy as np
import pytest

from tracktransition.inputs import InputError, design_from_dict
from tracktransition.io.files import design_to_toml
from tracktransition.static import track_stiffness
from tracktransition.track.assembly import build_track
from tracktransition.track.ballast import series, zhai_subgrade_stiffness
from tracktransition.track.components import SubgradeSupport
from tracktransition.track.layout import resolve_layout


def design(components=(), bedding="0.1 N/mm^3", boundary_seats=10):
    return design_from_dict(
        {
            "name": "subgrade-test",
            "boundary_seats": boundary_seats,
            "sections": [
                {
                    "type": "ballasted",
                    "length": "18 m",
                    "pad": {"stiffness": "65 kN/mm"},
                    "subgrade": {"bedding_modulus": bedding},
                },
                {"type": "ballastless", "length": "6.5 m", "pad": {"stiffness": "22.5 kN/mm"}},
            ],
            "components": list(components),
        }
    )


PATCH = {
    "type": "subgrade",
    "name": "soft patch",
    "start": "5.7 m",
    "end": "9.3 m",
    "bedding_modulus": "0.04 N/mm^3",
    "damping": "20 kN*s/m",
}


def area(lay, i):
    """l_s (l_e + 2 h_b tan a) of the Appendix 3-3 track at seat i: eq. (34) per unit E_f."""
    return zhai_subgrade_stiffness(0.6, 1.04, 0.35, np.radians(35.0), 1.0)


def test_component_sets_bedding_and_damping_of_the_ballasted_seats_in_range():
    lay = resolve_layout(design([PATCH]))
    ref = resolve_layout(design())
    k = dict(zip(lay.number, lay.support_bedding))
    # (5.7, 9.3] m holds seats 11..16 (x = 6.0 .. 9.0 m)
    assert [n for n in range(1, 32) if np.isclose(k[n], 0.04e9)] == list(range(11, 17))
    i = lay.seat_index(12)
    assert np.isclose(lay.subgrade_k[i], area(lay, i) * 0.04e9)
    assert lay.subgrade_c[i] == 20e3 and ref.subgrade_c[i] == 3.115e4
    j = lay.seat_index(10)
    assert lay.subgrade_k[j] == ref.subgrade_k[j] and lay.subgrade_c[j] == ref.subgrade_c[j]


def test_component_leaves_slab_seats_alone():
    full = {"type": "subgrade", "start": 0, "end": "24.5 m", "bedding_modulus": "0.05 N/mm^3"}
    lay, ref = resolve_layout(design([full])), resolve_layout(design())
    slab = lay.slab_area > 0
    assert slab.any()
    assert np.array_equal(lay.support_bedding[slab], ref.support_bedding[slab])
    assert np.array_equal(lay.contact_k, ref.contact_k)


def test_under_ballast_mat_stays_in_series_whatever_the_order():
    mat = {"type": "under_ballast_mat", "start": 0, "end": "18 m", "bedding_modulus": "0.1 N/mm^3"}
    a = resolve_layout(design([mat, PATCH]))
    b = resolve_layout(design([PATCH, mat]))
    assert np.array_equal(a.subgrade_k, b.subgrade_k)
    i = a.seat_index(12)
    expected = series(area(a, i) * 0.04e9, area(a, i) * 0.1e9)
    assert np.isclose(a.subgrade_k[i], expected) and np.isclose(a.support_bedding[i], 0.04e9)


def test_last_bedding_component_wins_over_a_bound_layer():
    hbl = {"type": "bound_layer", "start": "3 m", "end": "12 m", "bedding_modulus": "0.16 N/mm^3"}
    i = resolve_layout(design()).seat_index(12)
    assert np.isclose(resolve_layout(design([hbl, PATCH])).support_bedding[i], 0.04e9)
    assert np.isclose(resolve_layout(design([PATCH, hbl])).support_bedding[i], 0.16e9)


def test_component_over_the_whole_track_equals_the_section_modulus():
    # without boundary seats (components act on the design track only)
    whole = {"type": "subgrade", "start": 0, "end": "18 m", "bedding_modulus": "0.05 N/mm^3"}
    a = track_stiffness(build_track(design([whole], boundary_seats=0)))
    b = track_stiffness(build_track(design(bedding="0.05 N/mm^3", boundary_seats=0)))
    c = track_stiffness(build_track(design(boundary_seats=0)))
    assert np.allclose(a.deflection, b.deflection, rtol=1e-12, atol=0)
    assert (a.deflection[:31] > 1.1 * c.deflection[:31]).all()


def test_soft_patch_raises_the_deflection_over_it_only():
    lay = resolve_layout(design())
    ref = track_stiffness(build_track(design()))
    soft = track_stiffness(build_track(design([PATCH])))
    d = dict(zip(lay.number[ref.seats], soft.deflection / ref.deflection - 1))
    # over the patch clearly more; the effect decays with the distance along the rail
    assert min(d[n] for n in range(12, 16)) > 0.1
    assert d[13] > d[10] > d[7] > 0 and abs(d[2]) < 1e-3 and abs(d[25]) < 1e-3
    assert max(d.values()) == max(d[n] for n in range(11, 17))


def test_round_trips_through_toml_with_units():
    d = design([PATCH])
    text = design_to_toml(d)
    assert 'type = "subgrade"' in text and 'bedding_modulus = "0.04 N/mm^3"' in text
    assert 'damping = "20 kN*s/m"' in text
    back = design_from_dict(tomllib.loads(text))
    # (floats pass through "%.12g" in the display unit: equal to round-off)
    assert design_to_toml(back) == text and back.components == d.components
    assert isinstance(back.components[0], SubgradeSupport)
    no_damping = design([{k: v for k, v in PATCH.items() if k != "damping"}])
    assert "damping" not in design_to_toml(no_damping).split("[[components]]")[1]
    back = design_from_dict(tomllib.loads(design_to_toml(no_damping)))
    assert back.components == no_damping.components and back.components[0].damping is None


@pytest.mark.parametrize(
    "change, words",
    [
        ({"bedding_modulus": "0 N/mm^3"}, "components['soft patch'].bedding_modulus"),
        ({"bedding_modulus": "0.1 kN/mm"}, "is not a bedding modulus"),
        ({"start": "6.1 m", "end": "6.5 m"}, "no rail seat"),
        ({"end": "30 m"}, "outside"),
    ],
)
def test_bad_component_names_the_field(change, words):
    # a field by the component's name, the layout by its index and name
    with pytest.raises(InputError, match=r"components(\[0\]|\['soft patch'\])") as e:
        design([PATCH | change])
    assert words in str(e.value)
