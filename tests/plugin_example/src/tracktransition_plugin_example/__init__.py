"""An example plug-in: a settlement law and a component type, each one class.

Neither is registered here: tracktransition registers them from the entry points of
this package's ``pyproject.toml`` when it is imported.
"""

from typing import Literal

import numpy as np
from pydantic.dataclasses import dataclass

from tracktransition.model.design import CONFIG, Component, PositiveStiffness
from tracktransition.settlement import SettlementLaw
from tracktransition.units import Quantity


class _Linear:
    """Increments linear in the repetitions: k times the settlement of one block."""

    def __init__(self, per_block):
        self.per_block = per_block

    def increments(self, k):
        return k * self.per_block


@dataclass(frozen=True, config=CONFIG)
class LinearExampleLaw(SettlementLaw):
    """Settlement linear in the cycles: ``rate`` per cycle of amplitude ``f0`` [m]."""

    law: Literal["linear_example"] = "linear_example"
    rate: Quantity("m", "mm") = 1e-8
    f0: Quantity("N", "kN") = 50e3

    def start(self, bedding, factor):
        return {"settlement": np.zeros(len(bedding)), "factor": np.asarray(factor, float)}

    def _per_block(self, state, loads):
        return self.rate * state["factor"] * np.array([np.sum(ld) / self.f0 for ld in loads])

    def block(self, state, loads):
        return _Linear(self._per_block(state, loads))

    def add(self, state, loads, k):
        state["settlement"] += k * self._per_block(state, loads)

    def to_arrays(self, state):
        return dict(state)

    def from_arrays(self, arrays, bedding, factor):
        return {"settlement": np.array(arrays["settlement"]), "factor": np.asarray(factor, float)}


@dataclass(frozen=True, config=CONFIG)
class SeatSpringExample(Component):
    """A uniform extra spring in parallel with the rail pads over a range."""

    stiffness: PositiveStiffness
    type: Literal["seat_spring_example"] = "seat_spring_example"
    name: str = "extra rail-seat spring"

    def apply(self, seats, mask):
        seats.pad_k[mask] += self.stiffness
