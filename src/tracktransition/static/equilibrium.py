"""Module I: static equilibrium under self-weight, wheel or point loads, and settlement.

Module III hands a ballast settlement per sleeper to :func:`self_weight_equilibrium`,
which returns the unloaded geometry (rail and sleeper levels) and the under-sleeper
gap of every sleeper: the settlement lowers the ballast surface, so it opens the
sleeper-ballast contact of eq. (2) by that amount until the self-weight of rail and
sleeper closes it again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..track.assembly import TrackSystem
from .newton import StaticConvergenceError, internal_forces, solve_static

__all__ = ["StaticState", "self_weight_equilibrium", "loaded_equilibrium", "support_gap"]


@dataclass(frozen=True)
class StaticState:
    """A static equilibrium of the track (arrays per seat unless said otherwise)."""

    u: np.ndarray  #: all DoFs [m, rad]
    gap_input: np.ndarray  #: support offset delta of eq. (2) in the force law [m]
    rail: np.ndarray  #: main-rail deflection above each seat [m]
    sleeper: np.ndarray  #: sleeper deflection [m]
    ballast: np.ndarray  #: ballast-mass deflection (0 where none) [m]
    gap: np.ndarray  #: open gap between sleeper and support [m]
    contact_force: np.ndarray  #: sleeper-support force, compression + [N]
    pad_force: np.ndarray  #: rail pad force, compression + [N]
    fastening_force: np.ndarray  #: auxiliary-rail fastening forces [N]
    iterations: int  #: Newton iterations [-]

    @property
    def unsupported(self) -> np.ndarray:
        """True where the sleeper hangs (gap open) [-]."""
        return self.gap > 1e-9


def support_gap(system: TrackSystem, settlement: np.ndarray | None) -> np.ndarray:
    """delta_sb per seat from the ballast settlement alone [m] (no prescribed gaps).

    Parameters
    ----------
    system : assembled track
    settlement : ballast settlement per seat, boundary seats included [m]; None: none

    Raises
    ------
    InputError
        For a settlement of the wrong length or with non-finite values.

    Notes
    -----
    The support offset delta_sb of the sleeper-ballast contact, eq. (2).
    """
    gap = np.zeros(system.layout.n)
    if settlement is not None:
        s = np.asarray(settlement, float)
        if s.shape != gap.shape:
            raise InputError(
                f"settlement: expected {gap.size} values (one per rail seat, "
                f"boundary seats included), got {s.size}"
            )
        if not np.all(np.isfinite(s)):
            raise InputError("settlement: contains non-finite values")
        gap = gap + s
    return gap


def _open_gap(system: TrackSystem, u: np.ndarray, delta: np.ndarray) -> np.ndarray:
    b = system.elements.c_b  # the ballast mass, a deck node or the ground (-1)
    ballast = np.where(b >= 0, u[np.maximum(b, 0)], 0.0)
    return np.maximum(0.0, delta - (u[system.sleeper_dof] - ballast))


def _with_prescribed_gaps(system: TrackSystem, delta: np.ndarray, cache, max_iter: int = 20):
    """Self-weight state in which the design's prescribed gaps are open as given.

    A prescribed gap (eq. 2: the gap under self-weight) is the opening left between
    sleeper and support once the track has settled under its own weight. The
    hanging sleeper sags, so the support must lie lower by the gap plus that sag:
    delta is raised at those seats until the open gaps equal the prescribed ones.
    """
    target = system.layout.initial_gap
    where = target > 0
    res = solve_static(system, system.f_gravity, delta, cache=cache)
    if not where.any():
        return res, delta
    d = delta.copy()
    for _ in range(max_iter):
        err = target[where] - _open_gap(system, res.u, d)[where]
        if np.abs(err).max() < 1e-10:
            return res, d
        d[where] += err
        res = solve_static(system, system.f_gravity, d, u0=res.u, cache=cache)
    raise StaticConvergenceError(
        "static equilibrium: the prescribed gaps could not be opened "
        f"as given within {max_iter} iterations"
    )


def _state(system: TrackSystem, u: np.ndarray, gap: np.ndarray, iterations: int) -> StaticState:
    st = internal_forces(system, u, gap)
    b = system.elements.c_b  # the ballast mass, a deck node or the ground (-1)
    ballast = np.where(b >= 0, u[np.maximum(b, 0)], 0.0)
    rail = u[system.seat_rail_dof]
    sleeper = u[system.sleeper_dof]
    open_gap = np.maximum(0.0, gap - (sleeper - ballast))
    pad = system.layout.pad_k * (rail - sleeper)
    return StaticState(
        u=u,
        gap_input=gap,
        rail=rail,
        sleeper=sleeper,
        ballast=ballast,
        gap=open_gap,
        contact_force=st.contact_force,
        pad_force=pad,
        fastening_force=st.fastening_force,
        iterations=iterations,
    )


def self_weight_equilibrium(
    system: TrackSystem, settlement: np.ndarray | None = None, cache: dict | None = None
) -> StaticState:
    """Equilibrium under self-weight with the given ballast settlement per seat [m].

    The design's prescribed gaps are open by their size in this state; settlement
    lowers the ballast surface further.

    Parameters
    ----------
    system : assembled track
    settlement : ballast settlement per seat, boundary seats included [m]; None: none
    cache : optional dict reused across calls for factorisations by contact state

    Raises
    ------
    StaticConvergenceError
        When the equilibrium, or the prescribed gaps, cannot be found.
    """
    res, gap = _with_prescribed_gaps(system, support_gap(system, settlement), cache)
    return _state(system, res.u, gap, res.iterations)


def loaded_equilibrium(
    system: TrackSystem,
    base: StaticState,
    loads: list[tuple[float, float]],
    cache: dict | None = None,
) -> StaticState:
    """Equilibrium under self-weight plus vertical point loads on the main rail.

    Starts from ``base`` (the self-weight state) with the same gaps.

    Parameters
    ----------
    system : assembled track
    base : the self-weight state
    loads : point loads as (x [m], force [N]) pairs, force downwards positive
    cache : optional dict reused across calls for factorisations by contact state

    Raises
    ------
    StaticConvergenceError
        When the equilibrium cannot be found.
    """
    f = system.f_gravity.copy()
    for x, p in loads:
        f += system.rail_load(x, p)
    res = solve_static(system, f, base.gap_input, u0=base.u, cache=cache)
    return _state(system, res.u, base.gap_input, res.iterations)
