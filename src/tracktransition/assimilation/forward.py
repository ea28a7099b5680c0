"""The forward model of an assimilation: one long-term run per ensemble member.

A member is a vector of parameters: z_i = ln(gamma_i / gamma_0,i) for each settling
sleeper i (gamma_0 the law's gamma there, Table 4-3's class), then the logarithm of each
freed law parameter over the law's value (``n0``, ``beta``, ``alpha``). Its run is the
long-term loop (:func:`~tracktransition.longterm.loop.run_longterm`) on the design with
gamma scattered by a ``seat_scatter`` component (as the uncertainty analysis scatters
it) and the law's parameters changed, re-evaluated at the survey traffics (its
``stops``), so that the settlement at each survey is that of a train run there.

With the subgrade freed (the problem's ``subgrade``: design sections with a subgrade
bedding modulus, the ballasted ones), the member's vector ends with ln(k_j / k_0,j) for
each such section j (k_0 the design's modulus): the member's design has its sections'
modulus scaled (:func:`member_design`), which changes the track's stiffness and so the
loads on the sleepers. gamma stays each sleeper's own parameter: the scatter factor
makes up for the Table 4-3 class the scaled modulus would give, so that a sleeper's
gamma is the design's law's times exp(z) whatever its member's modulus (the classes
jump at 1e8 N/m^3, where the default subgrade lies).

Under a traffic mix (:mod:`~tracktransition.longterm.traffic`, the problem's ``mix``)
the run is the loop's under that mix: every member a train run at each state, its axles
in the sleepers' load histories with its share; the problem's vehicle, speed and side
are then the mix's line member's (they set the SR thresholds and name the case).

A rail irregularity is the problem's (``irregularity``, every member's train runs over
it); the keys and digests that describe the problem hold it among the train-run options
(:attr:`Problem.pass_content`), as they did when the options held it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from ..choices import SCALARS, SUBGRADE
from ..dynamics.setup import PassOptions, options_content, run_irregularity
from ..longterm.loop import LongTermOptions, run_longterm, settling_seats
from ..longterm.traffic import TrafficMix
from ..model.design import Design, Subgrade
from ..model.vehicle import Vehicle
from ..settlement.contract import SettlementLaw, default_law, make_law
from ..track.components import SeatScatter
from ..track.layout import SeatLayout, resolve_layout
from .data import AssimilationError

__all__ = [
    "Problem",
    "MemberRun",
    "run_member",
    "member_design",
    "member_law",
    "member_inputs",
    "subgrade_sections",
    "subgrade_factor",
    "scaled_subgrade",
    "class_correction",
    "SCALARS",
    "SUBGRADE",
]

#: Range of a sleeper's gamma factor exp(z) (the seat_scatter component's bound) [-].
FACTOR_RANGE = (1e-3, 9.9e2)
#: Bound of a section's log factor on its subgrade modulus (a factor of e^3 = 20) [-].
SUBGRADE_LOG_RANGE = 3.0


def subgrade_sections(design: Design) -> tuple[int, ...]:
    """Indices of the design's sections with a subgrade bedding modulus (ballasted) [-].

    Parameters
    ----------
    design : the design
    """
    has = [isinstance(getattr(s, "subgrade", None), Subgrade) for s in design.sections]
    return tuple(i for i, h in enumerate(has) if h)


@dataclass(frozen=True)
class Problem:
    """The fixed inputs of every member's run.

    Attributes
    ----------
    design, vehicle : the as-built track and the train (a mix's line member's vehicle)
    speed : [m/s] (a mix's line member's)
    direction : start side, "B" or "S" (a mix's line member's)
    options : the loop's options (its traffic is replaced per run)
    pass_options : the train runs' options
    law : the settlement law the parameters scale
    free : the freed law parameters, of :data:`SCALARS`
    stops : the survey traffics [axle loads]
    mix : the traffic the line carries; None: ``vehicle`` alone
    irregularity : the rail irregularity of every train run (x [m], eta [m], downwards
        positive); None: a smooth rail. One in ``pass_options`` (deprecated there) is
        taken as this
    subgrade : indices of the design sections whose subgrade bedding modulus is freed
        (of :func:`subgrade_sections`); empty: none
    """

    design: Design
    vehicle: Vehicle
    speed: float
    direction: str
    options: LongTermOptions = LongTermOptions()
    pass_options: PassOptions = PassOptions()
    law: SettlementLaw = field(default_factory=default_law)
    free: tuple[str, ...] = ()
    stops: tuple[float, ...] = ()
    mix: TrafficMix | None = None
    irregularity: tuple[np.ndarray, np.ndarray] | None = None
    subgrade: tuple[int, ...] = ()

    def __post_init__(self):
        options, profile = run_irregularity(self.pass_options, self.irregularity)
        object.__setattr__(self, "pass_options", options)
        object.__setattr__(self, "irregularity", profile)
        if self.subgrade:
            have = subgrade_sections(self.design)
            bad = [i for i in self.subgrade if i not in have]
            if bad or len(set(self.subgrade)) != len(self.subgrade):
                raise AssimilationError(
                    f"subgrade: section {bad[0] if bad else self.subgrade} of the design "
                    f"'{self.design.name}' is not one with a subgrade modulus (those: "
                    f"{', '.join(map(str, have)) or 'none'}), or is given twice"
                )
            object.__setattr__(self, "subgrade", tuple(int(i) for i in self.subgrade))

    @property
    def pass_content(self) -> PassOptions:
        """The train-run options with the rail irregularity among them, as the
        assimilation's key and a calibration's digest describe them
        (:func:`~tracktransition.dynamics.setup.options_content`)."""
        return options_content(self.pass_options, self.irregularity)

    @property
    def loop_train(self) -> tuple[Vehicle | None, float | None, str | None]:
        """The loop's vehicle, speed [m/s] and side: None each under a mix (whose members
        run instead), else the problem's."""
        if self.mix is not None:
            return None, None, None
        return self.vehicle, self.speed, self.direction

    @cached_property
    def layout(self) -> SeatLayout:
        """The design's seats (resolved once)."""
        return resolve_layout(self.design)

    @cached_property
    def settles(self) -> np.ndarray:
        """Layout indices of the settling sleepers, one parameter each [-]."""
        return settling_seats(self.layout)

    @property
    def n_sleepers(self) -> int:
        """Number of settling sleepers [-]."""
        return int(self.settles.size)

    @property
    def subgrade_names(self) -> list[str]:
        """The names of the freed subgrade sections (their index where names repeat)."""
        names = [self.design.sections[i].name for i in self.subgrade]
        if len(set(names)) < len(names):
            return [f"{n} [{i}]" for n, i in zip(names, self.subgrade)]
        return names

    @property
    def subgrade_base(self) -> np.ndarray:
        """The design's subgrade bedding modulus of each freed section [N/m^3]."""
        return np.array([self.design.sections[i].subgrade.bedding_modulus for i in self.subgrade])

    def split(self, params: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A member's vector as (z per sleeper, log of each freed law parameter, log of
        each freed section's subgrade modulus) [-]."""
        n, k = self.n_sleepers, len(self.free)
        p = np.asarray(params, float)
        return p[:n], p[n : n + k], p[n + k : n + k + len(self.subgrade)]


def subgrade_factor(s: float) -> float:
    """A section's factor on its subgrade modulus, exp(s) within e^+-3 [-].

    Parameters
    ----------
    s : the section's log factor [-]
    """
    return math.exp(min(SUBGRADE_LOG_RANGE, max(-SUBGRADE_LOG_RANGE, float(s))))


def scaled_subgrade(design: Design, sections: tuple[int, ...], s: np.ndarray) -> Design:
    """The design with each freed section's subgrade modulus times exp(s_j).

    Parameters
    ----------
    design : the design
    sections : indices of the freed sections (each with a subgrade)
    s : log factor of each [-]
    """
    secs = list(design.sections)
    for i, t in zip(sections, s):
        sec = secs[i]
        k = replace(sec.subgrade, bedding_modulus=sec.subgrade.bedding_modulus * subgrade_factor(t))
        secs[i] = replace(sec, subgrade=k)
    return replace(design, sections=secs)


def class_correction(law: Any, design: Design, scaled: Design, x: np.ndarray) -> np.ndarray:
    """The factor on gamma at the sleepers at ``x`` that keeps each sleeper's gamma the
    design's law's (its Table 4-3 class) under the scaled subgrade: gamma(old bedding) /
    gamma(new bedding) [-].

    Parameters
    ----------
    law : a law with a gamma per bedding (:meth:`~tracktransition.settlement.varandas.
        VarandasLaw.gamma`)
    design, scaled : the design and the design with its subgrade scaled (same seats)
    x : positions of the settling sleepers [m]
    """
    one = np.ones(x.size)
    beds = []
    for d in (design, scaled):
        lay = resolve_layout(d)
        j = np.clip(np.searchsorted(lay.x, x - 1e-6), 0, lay.x.size - 1)
        beds.append(lay.support_bedding[j])
    return law.gamma(beds[0], one) / law.gamma(beds[1], one)


def member_design(problem: Problem, z: np.ndarray, s: np.ndarray | None = None) -> Design:
    """The design with each settling sleeper's gamma scaled by exp(z_i) and each freed
    section's subgrade modulus by exp(s_j) (see the module text).

    Parameters
    ----------
    problem : the assimilation's inputs
    z : log factor of each settling sleeper's gamma [-]
    s : log factor of each freed section's subgrade modulus [-]; None: none freed
    """
    x = problem.layout.x[problem.settles]
    f = np.clip(np.exp(np.asarray(z, float)), *FACTOR_RANGE)
    design = problem.design
    if problem.subgrade and s is not None and len(s):
        design = scaled_subgrade(design, problem.subgrade, np.asarray(s, float))
        f = np.clip(f * class_correction(problem.law, problem.design, design, x), *FACTOR_RANGE)
    if x.size == 1:  # a component needs two positions
        x, f = np.array([x[0], x[0] + 1e-3]), np.repeat(f, 2)
    comp = SeatScatter(
        start=max(0.0, float(x[0]) - 1e-3),
        end=float(x[-1]),
        x=tuple(float(v) for v in x),
        settlement_factor=tuple(float(v) for v in f),
        name="assimilated gamma",
    )
    return replace(design, components=[*design.components, comp])


def member_inputs(problem: Problem, params: np.ndarray) -> tuple[Design, SettlementLaw]:
    """A member's design and law (see the module text).

    Parameters
    ----------
    problem : the assimilation's inputs
    params : the member's parameters [-]
    """
    z, theta, s = problem.split(params)
    return member_design(problem, z, s), member_law(problem, theta)


def member_law(problem: Problem, theta: np.ndarray) -> SettlementLaw:
    """The law with each freed parameter scaled by exp(theta_k).

    Parameters
    ----------
    problem : the assimilation's inputs
    theta : log factor of each freed parameter [-]
    """
    if not problem.free:
        return problem.law
    # beyond e^+-10 a parameter is far outside any law's range; the bound keeps exp finite
    values = {
        n: getattr(problem.law, n) * math.exp(min(10.0, max(-10.0, float(t))))
        for n, t in zip(problem.free, theta)
    }
    if "n0" in values:
        values["n0"] = min(max(values["n0"], 1.0), 1e12)
    return make_law(base=problem.law, **values)


@dataclass(frozen=True)
class MemberRun:
    """What a member's run gives (k surveys, n design seats, h re-evaluations).

    Attributes
    ----------
    at_surveys : settlement of every design seat at each survey (k, n) [m]
    traffic : traffic of each re-evaluation (h,) [axle loads]
    max_sr : largest SR value at each (h,) [m]
    max_settlement : largest settlement at each (h,) [m]
    exceeded : traffic at which each SR threshold was first exceeded (inf: not within
        the run) [axle loads], by name
    train_runs : train runs made, discarded ones included [-]
    wall_s : wall time of the run [s]
    error : why the run failed ("" when it did not)
    level_at_surveys : the loaded level of every design seat at each survey (k, n) [m]
        (the loop's ``level``: settlement and the deflection under the lead wheel),
        for a recording car's level; None: not recorded
    """

    at_surveys: np.ndarray
    traffic: np.ndarray
    max_sr: np.ndarray
    max_settlement: np.ndarray
    exceeded: dict
    train_runs: int = 0
    wall_s: float = 0.0
    error: str = ""
    level_at_surveys: np.ndarray | None = None


def _at(traffic: np.ndarray, profiles: np.ndarray, stops) -> np.ndarray:
    """The profiles at the stops, linear in traffic between re-evaluations (a stop is
    a re-evaluation to a train pass)."""
    out = np.empty((len(stops), profiles.shape[1]))
    for k, t in enumerate(stops):
        j = int(np.searchsorted(traffic, t))
        if j <= 0:
            out[k] = profiles[0] * (t / traffic[0] if traffic[0] > 0 else 1.0)
        elif j >= len(traffic):
            out[k] = profiles[-1]
        else:
            w = (t - traffic[j - 1]) / (traffic[j] - traffic[j - 1])
            out[k] = (1 - w) * profiles[j - 1] + w * profiles[j]
    return out


def run_member(
    problem: Problem, params: np.ndarray, traffic: float, stop_at: str | None = None
) -> MemberRun:
    """One member's long-term run to ``traffic``; a failed run is returned, not raised.

    Parameters
    ----------
    problem : the assimilation's inputs
    params : the member's parameters (see the module text)
    traffic : traffic to run to (at least the last survey's) [axle loads]
    stop_at : end early once this SR threshold is exceeded; None: run to ``traffic``
    """
    t0 = time.perf_counter()
    k = len(problem.stops)
    try:
        design, law = member_inputs(problem, params)
        opt = replace(problem.options, traffic_axles=float(traffic), stop_at=stop_at)
        res = run_longterm(
            design,
            *problem.loop_train,
            opt,
            problem.pass_options,
            law=law,
            stops=problem.stops,
            mix=problem.mix,
            irregularity=problem.irregularity,
        )
    except Exception as exc:  # a member that fails is dropped from the update
        return MemberRun(
            np.full((k, 0), np.nan),
            np.zeros(0),
            np.zeros(0),
            np.zeros(0),
            {},
            error=f"{type(exc).__name__}: {exc}",
            wall_s=time.perf_counter() - t0,
        )
    t = np.asarray(res.traffic, float)
    s = np.asarray(res.settlement, float)
    summary = res.summary().to_dict()
    exceeded = {}
    for name in res.thresholds:
        v = summary.get(f"{name}_exceeded_at_axle_loads")
        exceeded[name] = math.inf if v is None else float(v)
    return MemberRun(
        at_surveys=_at(t, s, problem.stops),
        traffic=t,
        max_sr=np.asarray(res.max_sr, float),
        max_settlement=np.asarray(res.max_settlement, float),
        exceeded=exceeded,
        train_runs=len(t) + res.rejected,
        wall_s=time.perf_counter() - t0,
        level_at_surveys=_at(t, np.asarray(res.level, float), problem.stops),
    )
