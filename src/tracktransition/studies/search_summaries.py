"""The key figures of a search: an optimisation, a sensitivity or an uncertainty analysis.

One typed summary each (:class:`OptimisationSummary`, :class:`SensitivitySummary`,
:class:`UncertaintySummary`), made by one function each from what the search found;
``to_dict()`` is what the search's summary.json holds (the provenance apart), in the
order and with the names it has always had, so that ``report`` and ``rerun`` read it
as before (so they are not :class:`~tracktransition.evaluation.summaries.Summary`
classes, whose dict is their fields). Figures per output, design or threshold are
tables (dicts) of the summary, written out one entry per name ("best max_sr_mm",
"L123_U2: P10 traffic to SR_lim [MGT]").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..evaluation.summaries import figure

__all__ = [
    "OptimisationSummary",
    "SensitivitySummary",
    "UncertaintySummary",
    "optimisation_summary",
    "sensitivity_summary",
    "uncertainty_summary",
]


@dataclass(frozen=True)
class OptimisationSummary:
    """The key figures of an optimisation."""

    case: str = figure("", "the optimisation ('optimisation NAME')")
    trials: int = figure("", "finished trials")
    failed: int = figure("", "failed trials")
    feasible: int = figure("", "trials within every constraint")
    sampler: str = figure("", "Optuna's sampler")
    searches: list[int] | None = figure(
        "", "the finished trials of each independent search (restart_after)", optional=True
    )
    objectives: list[str] = figure("", "each objective's direction and output")
    scatter: dict | None = figure("", "the scatter of the robust objectives", optional=True)
    best_trial: int | None = figure("", "the best trial (None: no feasible trial)")
    #: the best trial's outputs, then its variables, by name
    best: dict = figure("", "the best trial's outputs and variables")
    pareto_trials: list[int] = figure("", "the trials of the Pareto front (the best, for one)")
    references: dict = figure("", "each reference design's outputs")

    def to_dict(self) -> dict:
        """The figures as summary.json holds them: the best trial's as "best NAME"."""
        return {
            "case": self.case,
            "trials": self.trials,
            "failed": self.failed,
            "feasible": self.feasible,
            "sampler": self.sampler,
            **({} if self.searches is None else {"searches": list(self.searches)}),
            "objectives": list(self.objectives),
            **({} if self.scatter is None else {"scatter": self.scatter}),
            "best_trial": self.best_trial,
            **{f"best {k}": v for k, v in self.best.items()},
            "pareto_trials": list(self.pareto_trials),
            "references": self.references,
        }


def optimisation_summary(spec, trials, front, references: dict) -> OptimisationSummary:
    """The key figures of an optimisation.

    Parameters
    ----------
    spec : the optimisation (:class:`~tracktransition.studies.optimise.OptimisationSpec`)
    trials : every finished trial (:class:`~tracktransition.studies.optimise.Trial`)
    front : the Pareto trials (the best one first)
    references : reference design name -> its outputs
    """
    best = front[0] if front else None
    return OptimisationSummary(
        case=f"optimisation {spec.name}",
        trials=len(trials),
        failed=sum(t.state == "FAIL" for t in trials),
        feasible=sum(t.feasible for t in trials),
        sampler=spec.sampler,
        searches=None if spec.restart_after is None else _per_search(spec, trials),
        objectives=[f"{o.direction} {o.key}" for o in spec.objectives],
        scatter=None if spec.scatter is None else _scatter(spec.scatter),
        best_trial=None if best is None else best.number,
        best={} if best is None else {**best.outputs, **best.values},
        pareto_trials=[t.number for t in front],
        references=references,
    )


def _per_search(spec, trials) -> list[int]:
    """How many of ``trials`` each search holds (``spec.search_of``)."""
    counts = [0] * (1 + max((spec.search_of(t.number) for t in trials), default=0))
    for t in trials:
        counts[spec.search_of(t.number)] += 1
    return counts


def _scatter(scatter) -> dict:
    """The scatter of the robust objectives, in the units of the file."""
    return {
        "samples": scatter.samples,
        "seed": scatter.seed,
        "subgrade_cv": scatter.cv,
        "correlation_length_m": scatter.correlation_length,
        "model": scatter.model,
        "gamma_cv": scatter.gamma_cv,
        "common_random_numbers": "sample i has the same seeds in every trial",
    }


@dataclass(frozen=True)
class SensitivitySummary:
    """The key figures of a sensitivity analysis."""

    case: str = figure("", "the analysis ('sensitivity NAME')")
    inputs: int = figure("", "inputs D")
    samples: int = figure("", "N of the Sobol' design")
    points: int = figure("", "points (cases): N (D + 2)")
    outputs: list[str] = figure("", "the outputs")
    #: per output: the input of the largest total index, with it and its half-width
    largest_st: dict = figure("", "the input of each output's largest total index")

    def to_dict(self) -> dict:
        """The figures as summary.json holds them: "largest ST of OUTPUT" each."""
        return {
            "case": self.case,
            "inputs": self.inputs,
            "samples": self.samples,
            "points": self.points,
            "outputs": list(self.outputs),
            **{f"largest ST of {o}": text for o, text in self.largest_st.items()},
        }


def sensitivity_summary(spec, points: np.ndarray, indices) -> SensitivitySummary:
    """The key figures of a sensitivity analysis.

    Parameters
    ----------
    spec : the analysis (:class:`~tracktransition.studies.sensitivity.SensitivitySpec`)
    points : the Sobol' design, one row per point
    indices : the indices per output (:class:`~tracktransition.studies.sensitivity.Indices`)
    """
    return SensitivitySummary(
        case=f"sensitivity {spec.name}",
        inputs=len(spec.inputs),
        samples=spec.samples,
        points=int(points.shape[0]),
        outputs=list(spec.outputs),
        largest_st={ix.output: _largest(ix) for ix in indices},
    )


def _largest(ix) -> str:
    if not np.isfinite(ix.ST).any():
        return f"not computed ({ix.n_failed} points failed)" if ix.n_failed else "no variation"
    j = int(np.nanargmax(ix.ST))
    return f"{ix.inputs[j]} ({ix.ST[j]:.3f} +/- {ix.ST_conf[j]:.3f})"


@dataclass(frozen=True)
class UncertaintySummary:
    """The key figures of an uncertainty analysis (None: never reached in the run)."""

    case: str = figure("", "the analysis ('uncertainty NAME')")
    samples: int = figure("", "samples per design")
    designs: list[str] = figure("", "the designs compared")
    #: per design: the P90 of the final largest SR value [mm]
    p90_final_max_sr_mm: dict = figure("mm", "P90 of the final largest SR value, by design")
    #: per design and threshold: the P10 of the traffic to it [MGT]
    p10_mgt_to: dict = figure("MGT", "P10 of the traffic to each threshold, by design")
    #: per design and threshold: the probability that the run reaches it [-]
    p_reached: dict = figure("", "probability of each threshold within the run, by design")

    def to_dict(self) -> dict:
        """The figures as summary.json holds them: "DESIGN: ..." each."""
        out: dict = {"case": self.case, "samples": self.samples, "designs": list(self.designs)}
        for d in self.designs:
            out[f"{d}: P90 of the final largest SR [mm]"] = self.p90_final_max_sr_mm[d]
            for k, p10 in self.p10_mgt_to[d].items():
                out[f"{d}: P10 traffic to {k} [MGT]"] = p10
                out[f"{d}: probability of {k} within the run"] = self.p_reached[d][k]
        return {k: (None if isinstance(v, float) and math.isinf(v) else v) for k, v in out.items()}


def uncertainty_summary(spec, stats: dict) -> UncertaintySummary:
    """The key figures of an uncertainty analysis.

    Parameters
    ----------
    spec : the analysis (:class:`~tracktransition.studies.uncertainty.UncertaintySpec`)
    stats : design -> :func:`~tracktransition.studies.uncertainty.statistics`
    """
    p90, p10, reached = {}, {}, {}
    for d, st in stats.items():
        final = st["final_max_sr_mm"]
        p90[d] = float(np.percentile(final, 90)) if final.size else None
        p10[d] = {k: row["P10_mgt"] for k, row in st["to_threshold"].items()}
        reached[d] = {k: row["p_reached"] for k, row in st["to_threshold"].items()}
    return UncertaintySummary(
        case=f"uncertainty {spec.name}",
        samples=spec.samples,
        designs=list(stats),
        p90_final_max_sr_mm=p90,
        p10_mgt_to=p10,
        p_reached=reached,
    )
