"""The assimilation: the prior ensemble, its ES-MDA updates, the posterior predictive.

Stage 0 runs the prior ensemble to the last survey; each update (:mod:`.esmda`) makes
the ensemble of the next stage; the last stage, the posterior, runs on to the
forecast's horizon and stops once SR_lim is exceeded. Each member's run of each stage
can be handed to a store whose key hashes every input, so that a killed assimilation
goes on from the runs it finished (the ensemble of a stage follows from the stages
before it and the seed).

The prior (Table 4-3 through the design's settlement law): each settling sleeper's
gamma is the law's gamma there (its support's class) times exp(c + e_i), c a level
common to the track (standard deviation from ``level_cv``) and e_i the sleeper's own
scatter (from ``sleeper_cv``, independent or correlated exponentially over
``correlation_length``); each freed law parameter is its value times exp(t), t normal.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Protocol

import numpy as np

from .._version import __version__
from ..digest import canonical, content_fields
from ..errors import NumericalError
from ..model.design import fingerprint
from ..track.layout import resolve_layout
from .data import AssimilationError, Surveys
from .esmda import esmda_update, gaspari_cohn, inflation
from .forward import SCALARS, SUBGRADE, SUBGRADE_LOG_RANGE, MemberRun, Problem, run_member
from .level import LEVEL_FILTERS, filtered_at, footprint_distance

__all__ = [
    "Prior",
    "Settings",
    "MemberStore",
    "Assimilation",
    "assimilate",
    "prior_ensemble",
    "NOT_IDENTIFIED",
    "DEFAULT_SCALAR_SD",
    "DEFAULT_SUBGRADE_SD",
    "prior_offset",
]

log = logging.getLogger(__name__)

#: Standard deviation of the logarithm of each freed law parameter by default [-]: N0
#: within a factor 10 at two sigma (Table 4-3's 1e5 and the package's 1e6 both
#: inside), beta and alpha within some 20 and 30 % (choices, stated).
DEFAULT_SCALAR_SD = {"n0": math.log(10.0) / 2, "beta": 0.1, "alpha": 0.15}
#: Standard deviation of the log of a freed section's subgrade modulus by default [-]:
#: within a factor 2 of the design's at two sigma (a choice, stated; ``scalar_sd``'s
#: "subgrade" entry sets another). Not in DEFAULT_SCALAR_SD, whose content the keys hash.
DEFAULT_SUBGRADE_SD = math.log(2.0) / 2
#: A parameter whose posterior spread is above this share of its prior spread, or whose
#: posterior correlation with another is above it, is reported not identified [-].
NOT_IDENTIFIED = 0.9


@dataclass(frozen=True)
class Prior:
    """The prior of the parameters (see the module text).

    Parameters
    ----------
    level_cv : coefficient of variation of gamma's level common to the track [-]
    sleeper_cv : of each sleeper's gamma about that level [-]
    correlation_length : of the sleepers' scatter [m]; 0: independent
    scalar_sd : standard deviation of the log of each freed law parameter [-] (and,
        as "subgrade", of each freed section's subgrade modulus:
        :data:`DEFAULT_SUBGRADE_SD` without)
    gamma_median : the prior's median gamma of every settling sleeper (times its
        settlement factor, glued ballast) [m], e.g. the level fitted to a settlement
        test (:func:`~tracktransition.io.fit_files.fitted_gamma_level`); None: the
        design's law there (Table 4-3's class of its support)
    """

    level_cv: float = 0.5
    sleeper_cv: float = 0.3
    correlation_length: float = 0.0
    scalar_sd: dict = field(default_factory=lambda: dict(DEFAULT_SCALAR_SD))
    gamma_median: float | None = None

    def __content__(self) -> dict:
        """The fields that keys and provenance describe: ``gamma_median`` only when
        given, so that a prior without it keeps its keys."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        if self.gamma_median is None:
            del out["gamma_median"]
        return out

    def __post_init__(self):
        g = self.gamma_median
        if g is not None and not (isinstance(g, (int, float)) and math.isfinite(g) and g > 0):
            raise AssimilationError(f"gamma_median: must be a positive gamma [m], not {g!r}")
        for name in ("level_cv", "sleeper_cv"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise AssimilationError(f"{name}: must be >= 0, not {v!r}")
        if self.level_cv == 0 and self.sleeper_cv == 0:
            raise AssimilationError("level_cv, sleeper_cv: a prior without spread learns nothing")
        if not (math.isfinite(self.correlation_length) and self.correlation_length >= 0):
            raise AssimilationError("correlation_length: must be >= 0")


@dataclass(frozen=True)
class Settings:
    """How the assimilation runs.

    Parameters
    ----------
    members : ensemble size [-]
    iterations : ES-MDA's assimilations n_a [-]
    seed : seed of the prior and of the data's perturbations
    localisation : half-width of the Gaspari-Cohn taper between a sleeper and a
        measurement [m]; 0: no localisation
    horizon : traffic of the forecast [axle loads]; None: five times the last survey's
    level : level of the credible bands [-]
    """

    members: int = 64
    iterations: int = 4
    seed: int = 0
    localisation: float = 3.0
    horizon: float | None = None
    level: float = 0.9

    def __post_init__(self):
        if not (isinstance(self.members, int) and 4 <= self.members <= 10000):
            raise AssimilationError(
                f"members: a whole number from 4 to 10000, not {self.members!r}"
            )
        if not (isinstance(self.iterations, int) and 1 <= self.iterations <= 20):
            raise AssimilationError(f"iterations: from 1 to 20, not {self.iterations!r}")
        if not (math.isfinite(self.localisation) and self.localisation >= 0):
            raise AssimilationError("localisation: must be >= 0 [m]")
        if not 0 < self.level < 1:
            raise AssimilationError(f"level: within 0 and 1, not {self.level!r}")
        if self.horizon is not None and not (math.isfinite(self.horizon) and self.horizon > 0):
            raise AssimilationError("horizon: must be a positive traffic")


class MemberStore(Protocol):
    """Where the members' runs are kept (files: :mod:`tracktransition.io.assimilation_files`)."""

    def load(self, key: str, stage: int, member: int, params: np.ndarray) -> MemberRun | None:
        """The stored run, None when there is none (or it is of other parameters)."""
        ...

    def save(self, key: str, stage: int, member: int, params: np.ndarray, run: MemberRun) -> None:
        """Store a run, complete or not at all."""
        ...


def _draw(n: int, sd: float, x: np.ndarray, length: float, rng) -> np.ndarray:
    """(members, sleepers) zero-mean normal draws of standard deviation sd."""
    z = rng.standard_normal((n, x.size))
    if length > 0 and x.size > 1:
        cov = np.exp(-np.abs(x[:, None] - x[None, :]) / length)
        z = z @ np.linalg.cholesky(cov + 1e-10 * np.eye(x.size)).T
    return sd * z


def prior_ensemble(problem: Problem, prior: Prior, members: int, seed: int) -> np.ndarray:
    """The prior ensemble (members, sleepers + freed law parameters).

    Parameters
    ----------
    problem : the assimilation's inputs
    prior : the prior
    members : ensemble size [-]
    seed : its seed
    """
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0]))
    x = resolve_layout(problem.design).x[problem.settles]
    level = math.sqrt(math.log1p(prior.level_cv**2))
    local = math.sqrt(math.log1p(prior.sleeper_cv**2))
    z = level * rng.standard_normal((members, 1)) + _draw(
        members, local, x, prior.correlation_length, rng
    )
    if prior.gamma_median is not None:
        z = z + prior_offset(problem, prior)[None, :]
    sd = [prior.scalar_sd.get(n, DEFAULT_SCALAR_SD[n]) for n in problem.free]
    theta = rng.standard_normal((members, len(sd))) * np.array(sd)
    if not problem.subgrade:
        return np.hstack([z, theta])
    sg = prior.scalar_sd.get(SUBGRADE, DEFAULT_SUBGRADE_SD)  # drawn last: the rest as before
    return np.hstack([z, theta, sg * rng.standard_normal((members, len(problem.subgrade)))])


def prior_offset(problem: Problem, prior: Prior) -> np.ndarray:
    """The prior's median of each settling sleeper's z = ln(gamma / gamma_0) (sleepers,) [-]:
    0 at the design's law, ln(gamma_median / the law's gamma of its support) with a
    ``gamma_median`` (the settlement factor, as glued ballast's, kept on both).

    Parameters
    ----------
    problem : the assimilation's inputs
    prior : the prior
    """
    if prior.gamma_median is None:
        return np.zeros(problem.n_sleepers)
    law: Any = problem.law  # a law with a gamma per bedding (Varandas, Table 4-3)
    bedding = problem.layout.support_bedding[problem.settles]
    return np.log(prior.gamma_median / law.gamma(bedding, np.ones(bedding.size)))


@dataclass(frozen=True)
class Assimilation:
    """An assimilation's ensembles and the posterior's runs (s stages = n_a + 1).

    Attributes
    ----------
    problem, surveys, prior, settings : its inputs
    params : the ensemble of each stage (s, members, parameters) [-]; the last is the
        posterior
    predicted : each stage's prediction of the observations (s, members, q) [m]
        (NaN for a failed member)
    posterior : the posterior members' runs to the horizon
    horizon : the forecast's traffic [axle loads]
    failed : failed members of each stage (s,) [-]
    key : the hash of the inputs the stored runs are kept under
    """

    problem: Problem
    surveys: Surveys
    prior: Prior
    settings: Settings
    params: np.ndarray
    predicted: np.ndarray
    posterior: list[MemberRun]
    horizon: float
    failed: np.ndarray
    key: str

    @property
    def n_sleepers(self) -> int:
        """Number of settling sleepers (parameters before the law's) [-]."""
        return self.problem.n_sleepers

    def subgrade_modulus(self, stage: int = -1) -> np.ndarray:
        """The subgrade bedding modulus of each freed section in each member of a stage
        (members, sections) [N/m^3] (bounded as the member's design has it)."""
        n, k = self.n_sleepers, len(self.problem.free)
        s = np.clip(self.params[stage][:, n + k :], -SUBGRADE_LOG_RANGE, SUBGRADE_LOG_RANGE)
        return self.problem.subgrade_base[None, :] * np.exp(s)

    def gamma(self, stage: int = -1) -> np.ndarray:
        """gamma of every settling sleeper in each member of a stage (members, sleepers) [m]."""
        return self.gamma_base[None, :] * np.exp(self.params[stage][:, : self.n_sleepers])

    @property
    def gamma_base(self) -> np.ndarray:
        """The law's gamma of each settling sleeper [m]: the prior's median, unless the
        prior gives its own (``gamma_median``, :func:`prior_offset`)."""
        lay, s = self.problem.layout, self.problem.settles
        law: Any = self.problem.law  # a law with a gamma per bedding (Varandas, Table 4-3)
        return law.gamma(lay.support_bedding[s], lay.settlement_factor[s])

    @property
    def spread_ratio(self) -> np.ndarray:
        """Posterior over prior standard deviation of every parameter [-]."""
        prior = self.params[0].std(axis=0, ddof=1)
        return self.params[-1].std(axis=0, ddof=1) / np.where(prior > 0, prior, np.nan)

    def diagnostics(self) -> dict:
        """Which parameters the data identify (see :data:`NOT_IDENTIFIED`).

        Returns
        -------
        diagnostics : ``spread_ratio`` per sleeper, ``not_identified_seats``, per freed
            law parameter its spread ratio, its posterior correlation with gamma's
            level (the mean log gamma of the measured sleepers) and ``identified``;
            ``not_identified``: lines saying which and why
        """
        n, ratio = self.n_sleepers, self.spread_ratio
        lay = resolve_layout(self.problem.design)
        seats = lay.number[self.problem.settles]
        post = self.params[-1]
        measured = np.isin(self.problem.settles, self.surveys.seat)
        level = post[:, :n][:, measured].mean(axis=1)
        lines, scalars, common = [], {}, {}
        bad = seats[ratio[:n] > NOT_IDENTIFIED]
        if bad.size:
            lines.append(
                f"gamma at {bad.size} of {n} sleepers (seats {_ranges(bad)}): "
                "posterior spread close to the prior's"
            )
        if self.surveys.has_level:
            common = self._common_level()
            if not common["identified"]:
                lines.append(common["why"])
        names = [*self.problem.free, *(f"subgrade:{s}" for s in self.problem.subgrade_names)]
        for k, name in enumerate(names):
            t = post[:, n + k]
            corr = float(np.corrcoef(t, level)[0, 1]) if t.std() > 0 and level.std() > 0 else 0.0
            r = float(ratio[n + k])
            ok = r <= NOT_IDENTIFIED and abs(corr) <= NOT_IDENTIFIED
            scalars[name] = {"spread_ratio": r, "correlation_with_gamma": corr, "identified": ok}
            if not ok:
                why = (
                    f"posterior spread {r:.2f} of the prior's"
                    if r > NOT_IDENTIFIED
                    else f"only its combination with gamma: posterior correlation {corr:.2f}"
                )
                lines.append(f"{_said(name)}: {why}")
        out = {
            "spread_ratio": ratio[:n],
            "not_identified_seats": bad,
            "scalars": scalars,
            "not_identified": lines,
        }
        if common:
            out["common_level"] = {k: common[k] for k in ("spread_ratio", "identified")}
        return out

    def _common_level(self) -> dict:
        """Whether the data identify gamma's level common to the track: the posterior
        over the prior spread of the mean log gamma of the sleepers the data see (a
        level survey's sleepers and those within a filter's footprint)."""
        n, sv = self.n_sleepers, self.surveys
        xp = self.problem.layout.x[self.problem.settles]
        seen = (footprint_distance((xp, xp), _footprints(sv)) == 0).any(axis=1)
        spread = [self.params[s][:, :n][:, seen].mean(axis=1).std(ddof=1) for s in (0, -1)]
        r = float(spread[1] / spread[0]) if spread[0] > 0 else math.nan
        ok = bool(r <= NOT_IDENTIFIED)
        title = LEVEL_FILTERS[str(sv.level_filter)].title
        why = (
            f"gamma's level common to the track: posterior spread {r:.2f} of the prior's. "
            f"{title} removes the long wavelengths of the level (a uniform settlement is "
            "invisible through it): the data identify gamma's differences between the "
            "sleepers, not its level, and the posterior's mean gamma is its prior's"
        )
        return {"spread_ratio": r, "identified": ok, "why": why}


def _said(name: str) -> str:
    """A diagnostic's name as a line says it ("subgrade:a": the subgrade modulus of
    section 'a')."""
    if name.startswith("subgrade:"):
        return f"the subgrade modulus of section '{name.partition(':')[2]}'"
    return name


def _ranges(seats: np.ndarray) -> str:
    """Seat numbers as runs: '1-12, 15, 20-22'."""
    out, start = [], 0
    for k in range(1, len(seats) + 1):
        if k == len(seats) or seats[k] != seats[k - 1] + 1:
            a, b = seats[start], seats[k - 1]
            out.append(f"{a}" if a == b else f"{a}-{b}")
            start = k
    return ", ".join(out)


def _key(problem: Problem, surveys: Surveys, prior: Prior, settings: Settings) -> str:
    data = np.concatenate(
        [
            surveys.traffic,
            surveys.value,
            surveys.sigma,
            surveys.seat.astype(float),
            surveys.survey.astype(float),
        ]
    )
    parts = {
        "design": fingerprint(problem.design),
        "vehicle": fingerprint(problem.vehicle),
        "law": fingerprint(problem.law),
        "run": [problem.speed, problem.direction, list(problem.free), list(problem.stops)],
        "options": canonical(problem.options),
        "pass": canonical(problem.pass_content),  # the profile among the options, as before
        "data": hashlib.sha256(data.tobytes()).hexdigest()
        + surveys.reference
        + _level_key(surveys),
        "prior": content_fields(prior),
        "settings": asdict(settings),
        "version": __version__,
    }
    if problem.mix is not None:  # added only under a mix: the keys of one train stay theirs
        parts["mix"] = problem.mix.describe()
    if problem.subgrade:  # added only with the subgrade freed, likewise
        parts["subgrade"] = list(problem.subgrade)
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:20]


def _level_key(surveys: Surveys) -> str:
    """What the key adds for a recording car's level (nothing without one)."""
    if not surveys.has_level:
        return ""
    assert surveys.is_level is not None and surveys.x is not None
    data = np.concatenate([surveys.is_level.astype(float), surveys.x])
    return f"level:{surveys.level_filter}:" + hashlib.sha256(data.tobytes()).hexdigest()


def _observe(problem: Problem, surveys: Surveys, run: MemberRun) -> np.ndarray:
    """A run's prediction of the observations beyond the reference (q,) [m]."""
    first = int(np.flatnonzero(problem.layout.in_design)[0])
    if run.error:
        return np.full(int(surveys.observed.sum()), np.nan)
    j = surveys.seat - first
    g = run.at_surveys[surveys.survey, j]
    if surveys.reference == "first-survey":
        g = g - run.at_surveys[0, j]
    if surveys.has_level:
        assert surveys.is_level is not None
        g[surveys.is_level] = _observe_level(problem, surveys, run)
    return g[surveys.observed]


def _observe_level(problem: Problem, surveys: Surveys, run: MemberRun) -> np.ndarray:
    """A run's loaded level at each survey through the car's filter, at the measured
    positions of the level observations, relative to the reference [m]."""
    if run.level_at_surveys is None:
        raise AssimilationError(
            "forward: the forward model records no loaded level, which a recording "
            "car's level needs"
        )
    assert surveys.is_level is not None and surveys.x is not None
    lay, lv = problem.layout, surveys.is_level
    at = surveys.x[lv]
    f = filtered_at(str(surveys.level_filter), lay.x[lay.in_design], run.level_at_surveys, at)
    k = np.arange(at.size)
    g = f[surveys.survey[lv], k]
    if surveys.reference == "first-survey":
        g = g - f[0, k]
    return g


def _footprints(surveys: Surveys) -> tuple[np.ndarray, np.ndarray]:
    """Start and end of the stretch each observation beyond the reference sees [m]."""
    assert surveys.is_level is not None and surveys.x is not None
    obs = surveys.observed
    f = LEVEL_FILTERS[str(surveys.level_filter)]
    lv, x = surveys.is_level[obs], surveys.x[obs]
    return x - np.where(lv, f.behind, 0.0), x + np.where(lv, f.ahead, 0.0)


def _tapers(problem: Problem, surveys: Surveys, half_width: float):
    """Localisation of C_md and C_dd by distance; law parameters are not localised.

    A recording car's level datum sees the sleepers within its filter's footprint
    (:mod:`.level`; the chord's is 8.6 m long, from 2.6 m behind the measured point to
    6 m ahead): its taper is centred on the footprint's middle and widened by half the
    footprint's length, so that the taper about a measured point alone does not cut
    off sleepers the datum depends on. Between two data the width is the widest one's
    (one width for all keeps the taper a correlation, positive definite, as the update
    needs). Twins with the closed form chose this over a taper of 1 over the whole
    footprint and the half-width beyond it, whose update was overconfident (docs).
    """
    if half_width <= 0:
        return None, None
    x = resolve_layout(problem.design).x
    xp = x[problem.settles]
    if surveys.has_level:
        lo, hi = _footprints(surveys)
        c, w = (lo + hi) / 2, half_width + (hi - lo) / 2
        md = gaspari_cohn((xp[:, None] - c[None, :]) / w[None, :])
        md = np.vstack([md, np.ones((_globals(problem), c.size))])
        return md, gaspari_cohn((c[:, None] - c[None, :]) / w.max())
    xd = x[surveys.seat[surveys.observed]]
    md = gaspari_cohn((xp[:, None] - xd[None, :]) / half_width)
    md = np.vstack([md, np.ones((_globals(problem), xd.size))])
    dd = gaspari_cohn((xd[:, None] - xd[None, :]) / half_width)
    return md, dd


def _globals(problem: Problem) -> int:
    """Number of the parameters beyond the sleepers': freed law parameters, subgrade
    sections [-]."""
    return len(problem.free) + len(problem.subgrade)


def _groups(problem: Problem, surveys: Surveys) -> np.ndarray:
    """The group of each observation that the global parameters learn from (see
    :func:`~.esmda.esmda_update`): its survey; with the subgrade freed, its survey and
    the design section it lies in, so that the sections' moduli see their own data."""
    obs = surveys.observed
    groups = surveys.survey[obs]
    if not problem.subgrade:
        return groups
    x = problem.layout.x[surveys.seat] if surveys.x is None else surveys.x
    ends = np.array([b for _, b in problem.design.section_bounds])
    sec = np.minimum(np.searchsorted(ends, x[obs] - 1e-9), ends.size - 1)
    return groups * ends.size + sec


def _run_stage(problem, params, traffic, stop_at, key, stage, store, client, progress, forward):
    runs: list[MemberRun | None] = [None] * len(params)
    todo = []
    for j, p in enumerate(params):
        got = store.load(key, stage, j, p) if store is not None else None
        if got is not None:
            runs[j] = got
            if progress:
                progress(stage, j, got)
        else:
            todo.append(j)

    def done(j, run):
        runs[j] = run
        if store is not None:
            store.save(key, stage, j, params[j], run)
        if progress:
            progress(stage, j, run)

    if client is None:
        for j in todo:
            done(j, forward(problem, params[j], traffic, stop_at))
    elif todo:
        from distributed import as_completed  # the optional extra of the studies

        futs = {
            client.submit(forward, problem, params[j], traffic, stop_at, pure=False): j
            for j in todo
        }
        for fut in as_completed(futs):
            done(futs[fut], fut.result())
    return runs


def assimilate(
    problem: Problem,
    surveys: Surveys,
    prior: Prior = Prior(),
    settings: Settings = Settings(),
    *,
    store: MemberStore | None = None,
    client=None,
    progress: Callable[[int, int, MemberRun], None] | None = None,
    forward: Callable[..., MemberRun] = run_member,
) -> Assimilation:
    """Calibrate gamma per sleeper (and the freed law parameters) to level surveys.

    Parameters
    ----------
    problem : the forward model's inputs (its ``stops`` are replaced by the surveys')
    surveys : the measurements (:func:`~.data.surveys_on`)
    prior : the prior
    settings : ensemble size, assimilations, seed, localisation, horizon
    store : where each member's run of each stage is kept, and found when run again
    client : a dask.distributed client to run the members on; None: one after another
    progress : called with (stage, member, run) as each run is finished or found
    forward : the forward model, called as ``forward(problem, params, traffic,
        stop_at)`` (:func:`~.forward.run_member`, the long-term loop, by default; a
        module-level function, so that Dask can send it)

    Raises
    ------
    AssimilationError
        A freed parameter the law does not have.
    NumericalError
        When fewer than two members of a stage ran.
    """
    bad = [n for n in problem.free if n not in SCALARS or not hasattr(problem.law, n)]
    if bad:
        raise AssimilationError(
            f"free: {bad[0]!r} is not a parameter this law frees "
            f"(gamma, and of {', '.join(SCALARS)})"
        )
    problem = replace(problem, stops=tuple(float(t) for t in surveys.traffic))
    last = float(surveys.traffic[-1])
    horizon = max(settings.horizon or 5.0 * last, last)
    key = _key(problem, surveys, prior, settings)
    d_obs = surveys.value[surveys.observed]
    sd = surveys.sigma[surveys.observed]
    md, dd = _tapers(problem, surveys, settings.localisation)
    groups = _groups(problem, surveys)  # a law parameter learns from survey means
    m = prior_ensemble(problem, prior, settings.members, settings.seed)
    stages, predicted, failed = [], [], []
    for i, alpha in enumerate(inflation(settings.iterations)):
        runs = _run_stage(problem, m, last, None, key, i, store, client, progress, forward)
        g = np.array([_observe(problem, surveys, r) for r in runs])
        ok = np.array([not r.error for r in runs])
        stages.append(m.copy())
        predicted.append(g)
        failed.append(int((~ok).sum()))
        if ok.sum() < 2:
            raise NumericalError(
                f"assimilation stage {i}: {int((~ok).sum())} of {len(runs)} "
                f"members failed ({next(r.error for r in runs if r.error)})"
            )
        rng = np.random.default_rng(np.random.SeedSequence([settings.seed, i + 1]))
        if not ok.all():  # a failed member takes the place of a random one that ran
            src = rng.choice(np.flatnonzero(ok), size=int((~ok).sum()))
            m[~ok], g[~ok] = m[src], g[src]
            log.warning("stage %d: %d member(s) failed, replaced", i, int((~ok).sum()))
        scalars = np.arange(problem.n_sleepers, m.shape[1])
        m = esmda_update(m, g, d_obs, sd, alpha, rng, md, dd, scalars, groups)
    runs = _run_stage(
        problem, m, horizon, "SR_lim", key, settings.iterations, store, client, progress, forward
    )
    stages.append(m.copy())
    predicted.append(np.array([_observe(problem, surveys, r) for r in runs]))
    failed.append(sum(bool(r.error) for r in runs))
    return Assimilation(
        problem,
        surveys,
        prior,
        settings,
        np.array(stages),
        np.array(predicted),
        runs,
        horizon,
        np.array(failed),
        key,
    )
