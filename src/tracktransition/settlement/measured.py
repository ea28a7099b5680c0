"""A settlement test: curves of settlement against load cycles under a load sequence (§4.2).

A test applies phases of load cycles to one (half) sleeper, each phase a number of
cycles at one amplitude of the sleeper-ballast force; Demharter's laboratory test is
0.5 million cycles at 0.2 N/mm^2 and then 0.3 million at 0.3 N/mm^2 on 2826 cm^2, or
56.5 kN and 84.8 kN. Its curves are the settlement measured after given numbers of
cycles (counted from the start of the test), one curve per repetition.

:func:`law_settlement` is the forward model of a fit: it runs any registered settlement
law through the contract the long-term loop uses (``start``, ``block``, ``add``), so
that a fitted law is the law of the long-term runs, not a copy of its formula.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .contract import SettlementLaw

__all__ = [
    "LoadPhase",
    "SettlementCurve",
    "SettlementTest",
    "law_settlement",
    "TEST_BEDDING",
    "DEMHARTER_PHASES",
]

#: Bedding modulus below the ballast of a test that names none: normal support (the
#: chapter 5 and 6 open track), so that a law graded by the support takes its normal
#: parameters [N/m^3].
TEST_BEDDING = 0.1e9


@dataclass(frozen=True)
class LoadPhase:
    """Cycles of one amplitude of the sleeper-ballast force.

    Parameters
    ----------
    cycles : number of load cycles of the phase [-]
    force : load amplitude on the ballast below the (half) sleeper [N]

    Raises
    ------
    InputError
        For cycles or a force that is not a positive finite number.
    """

    cycles: float
    force: float

    def __post_init__(self):
        for name in ("cycles", "force"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"{name}: must be a positive number, not {v!r}")


#: Demharter's test (§4.2): 0.5 million cycles at 0.2 N/mm^2, then 0.3 million at
#: 0.3 N/mm^2, on 2826 cm^2 (half a B70 sleeper).
DEMHARTER_PHASES = (LoadPhase(5e5, 0.2e6 * 0.2826), LoadPhase(3e5, 0.3e6 * 0.2826))


@dataclass(frozen=True)
class SettlementCurve:
    """One measured curve: settlement after given numbers of cycles.

    Parameters
    ----------
    name : the curve's name (a repetition of the test)
    cycles : cycles since the start of the test, increasing, >= 0 [-]
    settlement : settlement after those cycles, positive down [m]
    source : where the curve came from, for messages (e.g. "column 'rep 1 [mm]'")

    Raises
    ------
    InputError
        Arrays of different lengths, no point, a value that is not finite, or cycles
        that do not increase.
    """

    name: str
    cycles: np.ndarray
    settlement: np.ndarray
    source: str = ""

    def __post_init__(self):
        n = np.asarray(self.cycles, float)
        s = np.asarray(self.settlement, float)
        object.__setattr__(self, "cycles", n)
        object.__setattr__(self, "settlement", s)
        where = self.source or f"curve '{self.name}'"
        if n.ndim != 1 or n.shape != s.shape or n.size == 0:
            raise InputError(f"{where}: cycles and settlement need the same number of points")
        if not (np.all(np.isfinite(n)) and np.all(np.isfinite(s))):
            raise InputError(f"{where}: cycles and settlement must be finite numbers")
        if n[0] < 0 or np.any(np.diff(n) <= 0):
            raise InputError(f"{where}: cycles must be >= 0 and increase from point to point")


@dataclass(frozen=True)
class SettlementTest:
    """A settlement test: its load sequence and its measured curves.

    Parameters
    ----------
    name : the test's name
    phases : the load sequence, in order
    curves : one curve per repetition
    bedding : bedding modulus below the ballast, for a law graded by the support
        [N/m^3]
    description : a line on the test

    Raises
    ------
    InputError
        No phase, no curve, two curves of one name, or a curve measured beyond the
        end of the load sequence.
    """

    name: str
    phases: tuple[LoadPhase, ...]
    curves: tuple[SettlementCurve, ...]
    bedding: float = TEST_BEDDING
    description: str = field(default="", compare=False)

    def __post_init__(self):
        object.__setattr__(self, "phases", tuple(self.phases))
        object.__setattr__(self, "curves", tuple(self.curves))
        if not self.phases:
            raise InputError("phases: a test needs at least one load phase")
        if not self.curves:
            raise InputError("curves: a test needs at least one measured curve")
        names = [c.name for c in self.curves]
        if len(set(names)) != len(names):
            raise InputError(f"curves: two curves share a name ({', '.join(names)})")
        if not (np.isfinite(self.bedding) and self.bedding > 0):
            raise InputError("bedding: must be a positive number")
        total = self.total_cycles
        for c in self.curves:
            if c.cycles[-1] > total:
                raise InputError(
                    f"{c.source or f'curve {c.name!r}'}: measured at {c.cycles[-1]:,.0f} "
                    f"cycles, beyond the load sequence's {total:,.0f}"
                )

    @property
    def total_cycles(self) -> float:
        """Cycles of the whole load sequence [-]."""
        return float(sum(p.cycles for p in self.phases))

    @property
    def phase_ends(self) -> np.ndarray:
        """Cycles at the end of each phase, counted from the start of the test [-]."""
        return np.cumsum([p.cycles for p in self.phases])


def law_settlement(law: SettlementLaw, phases, cycles, bedding: float = TEST_BEDDING) -> np.ndarray:
    """Settlement of one sleeper under a load sequence, after given numbers of cycles [m].

    Parameters
    ----------
    law : a registered settlement law
    phases : the load sequence (:class:`LoadPhase`, in order)
    cycles : cycles since the start of the sequence at which to answer, >= 0 and at
        most the sequence's total [-]
    bedding : bedding modulus below the ballast, for a law graded by the support
        [N/m^3]

    Returns
    -------
    settlement : the settlement after each of ``cycles`` [m]

    Notes
    -----
    The law's contract as the long-term loop calls it: one settling sleeper, one block
    of one load per phase, repeated ``k`` times; a point ``k`` cycles into a phase is
    the settlement at its start plus the block's increment for ``k`` repetitions.
    """
    cycles = np.asarray(cycles, float)
    out = np.zeros(cycles.shape)
    state = law.start(np.array([float(bedding)]), np.ones(1))
    start = done = 0.0
    for p in phases:
        loads = [np.array([p.force])]
        block = law.block(state, loads)
        end = start + p.cycles
        for i in np.flatnonzero((cycles > start) & (cycles <= end)):
            out[i] = done + block.increments(cycles[i] - start)[0]
        done += block.increments(p.cycles)[0]
        law.add(state, loads, p.cycles)
        start = end
    return out
