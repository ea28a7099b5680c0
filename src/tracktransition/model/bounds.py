"""Physical bounds of the design parameters: what exists in track engineering.

Each bounded field has a hard range (outside it the value is impossible or breaks the
model: an error) and a usual range (outside it the value is possible but unusual: a
:class:`BoundsWarning` naming the field, the value and the range; the run goes on, and
the command line's ``--strict`` makes it an error). docs/bounds.md is generated from
:data:`BOUNDS` by ``scripts/make_bounds_table.py``. A design is also refused when it
has more rail seats than :data:`MAX_SEATS` (environment variable
``TRACKTRANSITION_MAX_SEATS``), before anything is allocated.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from typing import NamedTuple

from ..errors import TrackTransitionWarning

__all__ = ["BOUNDS", "Bound", "BoundsWarning", "check_bounds", "max_seats"]


class BoundsWarning(TrackTransitionWarning):
    """A value outside the usual range of track engineering (possible, but unusual)."""


class Bound(NamedTuple):
    """The ranges of one field, in SI units, and the unit they are shown in."""

    unit: str  #: display unit
    scale: float  #: SI per display unit
    hard: tuple[float, float]  #: impossible outside (lower end open)
    usual: tuple[float, float]  #: unusual outside
    note: str  #: where the usual range comes from


_KN_MM = 1e6
_N_MM3 = 1e9
#: (class name, field) -> bounds. Usual ranges: the dissertation's values (Appendix 3-3,
#: Tables 3-1, 5-2, 6-1) and common track practice, widened so that every built-in design
#: lies inside.
BOUNDS: dict[tuple[str, str], Bound] = {
    ("Pad", "stiffness"): Bound("kN/mm", _KN_MM, (0.1e6, 1e12), (5e6, 2e9),
                                "rail pads 20-90 kN/mm in the designs; stiff pads to 2000"),
    ("Pad", "damping"): Bound("kN*s/m", 1e3, (0.0, 1e8), (1e3, 1e6), "75 kN*s/m (App. 3-3)"),
    ("Rail", "density"): Bound("kg/m^3", 1.0, (0.0, 2e4), (7.7e3, 7.9e3), "steel 7850"),
    ("Rail", "youngs_modulus"): Bound("N/mm^2", 1e6, (0.0, 1e12), (1.9e11, 2.2e11),
                                      "steel 200-210 kN/mm^2"),
    ("Rail", "area"): Bound("cm^2", 1e-4, (0.0, 0.1), (3e-3, 1e-2), "49E1 to 60E1: 63-77 cm^2"),
    ("Rail", "second_moment"): Bound("cm^4", 1e-8, (0.0, 1e-3), (1e-5, 5e-5),
                                     "49E1 to 60E1: 1819-3038 cm^4"),
    ("Sleeper", "mass"): Bound("kg", 1.0, (0.0, 5e3), (40.0, 300.0),
                               "half a concrete sleeper: 140 kg"),
    ("Sleeper", "effective_length"): Bound("m", 1.0, (0.0, 5.0), (0.3, 1.5), "1.04 m"),
    ("Sleeper", "width"): Bound("m", 1.0, (0.0, 2.0), (0.15, 0.5), "0.285 m"),
    ("Ballast", "thickness"): Bound("m", 1.0, (0.0, 5.0), (0.15, 0.7), "0.35 m"),
    ("Ballast", "density"): Bound("kg/m^3", 1.0, (0.0, 1e4), (1.3e3, 2.4e3), "1800 kg/m^3"),
    ("Ballast", "youngs_modulus"): Bound("N/mm^2", 1e6, (0.0, 1e11), (2e7, 1e9), "120 N/mm^2"),
    ("Subgrade", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e12), (0.02e9, 0.6e9),
                                           "Table 3-1: 50-435 MN/m^3"),
    ("SlabSupport", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e12), (0.05e9, 2e9),
                                              "0.30 N/mm^3 (Table 3-1, concrete)"),
    ("SlabSupport", "width"): Bound("m", 1.0, (0.0, 20.0), (0.5, 5.0), "1.6 m"),
    ("SlabSupport", "mass_per_length"): Bound("kg/m", 1.0, (0.0, 1e5), (100.0, 1e4),
                                              "921.6 kg/m"),
    ("SpringSupport", "stiffness"): Bound("kN/mm", _KN_MM, (0.0, 1e13), (1e6, 1e11),
                                          "20-200 kN/mm (§3.3)"),
    ("BallastedSection", "length"): Bound("m", 1.0, (0.0, 2e4), (1.0, 5e3), "15-120 m"),
    ("BallastlessSection", "length"): Bound("m", 1.0, (0.0, 2e4), (1.0, 5e3), "32.5-52 m"),
    ("SpringSection", "length"): Bound("m", 1.0, (0.0, 2e4), (1.0, 5e3), "23.4-47.4 m"),
    ("BallastedSection", "seat_spacing"): Bound("m", 1.0, (0.01, 5.0), (0.5, 0.8), "0.6 m"),
    ("BallastlessSection", "seat_spacing"): Bound("m", 1.0, (0.01, 5.0), (0.5, 0.8), "0.65 m"),
    ("SpringSection", "seat_spacing"): Bound("m", 1.0, (0.01, 5.0), (0.5, 0.8), "0.6 m"),
    ("Design", "gravity"): Bound("m/s^2", 1.0, (0.0, 1e5), (9.7, 9.9), "9.81 m/s^2"),
    ("UnderSleeperPad", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e12),
                                                  (0.03e9, 0.6e9), "USP 0.1-0.2 N/mm^3"),
    ("UnderBallastMat", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e12),
                                                  (0.01e9, 0.6e9), "UBM about 0.02-0.2"),
    # bridges and culverts: typical values of practice, per track (docs/model.md)
    ("BridgeDeck", "bending_stiffness"): Bound("MN*m^2", 1e6, (0.0, 1e14), (1e9, 1e12),
                                               "20 m concrete spans 1e10-1e11 N m^2"),
    ("BridgeDeck", "mass_per_length"): Bound("t/m", 1e3, (0.0, 1e6), (2e3, 5e4),
                                             "concrete decks 5-25 t/m per track"),
    ("BridgeDeck", "bearing_stiffness"): Bound("kN/mm", _KN_MM, (0.0, 1e14), (5e8, 1e12),
                                               "elastomeric 1-5 GN/m each, pot stiffer"),
    ("BridgeDeck", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e14), (0.1e9, 1e11),
                                             "concrete under ballast 10 N/mm^3"),
    ("ApproachSlab", "bending_stiffness"): Bound("MN*m^2", 1e6, (0.0, 1e13), (1e7, 1e10),
                                                 "0.25-0.4 m slabs, 3-6 m wide"),
    ("ApproachSlab", "mass_per_length"): Bound("t/m", 1e3, (0.0, 1e6), (500.0, 2e4),
                                               "3 t/m per track"),
    ("ApproachSlab", "width"): Bound("m", 1.0, (0.0, 50.0), (2.0, 15.0), "4 m per track"),
    ("ApproachSlab", "backfill_bedding"): Bound("N/mm^3", _N_MM3, (0.0, 1e12),
                                                (0.02e9, 0.6e9), "as the subgrade"),
    ("ApproachSlab", "hinge_stiffness"): Bound("kN/mm", _KN_MM, (0.0, 1e14), (5e8, 1e12),
                                               "a concrete corbel, as a bearing"),
    ("ApproachSlab", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e14), (0.1e9, 1e11),
                                               "concrete under ballast 10 N/mm^3"),
    ("Abutment", "bedding_modulus"): Bound("N/mm^3", _N_MM3, (0.0, 1e14), (0.1e9, 1e11),
                                           "concrete under ballast 10 N/mm^3"),
}  # fmt: skip

#: Default of the largest number of rail seats of a design, boundary seats included.
DEFAULT_MAX_SEATS = 20_000


def max_seats() -> int:
    """The seat limit: ``TRACKTRANSITION_MAX_SEATS`` if set, else the default [-]."""
    try:
        return int(os.environ.get("TRACKTRANSITION_MAX_SEATS", DEFAULT_MAX_SEATS))
    except ValueError:
        return DEFAULT_MAX_SEATS


def _fmt(v: float, b: Bound) -> str:
    return f"{v / b.scale:.4g} {b.unit}"


def _walk(obj, path: str):
    """(path, class name, field, value) of every number in a dataclass tree."""
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        here = f"{path}.{f.name}" if path else f.name
        if isinstance(v, float):
            yield here, type(obj).__name__, f.name, v
        elif dataclasses.is_dataclass(v):
            yield from _walk(v, here)
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                if dataclasses.is_dataclass(x):
                    yield from _walk(x, f"{here}[{i}]")


def check_bounds(design, warn: bool = False) -> None:
    """Refuse impossible values (ValueError) and, with ``warn``, warn of unusual ones.

    Every Design checks the hard ranges when it is made; the usual ranges are checked
    where a design enters from outside (files, the catalogue, studies:
    :func:`tracktransition.inputs.design_from_dict`), so that a root search or a
    calibration that passes through unusual values on its way does not warn.

    Parameters
    ----------
    design : the design (a :class:`~tracktransition.model.design.Design`)
    warn : also give a :class:`BoundsWarning` for each value outside its usual range

    Raises
    ------
    ValueError
        Naming the field, the value and the hard range; or too many seats.
    """
    for path, cls, name, v in _walk(design, ""):
        b = BOUNDS.get((cls, name))
        if b is None or not math.isfinite(v):
            continue
        lo, hi = b.hard
        if not (lo < v <= hi or (lo == 0 and v == 0 and name == "damping")):
            raise ValueError(
                f"{path}: {_fmt(v, b)} is impossible here (it must lie within "
                f"{_fmt(lo, b)} to {_fmt(hi, b)})"
            )
        ulo, uhi = b.usual
        if warn and not ulo <= v <= uhi:
            warnings.warn(
                f"{path}: {_fmt(v, b)} is outside the usual range {_fmt(ulo, b)} to "
                f"{_fmt(uhi, b)} ({b.note})",
                BoundsWarning,
                stacklevel=3,
            )
    for i, s in enumerate(design.sections):
        if s.seat_spacing > s.length + 1e-9:
            raise ValueError(
                f"sections[{i}].seat_spacing: {s.seat_spacing:g} m is longer than the "
                f"section ({s.length:g} m)"
            )
    seats = sum(s.length / s.seat_spacing for s in design.sections) + 2 * design.boundary_seats
    if seats > max_seats():
        raise ValueError(
            f"sections: the design has about {seats:,.0f} rail seats, more than the limit of "
            f"{max_seats():,} (TRACKTRANSITION_MAX_SEATS); shorten the sections or raise it"
        )
