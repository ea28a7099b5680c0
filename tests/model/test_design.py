"""Design validation: valid designs pass, each kind of bad input names its field."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tracktransition.inputs import InputError, design_from_dict
from tracktransition.track.layout import resolve_layout


def ballasted(length="6 m", pad="65 kN/mm", **kw):
    return {"type": "ballasted", "length": length, "pad": {"stiffness": pad}, **kw}


def slab(length="6.5 m", **kw):
    return {"type": "ballastless", "length": length, "pad": {"stiffness": "22.5 kN/mm"}, **kw}


def error_of(data) -> str:
    with pytest.raises(InputError) as e:
        design_from_dict(data)
    return str(e.value)


def test_minimal_design_uses_appendix_3_3_defaults():
    d = design_from_dict({"sections": [ballasted()]})
    s = d.sections[0]
    assert s.sleeper.mass == 140.0 and s.ballast.youngs_modulus == 1.2e8
    assert s.subgrade.bedding_modulus == 1.0e8 and d.rail.youngs_modulus == 2.1e11


@pytest.mark.parametrize(
    "data, field, words",
    [
        ({"sections": [ballasted(pad="65 kN")]}, "sections[0].pad.stiffness", "is not a stiffness"),
        (
            {"sections": [ballasted(length="-6 m")]},
            "sections[0].length",
            "must be positive, not '-6 m'",
        ),
        ({"sections": [ballasted(length=0)]}, "sections[0].length", "must be positive, not 0"),
        (
            {"sections": [ballasted(), slab(seat_spacing="0 m")]},
            "sections[1].seat_spacing",
            "must be positive",
        ),
        ({"sections": [ballasted(length="6.1 m")]}, "sections[0]", "whole number"),
        ({"sections": []}, "sections", "at least 1"),
        ({"sections": [ballasted(), slab(start="5 m")]}, "sections[1]", "overlapping"),
        ({"sections": [ballasted(), slab(start="7 m")]}, "sections[1]", "gap"),
        (
            {
                "sections": [ballasted()],
                "components": [{"type": "gap", "start": "4 m", "end": "9 m", "size": "1 mm"}],
            },
            "components[0]",
            "outside",
        ),
        (
            {
                "sections": [ballasted()],
                "components": [{"type": "gap", "start": "4 m", "end": "3 m", "size": "1 mm"}],
            },
            "components[0]",
            "after start",
        ),
        (
            {
                "sections": [ballasted()],
                "components": [{"type": "bound_layer", "start": "1.3 m", "end": "1.5 m"}],
            },
            "components[0]",
            "no rail seat",
        ),
        ({"sections": [{"type": "floating", "length": "6 m"}]}, "sections[0]", "floating"),
        (
            {"sections": [ballasted(padd={"stiffness": "1 kN/mm"})]},
            "sections[0].padd",
            "is not a field of the 'ballasted' section (check the spelling); the fields are: pad,",
        ),
        ({"sections": [ballasted()], "rail": "61E9"}, "rail", "unknown rail"),
        (
            {
                "sections": [ballasted()],
                "components": [
                    {"type": "auxiliary_rail", "start": 0, "end": "6 m", "fastening": "nope"}
                ],
            },
            "components[0].fastening",
            "unknown fastening",
        ),
        (
            {
                "sections": [slab()],
                "components": [
                    {
                        "type": "under_sleeper_pad",
                        "start": 0,
                        "end": "6.5 m",
                        "bedding_modulus": "0.1 N/mm^3",
                    }
                ],
            },
            "components[0]",
            "ballastless",
        ),
        (
            {"sections": [ballasted(ballast={"angle": "95 degree"})]},
            "sections[0].ballast.angle",
            "must be below 90 degree, not '95 degree'",
        ),
    ],
)
def test_bad_input_names_the_field(data, field, words):
    msg = error_of(data)
    assert field in msg
    assert words in msg


# --- property-based ------------------------------------------------------------------

section_st = st.one_of(
    st.builds(
        lambda n, k: ballasted(length=f"{0.6 * n} m", pad=f"{k} kN/mm"),
        st.integers(1, 40),
        st.floats(10, 200),
    ),
    st.builds(lambda n: slab(length=f"{0.65 * n} m"), st.integers(1, 40)),
    st.builds(
        lambda n, k: {
            "type": "spring",
            "length": f"{0.6 * n} m",
            "pad": {"stiffness": "65 kN/mm"},
            "support": {"stiffness": f"{k} kN/mm"},
        },
        st.integers(1, 40),
        st.floats(5, 500),
    ),
)


@st.composite
def valid_designs(draw):
    secs = draw(st.lists(section_st, min_size=1, max_size=5))
    from tracktransition.inputs import design_from_dict as build

    total = build({"sections": secs, "components": []}).length
    comps = []
    for _ in range(draw(st.integers(0, 3))):
        a = draw(st.floats(0, total * 0.6))
        b = draw(st.floats(a + 1.5, total)) if a + 1.5 < total else None
        if b is None:
            continue
        comps.append(
            draw(
                st.sampled_from(
                    [
                        {"type": "gap", "start": f"{a!r} m", "end": f"{b!r} m", "size": "0.5 mm"},
                        {"type": "glued_ballast", "start": f"{a!r} m", "end": f"{b!r} m"},
                        {"type": "auxiliary_rail", "start": f"{a!r} m", "end": f"{b!r} m"},
                    ]
                )
            )
        )
    return {"sections": secs, "components": comps}


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_designs())
def test_random_valid_designs_validate_and_lay_out(data):
    d = design_from_dict(data)
    lay = resolve_layout(d)
    n_design = sum(s.n_seats for s in d.sections) + 1
    assert lay.in_design.sum() == n_design
    assert (lay.number[lay.in_design] == range(1, n_design + 1)).all()
    assert (lay.x[1:] > lay.x[:-1]).all()


bad_value = st.sampled_from(["-1 m", 0, "1 kg", "abc", True, [], "1 N/mm", -3.0])


@settings(max_examples=60, deadline=None)
@given(field=st.sampled_from(["length", "seat_spacing"]), value=bad_value)
def test_random_invalid_section_values_are_named(field, value):
    data = {"sections": [ballasted(**{field: value})]}
    msg = error_of(data)
    assert f"sections[0].{field}" in msg or "sections[0]" in msg


@settings(max_examples=40, deadline=None)
@given(
    field=st.sampled_from(["stiffness", "damping"]),
    value=st.sampled_from(["1 m", "abc", -5.0, "-1 kN/mm", [1, 2], {"a": 1}]),
)
def test_random_invalid_pad_values_are_named(field, value):
    pad = {"stiffness": "65 kN/mm", field: value}
    msg = error_of({"sections": [{"type": "ballasted", "length": "6 m", "pad": pad}]})
    assert f"sections[0].pad.{field}" in msg
