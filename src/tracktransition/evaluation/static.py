"""The static analysis evaluated (§5.3): figures per section and the DIN EN 16432-2 check."""

from __future__ import annotations

import numpy as np

from ..static.stiffness import StiffnessResult
from ..track.assembly import TrackSystem
from ..track.critical_speed import critical_speed
from .limits import DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE
from .summaries import SectionFigures, StaticSummary

__all__ = ["static_summary"]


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
    under self-weight, and with a bridge deck or approach slab its largest deflection
    under self-weight and under the load.

    Parameters
    ----------
    design_name : for the record
    system : assembled track
    result : the stiffness analysis (eq. 15) of it
    limit : largest adjacent-section deflection difference allowed [m]
    rail_mass : the rail's mass per length [kg/m], for the critical speed of each
        section (:func:`~tracktransition.track.critical_speed.critical_speed`); None:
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
    vcr = (
        {}
        if rail_mass is None
        else {n: 3.6 * critical_speed(lay, i, system.rail_ei, rail_mass) for n, i, _ in mids}
    )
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
        **_deck_figures(system, result),
    )


def _deck_figures(system: TrackSystem, result: StiffnessResult) -> dict:
    """The deck deflections of the summary [mm]; none without a deck."""
    if not system.deck_x:
        return {}
    w0 = max(w.max() for w in system.deck_deflection(result.base.u))
    return {
        "deck_self_weight_deflection_mm": float(w0 * 1e3),
        "deck_load_deflection_mm": float(np.max(result.deck_deflection) * 1e3),
    }
