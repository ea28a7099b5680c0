"""The Varandas settlement law (eqs. 12-13) behind the settlement-law contract.

One load histogram per settling sleeper (:class:`~.laws.LoadHistogram`); gamma by the
support's bedding modulus (Table 4-3: stiff / normal / soft), times the sleeper's
factor (glued ballast). Increments for k repetitions of a block come in closed form
(:class:`~.laws.BlockIncrements`).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field
from pydantic.dataclasses import dataclass

from ..model.design import CONFIG, SETTLEMENT_LAWS
from ..units import Quantity
from .contract import SettlementLaw
from .laws import BlockIncrements, LoadHistogram, VarandasParameters

__all__ = ["VarandasLaw"]

_Positive = Annotated[float, Field(gt=0)]


@SETTLEMENT_LAWS.register
@dataclass(frozen=True, config=CONFIG)
class VarandasLaw(SettlementLaw):
    """Varandas law with the parameters of Table 4-3, gamma graded by the support.

    n0 defaults to 1e6, not the 1e5 of Table 4-3: with 1e5 the chapter 6 benchmark
    settles far more than the dissertation reports, with 1e6 (the value of the paper
    that applies the law to transitions, Varandas, Holscher & Silva 2014) it comes
    close; docs/validation.md shows both.

    Attributes
    ----------
    law : the tag, ``"varandas"``
    f0 : reference load amplitude [N]
    n0 : reference number of cycles [-]
    alpha, beta : exponents [-]
    gamma_stiff, gamma_normal, gamma_soft : settlement after n0 cycles at f0 on stiff
        (bound layer, bridge, culvert), normal and soft support [m]
    stiff_bedding : bedding modulus below the ballast from which the support counts
        as stiff [N/m^3]
    soft_bedding : bedding modulus below the ballast below which the support counts
        as soft [N/m^3]

    Notes
    -----
    Eqs. (12)-(13) and Table 4-3 of the dissertation.

    References
    ----------
    Varandas, Holscher & Silva (2014), for the default of n0.
    """

    law: Literal["varandas"] = "varandas"
    f0: Annotated[Quantity("N", "kN"), Field(gt=0)] = 50e3
    n0: _Positive = 1e6
    alpha: _Positive = 0.6
    beta: _Positive = 0.82
    gamma_stiff: Annotated[Quantity("m", "mm"), Field(gt=0)] = 5e-3
    gamma_normal: Annotated[Quantity("m", "mm"), Field(gt=0)] = 10e-3
    gamma_soft: Annotated[Quantity("m", "mm"), Field(gt=0)] = 15e-3
    stiff_bedding: Annotated[Quantity("N/m^3", "N/mm^3"), Field(gt=0)] = 0.15e9
    soft_bedding: Annotated[Quantity("N/m^3", "N/mm^3"), Field(gt=0)] = 0.1e9 - 1.0

    def gamma(self, bedding: np.ndarray, factor: np.ndarray) -> np.ndarray:
        """gamma per sleeper from its support (Table 4-3), times its factor [m].

        Parameters
        ----------
        bedding : bedding modulus below the ballast of each settling sleeper [N/m^3]
        factor : factor on each sleeper's settlement (glued ballast) [-]
        """
        g = np.where(
            bedding >= self.stiff_bedding,
            self.gamma_stiff,
            np.where(bedding < self.soft_bedding, self.gamma_soft, self.gamma_normal),
        )
        return g * factor

    def parameters(self, gamma: float) -> VarandasParameters:
        """The parameters of eqs. (12)-(13) for one sleeper.

        Parameters
        ----------
        gamma : the sleeper's gamma [m]
        """
        return VarandasParameters(
            gamma=float(gamma), f0=self.f0, n0=self.n0, alpha=self.alpha, beta=self.beta
        )

    def start(self, bedding, factor) -> list[LoadHistogram]:
        """One empty load histogram per settling sleeper.

        Parameters
        ----------
        bedding : bedding modulus below the ballast of each settling sleeper [N/m^3]
        factor : factor on each sleeper's settlement (glued ballast) [-]
        """
        return [LoadHistogram(self.parameters(g)) for g in self.gamma(bedding, factor)]

    def block(self, state, loads) -> BlockIncrements:
        """Closed-form increments for repetitions of one block of loads.

        Parameters
        ----------
        state : the sleepers' load histograms, left unchanged
        loads : ``loads[j]`` are the load amplitudes of sleeper j in one block [N]
        """
        return BlockIncrements(state, loads)

    def add(self, state, loads, k) -> None:
        """Add k repetitions of the block to each sleeper's histogram (in place).

        Parameters
        ----------
        state : the sleepers' load histograms
        loads : ``loads[j]`` are the load amplitudes of sleeper j in one block [N]
        k : number of repetitions [-]
        """
        for h, ld in zip(state, loads):
            h.add(ld, k)

    def to_arrays(self, state) -> dict[str, np.ndarray]:
        """The histograms as flat arrays: ``levels``, ``counts`` and per-sleeper ``offsets``.

        Parameters
        ----------
        state : the sleepers' load histograms
        """
        levels = [h.levels for h in state]
        return {
            "levels": np.concatenate(levels) if levels else np.zeros(0),
            "counts": np.concatenate([h.counts for h in state]) if levels else np.zeros(0),
            "offsets": np.cumsum([0] + [len(x) for x in levels]),
        }

    def from_arrays(self, arrays, bedding, factor) -> list[LoadHistogram]:
        """The histograms back from :meth:`to_arrays` for the same sleepers.

        Parameters
        ----------
        arrays : ``levels`` [N], ``counts`` [-] and ``offsets`` [-] of :meth:`to_arrays`
        bedding : bedding modulus below the ballast of each settling sleeper [N/m^3]
        factor : factor on each sleeper's settlement (glued ballast) [-]

        Raises
        ------
        ValueError
            When the arrays hold another number of sleepers.
        """
        state = self.start(bedding, factor)
        offs = arrays["offsets"]
        if len(offs) != len(state) + 1:
            raise ValueError("the load histories do not match this track")
        for i, h in enumerate(state):
            h.levels = np.asarray(arrays["levels"][offs[i] : offs[i + 1]], float).copy()
            h.counts = np.asarray(arrays["counts"][offs[i] : offs[i + 1]], float).copy()
        return state
