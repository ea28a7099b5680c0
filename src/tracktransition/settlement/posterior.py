"""The posterior of a settlement law's parameters given a settlement test: emcee and ArviZ.

The unknowns of each least-squares problem of :mod:`~.fit` (one curve, or all curves
with their shared parameters), theta = ln p, and the noise level ln sigma, are sampled
by emcee's ensemble sampler from

    ln P = -n ln sigma - r.r / (2 sigma^2) + const,

with flat priors on theta within the fit's search range (p from its start value
divided to multiplied by :data:`~.fit.SEARCH_RANGE`: log-uniform) and on ln sigma
(Jeffreys' prior). The walkers start around the least-squares answer and move by
differential evolution (80 %) and its snooker variant (20 %), which the emcee
documentation suggests for a few correlated parameters: their autocorrelation comes
out a few times shorter than with the default stretch move.

ArviZ gives the diagnostics, the walkers taken as chains: the rank-normalised split
R-hat and the bulk and tail effective sample sizes. A quantity counts as converged
with R-hat at most :data:`RHAT_MAX`, at least :data:`ESS_MIN` bulk draws, and at least
:data:`TAU_MIN` autocorrelation times after the burn-in (emcee's own rule for its
estimate). R-hat's 1.01 of Vehtari et al. (2021) is meant for independent chains; an
ensemble's walkers are not, and read as chains they stay a little above it however long
they run, so the looser 1.05 stands here beside the two rules on the draws. A
parameter that the test does not determine wanders over its prior and fails them.

References
----------
Foreman-Mackey, Hogg, Lang & Goodman (2013), emcee: the MCMC hammer. PASP 125, 306.
Vehtari, Gelman, Simpson, Carpenter & Bürkner (2021), Rank-normalization, folding, and
localization: an improved R-hat. Bayesian Analysis 16, 667.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from .fit import SEARCH_RANGE, LawFit, _residuals, _slots, law_values, with_values
from .measured import law_settlement

__all__ = ["Posterior", "sample_posterior", "credible_band", "RHAT_MAX", "ESS_MIN", "TAU_MIN"]

#: Largest R-hat of a converged quantity [-] (see the module text).
RHAT_MAX = 1.05
#: Fewest bulk effective draws of a converged quantity [-].
ESS_MIN = 400
#: Fewest autocorrelation times after the burn-in of a converged quantity [-].
TAU_MIN = 50
#: Range of the noise level's prior [m].
_SIGMA_RANGE = (1e-9, 1.0)


@dataclass(frozen=True)
class Posterior:
    """Posterior samples of one least-squares problem (one curve, or a joint fit).

    Attributes
    ----------
    curves : the curves of the problem
    labels : one per sampled quantity: a parameter's name (``"gamma"``), with its
        curve in a joint fit (``"gamma[rep 2]"``), and ``"sigma"`` last
    samples : values after the burn-in, (walkers, draws, quantities) [SI]
    level : level of the intervals [-]
    stats : per label: ``mean``, ``sd``, ``median``, ``lower``, ``upper`` (the
        equal-tailed interval of ``level``) [SI], ``r_hat``, ``ess_bulk``,
        ``ess_tail`` [-], ``tau`` (autocorrelation time) [steps], ``converged``
    acceptance : mean acceptance fraction of the walkers [-]
    autocorrelation : emcee's integrated autocorrelation time per quantity [steps]
        (emcee asks for at least 50 of them after the burn-in before it trusts them)
    steps, burn : steps run per walker, and those discarded [-]
    """

    curves: tuple[str, ...]
    labels: tuple[str, ...]
    samples: np.ndarray
    level: float
    stats: dict
    acceptance: float
    autocorrelation: np.ndarray
    steps: int
    burn: int

    @property
    def converged(self) -> bool:
        """Whether every quantity passed the diagnostics."""
        return all(s["converged"] for s in self.stats.values())

    def curve_samples(self, curve: str, names) -> np.ndarray:
        """The draws of one curve's parameters, walkers flattened: (draws, len(names)) [SI].

        Parameters
        ----------
        curve : one of :attr:`curves`
        names : the free parameters, in order
        """
        flat = self.samples.reshape(-1, self.samples.shape[-1])
        cols = [self.labels.index(n if n in self.labels else f"{n}[{curve}]") for n in names]
        return flat[:, cols]


def _log_probability(fit: LawFit, slots, curves, bounds):
    law, test, free = fit.start, fit.test, fit.free
    lo, hi = bounds
    n = sum(len(test.curves[i].cycles) for i in curves)

    def log_p(x):
        theta, log_sigma = x[:-1], x[-1]
        if np.any(theta < lo) or np.any(theta > hi):
            return -np.inf
        if not math.log(_SIGMA_RANGE[0]) < log_sigma < math.log(_SIGMA_RANGE[1]):
            return -np.inf
        r = _residuals(law, test, free, slots, curves, theta)
        return -n * log_sigma - float(r @ r) / (2.0 * math.exp(2.0 * log_sigma))

    return log_p


def _start(fit: LawFit, slots, curves, walkers: int, rng) -> np.ndarray:
    """Walkers around the least-squares answer: its covariance, 1e-3 to 0.1 in ln p."""
    theta, sd = [], []
    for c, n in slots:
        f = fit.curves[curves[0] if c is None else c]
        k = f.names.index(n)
        theta.append(math.log(f.value[k]))
        v = f.log_covariance[k, k]
        sd.append(min(max(math.sqrt(v), 1e-3), 0.1) if np.isfinite(v) else 1e-3)
    theta.append(math.log(max(fit.curves[curves[0]].sigma, 2 * _SIGMA_RANGE[0])))
    sd.append(1e-2)
    return np.array(theta) + rng.standard_normal((walkers, len(theta))) * np.array(sd)


def _diagnostics(labels, samples, level, tau):
    """Mean, sd, median, interval, R-hat and ESS per label (ArviZ, walkers as chains)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)  # ArviZ announces its refactor
        import arviz as az  # a second or more to import: only when sampling

    data = az.from_dict(posterior={lab: samples[:, :, k] for k, lab in enumerate(labels)})
    rhat, bulk = az.rhat(data), az.ess(data, method="bulk")
    tail = az.ess(data, method="tail")
    q = (0.5 - level / 2, 0.5, 0.5 + level / 2)
    out = {}
    long_enough = samples.shape[1] >= TAU_MIN * np.asarray(tau)
    for k, lab in enumerate(labels):
        x = samples[:, :, k].ravel()
        lo, med, hi = np.quantile(x, q)
        r, eb, et = float(rhat[lab]), float(bulk[lab]), float(tail[lab])
        out[lab] = {
            "mean": float(x.mean()),
            "sd": float(x.std(ddof=1)),
            "median": float(med),
            "lower": float(lo),
            "upper": float(hi),
            "r_hat": r,
            "ess_bulk": eb,
            "ess_tail": et,
            "tau": float(tau[k]),
            "converged": bool(r <= RHAT_MAX and eb >= ESS_MIN and long_enough[k]),
        }
    return out


def _sample_problem(fit, curves, walkers, steps, burn, seed, level):
    import emcee  # only when sampling

    slots = _slots(fit.free, fit.shared, curves)
    start = law_values(fit.start, fit.free)
    theta0 = np.log([start[fit.free.index(n)] for _, n in slots])
    span = math.log(SEARCH_RANGE)
    x0 = _start(fit, slots, curves, walkers, np.random.default_rng(seed))
    log_p = _log_probability(fit, slots, curves, (theta0 - span, theta0 + span))
    moves = [(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)]
    sampler = emcee.EnsembleSampler(walkers, x0.shape[1], log_p, moves=moves)
    sampler.random_state = np.random.RandomState(seed).get_state()
    sampler.run_mcmc(x0, steps, progress=False)
    kept = sampler.get_chain(discard=burn)  # (draws, walkers, k), in ln p
    tau = emcee.autocorr.integrated_time(kept, tol=0)  # an estimate; the rule is checked below
    chain = np.exp(np.swapaxes(kept, 0, 1))  # (walkers, draws, k)
    names = [fit.test.curves[c].name for c in curves]
    labels = [
        n if c is None or len(curves) == 1 else f"{n}[{names[curves.index(c)]}]" for c, n in slots
    ] + ["sigma"]
    return Posterior(
        curves=tuple(names),
        labels=tuple(labels),
        samples=chain,
        level=level,
        stats=_diagnostics(labels, chain, level, tau),
        acceptance=float(np.mean(sampler.acceptance_fraction)),
        autocorrelation=np.asarray(tau),
        steps=steps,
        burn=burn,
    )


def sample_posterior(
    fit: LawFit,
    walkers: int = 32,
    steps: int = 2000,
    burn: int | None = None,
    seed: int = 0,
) -> LawFit:
    """Sample the posterior of every problem of a least-squares fit.

    Parameters
    ----------
    fit : the least-squares fit (:func:`~.fit.fit_law`)
    walkers : emcee walkers, at least twice the sampled quantities [-]
    steps : steps per walker [-]
    burn : steps discarded at the start; None: a quarter of ``steps`` (the walkers start
        in the least-squares ellipse) [-]
    seed : seed of the walkers' start and of the sampler [-]

    Returns
    -------
    fit : ``fit`` with its ``posterior``, one :class:`Posterior` per problem

    Raises
    ------
    ValueError
        Too few walkers or steps, or a burn-in that leaves fewer than 10 steps.
    """
    burn = steps // 4 if burn is None else int(burn)
    if steps - burn < 10 or burn < 0:
        raise ValueError("steps, burn: at least 10 steps must remain after the burn-in")
    joint = bool(fit.shared)
    problems = [tuple(range(len(fit.curves)))] if joint else [(i,) for i in range(len(fit.curves))]
    out = []
    for k, curves in enumerate(problems):
        dims = len(_slots(fit.free, fit.shared, curves)) + 1
        if walkers < 2 * dims:
            raise ValueError(f"walkers: at least {2 * dims} for {dims} sampled quantities")
        out.append(
            _sample_problem(
                fit, curves, walkers, steps, burn, seed + k, fit.curves[curves[0]].level
            )
        )
    return replace(fit, posterior=tuple(out))


def credible_band(fit: LawFit, curve: int, cycles, draws: int = 200, seed: int = 0) -> np.ndarray:
    """The credible band of one curve's fitted law: the law run for posterior draws.

    Parameters
    ----------
    fit : a fit with its posterior (:func:`sample_posterior`)
    curve : the curve's index in the test
    cycles : where to answer [-]
    draws : posterior draws to run the law for [-]
    seed : seed of the choice of draws [-]

    Returns
    -------
    band : lower and upper end of the equal-tailed band of the fit's level, (2, len(cycles))
        [m]; without the measurement noise
    """
    c = fit.curves[curve]
    post = next(p for p in fit.posterior if c.curve in p.curves)
    samples = post.curve_samples(c.curve, fit.free)
    pick = np.random.default_rng(seed).choice(len(samples), min(draws, len(samples)), False)
    runs = np.array(
        [
            law_settlement(
                with_values(fit.start, fit.free, samples[k]),
                fit.test.phases,
                cycles,
                fit.test.bedding,
            )
            for k in pick
        ]
    )
    return np.quantile(runs, [0.5 - c.level / 2, 0.5 + c.level / 2], axis=0)
