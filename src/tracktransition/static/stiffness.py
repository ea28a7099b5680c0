"""Static track stiffness per rail seat, eq. (15)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..track.assembly import TrackSystem
from .equilibrium import StaticState, loaded_equilibrium, self_weight_equilibrium

__all__ = ["StiffnessResult", "track_stiffness", "DEFAULT_POINT_LOAD"]

#: Wheel load of the passenger power car, Appendix 3-1 [N] (§5.3).
DEFAULT_POINT_LOAD = 95.6e3


@dataclass(frozen=True)
class StiffnessResult:
    """Elastic deflection and track stiffness with the load over each seat in turn."""

    load: float  #: point load [N]
    seats: np.ndarray  #: seat indices evaluated
    deflection: np.ndarray  #: s_F - s_0 at the loaded seat [m]
    stiffness: np.ndarray  #: F / (s_F - s_0) [N/m]
    base: StaticState  #: the self-weight state
    newton_iterations: np.ndarray  #: per load case [-]
    #: largest deflection of each bridge deck or approach slab under the load, per load
    #: case (load cases, decks) [m]; None without a deck
    deck_deflection: np.ndarray | None = None


def track_stiffness(
    system: TrackSystem,
    load: float = DEFAULT_POINT_LOAD,
    settlement: np.ndarray | None = None,
    seats: np.ndarray | None = None,
) -> StiffnessResult:
    """Static track stiffness k = F / (s_F - s_0) of eq. (15), load over each seat.

    Parameters
    ----------
    system : assembled track
    load : point load F [N]
    settlement : ballast settlement per seat [m]; none by default
    seats : seat indices to load; by default every seat of the design (no boundary)

    Notes
    -----
    Eq. (15); s_0 under self-weight, s_F under self-weight and F over the seat, both
    with Module I (§5.3).
    """
    if not load > 0:
        raise InputError("load: must be positive")
    cache: dict = {}
    base = self_weight_equilibrium(system, settlement, cache=cache)
    lay = system.layout
    idx = np.flatnonzero(lay.in_design) if seats is None else np.asarray(seats, int)
    defl = np.empty(len(idx))
    iters = np.empty(len(idx), int)
    deck = np.empty((len(idx), len(system.deck_x))) if system.deck_x else None
    for k, i in enumerate(idx):
        st = loaded_equilibrium(system, base, [(lay.x[i], load)], cache=cache)
        defl[k] = st.rail[i] - base.rail[i]
        iters[k] = st.iterations
        if deck is not None:
            deck[k] = [w.max() for w in system.deck_deflection(st.u - base.u)]
    return StiffnessResult(
        load=load,
        seats=idx,
        deflection=defl,
        stiffness=load / defl,
        base=base,
        newton_iterations=iters,
        deck_deflection=deck,
    )
