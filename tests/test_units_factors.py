"""A unit has exactly the dimension of its field, with no dimensionless factor.

pint reads '65 kN/mm percent' as 0.65 kN/mm and '27 kN/mm B' (B: the byte, 8 bits) as
216 kN/mm: the dimension is right and the number silently wrong. Every word of a unit
that is dimensionless (percent, ppm, pi, count, bit, byte), an angle outside an angle
field (degree, turn, gon, radian, rpm's turns) or logarithmic (dB, octave, decade, Np)
is refused with a message that names it; an angle field takes exactly one angle unit.
"""

import math

import pytest

from tracktransition.units import UnitWordError, to_si, unit_problem

DIMENSIONLESS = ["percent", "ppm", "pi", "count", "bit", "B", "byte", "dimensionless"]
ANGLES = ["degree", "deg", "turn", "gon", "radian", "rad", "mrad", "arcmin"]
LOGARITHMIC = ["dB", "octave", "decade", "Np"]
FIELDS = [("65 kN/mm", "N/m"), ("0.6 m", "m"), ("0.1 N/mm^3", "N/m^3"), ("140 kg", "kg"),
          ("75 kN*s/m", "N*s/m"), ("1000 Hz", "1/s"), ("25 MGT/year", "kg/s")]  # fmt: skip


@pytest.mark.parametrize("word", DIMENSIONLESS + ANGLES + LOGARITHMIC)
@pytest.mark.parametrize("text, si_unit", FIELDS)
def test_a_dimensionless_or_logarithmic_word_after_a_unit_is_refused(word, text, si_unit):
    with pytest.raises(ValueError) as e:
        to_si(f"{text} {word}", si_unit)
    msg = str(e.value)
    assert f"'{word}'" in msg, msg
    assert "with its unit alone" in msg, msg
    assert type(e.value) is UnitWordError  # not pint's AttributeError of a logarithmic unit


@pytest.mark.parametrize("word", DIMENSIONLESS)
def test_a_dimensionless_word_in_front_or_inside_is_refused(word):
    for text in (f"65 {word} kN/mm", f"65 kN*{word}/mm", f"65 kN/mm/{word}"):
        with pytest.raises(ValueError, match=f"'{word}'"):
            to_si(text, "N/m")


def test_the_message_says_what_the_word_would_have_done():
    with pytest.raises(ValueError, match=r"'percent' is a dimensionless factor \(x 0.01\)"):
        to_si("65 kN/mm percent", "N/m")
    with pytest.raises(ValueError, match=r"'B' is a dimensionless factor \(x 8\)"):
        to_si("27 kN/mm B", "N/m")
    with pytest.raises(ValueError, match="'dB' is a logarithmic unit"):
        to_si("65 kN/mm dB", "N/m")


def test_a_unit_built_on_a_dimensionless_one_is_refused():
    # rpm is turns per minute: a frequency with a factor of 2 pi in it
    with pytest.raises(ValueError, match="'rpm'"):
        to_si("3000 rpm", "1/s")


@pytest.mark.parametrize(
    "text, expected",
    [("35 degree", math.radians(35)), ("35 deg", math.radians(35)), ("2 mrad", 2e-3),
     ("0.5 rad", 0.5), ("10 gon", math.pi / 20)],
)  # fmt: skip
def test_an_angle_field_takes_one_angle_unit(text, expected):
    assert to_si(text, "radian") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text", ["35 degree percent", "2 mrad mrad", "0.002 m/m", "2 pi",
                                  "1 sr", "35 degree dB"])  # fmt: skip
def test_an_angle_field_refuses_anything_else(text):
    with pytest.raises(ValueError):
        to_si(text, "radian")


@pytest.mark.parametrize("text", ["5 percent", "3 count", "2 degree"])
def test_a_dimensionless_field_takes_a_bare_number(text):
    with pytest.raises(ValueError, match="a bare number"):
        to_si(text, "")


@pytest.mark.parametrize(
    "unit, si_unit",
    [("kN/mm", "N/m"), ("N/mm^3", "N/m^3"), ("kN*s/m", "N*s/m"), ("1 / day", "1/s"),
     ("MGT/year", "kg/s"), ("km/h", "m/s"), ("cm^4", "m^4"), ("kHz", "1/s"), ("h", "s"),
     ("t", "kg"), ("meters", "m")],
)  # fmt: skip
def test_the_units_engineers_write_have_no_problem(unit, si_unit):
    assert unit_problem(unit, si_unit) == ""


def test_an_offset_unit_is_refused():
    with pytest.raises(ValueError, match="'degC' is a unit with an offset"):
        to_si("20 degC", "m")


@pytest.mark.parametrize(
    "parse, text, word",
    [("speed_from", "300 km/h percent", "'percent'"), ("speed_from", "83 m/s dB", "'dB'"),
     ("traffic_rate_from", "25 MGT/year percent", "'percent'"),
     ("traffic_axles_from", "80 MGT B", "'B'")],
)  # fmt: skip
def test_speeds_and_traffic_name_the_word_too(parse, text, word):
    from tracktransition import units

    with pytest.raises(ValueError, match=word):
        getattr(units, parse)(text)
