"""The re-evaluation rules of the long-term loop: how far the track settles under the
loads of one train run before the next.

Between two train runs (re-evaluations) the settlement grows under loads that only a
train run gives exactly; a rule decides how it grows and when to run again. Every rule
meets one contract, :class:`ReevaluationRule`, and the loop calls nothing else:

- ``for_run(run, law, opt, triggers)`` builds the rule of one run: its options, the
  maintenance plan's triggers whose crossings it may resolve
  (:class:`~.maintenance.Triggers`), and the traffic the current maintenance cycle
  began at (``run.loop.cycle_start``);
- ``advance(run, r, remaining)`` makes one accepted step from the state of train run
  ``r``, at most ``remaining`` passes: it settles the track (``run.loop``), records the
  state at its end (``run.record``, or ``run.evaluate``) and returns the train run there;
- ``restart(traffic)`` says that maintenance renewed the track at ``traffic``;
- ``state()`` and ``restore(arrays)`` carry what the rule has learnt through a
  checkpoint, and ``rejected`` counts the train runs it made and discarded.

Rules are chosen by name (``LongTermOptions.reevaluation``) from
:data:`REEVALUATION_RULES`:

- ``"literal"`` (:class:`LiteralRule`, §6.2.1 as written): the loads are held until the
  largest settlement increment since the last run reaches delta_s, the number of passes
  until then found on the law's closed form (:func:`~.controlled.passes_until`);
- ``"controlled"`` (:class:`~.controlled.ControlledRule`, the default): the loads are
  carried forward with the track's linear response to settlement, and the step to the
  next run follows an estimate of its error, as an ODE solver chooses its step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..registry import Registry
from ..settlement.contract import SettlementLaw
from .controlled import ControlledRule, law_add, law_block, passes_until
from .maintenance import Triggers
from .traffic import MixRun

__all__ = ["ReevaluationRule", "LiteralRule", "REEVALUATION_RULES"]


class ReevaluationRule(Protocol):
    """What the long-term loop asks of a re-evaluation rule (see the module text)."""

    rejected: int  #: train runs made and discarded so far [-]

    @classmethod
    def for_run(
        cls, run: Any, law: SettlementLaw, opt: Any, triggers: Triggers
    ) -> ReevaluationRule:
        """The rule of one long-term run.

        Parameters
        ----------
        run : the run, its loop state set (``run.loop.cycle_start``: the traffic of
            the last tamping, also for a resumed run) [axle loads]
        law : the settlement law on this track
        opt : the loop's options (delta_s, tolerance, ...)
        triggers : the maintenance plan's triggers [m]
        """
        ...

    def advance(self, run: Any, r: MixRun, remaining: int) -> MixRun:
        """One accepted step from the state of train run ``r``: settle, record the state
        at its end, return the train run there.

        Parameters
        ----------
        run : the long-term run under way (:class:`~.loop._Run`)
        r : the train run at the current state
        remaining : the most passes the step may take [-]
        """
        ...

    def restart(self, traffic: float) -> None:
        """Maintenance renewed the track at ``traffic`` [axle loads]: a new cycle."""
        ...

    def state(self) -> dict[str, np.ndarray]:
        """What the rule has learnt, as arrays for a checkpoint (may be empty)."""
        ...

    def restore(self, arrays: dict[str, np.ndarray]) -> None:
        """Continue from :meth:`state` of an earlier run; ValueError when the arrays do
        not belong to this track.

        Parameters
        ----------
        arrays : the arrays of :meth:`state`
        """
        ...


@dataclass
class LiteralRule:
    """The literal rule of §6.2.1: settle under the loads of the last train run until
    the largest increment reaches ``delta_s``, then run again.

    Parameters
    ----------
    law : the settlement law
    delta_s : settlement step between train runs [m]
    """

    law: SettlementLaw
    delta_s: float
    rejected: int = 0  #: always 0: every train run is kept [-]

    @classmethod
    def for_run(cls, run: Any, law: SettlementLaw, opt: Any, triggers: Triggers) -> LiteralRule:
        """The rule of a run (see :meth:`ReevaluationRule.for_run`): delta_s of ``opt``;
        the states of the triggers are those the steps reach."""
        return cls(law, opt.delta_s)

    def advance(self, run: Any, r: MixRun, remaining: int) -> MixRun:
        """Settle under the loads of runs ``r`` until the largest increment reaches
        delta_s (or ``remaining`` passes), run again (see
        :meth:`ReevaluationRule.advance`)."""
        loop, law = run.loop, self.law
        loads, weights = run.loads(r), run.column_weights
        block = law_block(law, loop.law_state, loads, weights)
        k = passes_until(block, self.delta_s, remaining)
        loop.settlement = run.spread(loop.settlement[run.settles] + block.increments(k))
        law_add(law, loop.law_state, loads, k, weights)
        loop.passes_done += k
        return run.evaluate(run.res.traffic[-1] + k * r.axles)

    def restart(self, traffic: float) -> None:
        """Nothing to restart: each step starts from the last train run alone."""

    def state(self) -> dict[str, np.ndarray]:
        """Nothing learnt: no arrays."""
        return {}

    def restore(self, arrays: dict[str, np.ndarray]) -> None:
        """Nothing to restore; arrays of another rule are refused (ValueError)."""
        if arrays:
            raise ValueError(
                f"the literal rule keeps no state, the checkpoint has {sorted(arrays)}"
            )


#: The re-evaluation rules by name (``LongTermOptions.reevaluation``): classes meeting
#: :class:`ReevaluationRule`. "settlement" is the older name of "literal". Plug-ins name
#: theirs in the entry-point group ``tracktransition.reevaluation_rules`` (the entry
#: point's name is the rule's).
REEVALUATION_RULES: Registry[type[ReevaluationRule]] = Registry("re-evaluation rule")
REEVALUATION_RULES.register(ControlledRule, name="controlled")
REEVALUATION_RULES.register(LiteralRule, name="literal")
