"""§6.8: the minimum length of an ideal continuous transition.

The final state of the transition is a settlement pattern on the ballasted side: zero
at the ballastless track, growing to the settlement difference dH over the length L
(Fig. 6-41 is lost; the shape used is ``linear``, the constant-gradient ramp of Lei &
Mao (2004) that the dissertation cites, or ``cosine``, a half-cosine ramp without kinks).
Where the ramp lies is a choice too: ``ballast`` settles the ballast under the sleepers,
so that the rail, with its bending stiffness, comes to rest on them (Module I) and
rounds the ramp's kinks; ``rail`` puts the ramp into the rail's top as a contact
irregularity, so that the wheel meets the kinks as sharp as the ramp has them.
One train run from the ballastless side (Modules I and II) gives the dynamic factor;
the minimum length is the L at which it equals the limit (1.25: 25 %), found by Brent's
method on L, not read from a plot.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..dynamics.rigid_rail import rigid_rail_run
from ..dynamics.run import run_pass
from ..dynamics.setup import PassOptions, PassScenario, run_irregularity
from ..errors import InputError
from ..evaluation.wheel_rail import pass_summary
from ..track.layout import resolve_layout
from ..vehicle.model import build_vehicle

__all__ = [
    "ramp_settlement",
    "ramp_profile",
    "dynamic_factor_for_length",
    "minimum_length",
    "MinimumLength",
    "RAMPS",
    "SHAPES",
]

#: where the ramp lies: under the sleepers (ballast settlement), in the rail's top, or in
#: the top of a rigid rail (the vehicle alone on an immovable rail: the test of whether
#: Table 6-10 behaves as if the wheel struck a rigid rail; not a model of the track)
RAMPS = ("ballast", "rail", "rigid")
#: Rigid rail: the leading wheel starts this far before the ramp and the run ends with
#: the rear wheel this far beyond it [m].
RIGID_LEAD_IN, RIGID_RUN_OUT = 2.0, 10.0
#: the ramp's shape: constant gradient, or a half cosine without kinks
SHAPES = ("linear", "cosine")


def _ramp(layout, depth: float, length: float, shape: str):
    """``f(x)``, the ramp's depth [m] at positions x; the ballasted seats; the kinks [m]."""
    if shape not in SHAPES:
        raise InputError(f"shape: must be 'linear' or 'cosine', not '{shape}'")
    ballasted = layout.has_ballast
    d = np.flatnonzero(layout.in_design)
    slab = d[~ballasted[d]]
    if slab.size == 0 or not ballasted[d].any():
        raise InputError("design: the ideal transition needs ballasted and ballastless track")
    # the interface: midway between the last ballasted and the first ballastless seat
    if layout.x[slab[0]] > layout.x[d[ballasted[d]][0]]:
        x0, sign = 0.5 * (layout.x[slab[0]] + layout.x[slab[0] - 1]), -1.0
    else:
        x0, sign = 0.5 * (layout.x[slab[-1]] + layout.x[slab[-1] + 1]), 1.0

    def f(x):
        t = np.clip(sign * (np.asarray(x, dtype=float) - x0) / length, 0.0, 1.0)
        return depth * (t if shape == "linear" else 0.5 * (1.0 - np.cos(np.pi * t)))

    return f, ballasted, np.array([x0, x0 + sign * length])


def ramp_settlement(layout, depth: float, length: float, shape: str = "linear") -> np.ndarray:
    """Settlement per seat [m]: 0 at the ballastless track, ``depth`` beyond ``length``.

    Parameters
    ----------
    layout : the per-seat properties of the track (ballasted and ballastless seats)
    depth : settlement difference dH at the end of the ramp [m]
    length : length L of the ramp [m]
    shape : ``"linear"`` or ``"cosine"`` (:data:`SHAPES`)

    Returns
    -------
    settlement : per seat, boundary seats included, 0 off the ballast [m]

    Raises
    ------
    InputError
        For an unknown shape, or a design without both ballasted and ballastless track.

    Notes
    -----
    The final state of the ideal transition of §6.8 (Fig. 6-41).
    """
    f, ballasted, _ = _ramp(layout, depth, length, shape)
    return np.where(ballasted, f(layout.x), 0.0)


def ramp_profile(
    layout, depth: float, length: float, shape: str = "linear", dx: float = 0.05, pad: float = 100.0
) -> tuple[np.ndarray, np.ndarray]:
    """The same ramp as a rail irregularity (x [m], eta [m], downwards positive).

    Sampled every ``dx`` with a sample on each kink, so that the kinks stay sharp;
    it reaches ``pad`` beyond the outermost seats, for the vehicle's overhang.

    Parameters
    ----------
    layout : the per-seat properties of the track (ballasted and ballastless seats)
    depth : settlement difference dH at the end of the ramp [m]
    length : length L of the ramp [m]
    shape : ``"linear"`` or ``"cosine"`` (:data:`SHAPES`)
    dx : sample spacing [m]
    pad : length the profile reaches beyond the outermost seats [m]

    Returns
    -------
    x, eta : positions [m] and irregularity, downwards positive [m]
    """
    f, _, kinks = _ramp(layout, depth, length, shape)
    x = np.union1d(np.arange(layout.x[0] - pad, layout.x[-1] + pad + dx, dx), kinks)
    return x, f(x)


def dynamic_factor_for_length(
    design,
    vehicle,
    speed: float,
    depth: float,
    length: float,
    shape: str = "linear",
    options=None,
    cache=None,
    ramp: str = "ballast",
    irregularity=None,
) -> float:
    """Dynamic factor [%] of one run from the ballastless side over the ramp.

    Parameters
    ----------
    design, vehicle : the track and the train
    speed : train speed [m/s]
    depth : settlement difference dH [m]
    length : length L of the ramp [m]
    shape : ``"linear"`` or ``"cosine"`` (:data:`SHAPES`)
    options : numerical options of the run; None: the defaults
    cache : dict reused across runs on the same track (the implicit matrix)
    ramp : ``"ballast"``, ``"rail"`` or ``"rigid"`` (:data:`RAMPS`): where the ramp lies
    irregularity : the rail irregularity of the run over settled sleepers (x [m], eta
        [m], downwards positive); None: a smooth rail (one in ``options``, deprecated
        there, is taken as this). The rigid rail's run has the ramp alone

    Raises
    ------
    InputError
        For an unknown ``ramp``, or ``"rail"`` with a rail irregularity of its own.

    Notes
    -----
    §6.8: Modules I and II on the final state of the ideal transition.
    """
    options, irregularity = run_irregularity(options or PassOptions(), irregularity)
    layout = resolve_layout(design)
    if ramp == "rigid":
        return _rigid_dynamic_factor(design, vehicle, speed, layout, depth, length, shape)
    if ramp == "ballast":
        sc = PassScenario(design, vehicle, speed, "S",
                          settlement=ramp_settlement(layout, depth, length, shape),
                          irregularity=irregularity)  # fmt: skip
    elif ramp == "rail":
        if irregularity is not None:
            raise InputError(
                "ramp: 'rail' puts the ramp into the rail irregularity, "
                "which the run's irregularity already sets"
            )
        sc = PassScenario(
            design, vehicle, speed, "S", irregularity=ramp_profile(layout, depth, length, shape)
        )
    else:
        raise InputError(f"ramp: must be one of {', '.join(RAMPS)}, not '{ramp}'")
    r = run_pass(sc, options, cache=cache)
    return pass_summary(r).dynamic_factor_percent


def _rigid_dynamic_factor(design, vehicle, speed, layout, depth, length, shape) -> float:
    """The dynamic factor [%] of the vehicle alone over the ramp in a rigid rail's top,
    from the ballastless side (:func:`~tracktransition.dynamics.rigid_rail.rigid_rail_run`)."""
    _, _, kinks = _ramp(layout, depth, length, shape)
    sign = float(np.sign(kinks[1] - kinks[0]))
    model = build_vehicle(vehicle, design.gravity)
    run = rigid_rail_run(
        model,
        speed,
        ramp_profile(layout, depth, length, shape),
        kinks[0] - sign * RIGID_LEAD_IN,
        RIGID_LEAD_IN + length + model.length + RIGID_RUN_OUT,
        sign,
    )
    return run.dynamic_factor_percent


@dataclass
class MinimumLength:
    """Result of :func:`minimum_length`.

    Parameters
    ----------
    speed : train speed [m/s]
    depth : settlement difference dH [m]
    limit_percent : limit of the dynamic factor [%]
    length : the minimum length [m]; None when not bracketed
    evaluations : the runs made, as (L [m], dynamic factor [%]) pairs
    note : why the search ended at a bound, if it did
    """

    speed: float  # [m/s]
    depth: float  # [m]
    limit_percent: float
    length: float | None  # [m]; None when not bracketed
    evaluations: list = field(default_factory=list)  # (L [m], DF [%])
    note: str = ""


def minimum_length(
    design,
    vehicle,
    speed: float,
    depth: float,
    limit_percent: float = 25.0,
    shape: str = "linear",
    bounds: tuple[float, float] = (0.6, 90.0),
    xtol: float = 0.25,
    options=None,
    ramp: str = "ballast",
    irregularity=None,
) -> MinimumLength:
    """The L at which the dynamic factor falls to ``limit_percent`` (Brent on L).

    Parameters
    ----------
    design, vehicle : the track and the train
    speed : train speed [m/s]
    depth : settlement difference dH [m]
    limit_percent : limit of the dynamic factor [%] (25: a factor of 1.25)
    shape : ``"linear"`` or ``"cosine"`` (:data:`SHAPES`)
    bounds : shortest and longest L searched [m]
    xtol : tolerance on L [m]
    options : numerical options of the runs; None: the defaults
    ramp : ``"ballast"`` or ``"rail"`` (:data:`RAMPS`): where the ramp lies
    irregularity : the rail irregularity of the runs (:func:`dynamic_factor_for_length`);
        None: a smooth rail

    Notes
    -----
    §6.8, Table 6-10. Returns ``bounds[0]`` when the limit already holds there, and
    no length (with a note) when it does not hold at ``bounds[1]``.
    """
    cache: dict = {}
    out = MinimumLength(speed, depth, limit_percent, None)

    def excess(length):
        df = dynamic_factor_for_length(
            design, vehicle, speed, depth, length, shape, options, cache, ramp, irregularity
        )
        out.evaluations.append((float(length), df))
        return df - limit_percent

    lo, hi = bounds
    f_hi = excess(hi)
    if f_hi > 0:
        out.note = f"the dynamic factor exceeds the limit even at L = {hi:g} m"
        return out
    f_lo = excess(lo)
    if f_lo <= 0:
        out.length = lo
        out.note = f"the limit holds already at L = {lo:g} m"
        return out
    from scipy.optimize import brentq  # here: scipy.optimize imports slowly

    out.length = float(brentq(excess, lo, hi, xtol=xtol))
    return out
