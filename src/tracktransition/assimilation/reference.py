"""A forward model in closed form, for twin experiments that need no train run: the
Varandas law under one constant load per sleeper.

Under K cycles of one amplitude F, eqs. (12)-(13) give

    u = gamma (F / f0)^(alpha+1) H_beta(K) / H_beta(N0),

so that gamma and N0 enter only as gamma / H_beta(N0): no history of surveys, however
long, tells them apart. The load does not depend on the track's stiffness here: a freed
subgrade modulus (:mod:`.forward`) has no effect on this model. The largest SR stands
in as the largest settlement difference of neighbouring seats, and the loaded level as
the settlement itself (the deflection under a constant load does not change with
traffic, so that it drops out of every level measured from the first survey). The
assimilation's tests and the validation's twins check ES-MDA's coverage on it; the
long-term loop (:func:`~.forward.run_member`) is the forward model of every real calibration.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..evaluation.limits import sr_thresholds
from ..evaluation.quality import first_exceedance
from ..settlement.laws import generalized_harmonic
from .forward import MemberRun, Problem, member_law

__all__ = ["closed_form", "LOAD"]

#: The constant load of every sleeper [N]: a little above f0.
LOAD = 60e3


def closed_form(
    problem: Problem, params: np.ndarray, traffic: float, stop_at: str | None = None
) -> MemberRun:
    """A member's settlement under the constant load :data:`LOAD` (see the module text).

    Parameters
    ----------
    problem : the assimilation's inputs (design, law, freed parameters, stops)
    params : the member's parameters (:mod:`~.forward`)
    traffic : traffic to run to [axle loads]
    stop_at : not used (the whole traffic is evaluated)

    Returns
    -------
    run : as :func:`~.forward.run_member`'s, on a geometric grid of traffic
    """
    n = problem.n_sleepers
    law: Any = member_law(problem, problem.split(params)[1])  # a Varandas law (its closed form)
    lay = problem.layout
    first = int(np.flatnonzero(lay.in_design)[0])
    s = problem.settles
    gamma = law.gamma(lay.support_bedding[s], lay.settlement_factor[s]) * np.exp(params[:n])
    scale = gamma * (LOAD / law.f0) ** (law.alpha + 1) / generalized_harmonic(law.n0, law.beta)
    grid = np.unique(np.concatenate([np.geomspace(1.0, traffic, 60), problem.stops]))
    grid = grid[grid <= traffic]
    profile = np.zeros((grid.size, int(lay.in_design.sum())))
    profile[:, s - first] = scale[None, :] * generalized_harmonic(grid, law.beta)[:, None]
    sr = np.abs(np.diff(profile, axis=1)).max(axis=1)
    at = np.array([profile[np.searchsorted(grid, t)] for t in problem.stops])
    exceeded = {}
    for name, thr in sr_thresholds(problem.speed).items():
        t = first_exceedance(list(grid), list(sr), thr)
        exceeded[name] = math.inf if t is None else float(t)
    return MemberRun(at, grid, sr, profile.max(axis=1), exceeded, level_at_surveys=at)
