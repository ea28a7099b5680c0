"""Decisions on a calibrated transition: its life cycle from the last survey.

The life of a measured track starts at its last survey, in the state the posterior
gives it there (:func:`~.calibrated.survey_state`), and runs the life's years on from
that traffic under the maintenance policy: when it must first be tamped, and what the
tamping costs over the years ahead (no construction cost: the track is in service).
The run is that of the posterior mean of the parameters (in log space: the median
gamma of each sleeper); with ``members``, as many posterior members run the same life
besides, and the summary gives P10 / P50 / P90 of the first tamping and of the cost
over them (a tamping not due within the life counts as later than any).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from ..dynamics.setup import PassOptions
from ..lcc.costs import CostModel
from ..lcc.run import LifecycleOptions, LifecycleResult, run_lifecycle
from ..longterm.loop import CheckpointStore, LongTermOptions
from ..longterm.traffic import TrafficMix
from ..model.design import Design
from ..model.vehicle import Vehicle
from ..units import AXLE_LOAD_TONNES
from .calibrated import CalibratedTrack, survey_state

__all__ = ["calibrated_lifecycle", "quantiles"]

_MGT = AXLE_LOAD_TONNES / 1e6


def quantiles(values, censored: bool = False) -> dict:
    """P10, P50 and P90 of ``values`` (None where a percentile is not finite).

    Parameters
    ----------
    values : one value per member (inf: not within the life)
    censored : values with inf: the percentile of the empirical distribution
        (numpy's "inverted_cdf", an inf kept as not reached) rather than linear
        interpolation between order statistics
    """
    v = np.asarray(values, float)
    if v.size == 0:
        return {"P10": None, "P50": None, "P90": None}
    out = {}
    for q in (10, 50, 90):
        p = float(
            np.quantile(v, q / 100, method="inverted_cdf") if censored else np.quantile(v, q / 100)
        )
        out[f"P{q}"] = p if math.isfinite(p) else None
    return out


def _first_tamping(res: LifecycleResult) -> float:
    """Years from the life's start to its first tamping [years] (inf: none)."""
    ev = res.longterm.events
    return float(res.years(ev[0].axle_loads)) if ev else math.inf


def _from(progress, start: float):
    """``progress`` of the life's traffic from its start (None: none)."""
    if progress is None:
        return None

    def shown(done: float, total: float) -> None:
        progress(done - start, total - start)

    return shown


def _life(problem, params, life, costs, opt, store=None, resume=False, progress=None):
    """A member's life from its state at the last survey: (result, that state), under
    the problem's train or traffic mix, its train-run options and rail irregularity."""
    design, law, start = survey_state(problem, params)
    life = replace(life, start=start.traffic)
    res = run_lifecycle(design, *problem.loop_train, life, costs, opt, problem.pass_options,
                        law=law, store=store, resume=resume,
                        progress=_from(progress, start.traffic), start=start,
                        mix=problem.mix, irregularity=problem.irregularity)  # fmt: skip
    return res, start


def calibrated_lifecycle(
    calibration: CalibratedTrack,
    design: Design,
    vehicle: Vehicle,
    speed: float,
    direction: str,
    life: LifecycleOptions,
    costs: CostModel | None = None,
    opt: LongTermOptions = LongTermOptions(),
    pass_options: PassOptions = PassOptions(),
    members: int = 0,
    store: CheckpointStore | None = None,
    resume: bool = False,
    progress: Callable[[float, float], None] | None = None,
    mix: TrafficMix | None = None,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> LifecycleResult:
    """The life of a calibrated track from its last survey (see the module text).

    Parameters
    ----------
    calibration : the posterior (:class:`~.calibrated.CalibratedTrack`)
    design : the as-built design (checked: the calibrated one)
    vehicle, speed, direction : the train (checked: the calibration's) [m/s for speed]
    life : rate, years and policy (its ``start`` is set to the last survey's traffic)
    costs : the prices; None: no cost
    opt : the loop's options of the life (the run to the last survey takes the
        calibration's)
    pass_options : the train runs' options
    members : posterior members whose lives are run besides the mean's, for the
        spread [-]; 0: the mean's alone
    store, resume : the checkpoint of the mean's life, and whether to resume it
    progress : called with (traffic done, traffic) [axle loads] in the mean's life
    mix : the traffic mix (checked: the calibration's; ``vehicle``, ``speed`` and
        ``direction`` its line member's); None: the train alone (a calibration made
        with one train)
    irregularity : the rail irregularity of the train runs (x [m], eta [m], downwards
        positive; checked: the calibration's); None: a smooth rail

    Returns
    -------
    result : the mean's life, with ``calibration`` set (its start and the spread)

    Raises
    ------
    CalibratedTrackError
        Another design, train or traffic mix than the calibration's.
    """
    problem = calibration.problem(design, vehicle, speed, direction, pass_options, mix,
                                  irregularity)  # fmt: skip
    args = (life, costs, opt)
    res, start = _life(problem, calibration.mean_params, *args, store=store, resume=resume,
                       progress=progress)  # fmt: skip
    picked = [int(j) for j in calibration.draw(min(members, calibration.ran.size))]
    lives = [_life(problem, calibration.params[j], *args)[0] for j in picked]
    res.calibration = _figures(calibration, res, start.traffic, lives, picked)
    return res


def _figures(cal: CalibratedTrack, res: LifecycleResult, start: float, lives, picked) -> dict:
    lt = res.longterm
    first = _first_tamping(res)
    out = {
        "folder": cal.origin,
        "key": cal.key,
        "design_sha1": cal.design_sha1,
        "last_survey_mgt": cal.last_survey * _MGT,
        "start_mgt": start * _MGT,
        "start_state": "the posterior mean's run to the last survey (its settlement and "
        "load history); the life's years count from there",
        "start_max_settlement_mm": float(lt.max_settlement[0] * 1e3),
        "start_max_sr_mm": float(lt.max_sr[0] * 1e3),
        "first_tamping_years": None if math.isinf(first) else first,
        "members": len(picked),
    }
    if lives:
        firsts = [_first_tamping(r) for r in lives]
        out["member_indices"] = picked
        out["first_tamping_years_spread"] = quantiles(firsts, censored=True)
        out["p_tamping_within_life"] = float(np.mean(np.isfinite(firsts)))
        out["interventions_spread"] = quantiles([len(r.longterm.events) for r in lives])
        if all(r.cost is not None for r in lives):
            out["npv_spread"] = quantiles([r.cost.npv for r in lives if r.cost is not None])
    return out
