"""The static analysis evaluated (§5.3): figures per section and the DIN EN 16432-2 check."""

from __future__ import annotations

import numpy as np

from ..static.stiffness import StiffnessResult
from ..track.assembly import TrackSystem
from ..track.critical_speed import critical_speeds
from .limits import DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE
from .summaries import SectionFigures, StaticSummary

__all__ = ["static_summary", "hanging_steps"]


def _middle_seats(system: TrackSystem, result: StiffnessResult):
    """(name, middle seat index, position in result) of each section with loaded seats."""
    lay = system.layout
    pos = {int(i): j for j, i in enumerate(result.seats)}
    out = []
    for s, name in enumerate(lay.section_names):
        idx = [i for i in np.flatnonzero(lay.in_design & (lay.section == s)) if int(i) in pos]
        if idx:
            mid = idx[len(idx) // 2]
            out.append((name, mid, pos[int(mid)]))
    return out


def _hanging_groups(hanging: np.ndarray) -> list[np.ndarray]:
    """Runs of adjacent hanging sleepers: positions into the loaded seats, per run."""
    idx = np.flatnonzero(hanging)
    return np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1) if idx.size else []


def hanging_steps(
    system: TrackSystem,
    result: StiffnessResult,
    limit: float = DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE,
) -> dict:
    """Deflection and stiffness step at the hanging sleepers, judged by DIN EN 16432-2.

    A group of adjacent hanging sleepers (a gap open under self-weight) is judged as
    a subsection of its own: its largest deflection against the deflection of each
    section beside it (at that section's middle seat, as the sections are judged
    against each other); the sections beside it are those of the seats just outside
    the group (the group's own where it reaches the design's ends).

    Parameters
    ----------
    system : assembled track
    result : the stiffness analysis (eq. 15) of it
    limit : largest deflection difference allowed [m]

    Returns
    -------
    figures : the largest deflection anywhere and, with hanging sleepers, the largest
        step and where, named as in
        :class:`~tracktransition.evaluation.summaries.StaticSummary` (mm, kN/mm, m)
    """
    lay = system.layout
    x, sec = lay.x[result.seats], lay.section[result.seats]
    defl, k = result.deflection, result.stiffness
    j = int(np.argmax(defl))
    out = {"max_deflection_mm": float(defl[j] * 1e3), "max_deflection_at_m": float(x[j])}
    mids = {lay.section[i]: pos for _, i, pos in _middle_seats(system, result)}
    best = None
    for g in _hanging_groups(result.base.unsupported[result.seats]):
        h = int(g[np.argmax(defl[g])])
        beside = {sec[i] for i in (g[0] - 1, g[-1] + 1) if 0 <= i < len(x)} or set(sec[g])
        for s in beside:
            step = abs(defl[h] - defl[mids[s]])
            if best is None or step > best[0]:
                best = (step, h, s)
    if best is None:
        return out
    step, h, s = best
    return out | {
        "hanging_deflection_step_mm": float(step * 1e3),
        "hanging_stiffness_step_kN_per_mm": float(abs(k[h] - k[mids[s]]) / 1e6),
        "hanging_step_at_m": float(x[h]),
        "hanging_step_against": lay.section_names[s],
        "din_en_16432_2_met_at_hanging_sleepers": bool(step <= limit + 1e-12),
    }


def static_summary(
    design_name: str,
    system: TrackSystem,
    result: StiffnessResult,
    limit: float = DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE,
    rail_mass: float | None = None,
) -> StaticSummary:
    """Key figures of the static analysis per section, with the DIN EN 16432-2 check.

    Deflection and stiffness at the middle seat of each section, the largest
    deflection difference of adjacent sections against DIN EN 16432-2, the gaps
    under self-weight, the largest deflection of any seat and the step at the
    hanging sleepers against DIN EN 16432-2 (:func:`hanging_steps`), and with a bridge
    deck or approach slab its largest deflection under self-weight and under the load.

    Parameters
    ----------
    design_name : for the record
    system : assembled track
    result : the stiffness analysis (eq. 15) of it
    limit : largest adjacent-section deflection difference allowed [m]
    rail_mass : the rail's mass per length [kg/m], for the critical speed of each
        section (:func:`~tracktransition.track.critical_speed.critical_speeds`); None:
        not computed

    Notes
    -----
    §5.3; the track stiffness is that of eq. (15).
    """
    lay = system.layout
    mids = _middle_seats(system, result)
    d = np.array([result.deflection[j] for _, _, j in mids])
    diff = np.abs(np.diff(d))
    j = int(np.argmax(diff)) if diff.size else 0
    names = [n for n, _, _ in mids]
    biggest = float(diff[j]) if diff.size else 0.0
    base = result.base
    m = lay.in_design
    speeds = None if rail_mass is None else critical_speeds(lay, system.rail_ei, rail_mass)
    vcr = {} if speeds is None else {n: 3.6 * float(speeds[i]) for n, i, _ in mids}
    return StaticSummary(
        design=design_name,
        load_kN=result.load / 1e3,
        sections=[
            SectionFigures(
                name=n,
                middle_seat=int(lay.number[i]),
                deflection_mm=float(result.deflection[k] * 1e3),
                track_stiffness_kN_per_mm=float(result.stiffness[k] / 1e6),
                critical_speed_kmh=vcr.get(n),
            )
            for n, i, k in mids
        ],
        max_adjacent_deflection_difference_mm=biggest * 1e3,
        max_difference_between=[names[j], names[j + 1]] if diff.size else [names[0], names[0]],
        din_en_16432_2_limit_mm=limit * 1e3,
        din_en_16432_2_met=bool(biggest <= limit + 1e-12),
        max_gap_mm=float(base.gap[m].max() * 1e3),
        unsupported_sleepers=int(base.unsupported[m].sum()),
        max_newton_iterations=int(result.newton_iterations.max()),
        min_critical_speed_kmh=min(vcr.values()) if vcr else None,
        **hanging_steps(system, result, limit),
        **_deck_figures(system, result),
    )


def _deck_figures(system: TrackSystem, result: StiffnessResult) -> dict:
    """The deck deflections of the summary [mm]; none without a deck."""
    if not system.deck_x or result.deck_deflection is None:
        return {}
    w0 = max(w.max() for w in system.deck_deflection(result.base.u))
    return {
        "deck_self_weight_deflection_mm": float(w0 * 1e3),
        "deck_load_deflection_mm": float(np.max(result.deck_deflection) * 1e3),
    }
