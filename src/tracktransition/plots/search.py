"""Figures of optimisation, sensitivity and uncertainty (PNG files in the result folder)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ..io.names import (
    CONVERGENCE_PNG,
    EXCEEDANCE_PROBABILITY_PNG,
    FAN_CHART_PNG,
    MC_CONVERGENCE_PNG,
    PARALLEL_COORDINATES_PNG,
    PARETO_FRONT_PNG,
    SOBOL_INDICES_PNG,
)
from .figure import pyplot, save
from .labels import field_label, variable_label

__all__ = ["plot_optimisation", "plot_sensitivity", "plot_uncertainty"]


def _wrapped(text: str, width: int = 55) -> str:
    return "\n".join(textwrap.wrap(text, width))


def _objective_label(output: str) -> str:
    """An objective's output by its label (a scalarised objective's text as it is; a
    robust objective's "P90 of <output>" with the output's label)."""
    head, of, name = output.partition(" of ")
    if of and head[:1] == "P" and " " not in name:
        return f"{head} over the scatter of {field_label(name)}"
    return field_label(output) if " " not in output else output


def _legend_outside(ax, **kw) -> None:
    """The legend to the right of the axes, clear of the data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)


def _sign(o) -> float:
    return 1.0 if o.direction == "minimize" else -1.0


def _convergence(plt, spec, trials, references):
    from ..studies.optimise import Objective, achievement

    fig, ax = plt.subplots(figsize=(9, 4))
    n = [t.number for t in trials if t.feasible]
    if spec.scalarise:
        name = spec.references[0]
        ref = references[name]
        o = Objective(f"largest ratio to {name} (below 1: better in every objective)")
        y = [achievement(t.outputs, ref, spec.objectives) for t in trials if t.feasible]
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
    else:
        o = spec.objectives[0]
        y = [t.outputs[o.key] for t in trials if t.feasible]
    ax.plot(n, y, "o", ms=4, alpha=0.6, label="feasible trial")
    if y:
        best = np.minimum.accumulate(_sign(o) * np.asarray(y)) * _sign(o)
        ax.step(n, best, where="post", color="C3", label="best so far")
    bad = [t.number for t in trials if not t.feasible]
    if bad:
        ax.plot(bad, [ax.get_ylim()[1]] * len(bad), "x", color="0.5", label="infeasible or failed")
    ax.set_xlabel("trial")
    ax.set_ylabel(_wrapped(_objective_label(o.key), 40))
    ax.set_title(_wrapped(f"Convergence of the search: {o.direction} {_objective_label(o.key)}"))
    _legend_outside(ax)
    return fig


def _pareto(plt, spec, trials, front, references):
    a, b = spec.objectives[0].key, spec.objectives[1].key
    fig, ax = plt.subplots(figsize=(9, 5))
    ok = [t for t in trials if t.feasible]
    ax.plot(
        [t.outputs[a] for t in ok],
        [t.outputs[b] for t in ok],
        "o",
        color="0.6",
        ms=4,
        label="feasible trials",
    )
    f = sorted(front, key=lambda t: t.outputs[a])
    ax.plot(
        [t.outputs[a] for t in f], [t.outputs[b] for t in f], "o-", color="C3", label="Pareto front"
    )
    for name, outs in references.items():
        if outs.get(a) is not None and outs.get(b) is not None:
            ax.plot(outs[a], outs[b], "*", ms=14, label=f"reference {name}")
    ax.set_xlabel(_wrapped(_objective_label(a), 60))
    ax.set_ylabel(_wrapped(_objective_label(b), 40))
    ax.set_title("Pareto front of the feasible trials")
    _legend_outside(ax)
    return fig


def _parallel(plt, spec, trials):
    nums = [v for v in spec.variables if v.choices is None]
    ok = [t for t in trials if t.feasible]
    if not nums or not ok:
        return None
    o = spec.objectives[0]
    fig, ax = plt.subplots(figsize=(max(7, 1.6 * len(nums) + 1.5), 4.8))
    score = np.array([t.outputs[o.key] for t in ok])
    cmap = pyplot().get_cmap("viridis_r" if o.direction == "minimize" else "viridis")
    norm = (score - score.min()) / (np.ptp(score) or 1.0)
    # one variable: a line through one point draws nothing, so a dot per trial
    style = {"marker": "o", "ms": 5, "ls": "none"} if len(nums) == 1 else {"lw": 1}
    for t, c in zip(ok, norm):
        y = [(t.values[v.label] - v.low) / (v.high - v.low) for v in nums]
        ax.plot(range(len(nums)), y, color=cmap(c), alpha=0.7, **style)
    ax.set_xticks(range(len(nums)))
    ax.set_xticklabels(
        [
            f"{_wrapped(variable_label(v.label), 18)}\n{v.low:g} to {v.high:g} {v.unit}"
            for v in nums
        ],
        fontsize=7,
    )
    ax.set_ylabel("position in the range (0 = low, 1 = high)")
    lo, hi = score.min(), score.max()
    bar = fig.colorbar(
        pyplot().cm.ScalarMappable(
            norm=pyplot().Normalize(lo, hi if hi > lo else lo + 1), cmap=cmap
        ),
        ax=ax,
    )
    bar.set_label(_wrapped(_objective_label(o.key), 30), fontsize=8)
    ax.set_title(_wrapped(f"Each feasible trial, coloured by {_objective_label(o.key)}", 70))
    return fig


def plot_optimisation(out: Path, spec, trials, front, references: dict) -> list[Path]:
    """convergence.png, pareto_front.png (two or more objectives), parallel_coordinates.png.

    Parameters
    ----------
    out : the folder
    spec : the optimisation
    trials : its finished trials
    front : the Pareto trials
    references : reference design -> its outputs (stars on the Pareto front)
    """
    plt = pyplot()
    out = Path(out)
    paths = [save(_convergence(plt, spec, trials, references), out / CONVERGENCE_PNG)]
    if len(spec.objectives) > 1 and front:
        paths.append(save(_pareto(plt, spec, trials, front, references), out / PARETO_FRONT_PNG))
    fig = _parallel(plt, spec, trials)
    if fig is not None:
        paths.append(save(fig, out / PARALLEL_COORDINATES_PNG))
    return paths


def plot_sensitivity(out: Path, indices) -> list[Path]:
    """sobol_indices.png: S1 and ST per input with their confidence intervals.

    Parameters
    ----------
    out : the folder
    indices : per output (:class:`~tracktransition.studies.sensitivity.Indices`)
    """
    plt = pyplot()
    fig, axes = plt.subplots(len(indices), 1, figsize=(9, 2.6 * len(indices) + 0.6), squeeze=False)
    for ax, ix in zip(axes[:, 0], indices):
        x = np.arange(len(ix.inputs))
        ax.bar(x - 0.2, ix.S1, 0.4, yerr=ix.S1_conf, capsize=3, label="first order S1")
        ax.bar(x + 0.2, ix.ST, 0.4, yerr=ix.ST_conf, capsize=3, label="total ST")
        ax.set_xticks(x)
        ax.set_xticklabels([_wrapped(i, 24) for i in ix.inputs], fontsize=7)
        ax.set_ylabel("Sobol index")
        failed = f" ({ix.n_failed} points failed)" if ix.n_failed else ""
        ax.set_title(_wrapped(field_label(ix.output) + failed, 90), fontsize=10)
        ax.axhline(0, color="k", lw=0.5)
        if not np.isfinite(ix.ST).any():
            why = "failed points" if ix.n_failed else "the output is the same at every point"
            ax.text(
                0.5,
                0.5,
                f"no indices: {why}",
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=9,
                color="0.3",
            )
        _legend_outside(ax, fontsize=8)
    return [save(fig, Path(out) / SOBOL_INDICES_PNG)]


def plot_uncertainty(out: Path, stats: dict) -> list[Path]:
    """fan_chart.png, exceedance_probability.png and mc_convergence.png.

    Parameters
    ----------
    out : the folder
    stats : design -> :func:`~tracktransition.studies.uncertainty.statistics`
    """
    plt = pyplot()
    out = Path(out)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for k, (d, st) in enumerate(stats.items()):
        x = st["grid_mgt"]
        for ax, key, label in (
            (axes[0], "max_sr_mm", "largest SR value [mm]"),
            (axes[1], "max_gap_mm", "largest gap [mm]"),
        ):
            ax.fill_between(
                x, st[key]["P10"], st[key]["P90"], color=f"C{k}", alpha=0.25, label=f"{d}: P10-P90"
            )
            ax.plot(x, st[key]["P50"], color=f"C{k}", label=f"{d}: P50")
            ax.set_xlabel("traffic [MGT]")
            ax.set_ylabel(label)
    first = next(iter(stats.values()))
    for name, v in first["thresholds_mm"].items():
        axes[0].axhline(v, color="k", ls=":", lw=0.8)
        axes[0].text(0, v, f" {name}", va="bottom", fontsize=7)
    axes[1].legend(
        *axes[0].get_legend_handles_labels(),
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
    )
    axes[0].set_title("Percentile fan of the largest SR value")
    axes[1].set_title("Percentile fan of the largest gap")
    paths = [save(fig, out / FAN_CHART_PNG)]
    fig, ax = plt.subplots(figsize=(9, 4.2))
    for k, (d, st) in enumerate(stats.items()):
        for j, (name, p) in enumerate(st["p_exceed"].items()):
            se = st["p_exceed_se"][name]
            ax.plot(st["grid_mgt"], p, color=f"C{k}", ls=["-", "--", ":"][j], label=f"{d}: {name}")
            ax.fill_between(st["grid_mgt"], p - 2 * se, p + 2 * se, color=f"C{k}", alpha=0.1)
    ax.set_xlabel("traffic [MGT]")
    ax.set_ylabel("probability of exceedance")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(
        _wrapped("Probability that the largest SR value exceeds each threshold (band: 2 SE)")
    )
    _legend_outside(ax, fontsize=7)
    paths.append(save(fig, out / EXCEEDANCE_PROBABILITY_PNG))
    fig, ax = plt.subplots(figsize=(9, 4.2))
    for k, (d, st) in enumerate(stats.items()):
        c = st["convergence"]
        ax.plot(c["n"], c["mean"], color=f"C{k}", label=f"{d}: mean")
        ax.fill_between(
            c["n"],
            c["mean"] - 2 * c["se_mean"],
            c["mean"] + 2 * c["se_mean"],
            color=f"C{k}",
            alpha=0.15,
        )
        ax.plot(c["n"], c["P90"], color=f"C{k}", ls="--", label=f"{d}: P90")
    ax.set_xlabel("number of samples")
    ax.set_ylabel("final largest SR value [mm]")
    ax.set_title(_wrapped("Monte Carlo convergence (band: mean +/- 2 standard errors)"))
    _legend_outside(ax, fontsize=7)
    paths.append(save(fig, out / MC_CONVERGENCE_PNG))
    return paths
