"""Quantities with units at the edge of the model.

Every physical input field of the model is annotated with :func:`Quantity`. A value
may be given as a bare number, read as SI, or as a string with a unit
(``"65 kN/mm"``, ``"0.10 N/mm^3"``), which pint converts to SI once, at
validation. Inside the package every number is SI (m, s, kg, N, Pa, N/m, N/m^3).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Annotated, Any

from pydantic import BeforeValidator, PlainSerializer

__all__ = [
    "Quantity",
    "QuantitySpec",
    "to_si",
    "format_quantity",
    "quantity_spec",
    "speed_from",
    "traffic_axles_from",
    "traffic_rate_from",
    "AXLE_LOAD_TONNES",
    "SECONDS_PER_YEAR",
]

#: The year of traffic rates and service lives (Julian year, pint's ``year``) [s].
SECONDS_PER_YEAR = 365.25 * 86400.0

#: Axle load that converts axle loads to gross tonnes (§6.1.2) [t].
AXLE_LOAD_TONNES = 19.5


@lru_cache(maxsize=1)
def _registry():
    import pint

    ureg = pint.UnitRegistry()
    # Traffic in million gross tonnes, used by the long-term modules.
    ureg.define("MGT = 1e9 * kilogram")
    return ureg


@dataclass(frozen=True)
class QuantitySpec:
    """Dimension and display unit of a physical field."""

    si_unit: str
    display_unit: str

    def scale(self) -> float:
        """Factor from the display unit to SI [-]."""
        return to_si(f"1 {self.display_unit}", self.si_unit)


def to_si(value: Any, si_unit: str) -> float:
    """Convert a number (SI) or a string with a unit to a float in ``si_unit``.

    Parameters
    ----------
    value : a number (taken as SI) or a string with a unit, e.g. ``"65 kN/mm"``
    si_unit : the SI unit of the result, e.g. ``"N/m"``

    Raises
    ------
    ValueError
        With a message naming the expected dimension when the unit does not fit.
    """
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a quantity in {si_unit}, got a boolean")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise ValueError(f"expected a number or a quantity such as '1 {si_unit}', got {value!r}")
    ureg = _registry()
    import pint

    try:
        q = ureg.Quantity(value.strip())
    except (
        pint.errors.UndefinedUnitError,
        pint.errors.DefinitionSyntaxError,
        ValueError,
        AttributeError,
        TypeError,
        SyntaxError,
    ) as exc:
        raise ValueError(f"cannot read {value!r} as a quantity ({exc})") from None
    target = ureg.Quantity(1.0, si_unit)
    if not isinstance(q, ureg.Quantity):  # a bare number written as a string
        q = ureg.Quantity(float(q), "")
    if q.dimensionality != target.dimensionality:
        raise ValueError(
            f"{value!r} has dimension {q.dimensionality}, expected {target.dimensionality} "
            f"(for example '1 {si_unit}')"
        )
    return float(q.to(si_unit).magnitude)


def speed_from(value: Any) -> float:
    """A speed [m/s]: a bare number is km/h (railway usage), else a quantity ('83.3 m/s').

    Parameters
    ----------
    value : a number or numeric string [km/h], or a string with a unit

    Raises
    ------
    ValueError
        When it is not a positive speed.
    """
    try:
        v = float(value) / 3.6 if not isinstance(value, bool) else None
    except (TypeError, ValueError):
        v = None
    if v is None and isinstance(value, str) and value.strip().endswith("km/h"):
        # "300 km/h" is exactly the bare 300: both divided by 3.6
        v = to_si(value.strip()[:-4] + " m/s", "m/s") / 3.6
    if v is None:
        v = to_si(value, "m/s")
    if not v > 0:
        raise ValueError("must be positive")
    return v


def traffic_axles_from(value) -> float:
    """Traffic [axle loads]: a bare number is axle loads, else a mass ('80 MGT').

    A mass counts :data:`AXLE_LOAD_TONNES` per axle.

    Parameters
    ----------
    value : a number or numeric string [axle loads], or a mass with a unit

    Raises
    ------
    ValueError
        When it is not positive.
    """
    try:
        n = float(value) if not isinstance(value, bool) else None
    except (TypeError, ValueError):
        n = None
    if n is None:
        n = to_si(value, "kg") / (AXLE_LOAD_TONNES * 1e3)
    if not n > 0:
        raise ValueError("must be positive")
    return n


def traffic_rate_from(value, axle_load_tonnes: float = AXLE_LOAD_TONNES) -> float:
    """A traffic rate [axle loads per year]: a mass per time ('25 MGT/year') at
    ``axle_load_tonnes`` per axle, or axle loads per time ('3000 / day').

    Parameters
    ----------
    value : a string with a unit of mass / time or 1 / time
    axle_load_tonnes : the axle load that converts a mass to axle loads [t]

    Raises
    ------
    ValueError
        When it is not a positive, finite rate of either kind.
    """
    if not isinstance(value, str):
        raise ValueError(f"expected a rate such as '25 MGT/year' or '3000 / day', got {value!r}")
    try:
        n = to_si(value, "kg/s") * SECONDS_PER_YEAR / (axle_load_tonnes * 1e3)
    except ValueError:
        try:
            n = to_si(value, "1/s") * SECONDS_PER_YEAR
        except ValueError:
            raise ValueError(
                f"cannot read {value!r} as a traffic rate: give a mass per time "
                "('25 MGT/year') or axle loads per time ('3000 / day')"
            ) from None
    if not (n > 0 and n < float("inf")):
        raise ValueError("must be positive and finite")
    return n


def format_quantity(value: float, spec: QuantitySpec) -> str:
    """Write an SI value in the field's display unit, e.g. ``"65 kN/mm"``.

    Parameters
    ----------
    value : the value in SI units
    spec : the field's SI and display units

    Notes
    -----
    The text reads back to the same float: 12 significant digits where they do
    (almost always), else all 17, else the value in the SI unit.
    """
    x = value / spec.scale()
    for text in (f"{x:.12g} {spec.display_unit}", f"{x!r} {spec.display_unit}"):
        if to_si(text, spec.si_unit) == value:
            return text
    return f"{value!r} {spec.si_unit}"


def Quantity(si_unit: str, display_unit: str | None = None):
    """Annotation for a float field given in SI or as a string with a unit.

    Parameters
    ----------
    si_unit : the SI unit the value is stored in, e.g. ``"N/m"``
    display_unit : the unit it is written in (JSON, TOML); None: ``si_unit``

    Returns
    -------
    annotation : ``Annotated[float, ...]`` that converts on validation and writes the
        display unit on JSON serialisation
    """
    spec = QuantitySpec(si_unit, display_unit or si_unit)
    return Annotated[
        float,
        BeforeValidator(lambda v: to_si(v, si_unit)),
        PlainSerializer(lambda v: format_quantity(v, spec), when_used="json"),
        spec,
    ]


def quantity_spec(metadata: tuple | list) -> QuantitySpec | None:
    """The :class:`QuantitySpec` among a field's metadata, if any.

    Parameters
    ----------
    metadata : the field's annotation metadata

    Returns
    -------
    spec : the first :class:`QuantitySpec`, or None
    """
    for m in metadata:
        if isinstance(m, QuantitySpec):
            return m
    return None
