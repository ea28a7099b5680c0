"""The wheel-rail force of a train run: dynamic factor, dynamic loss factor, coefficient
of variation (§5.4, §6.6) and where the extremes occur."""

from __future__ import annotations

import numpy as np

from ..dynamics.run import PassResult
from .summaries import PassSummary

__all__ = ["pass_summary", "dynamic_factor_percent"]


def dynamic_factor_percent(force: np.ndarray, static_wheel_load: float) -> float:
    """Largest force above the static wheel load [%]: "2.6 %" is 1.026 times it.

    Parameters
    ----------
    force : wheel-rail forces [N]
    static_wheel_load : static wheel load [N]
    """
    return float(100 * (np.max(force) / static_wheel_load - 1))


def pass_summary(r: PassResult) -> PassSummary:
    """Key figures of a run over the forces where a wheel is on the design track.

    Parameters
    ----------
    r : the histories of one train run

    Notes
    -----
    Dynamic factor and loss factor as in §5.4 (the extremes against the static wheel
    load), CV = standard deviation / mean over every wheel and step (§6.6, Table 6-9).
    """
    f = r.force[r.evaluated]
    w = r.static_wheel_load
    imax = np.unravel_index(np.argmax(np.where(r.evaluated, r.force, -np.inf)), r.force.shape)
    imin = np.unravel_index(np.argmin(np.where(r.evaluated, r.force, np.inf)), r.force.shape)
    return PassSummary(
        case=r.case,
        algorithm=r.algorithm,
        time_step_s=r.time_step,
        static_wheel_load_kN=w / 1e3,
        max_wrc_force_kN=float(f.max() / 1e3),
        min_wrc_force_kN=float(f.min() / 1e3),
        dynamic_factor_percent=dynamic_factor_percent(f, w),
        dynamic_loss_factor_percent=float(100 * (1 - f.min() / w)),
        cv_percent=float(100 * f.std() / f.mean()),
        mean_wrc_force_kN=float(f.mean() / 1e3),
        max_wrc_force_at_m=float(r.wheel_x[imax]),
        max_wheelset=int(imax[1]) + 1,
        min_wrc_force_at_m=float(r.wheel_x[imin]),
        min_wheelset=int(imin[1]) + 1,
        **_contact_lost(r),
    )


def _contact_lost(r: PassResult) -> dict:
    """How long and where a wheel was off the rail (force 0) on the design track."""
    off = r.evaluated & (r.force <= 0.0)
    if not off.any():
        return {}
    x = r.wheel_x[off]
    return {
        "contact_lost_ms": float(off.any(axis=1).sum() * r.time_step * 1e3),
        "contact_lost_from_m": float(x.min()),
        "contact_lost_to_m": float(x.max()),
    }
