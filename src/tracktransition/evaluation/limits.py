"""Limits of the standards the dissertation evaluates against (SI units).

DIN EN 16432-2: the minimum transition length (eq. 1) and the largest design
deflection difference between adjacent subsections. Ril 821.2001: the SR levels of
the longitudinal level by line speed (Table 6-3), a data file of the catalogue with
one row per level (:data:`SR_LEVELS`); the summaries' figures, the maintenance
triggers, the outputs of the searches and the checks of the reports are made from
it, so that a new level is one row of that file.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import catalog
from ..errors import InputError

__all__ = [
    "DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE",
    "din_minimum_transition_length",
    "SRLevel",
    "SR_LEVELS",
    "SR_SPEED_BANDS_KMH",
    "sr_thresholds",
    "SR_THRESHOLD_NAMES",
]

#: Largest design deflection difference between adjacent subsections [m].
DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE = 0.5e-3


@dataclass(frozen=True)
class SRLevel:
    """One SR level of the longitudinal level (a row of Table 6-3).

    Attributes
    ----------
    name : its name in results and inputs, e.g. "SR_A"
    label : what exceeding it means
    values_mm : the threshold in each speed band of :data:`SR_SPEED_BANDS_KMH` [mm]
    source : where the values come from
    """

    name: str
    label: str
    values_mm: tuple[float, ...]
    source: str


def _read_levels() -> tuple[tuple[float, ...], tuple[SRLevel, ...]]:
    table = catalog.read("reference", "table-6-3")
    bands = tuple(np.inf if v == "inf" else float(v) for v in table["speed_kmh_max"])
    levels = tuple(
        SRLevel(r["name"], r["label"], tuple(float(v) for v in r["values_mm"]), r["source"])
        for r in table["levels"]
    )
    bad = [lv.name for lv in levels if len(lv.values_mm) != len(bands)]
    if bad:
        raise AssertionError(f"table-6-3: {', '.join(bad)} need one value per speed band")
    return bands, levels


#: Upper line speed of each band of Table 6-3, inclusive (the last: inf) [km/h].
#: The SR levels of Table 6-3 (Ril 821.2001), in their order.
SR_SPEED_BANDS_KMH, SR_LEVELS = _read_levels()
#: The names of the SR levels, in their order.
SR_THRESHOLD_NAMES = tuple(level.name for level in SR_LEVELS)


def din_minimum_transition_length(speed: float) -> float:
    """Minimal length of a transition section L = 0.5 V [m], DIN EN 16432-2.

    Parameters
    ----------
    speed : maximal line speed V [m/s]

    Notes
    -----
    Eq. (1) of the dissertation.
    """
    if not speed > 0:
        raise InputError("speed: must be positive")
    return 0.5 * speed


def sr_thresholds(line_speed: float) -> dict[str, float]:
    """The thresholds of the SR levels of Table 6-3 (Ril 821.2001) at a line speed.

    Parameters
    ----------
    line_speed : line speed [m/s]

    Returns
    -------
    thresholds : each level's threshold by its name (``{"SR_A": ..., ...}``) [m]

    Notes
    -----
    Table 6-3 of the dissertation: thresholds of the longitudinal level's single
    faults by line speed band (the band's upper speed inclusive).
    """
    kmh = line_speed * 3.6
    band = next(i for i, vmax in enumerate(SR_SPEED_BANDS_KMH) if kmh <= vmax + 1e-9)
    # divided, not multiplied by 1e-3: the nearest float to the table's value, which
    # reads back in mm as written (9 * 1e-3 * 1e3 gives 9.000000000000002)
    return {level.name: level.values_mm[band] / 1000 for level in SR_LEVELS}
