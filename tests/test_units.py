import math

import pytest

from tracktransition.units import to_si


@pytest.mark.parametrize(
    "text, unit, expected",
    [
        ("65 kN/mm", "N/m", 65e6),
        ("0.10 N/mm^3", "N/m^3", 1e8),
        ("0.6 m", "m", 0.6),
        ("140 kg", "kg", 140.0),
        ("35 deg", "radian", math.radians(35)),
        ("75 kN*s/m", "N*s/m", 7.5e4),
        ("300 km/h", "m/s", 300 / 3.6),
        ("80 MGT", "kg", 80e9),
        (2.5, "m", 2.5),
    ],
)
def test_to_si_converts(text, unit, expected):
    assert to_si(text, unit) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "text, unit",
    [("65 kN", "N/m"), ("3 s", "m"), ("abc", "m"), ("1 furlongz", "m"), (True, "m"), ([1], "m")],
)
def test_to_si_rejects_with_a_message(text, unit):
    with pytest.raises(ValueError) as e:
        to_si(text, unit)
    assert str(e.value)
