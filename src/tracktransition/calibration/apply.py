"""Write a calibration back into a design as ``subgrade`` components."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..model.design import Design
from ..track.components import SubgradeSupport
from ..track.layout import in_range, resolve_layout
from .identify import CalibrationError, CalibrationResult

__all__ = ["calibrated_design"]


def _runs(seats: np.ndarray, values: np.ndarray):
    """(first, last) positions of runs of consecutive seat numbers with equal values."""
    start = 0
    for k in range(1, len(seats) + 1):
        if k == len(seats) or seats[k] != seats[k - 1] + 1 or values[k] != values[start]:
            yield start, k - 1
            start = k


def calibrated_design(
    design: Design, result: CalibrationResult, significant_digits: int | None = None
) -> Design:
    """The design with the identified bedding moduli as ``subgrade`` components.

    One component per run of consecutive calibrated seats with equal modulus (all
    seats unless ``significant_digits`` rounds the moduli first), each reaching half
    way to the neighbouring seats but not beyond its section, appended after the
    existing components so that it wins over the section's subgrade and any bound
    layer (an under-ballast mat stays in series). Earlier ``subgrade`` components whose
    ballasted seats are all recalibrated are dropped.

    Parameters
    ----------
    design : the design that was calibrated
    result : its calibration
    significant_digits : round the moduli to this many digits before merging runs

    Raises
    ------
    CalibrationError
        When the result's seats do not lie where the design has them.
    """
    lay = resolve_layout(design)
    try:
        idx = lay.seat_indices(result.seats)
    except KeyError as exc:
        raise CalibrationError(f"result does not fit the design: {exc.args[0]}") from None
    if not np.allclose(lay.x[idx], result.x, atol=1e-6):
        raise CalibrationError("result does not fit the design: its seat positions differ")
    cal = result.calibrated & lay.has_ballast[idx]
    seats, idx = result.seats[cal], idx[cal]
    values = np.asarray(result.bedding_modulus, float)[cal]
    if significant_digits is not None:
        values = np.array([float(f"{v:.{significant_digits}g}") for v in values])
    new = []
    bounds = design.section_bounds
    for a, b in _runs(seats, values):
        ia, ib = idx[a], idx[b]
        lo, hi = bounds[lay.section[ia]][0], bounds[lay.section[ib]][1]
        start = 0.5 * (lay.x[ia - 1] + lay.x[ia]) if ia > 0 else lay.x[ia]
        end = 0.5 * (lay.x[ib] + lay.x[ib + 1]) if ib + 1 < lay.n else lay.x[ib]
        start, end = max(lo, start), min(hi, end)
        label = f"seat {seats[a]}" if a == b else f"seats {seats[a]}-{seats[b]}"
        new.append(
            SubgradeSupport(
                start=start,
                end=end,
                bedding_modulus=float(values[a]),
                name=f"calibrated subgrade, {label}",
            )
        )
    done = {int(s) for s in seats}
    keep = [
        c
        for c in design.components
        if not (isinstance(c, SubgradeSupport) and _covered(lay, c, done))
    ]
    text = f"subgrade calibrated from measured deflections (§3.4, {result.method})"
    return dataclasses.replace(
        design,
        components=keep + new,
        description=f"{design.description}; {text}" if design.description else text,
    )


def _covered(lay, c: SubgradeSupport, seats: set[int]) -> bool:
    m = in_range(lay.x, c.start, c.end) & lay.in_design & lay.has_ballast
    return {int(n) for n in lay.number[m]} <= seats
