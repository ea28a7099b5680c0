"""The measurements of an assimilation: level surveys placed on a design's sleepers.

A survey table (:class:`~tracktransition.io.surveys.SurveyTable`, or the same arrays
made in code) becomes :class:`Surveys`: the traffic of each survey, and one observation
per measured sleeper and survey with its standard deviation. Settlement is measured
relative to a reference: the first survey (the default: a level survey measures
heights, and the first one is the zero of the others) or the as-built level. Against
the first survey an observation is s(N_k) - s(N_1) of the model, and the first
survey's rows must read zero.

A recording car's loaded longitudinal level (:mod:`.level`) can stand beside or in place
of the level survey: each such observation is the filtered loaded level at a measured
position (any position whose filter footprint lies inside the design, not only a
sleeper's), relative to the same reference, with the filter stated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..longterm.loop import settling_seats
from ..model.design import Design
from ..track.layout import resolve_layout
from ..units import AXLE_LOAD_TONNES
from .level import LEVEL_FILTERS, filter_names

__all__ = ["Surveys", "AssimilationError", "REFERENCES", "surveys_on", "DEFAULT_NOISE"]

#: What settlement is measured from: the first survey, or the as-built level.
REFERENCES = ("first-survey", "as-built")
#: Standard deviation of a level survey's reading when the file gives none [m]: a
#: digital level over a sleeper's length, some 0.5 mm (a stated choice, not a source).
DEFAULT_NOISE = 0.5e-3


class AssimilationError(InputError):
    """Measurements or options an assimilation cannot use (the message says which)."""


@dataclass(frozen=True)
class Surveys:
    """Level surveys on a design (k surveys, q observations).

    Attributes
    ----------
    traffic : traffic of each survey, increasing (k,) [axle loads]
    reference : "first-survey" or "as-built" (see the module text)
    survey : survey of each observation (q,) [-]
    seat : layout index of each observation's sleeper (q,) [-]
    value : measured settlement (q,) [m], relative to the reference
    sigma : its standard deviation (q,) [m]
    line : the file's line of each observation (q,) (0: not from a file) [-]
    dates : the date of each survey (ISO text), or None
    origin : where the surveys came from (a file name)
    level_filter : the filter of the level observations (:data:`.level.LEVEL_FILTERS`),
        or None without any
    is_level : which observations are a recording car's filtered level (q,), or None
        (level surveys only)
    x : the measured position of each observation (q,) [m], or None (at ``seat``); a
        level observation's ``seat`` is the sleeper nearest to it
    """

    traffic: np.ndarray
    reference: str
    survey: np.ndarray
    seat: np.ndarray
    value: np.ndarray
    sigma: np.ndarray
    line: np.ndarray
    dates: tuple[str, ...] | None = None
    origin: str = ""
    level_filter: str | None = None
    is_level: np.ndarray | None = None
    x: np.ndarray | None = None

    @property
    def has_level(self) -> bool:
        """Whether any observation is a recording car's filtered level."""
        return self.is_level is not None and bool(self.is_level.any())

    @property
    def mgt(self) -> np.ndarray:
        """Traffic of each survey [MGT]."""
        return self.traffic * AXLE_LOAD_TONNES / 1e6

    @property
    def observed(self) -> np.ndarray:
        """Which observations carry information (not those of the reference survey)."""
        if self.reference == "first-survey":
            return self.survey > 0
        return np.ones(self.survey.size, bool)


def _where(origin: str, line: int) -> str:
    return f"{origin}, line {line}" if origin and line else origin or "surveys"


def _seats(design: Design, by: str, position: np.ndarray, origin: str, lines) -> np.ndarray:
    """Layout indices of the measured positions, a position off the design named."""
    lay = resolve_layout(design)
    xs, first = lay.x[lay.in_design], int(np.flatnonzero(lay.in_design)[0])
    numbers = lay.number[lay.in_design]
    out = np.empty(len(position), np.int64)
    for k, v in enumerate(position):
        if by == "seat":
            j = int(v) - int(numbers[0])
            if not 0 <= j < len(numbers):
                raise AssimilationError(
                    f"{_where(origin, lines[k])}: column 'seat': {int(v)} is not a rail seat of "
                    f"the design (seats {numbers[0]}..{numbers[-1]})"
                )
        else:
            j = int(np.argmin(np.abs(xs - v)))
            if abs(xs[j] - v) > 0.01:
                raise AssimilationError(
                    f"{_where(origin, lines[k])}: column 'x_m': no rail seat of the design "
                    f"[{xs[0]:g}, {xs[-1]:g}] m at {v:g} m (nearest: seat {numbers[j]} at "
                    f"{xs[j]:g} m)"
                )
        out[k] = first + j
    return out


def surveys_on(
    design: Design,
    by: str,
    position,
    traffic,
    settlement,
    sigma=None,
    *,
    reference: str = "first-survey",
    noise: float = DEFAULT_NOISE,
    line=None,
    dates=None,
    origin: str = "",
    free_scalars: int = 0,
    level=None,
    level_filter: str | None = None,
) -> Surveys:
    """Survey rows placed on a design's sleepers, checked.

    Parameters
    ----------
    design : the as-built design
    by : "seat" (``position`` are seat numbers) or "x" (positions [m])
    position, traffic, settlement : one entry per row: the seat number or position
        [m], the traffic [axle loads] and the measured settlement [m], rows in survey
        order (a survey is a run of rows with one traffic)
    sigma : standard deviation of each row [m] (NaN: ``noise``); None: ``noise``
    reference : "first-survey" or "as-built" (see the module text)
    noise : standard deviation of a row without its own [m]
    line : the file's line of each row, for messages
    dates : the date of each row (ISO text), or None
    origin : the file, for messages
    free_scalars : parameters freed besides gamma, for the count of data: the law's,
        and one per section whose subgrade modulus is freed
    level : a recording car's loaded level of each row [m], positive down, relative to
        the reference as ``settlement`` is, NaN in the rows of a level survey (whose
        ``settlement`` is then NaN in the level's rows); None: level surveys only
    level_filter : the level's filter, of :data:`.level.LEVEL_FILTERS` (``chord``,
        ``d1``)

    Raises
    ------
    AssimilationError
        Naming the row and column: a position off the design, a sleeper measured twice
        in one survey, a traffic that goes back, a survey before any traffic, a first
        survey that does not read zero against itself, a ballasted sleeper that does not
        settle, too few surveys or points for what is freed.
    """
    pos = np.asarray(position)
    t = np.asarray(traffic, float)
    s = np.asarray(settlement, float)
    n = len(pos)
    lines = np.zeros(n, np.int64) if line is None else np.asarray(line, np.int64)
    sd = np.full(n, noise) if sigma is None else np.asarray(sigma, float).copy()
    if reference not in REFERENCES:
        raise AssimilationError(f"reference: one of {', '.join(REFERENCES)}, not {reference!r}")
    if not (math.isfinite(noise) and noise > 0):
        raise AssimilationError(f"noise: must be a positive standard deviation, not {noise!r}")
    if n == 0:
        raise AssimilationError(f"{origin or 'surveys'}: no measurements")
    col = "traffic_mgt" if dates is None else "date"
    is_level = None
    if level is not None:
        is_level, s = _level_rows(s, np.asarray(level, float), level_filter, origin, lines)
    for name, a in (("settlement_mm", s), (col, t)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise AssimilationError(
                f"{_where(origin, lines[bad[0]])}: column '{name}': not a number"
            )
    _check_order(t, col, origin, lines)
    sd[~np.isfinite(sd)] = noise
    traffics, survey = np.unique(t, return_inverse=True)
    if is_level is None:
        seat = _seats(design, by, pos, origin, lines)
        _check_duplicates(survey, seat, t, origin, lines, by)
        _check_settling(design, seat, origin, lines, by)
        _check_reference(reference, traffics, survey, s, origin, lines)
        extra: dict = {}
    else:
        seat, x = _level_seats(design, by, pos, is_level, str(level_filter), origin, lines)
        lv = is_level
        _check_duplicates(survey[~lv], seat[~lv], t[~lv], origin, lines[~lv], by)
        _check_duplicates(survey[lv], x[lv], t[lv], origin, lines[lv], by, "position")
        if (~lv).any():
            _check_settling(design, seat[~lv], origin, lines[~lv], by)
        _check_reference(reference, traffics, survey, s, origin, lines, is_level)
        extra = {"level_filter": level_filter, "is_level": is_level, "x": x}
    out = Surveys(
        traffics,
        reference,
        survey.astype(np.int64),
        seat,
        s,
        sd,
        lines,
        _survey_dates(dates, survey, len(traffics)),
        origin,
        **extra,
    )
    _check_count(out, free_scalars)
    return out


def _check_order(t: np.ndarray, col: str, origin: str, lines) -> None:
    """A traffic that goes back, or a survey before any traffic, named."""
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        k = back[0] + 1
        raise AssimilationError(
            f"{_where(origin, lines[k])}: column '{col}': comes after a "
            "later survey: give the surveys in order of traffic"
        )
    if t[0] < 0:
        raise AssimilationError(
            f"{_where(origin, lines[0])}: column '{col}': a survey before any traffic"
        )


def _check_duplicates(survey, key, t, origin, lines, by, what: str = "sleeper") -> None:
    """A sleeper (or a level's position) measured twice in one survey, named."""
    if key.size == 0:
        return
    order = np.lexsort((key, survey))
    same = (np.diff(survey[order]) == 0) & (np.diff(key[order]) == 0)
    dup = np.flatnonzero(same)
    if dup.size:
        a, b = order[dup[0]], order[dup[0] + 1]
        a, b = min(a, b), max(a, b)
        raise AssimilationError(
            f"{_where(origin, lines[b])}: column '{'seat' if by == 'seat' else 'x_m'}': the "
            f"{what} of line {lines[a]} again in the same survey (duplicate traffic "
            f"{t[b] * AXLE_LOAD_TONNES / 1e6:g} MGT)"
        )


def _level_rows(settlement, level, level_filter, origin, lines):
    """Which rows are a recording car's level, and every row's value [m], checked."""
    has_s, has_l = np.isfinite(settlement), np.isfinite(level)
    both = np.flatnonzero(has_s & has_l)
    if both.size:
        raise AssimilationError(
            f"{_where(origin, lines[both[0]])}: columns 'settlement_mm' and 'level_mm': one "
            "measurement per row, a level survey's settlement or a recording car's level, "
            "not both (give each in a row of its own)"
        )
    none = np.flatnonzero(~has_s & ~has_l)
    if none.size:
        raise AssimilationError(
            f"{_where(origin, lines[none[0]])}: column 'settlement_mm' or 'level_mm': "
            "neither is a number"
        )
    if has_l.any():
        if level_filter is None:
            raise AssimilationError(
                f"{_where(origin, lines[np.flatnonzero(has_l)[0]])}: column 'level_mm': the "
                "loaded longitudinal level of a recording car needs its filter or chord "
                f"to compare with the model: state it ({filter_names()})"
            )
        if level_filter not in LEVEL_FILTERS:
            raise AssimilationError(
                f"level_filter: {level_filter!r} is not a filter of the level; one of "
                f"{filter_names()}"
            )
    return has_l, np.where(has_l, level, settlement)


def _level_seats(design, by, position, is_level, name, origin, lines):
    """The sleeper and position of each row: a settlement's snapped to its sleeper, a
    level's where it was measured, its filter's footprint inside the design."""
    lay = resolve_layout(design)
    xs = lay.x[lay.in_design]
    first = int(np.flatnonzero(lay.in_design)[0])
    seat = np.empty(len(position), np.int64)
    x = np.empty(len(position))
    lv = np.asarray(is_level, bool)
    if (~lv).any():
        seat[~lv] = _seats(design, by, position[~lv], origin, lines[~lv])
        x[~lv] = lay.x[seat[~lv]]
    if not lv.any():
        return seat, x
    f = LEVEL_FILTERS[name]
    try:
        f.apply(xs, np.zeros_like(xs))
    except InputError as exc:
        raise AssimilationError(f"{origin or 'surveys'}: column 'level_mm': {exc}") from None
    rows = np.flatnonzero(lv)
    if by == "seat":
        seat[rows] = _seats(design, by, position[rows], origin, lines[rows])
        x[rows] = lay.x[seat[rows]]
    else:
        x[rows] = np.asarray(position, float)[rows]
    lo, hi = xs[0] + f.behind, xs[-1] - f.ahead
    out = rows[(x[rows] < lo - 1e-9) | (x[rows] > hi + 1e-9)]
    if out.size:
        k = out[0]
        raise AssimilationError(
            f"{_where(origin, lines[k])}: column '{'seat' if by == 'seat' else 'x_m'}': the "
            f"level at {x[k]:g} m is filtered by {f.title} over {x[k] - f.behind:g} to "
            f"{x[k] + f.ahead:g} m, beyond the design's seats [{xs[0]:g}, {xs[-1]:g}] m: "
            f"give levels from {lo:g} to {hi:g} m"
        )
    seat[rows] = first + np.abs(xs[None, :] - x[rows, None]).argmin(axis=1)
    return seat, x


def _survey_dates(dates, survey, k: int):
    if dates is None:
        return None
    out = [""] * k
    for d, i in zip(dates, survey):
        out[i] = out[i] or d
    return tuple(out)


def _check_settling(design: Design, seat: np.ndarray, origin: str, lines, by: str) -> None:
    lay = resolve_layout(design)
    settles = set(settling_seats(lay).tolist())
    for k, i in enumerate(seat):
        if lay.has_ballast[i] and int(i) not in settles:
            raise AssimilationError(
                f"{_where(origin, lines[k])}: column '{'seat' if by == 'seat' else 'x_m'}': "
                f"seat {lay.number[i]} has glued ballast that does not settle in the model"
            )
    if not any(int(i) in settles for i in seat):
        raise AssimilationError(
            f"{origin or 'surveys'}: no measured sleeper has ballast that "
            "settles: there is no gamma to learn"
        )


def _check_reference(reference, traffics, survey, s, origin, lines, is_level=None) -> None:
    if reference == "first-survey":
        if len(traffics) < 2:
            raise AssimilationError(
                f"{origin or 'surveys'}: one survey only: against the first survey (the "
                "reference) a second one is needed; give --reference as-built if the "
                "settlement is measured from the as-built level"
            )
        first = np.flatnonzero((survey == 0) & (np.abs(s) > 1e-9))
        if first.size:
            col = "level_mm" if is_level is not None and is_level[first[0]] else "settlement_mm"
            raise AssimilationError(
                f"{_where(origin, lines[first[0]])}: column '{col}': the first survey "
                "is the reference and reads 0 against itself; give --reference as-built if "
                "the settlement is measured from the as-built level"
            )
    elif traffics[0] <= 0:
        raise AssimilationError(
            f"{_where(origin, lines[0])}: a survey at traffic 0 is the as-built level itself, "
            "not a measurement of settlement: leave it out, or measure from it "
            "(--reference first-survey)"
        )


def _check_count(s: Surveys, free_scalars: int) -> None:
    n = int(s.observed.sum())
    need = 1 + free_scalars
    if n < need:
        raise AssimilationError(
            f"{s.origin or 'surveys'}: {n} measured point(s) beyond the reference, too few "
            f"for what is freed (gamma and {free_scalars} further parameter(s): the freed "
            f"law parameters and one subgrade modulus per freed section; at least {need})"
        )
