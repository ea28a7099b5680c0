"""The long-term loop as an ODE with error control: the "controlled" re-evaluation rule.

The settlement s of the sleepers grows with the traffic N at a rate set by the law and
by the loads, and the loads depend on s: ds/dN = f(s, history, L(s)). A train run
gives L at one state and is the expensive part. The literal rule of §6.2.1 holds L
fixed until the largest increment reaches delta_s; this rule instead

1. carries the loads of the last run forward with the linear map of
   :mod:`tracktransition.static.sensitivity`: L(s) = max(0, L_n + J (s - s_n)), which
   holds the fast part of the coupling (a settling sleeper sheds load to its
   neighbours, which settle in turn), and integrates the law under these loads in
   small settlement substeps (cheap: no train run) until the largest settlement
   since the last run reaches the step h, or the traffic ends;
2. makes a train run at the state reached: the actual loads L_a. Their difference to
   the carried-forward loads, E = L_a - L(s_{n+1}), is the error of the carried loads at
   the end of the step;
3. integrates the step again with the loads corrected by E in proportion to the
   progress through the step (E grows from nothing at the start to E at the end).
   The largest difference of the two end states is the estimate of the local error
   of the settlement; the step is accepted when it is within ``tolerance``, else the
   train run is discarded and the step retried from s_n with a smaller h;
4. chooses the next h from the error, h * min(2, 0.9 sqrt(tolerance / error)), up to
   ``max_step``, as an ODE solver chooses its step.

Every state in the result is one a train run was made at, so the loads, gaps and
dynamic factors reported are those of that run. Where an SR threshold is crossed
within a step wider than 2 % of the traffic, the step is retried to end just before
and just after the crossing, so that the traffic of the first exceedance
(interpolated between the two states) is resolved to about 1 %. The maintenance plan's
triggers (:class:`~.maintenance.Triggers`) are bracketed the same way, each within the
cycle since the last tamping. The rule meets the contract of :mod:`~.rules`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..evaluation.en13848 import largest_defect, largest_sd
from ..settlement.contract import SettlementLaw
from ..static.sensitivity import settlement_sensitivity
from ..track.assembly import build_track
from .maintenance import Triggers

__all__ = ["ControlledRule", "passes_until", "law_block", "law_add", "BRACKET"]

#: Relative width of the traffic interval that brackets an SR threshold crossing [-].
BRACKET = 0.02
#: Largest growth of the settlement step from one train run to the next [-].
GROWTH = 1.5
#: Largest change of a sleeper's load, relative to it, that a step may carry forward [-].
TRUST = 0.25


def law_block(law: SettlementLaw, state, loads: np.ndarray, weights: np.ndarray | None):
    """``law.block`` with the loads' weights (a traffic mix), without them when None
    (so that a law without weights runs every traffic of one member).

    Parameters
    ----------
    law : the settlement law
    state : the sleepers' state, left unchanged
    loads : load amplitudes of one block, per sleeper and axle [N]
    weights : cycles per repetition of each column of ``loads``; None: one each [-]
    """
    if weights is None:
        return law.block(state, loads)
    return law.block(state, loads, weights)


def law_add(law: SettlementLaw, state, loads: np.ndarray, k: float, weights: np.ndarray | None):
    """``law.add`` with the loads' weights (a traffic mix), without them when None.

    Parameters
    ----------
    law : the settlement law
    state : the sleepers' state (in place)
    loads : load amplitudes of one block, per sleeper and axle [N]
    k : repetitions of the block [-]
    weights : cycles per repetition of each column of ``loads``; None: one each [-]
    """
    if weights is None:
        law.add(state, loads, k)
    else:
        law.add(state, loads, k, weights)


def passes_until(block, delta_s: float, remaining: int, guess: int = 1) -> int:
    """Number of passes (at least 1) after which the largest increment reaches delta_s.

    The root of largest(k) = delta_s on the law's closed form for repetitions of one
    block of loads, bracketed from ``guess`` and refined by the Illinois variant of
    regula falsi to a relative precision of 1e-3 in the passes; all ``remaining`` when
    the increment stays below delta_s.

    Parameters
    ----------
    block : the law's increments for repetitions of one block of loads; one with a
        true ``subsets`` attribute also answers ``increments(k, rows)`` for some rows
    delta_s : settlement step [m]
    remaining : passes left [-]
    guess : a first estimate of the passes [-]
    """

    rows = None  # once bracketed: the sleepers that can reach delta_s first
    last = {}

    def f(k):
        inc = block.increments(k) if rows is None else block.increments(k, rows)
        last["k"], last["inc"] = k, inc
        return (float(np.max(inc)) if inc.size else 0.0) - delta_s

    lo, flo = 0, -delta_s
    hi = int(min(remaining, max(1, guess)))
    fhi = f(hi)
    while fhi < 0:
        if hi >= remaining:
            return max(1, remaining)
        lo, flo = hi, fhi
        hi = min(remaining, hi * 4)
        fhi = f(hi)
    if hi <= 1:
        return 1
    if getattr(block, "subsets", False):
        # the increments grow with k: a sleeper below delta_s at hi stays below it
        rows = np.flatnonzero(last["inc"] >= delta_s)
    side = 0
    while hi - lo > max(1, lo // 1000):
        k = lo + (hi - lo) * (-flo) / (fhi - flo)
        mid = min(hi - 1, max(lo + 1, int(round(k))))
        if side != 0 and (hi - lo) > 8:  # keep at least a bisection's pace
            mid = min(mid, lo + (hi - lo) * 7 // 8) if side < 0 else max(mid, lo + (hi - lo) // 8)
        fm = f(mid)
        if fm < 0:
            lo, flo = mid, fm
            if side < 0:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = mid, fm
            if side > 0:
                flo *= 0.5
            side = 1
    return max(1, hi)


@dataclass
class _Path:
    """The end of an integration under carried-forward loads."""

    settlement: np.ndarray  #: of the settling sleepers [m]
    state: object  #: the law's state
    passes: int  #: train passes integrated [-]
    substeps: list  #: passes of each substep [-]


@dataclass
class ControlledRule:
    """The controlled re-evaluation rule of one long-term run (see the module text).

    Parameters
    ----------
    law : the settlement law
    jac : change of each settling sleeper's load per settlement of each, load factors
        included, shape (sleepers, sleepers) [N/m]
    tolerance : local error of the settlement accepted per step [m]
    substep : settlement step of the integration between train runs [m]
    max_step : largest settlement step between train runs [m]
    min_step : smallest; a step this small is accepted whatever its error [m]
    thresholds : the SR values whose crossings are bracketed [m]; None: the run's
        thresholds of Table 6-3
    origin : the traffic the bracket's relative width counts from (the last
        tamping; :meth:`restart` moves it) [axle loads]
    weights : cycles per block of each column of the loads (a traffic mix); None: one
        each [-]
    d1_trigger, d1_sd_trigger : the maintenance plan's D1 and D1 SD triggers, bracketed
        as the SR thresholds are [m]; inf: none
    """

    law: SettlementLaw
    jac: np.ndarray | sp.csr_matrix
    tolerance: float
    substep: float
    max_step: float
    min_step: float
    rejected: int = 0  #: train runs discarded so far [-]
    clipped: bool = False  #: the last integration left the trusted range of the loads
    thresholds: dict | None = None
    origin: float = 0.0
    weights: np.ndarray | None = None
    d1_trigger: float = math.inf
    d1_sd_trigger: float = math.inf

    @classmethod
    def for_run(cls, run: Any, law: SettlementLaw, opt: Any, triggers: Triggers) -> ControlledRule:
        """The rule of a long-term run (see :meth:`~.rules.ReevaluationRule.for_run`):
        the load sensitivity of its track (load factors in), its options, the plan's
        triggers to bracket (the SR trigger instead of Table 6-3's thresholds where
        there is one: the tamping point is what must be resolved), the last tamping as
        the origin."""
        return cls(
            weights=run.column_weights,
            law=law,
            jac=_settling_sensitivity(run),
            tolerance=opt.tolerance,
            substep=opt.substep,
            max_step=opt.max_step,
            min_step=opt.delta_s,
            thresholds={"trigger": triggers.sr} if math.isfinite(triggers.sr) else None,
            origin=run.loop.cycle_start,
            d1_trigger=triggers.d1,
            d1_sd_trigger=triggers.d1_sd,
        )

    def restart(self, traffic: float) -> None:
        """Maintenance renewed the track at ``traffic`` [axle loads]: crossings are
        bracketed within the new cycle (the learnt J is kept: the track is the same)."""
        self.origin = traffic

    def carried(self, base: np.ndarray, s0: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Loads at settlement s carried forward from ``base`` at s0 [N] (sleepers, axles).

        The change is trusted up to ``TRUST`` of a sleeper's load (or of the typical
        load, for a sleeper that carried little); beyond, it is cut there and the step
        marked as too large (``self.clipped``).
        """
        change = self.jac @ (s - s0)
        peak = base.max(axis=1)
        bound = TRUST * np.maximum(peak, np.median(peak))
        if np.any(np.abs(change) > bound):
            self.clipped = True
            change = np.clip(change, -bound, bound)
        return np.maximum(0.0, base + change[:, None])

    def integrate(self, base, s0, state, step, passes, error=None, rise=1.0, substeps=None):
        """Settle from s0 under the carried-forward loads; returns the end (a _Path).

        Parameters
        ----------
        base : loads of the last train runs at s0 [N] (sleepers, axles of every member)
        s0 : settlement of the settling sleepers at the start [m]
        state : the law's state at the start (left unchanged)
        step : stop once the largest increment reaches this [m]
        passes : the most passes to integrate [-]
        error : load error at the end of the step, grown in proportion to the
            progress (the largest increment so far relative to ``rise``) [N]; None: none
        rise : the largest increment of the whole step [m]
        substeps : the passes of each substep, as an earlier integration found them;
            None: each substep ends where the largest increment reaches ``substep``
        """
        law = self.law
        state = law.copy(state)
        s = s0.copy()
        done, k = 0, 1
        reach = step if step is not None else np.inf

        def loads_at(x):
            loads = self.carried(base, s0, x)
            if error is None:
                return loads
            progress = float(np.max(x - s0, initial=0.0))
            return np.maximum(0.0, loads + error * min(1.0, progress / rise))

        taken = []
        while done < passes:
            progress = float(np.max(s - s0, initial=0.0))
            if substeps is None and progress >= reach * (1 - 1e-9):
                break
            if substeps is not None and len(taken) == len(substeps):
                break
            loads = loads_at(s)
            block = law_block(law, state, loads, self.weights)
            if substeps is None:
                k = passes_until(block, min(self.substep, reach - progress), passes - done, k)
            else:
                k = substeps[len(taken)]
            s += block.increments(k)
            law_add(law, state, loads, k, self.weights)
            done += k
            taken.append(k)
        return _Path(s, state, done, taken)

    def state(self) -> dict[str, np.ndarray]:
        """What the rule has learnt, as arrays for a checkpoint."""
        jac = self.jac if isinstance(self.jac, np.ndarray) else self.jac.toarray()
        return {"jac": jac.copy(), "rejected": np.array(self.rejected)}

    def restore(self, arrays: dict[str, np.ndarray]) -> None:
        """Continue from :meth:`state` of an earlier run.

        Parameters
        ----------
        arrays : the arrays of :meth:`state`

        Raises
        ------
        ValueError
            When the arrays belong to another track.
        """
        jac = np.asarray(arrays["jac"], float)
        if jac.shape != self.jac.shape:
            raise ValueError("the load sensitivity does not match this track")
        n = np.asarray(arrays["rejected"])
        if n.shape != () or n.dtype.kind not in "iuf" or not (n >= 0 and n == np.floor(n)):
            raise ValueError(f"the count of rejected steps is {n.tolist()!r}")
        self.jac, self.rejected = jac.copy(), int(n)

    def learn(self, ds: np.ndarray, dp: np.ndarray) -> None:
        """Broyden's update of J from a settlement change and the load change it made.

        Parameters
        ----------
        ds : settlement change of the settling sleepers [m]
        dp : the change of their loads (mean over the axles) [N]
        """
        nn = float(ds @ ds)
        if nn > 1e-18:
            if not isinstance(self.jac, np.ndarray):  # sparse until the first update
                self.jac = self.jac.toarray()
            self.jac += np.outer(dp - self.jac @ ds, ds / nn)

    def local_error(self, base, s0, state, path: _Path, actual: np.ndarray) -> float:
        """Estimated local error of the settlement at the end of ``path`` [m].

        Parameters
        ----------
        base : loads of the train run at s0 [N]
        s0 : settlement at the start of the step [m]
        state : the law's state at the start
        path : the step as integrated under the carried-forward loads
        actual : the loads of the train run at the end of the step [N]
        """
        error = actual - self.carried(base, s0, path.settlement)
        rise = float(np.max(path.settlement - s0, initial=0.0))
        if rise <= 0.0:
            return 0.0
        again = self.integrate(base, s0, state, None, path.passes, error, rise, path.substeps)
        return float(np.max(np.abs(again.settlement - path.settlement), initial=0.0))

    def next_step(self, step: float, err: float, accepted: bool) -> float:
        """The settlement step after a step of size ``step`` with local error ``err`` [m].

        Parameters
        ----------
        step : the step just tried [m]
        err : its estimated local error [m]
        accepted : whether it was accepted
        """
        factor = 0.9 * math.sqrt(self.tolerance / err) if err > 0 else 2.0
        factor = min(GROWTH, factor) if accepted else min(0.7, max(0.2, factor))
        return min(self.max_step, max(self.min_step, step * factor))

    def bracket(self, thresholds: dict, n0: float, sr0: float, n1: float, sr1: float):
        """Where to end a retried step when it crosses an SR threshold too coarsely.

        Parameters
        ----------
        thresholds : the SR thresholds [m]
        n0, sr0 : traffic [axle loads] and largest SR [m] at the start of the step
        n1, sr1 : the same at its end

        Returns
        -------
        stop : the traffic to end the retried step at (just before the estimated
            crossing, or within ``BRACKET`` after the start when the start is that
            close already) [axle loads]; None when no crossing needs it
        """
        for thr in sorted((self.thresholds or thresholds).values()):
            stop = self._crossing(thr, n0, sr0, n1, sr1)
            if stop is not None:
                return stop
        return None

    def _crossing(self, thr: float, n0: float, v0: float, n1: float, v1: float):
        """Where to end a retried step whose value crosses ``thr`` from v0 at n0 to v1 at
        n1 too coarsely (see :meth:`bracket`); None when it does not need it."""
        o = self.origin  # the last tamping: the crossing is resolved within its cycle
        if v0 <= thr < v1 and n1 - n0 > BRACKET * (n1 - o):
            est = n0 + (thr - v0) / (v1 - v0) * (n1 - n0)
            if n0 - o < (1 - BRACKET) * (est - o):
                return o + 0.995 * (est - o)
            return o + (1 + BRACKET) * (n0 - o)
        return None

    def advance(self, run, r, remaining: int):
        """One accepted step from the state of run ``r``; returns the run at its end.

        Parameters
        ----------
        run : the long-term run under way (:class:`~.loop._Run`): its state, result,
            train runs and Module IV
        r : the train run at the current state
        remaining : passes of the traffic left [-]
        """
        loop, res = run.loop, run.res
        n_axles = r.axles  # of one block: one pass of every member of the traffic
        base, s0, n0 = run.loads(r), loop.settlement[run.settles], res.traffic[-1]
        while True:
            cap = remaining
            if math.isfinite(loop.next_stop):
                cap = max(1, min(cap, int(round((loop.next_stop - n0) / n_axles))))
            self.clipped = False
            path = self.integrate(base, s0, loop.law_state, loop.step, cap)
            if self.clipped and loop.step > self.min_step:
                loop.step = max(self.min_step, 0.5 * loop.step)  # beyond the trusted loads
                continue
            n1 = n0 + path.passes * n_axles
            settlement = run.spread(path.settlement)
            new = run.train_run(settlement, n1)
            actual = run.loads(new)
            self.clipped = False
            err = self.local_error(base, s0, loop.law_state, path, actual)
            self.learn(path.settlement - s0, run.mean_load(actual - base))
            if (err > self.tolerance or self.clipped) and loop.step > self.min_step:
                self.rejected += 1
                loop.step = (max(self.min_step, 0.5 * loop.step) if self.clipped
                             else self.next_step(loop.step, err, accepted=False))  # fmt: skip
                continue
            values = run.values(new, settlement)
            stop = self.bracket(res.thresholds, n0, res.max_sr[-1], n1, values["max_sr"])
            if stop is None and math.isfinite(self.d1_trigger):
                d0, d1 = (largest_defect(res.seat_x, lv) for lv in (res.level[-1], values["level"]))
                if d0 is not None and d1 is not None:
                    stop = self._crossing(self.d1_trigger, n0, d0, n1, d1)
            if stop is None and math.isfinite(self.d1_sd_trigger):
                d0, d1 = (largest_sd(res.seat_x, lv) for lv in (res.level[-1], values["level"]))
                if d0 is not None and d1 is not None:
                    stop = self._crossing(self.d1_sd_trigger, n0, d0, n1, d1)
            if stop is not None and max(1, int(round((stop - n0) / n_axles))) < path.passes:
                # retried only where ending at ``stop`` is a shorter step: a step that
                # cannot be cut finer (to whole passes) is taken as it is
                self.rejected += 1
                loop.next_stop = stop
                continue
            loop.settlement, loop.law_state = settlement, path.state
            loop.passes_done += path.passes
            loop.step = self.next_step(loop.step, err, accepted=True)
            loop.next_stop = math.inf
            run.record(values, n1)
            return new


def _settling_sensitivity(run) -> sp.csr_matrix:
    """The change of each settling sleeper's load (load factors in) per settlement of
    each, from the load sensitivity of the run's track [N/m] (sleepers, sleepers).

    Parameters
    ----------
    run : the long-term run (:class:`~.loop._Run`): its design, layout, settling seats
    """
    lay, settles = run.layout, run.settles
    system = build_track(run.scenario.design)
    jac = settlement_sensitivity(system)
    # settling sleepers -> every seat: the boundary seats follow the design's end seats
    d = np.flatnonzero(lay.in_design)
    src = np.arange(lay.n).clip(d[0], d[-1])
    where = {int(i): j for j, i in enumerate(settles)}
    rows = [i for i in range(lay.n) if int(src[i]) in where]
    spread = sp.csr_matrix(
        (np.ones(len(rows)), (rows, [where[int(src[i])] for i in rows])),
        shape=(lay.n, len(settles)),
    )
    factor = lay.settlement_load_factor[settles]
    return (sp.diags(factor) @ jac[settles] @ spread).tocsr()
