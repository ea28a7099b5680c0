"""Limits of the standards the dissertation evaluates against (SI units).

DIN EN 16432-2: the minimum transition length (eq. 1) and the largest design
deflection difference between adjacent subsections. Ril 821.2001: the SR thresholds
of the longitudinal level by line speed (Table 6-3), as a data file of the catalogue.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import catalog
from ..errors import InputError

__all__ = [
    "DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE",
    "din_minimum_transition_length",
    "sr_thresholds",
    "SR_THRESHOLD_NAMES",
]

#: Largest design deflection difference between adjacent subsections [m].
DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE = 0.5e-3
#: The thresholds of Table 6-3, in their order.
SR_THRESHOLD_NAMES = ("SR_A", "SR_100", "SR_lim")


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


@lru_cache(maxsize=1)
def _table_6_3() -> tuple:
    rows = catalog.read("reference", "table-6-3")["rows"]
    return tuple(
        (
            np.inf if r["speed_kmh_max"] == "inf" else float(r["speed_kmh_max"]),
            *(float(r[k]) for k in SR_THRESHOLD_NAMES),
        )
        for r in rows
    )


def sr_thresholds(line_speed: float) -> dict[str, float]:
    """SR thresholds SR_A, SR_100, SR_lim of Table 6-3 (Ril 821.2001) for a line speed.

    Parameters
    ----------
    line_speed : line speed [m/s]

    Returns
    -------
    thresholds : ``{"SR_A": ..., "SR_100": ..., "SR_lim": ...}`` [m]

    Notes
    -----
    Table 6-3 of the dissertation: thresholds of the longitudinal level's single
    faults by line speed band (the band's upper speed inclusive).
    """
    kmh = line_speed * 3.6
    for vmax, a, h, lim in _table_6_3():
        if kmh <= vmax + 1e-9:
            return {"SR_A": a * 1e-3, "SR_100": h * 1e-3, "SR_lim": lim * 1e-3}
    raise AssertionError("Table 6-3 covers every speed")
