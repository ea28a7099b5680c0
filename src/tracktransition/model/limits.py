"""The limits of the work one command may ask for, stated once and checked first.

Every count a user controls (rail seats, sections, points of a curve, time steps,
axle loads, train runs, tampings, study cases, subsections) has a limit here. Each is
checked before the work it bounds starts, so that a run that could not finish in a
working day is refused at once with the limit and how to change it, instead of
running for hours or being refused after minutes. Some limits can be changed by an
environment variable; its value must be a positive, finite number (a NaN or a word is
refused, never taken for "no limit"). docs/bounds.md is generated from :data:`LIMITS`
by ``scripts/make_bounds_table.py``.
"""

from __future__ import annotations

import math
import os
from typing import NamedTuple

from ..errors import InputError
from ..units import MAX_TRAFFIC_AXLES

__all__ = ["Limit", "LIMITS", "limit", "check_limit"]


class Limit(NamedTuple):
    """One limit: what it counts, its default, the variable that changes it."""

    what: str  #: what is counted, in the words of the messages
    default: float  #: the limit [of ``unit``]
    variable: str | None  #: the environment variable that changes it, or None
    unit: str = ""  #: the unit of the count ("" for a plain number)
    why: str = ""  #: what the default allows, for the docs


#: The limits by key. The defaults allow every study of the dissertation several times
#: over and keep one command within hours on one machine.
LIMITS: dict[str, Limit] = {
    "seats": Limit("rail seats of a design (boundary seats included)", 20_000,
                   "TRACKTRANSITION_MAX_SEATS", why="12 km of track at 0.6 m"),
    "sections": Limit("sections of a design", 1_000, None,
                      why="the designs have 2-10; refused before they are validated"),
    "components": Limit("components of a design", 1_000, None, why="the designs have 0-6"),
    "curve_points": Limit("points of a fastening curve", 1_000, None,
                          why="a piecewise-linear curve of §5.2 has 4"),
    "dof": Limit("degrees of freedom of the track model (estimate)", 200_000,
                 "TRACKTRANSITION_MAX_DOF", why="the standard design has about 1 100"),
    "steps": Limit("time steps of one train run", 2_000_000, "TRACKTRANSITION_MAX_STEPS",
                   why="a 275 m run at 1 km/h with a 0.5 ms step"),
    "memory_gb": Limit("memory of the histories of one train run", 4.0,
                       "TRACKTRANSITION_MAX_MEMORY_GB", "GB",
                       "room for the histories of the 2 million steps a run may take"),
    "traffic_axles": Limit("axle loads of a long-term run or a life cycle", MAX_TRAFFIC_AXLES,
                           None, why="about 2 000 MGT: 80 years at 25 MGT a year"),
    "reevaluations": Limit("train runs of one long-term run (after the first)", 5_000, None,
                           why="settlement in 0.2 mm steps (§6.2.1) to 1 m"),
    "tampings": Limit("tampings of one life cycle", 1_000, None,
                      why="a tamping a month for 80 years"),
    "study_cases": Limit("cases of one study, optimisation, Sobol' design or uncertainty "
                         "analysis", 20_000, "TRACKTRANSITION_MAX_CASES",
                         why="the dissertation's studies have up to 100"),
    "subsections": Limit("transition subsections of a pad design (design-pads)", 100, None,
                         why="§6.5.2 uses 3"),
    "scheduler_wait": Limit("seconds a command waits for its --scheduler to answer", 10.0,
                            "TRACKTRANSITION_SCHEDULER_TIMEOUT", "s",
                            why="a running scheduler answers within a second; longer for one "
                                "a batch system is still starting"),
}  # fmt: skip


def limit(key: str) -> float:
    """The limit ``key``: its environment variable if set, else the default.

    Parameters
    ----------
    key : a key of :data:`LIMITS`

    Raises
    ------
    InputError
        When the variable is set to anything but a positive, finite number.
    """
    lim = LIMITS[key]
    text = os.environ.get(lim.variable) if lim.variable else None
    if text is None:
        return lim.default
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise InputError(
            f"{lim.variable}: {text!r} is not a limit; give a positive number (the default "
            f"is {lim.default:,g} {lim.what})"
        )
    return value


def check_limit(key: str, count: float, where: str, advice: str = "") -> None:
    """Refuse ``count`` above the limit ``key``, before the work it counts.

    Parameters
    ----------
    key : a key of :data:`LIMITS`
    count : what the input asks for, in the limit's unit
    where : the field or option that asks for it, for the message
    advice : what to change instead, for the message

    Raises
    ------
    InputError
        Naming ``where``, the count, the limit and the variable that changes it.
    """
    lim, top = LIMITS[key], limit(key)
    if not count <= top:  # a NaN count is refused too
        unit = f" {lim.unit}" if lim.unit else ""
        change = f" ({lim.variable} changes it)" if lim.variable else ""
        asked = f"{count:,.0f}" if count >= 100 else f"{count:.3g}"
        raise InputError(
            f"{where}: {asked}{unit} {lim.what}, more than the limit of {top:,g}{unit}"
            f"{change}" + (f"; {advice}" if advice else "")
        )
