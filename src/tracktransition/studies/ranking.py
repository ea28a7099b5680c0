"""The cases of a study ranked by their key figures, best first, and the few cases a
figure of histories shows (the best, the worst, the reference).

A study's cases are ranked by the first of :data:`CRITERIA` that any case has: the
life-cycle cost where the study has one, else the largest SR value (the figure the
maintenance thresholds of Table 6-3 judge), else the dynamic factor, else the static
deflection difference of DIN EN 16432-2; smaller is better for each. Ties go to the
next criterion, then to the study's order. A failed case (no value) ranks last.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["CRITERIA", "REFERENCE_DESIGNS", "Ranking", "rank_cases", "shown_cases", "case_keys"]

#: The figures a study is ranked by, in order of precedence (each: smaller is better).
CRITERIA = (
    "npv",
    "max_sr_mm",
    "dynamic_factor_percent",
    "max_adjacent_deflection_difference_mm",
)
#: Designs that are the dissertation's references (chapter 6's benchmark, chapter 5's
#: standard transition): a case of one is "the reference" of a study.
REFERENCE_DESIGNS = ("benchmark", "standard")


@dataclass(frozen=True)
class Ranking:
    """The order of a study's cases.

    Parameters
    ----------
    criterion : the figure ranked by (a summary field name); "" when the study has none
    order : case indices, best first, the failed cases last
    unranked : the cases without a value of the criterion (failed), last in ``order``
    """

    criterion: str
    order: tuple[int, ...]
    unranked: tuple[int, ...] = ()


def _value(x) -> float:
    """A figure as a float; nan for none, an empty cell or text."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v


def rank_cases(figures: Mapping[str, Sequence | np.ndarray]) -> Ranking:
    """Rank the cases of a study by :data:`CRITERIA`.

    Parameters
    ----------
    figures : figure name -> its value per case (numbers, None or empty strings for a
        case without one); every sequence has one entry per case

    Returns
    -------
    ranking : the criterion and the order of the cases, best first
    """
    n = len(next(iter(figures.values()), ()))
    present = [
        c for c in CRITERIA if c in figures and any(math.isfinite(_value(x)) for x in figures[c])
    ]
    if not present:
        return Ranking("", tuple(range(n)))
    first = [_value(x) for x in figures[present[0]]]

    def key(i: int):
        vals = [_value(figures[c][i]) for c in present]
        return (not math.isfinite(vals[0]), *[v if math.isfinite(v) else math.inf for v in vals], i)

    order = tuple(sorted(range(n), key=key))
    return Ranking(present[0], order, tuple(i for i in order if not math.isfinite(first[i])))


def case_keys(n: int) -> list[str]:
    """Short labels of a study's cases in the study's order: C1, C2, ...

    Parameters
    ----------
    n : the number of cases
    """
    return [f"C{i + 1}" for i in range(n)]


def shown_cases(ranking: Ranking, designs: Sequence[str], most: int = 6) -> dict[int, str]:
    """The cases a figure of lines shows, each with its role: all of them for a small
    study, else the best, the second best, the median, the worst and the reference
    (the first case of a :data:`REFERENCE_DESIGNS` design).

    Parameters
    ----------
    ranking : the study's ranking
    designs : each case's design name, in the study's order
    most : the most cases shown

    Returns
    -------
    cases : case index -> its role ("best", "worst", "reference", ...), best first
    """
    order = [i for i in ranking.order if i not in ranking.unranked]
    if len(order) <= most:
        return {i: f"rank {r + 1}" for r, i in enumerate(order)}
    roles = {
        order[0]: "best",
        order[1]: "second best",
        order[len(order) // 2]: "median",
        order[-1]: "worst",
    }
    ref = next((i for i, d in enumerate(designs) if d in REFERENCE_DESIGNS), None)
    if ref is not None:
        roles[ref] = "reference" if ref not in roles else f"{roles[ref]}, reference"
    picked = sorted(roles, key=order.index)[:most]
    return {i: roles[i] for i in picked}
