"""A quantity is a number and a unit, read as written: no arithmetic, no guessing."""

import math

import numpy as np
import pytest

from tracktransition.units import split_quantity, to_si


@pytest.mark.parametrize(
    "text",
    [
        "9**9**9 m",  # hung the CPU
        "10**400 m",  # overflowed
        "6 m / 0",  # divided by zero
        "1,5 m",  # read as 15 m
        "--3 m",
        "\u221295 kN",  # the Unicode minus was dropped
        "65 65 kN/mm",  # was multiplied
        "0.6 m; 1",  # trailing junk ignored
        "[0.6] m",
        "(65 kN/mm",  # a tokenizer traceback
        "65 kN/mm)",
        "nan m",
        "Infinity m",
        "inf",
        "1e400 m",
        "1 m^999",
        "",
    ],
)
def test_anything_but_a_number_and_a_unit_is_refused(text):
    with pytest.raises(ValueError, match=r"quantity|range"):
        to_si(text, "m")


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_non_finite_numbers_are_refused(value):
    with pytest.raises(ValueError, match="finite"):
        to_si(value, "m")


@pytest.mark.parametrize(
    "text, unit, want",
    [
        ("65 kN/mm", "N/m", 65e6),
        ("75 kN*s/m", "N*s/m", 75e3),
        ("0.10 N/mm^3", "N/m^3", 0.1e9),
        (".5 m", "m", 0.5),
        ("-3e-3 m", "m", -3e-3),
        ("300 km/h", "m/s", 300 / 3.6),
        ("3000 / day", "1/s", 3000 / 86400),
        ("1 1/s", "1/s", 1.0),
        ("1000 kg*m^2", "kg*m^2", 1000.0),
        ("2", "", 2.0),
    ],
)
def test_quantities_as_written_are_read(text, unit, want):
    assert to_si(text, unit) == pytest.approx(want, rel=1e-12)


def test_numpy_numbers_and_the_split():
    assert to_si(np.int64(3), "m") == 3.0 and to_si(np.float32(0.5), "m") == 0.5
    with pytest.raises(ValueError, match=r"expected a length such as '0\.6 m', not true or false"):
        to_si(np.bool_(True), "m")
    assert split_quantity(" 65  kN/mm ") == (65.0, "kN/mm")
    assert split_quantity("3000 / day") == (3000.0, "1 / day")


@pytest.mark.parametrize(
    "text, unit, words",
    [
        ("65 kg", "N/m", "is not a stiffness: expected one such as '65 kN/mm'"),
        ("3 m", "N/m^3", "is not a bedding modulus"),
        ("5 kN", "m", "is not a length"),
    ],
)
def test_a_wrong_unit_is_named_in_engineers_words(text, unit, words):
    with pytest.raises(ValueError) as e:
        to_si(text, unit)
    assert words in str(e.value) and "[mass]" not in str(e.value)
