"""How sure: Monte Carlo over the scatter of the subgrade, the ballast and the rail.

An uncertainty file (``search = "uncertainty"``) names a base long-term case, the
``designs`` compared under the same uncertainty, ``samples``, a ``seed``, and what
scatters:

- ``[subgrade]``: the bedding modulus below the ballast as a log-normal random field
  along the track, ``cv`` (coefficient of variation), ``correlation_length`` (the
  integral scale of the correlation of its logarithm; gstools' ``len_scale``) and
  ``model`` ("exponential", the Markov field common for soils, or "gaussian"); the
  field multiplies each seat's modulus with mean 1, so the design's own moduli are the
  means (``mean`` sets one mean for every ballasted seat instead);
- ``[settlement]``: ``gamma_cv``, the scatter of Varandas's gamma from sleeper to
  sleeper (independent log-normal factors of mean 1);
- ``[irregularity]``: a PSD (``spectrum``, ``scale``) from which each sample draws its
  own rail profile.

Sample i uses the same random numbers for every design (common random numbers, so
that the designs are compared on the same ground): its seeds come from
``numpy.random.SeedSequence(seed).spawn``. Each sample is a study case, cached under
``OUT/cases`` and run on Dask.

The file is read by its typed spec
(:class:`~tracktransition.studies.search_specs.UncertaintyFile`), which is also the spec
of the ``uncertainty`` run kind (:mod:`tracktransition.runs.uncertainty`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..assimilation.calibrated import CalibratedTrack
from ..errors import InputError
from ..evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds
from ..model.limits import check_limit
from ..track.layout import resolve_layout
from ..units import speed_from
from .posterior import check_base, posterior_inputs
from .runner import run_study
from .search import base_table
from .search_specs import MODELS, UncertaintyFile, rate_si
from .spec import StudyError, single_case

__all__ = [
    "UncertaintySpec",
    "read_uncertainty",
    "uncertainty_spec",
    "bedding_field",
    "sample_components",
    "run_uncertainty",
    "statistics",
    "MODELS",
]

#: traffic grid of the statistics: points from 0 to the run's traffic
GRID_POINTS = 101


@dataclass(frozen=True)
class UncertaintySpec:
    """An uncertainty file, read and checked."""

    name: str
    base: dict
    designs: tuple[str, ...]
    samples: int
    seed: int
    cv: float | None = None
    correlation_length: float | None = None
    model: str = "exponential"
    mean: float | None = None
    gamma_cv: float | None = None
    irregularity: dict | None = None
    traffic_rate: float | None = None  #: [axle loads / year]


def read_uncertainty(
    table: dict, samples: int | None = None, *, calibrated: bool = False
) -> UncertaintySpec:
    """An uncertainty file's table, checked (every design's case built once).

    Parameters
    ----------
    table : the file's table
    samples : samples per design; None: the file's ``samples``
    calibrated : the scatter of gamma comes from a calibration's posterior
        (:mod:`~.posterior`): the file may scatter nothing else, and not gamma

    Raises
    ------
    StudyError
        Naming the field: a CV or a correlation length <= 0, a sample count of 0, an
        unknown model, design or field, nothing that scatters.
    """
    file = UncertaintyFile.read(table, {"samples": samples}, calibrated=calibrated)
    return uncertainty_spec(file)


def uncertainty_spec(file: UncertaintyFile) -> UncertaintySpec:
    """The analysis of a file's typed spec, every design's case built once.

    Parameters
    ----------
    file : the file's spec (:class:`~tracktransition.studies.search_specs.UncertaintyFile`)

    Raises
    ------
    StudyError
        Naming the field: components in the base, a base that is not long-term, an
        unknown design, more cases than the limit.
    """
    base, comps = base_table({"base": file.base})
    if comps:
        raise StudyError("base.components: not used by an uncertainty analysis")
    if base.get("kind") not in ("longterm", "lifecycle"):
        raise StudyError("base.kind: an uncertainty analysis runs long-term cases")
    designs = list(file.designs) if file.designs is not None else base.get("designs")
    if not isinstance(designs, list) or not designs or not all(isinstance(d, str) for d in designs):
        raise StudyError("designs: expected a non-empty list of design names or files")
    sub = file.subgrade
    spec = UncertaintySpec(
        name=file.name,
        base=base,
        designs=tuple(designs),
        samples=file.samples,
        seed=file.seed,
        cv=sub.cv,
        correlation_length=sub.correlation_length,
        model=sub.model,
        mean=sub.mean,
        gamma_cv=file.settlement.gamma_cv,
        irregularity=file.irregular,
        traffic_rate=rate_si(file.traffic_rate),
    )
    try:
        check_limit("study_cases", spec.samples * len(spec.designs),
                    f"samples: {spec.samples} x {len(spec.designs)} design(s)")  # fmt: skip
    except InputError as exc:
        raise StudyError(str(exc)) from None
    for d in spec.designs:
        _case(spec, d, 0)
    return spec


def bedding_field(
    x: np.ndarray, cv: float, length: float, seed: int, model: str = "exponential"
) -> np.ndarray:
    """Log-normal factors of mean 1 and coefficient of variation ``cv`` at positions ``x``.

    The logarithm is a stationary Gaussian field (gstools' randomisation method) with
    variance ln(1 + cv^2) and correlation exp(-r/l) ("exponential") or
    exp(-pi r^2 / (4 l^2)) ("gaussian"), l = ``length``, the integral scale.

    Parameters
    ----------
    x : positions [m]
    cv : coefficient of variation of the factor [-]
    length : correlation length [m]
    seed : seed of the field
    model : "exponential" or "gaussian"
    """
    import gstools as gs

    var = math.log1p(cv * cv)
    cls = gs.Exponential if model == "exponential" else gs.Gaussian
    srf = gs.SRF(cls(dim=1, var=var, len_scale=length), seed=seed)
    g = srf((np.asarray(x, float),), mesh_type="unstructured")
    return np.exp(np.asarray(g) - 0.5 * var)


def _seeds(seed: int, i: int) -> tuple[int, int, int]:
    ss = np.random.SeedSequence([seed, i]).generate_state(3)
    return int(ss[0]), int(ss[1]), int(ss[2])


def sample_components(spec: UncertaintySpec, design, i: int) -> tuple:
    """The scatter of sample ``i`` over ``design`` as a ``seat_scatter`` component table.

    Parameters
    ----------
    spec : the analysis
    design : the design the sample scatters
    i : the sample's number (its seeds derive from it and ``spec.seed``)

    Returns
    -------
    components : one table, or none when only the irregularity scatters
    """
    lay = resolve_layout(design)
    x = lay.x[lay.in_design]
    f_seed, g_seed, _ = _seeds(spec.seed, i)
    comp: dict[str, Any] = {
        "type": "seat_scatter",
        "name": f"sample {i}",
        "start": f"{x[0]:.6f} m",
        "end": f"{x[-1]:.6f} m",
        "x": [f"{v:.6f} m" for v in x],
    }
    if spec.cv is not None and spec.correlation_length is not None:  # both or neither
        b = bedding_field(x, spec.cv, spec.correlation_length, f_seed, spec.model)
        if spec.mean is not None:
            own = lay.support_bedding[lay.in_design]
            b = np.where(lay.has_ballast[lay.in_design], spec.mean * b / own, 1.0)
        comp["bedding_factor"] = [float(v) for v in b]
    if spec.gamma_cv is not None:
        s2 = math.log1p(spec.gamma_cv**2)
        z = np.random.default_rng(g_seed).standard_normal(x.size)
        comp["settlement_factor"] = [float(v) for v in np.exp(math.sqrt(s2) * z - 0.5 * s2)]
    return () if len(comp) == 5 else (comp,)


def _case(spec: UncertaintySpec, design: str, i: int, plain=None, posterior=None):
    """Sample ``i`` of ``design``; ``plain`` is the design without scatter (built if None);
    ``posterior``: a calibrated track whose member the sample takes (:mod:`~.posterior`)."""
    base = dict(spec.base, designs=[design])
    values: dict = {}
    extra: tuple = ()
    if spec.irregularity is not None:
        base["irregularity"] = {
            "spectrum": spec.irregularity.get("spectrum", "german-low"),
            "scale": spec.irregularity.get("scale", 1.0),
        }
    plain = plain or single_case(base, {}, ()).design
    if posterior is not None:
        extra, values = posterior_inputs(posterior, i, plain)
    if spec.irregularity is not None:
        values["irregularity.seed"] = _seeds(spec.seed, i)[2] % (2**31)
    comps = sample_components(spec, plain, i) + extra
    return single_case(base, values, comps, f"{design} sample {i}")


def run_uncertainty(
    spec: UncertaintySpec,
    out: Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
    calibration: CalibratedTrack | None = None,
) -> dict[str, list[dict]]:
    """Every sample of every design, as case records (design -> records in sample order).

    Parameters
    ----------
    spec : the analysis (:func:`read_uncertainty`)
    out : output folder (the case cache)
    scheduler, workers, serial : where the cases run, as for studies
    progress : called with each case's record as it is finished or found
    calibration : the calibrated track whose posterior the samples draw (sample i its
        i-th member that ran; :mod:`~.posterior`); the design must be its design
    """
    bases = {d: single_case(dict(spec.base, designs=[d]), {}, ()) for d in spec.designs}
    if calibration is not None:
        for case in bases.values():
            check_base(calibration, case)
    plain = {d: c.design for d, c in bases.items()}
    cases = {
        d: [_case(spec, d, i, plain[d], calibration) for i in range(spec.samples)]
        for d in spec.designs
    }
    flat = [c for d in spec.designs for c in cases[d]]
    records = run_study(
        flat, Path(out), scheduler=scheduler, workers=workers, serial=serial, progress=progress
    )
    n = spec.samples
    return {d: records[k * n : (k + 1) * n] for k, d in enumerate(spec.designs)}


def _on_grid(rec: dict, key: str, grid: np.ndarray) -> np.ndarray:
    h = rec.get("history") if not rec.get("error") else None
    if not h:
        return np.full(grid.size, np.nan)
    t, v = np.asarray(h["axle_loads"], float), np.asarray(h[key], float)
    out = np.interp(grid, t, v)
    out[grid > t[-1] * (1 + 1e-9)] = np.nan
    return out


def _bootstrap_se(values: np.ndarray, stat: Callable, n: int = 200, seed: int = 0) -> float:
    rng = np.random.default_rng(seed)
    k = values.size
    if k < 2:
        return math.nan
    draws = [stat(values[rng.integers(0, k, k)]) for _ in range(n)]
    return float(np.nanstd(draws, ddof=1))


def _percentile(values: np.ndarray, q: float) -> float:
    """Percentile with censored values (inf: not reached) kept as inf."""
    v = np.sort(values)
    if v.size == 0:
        return math.nan
    return float(np.quantile(v, q / 100.0, method="inverted_cdf"))


def statistics(spec: UncertaintySpec, records: list[dict]) -> dict:
    """Percentiles against traffic, exceedance probabilities, traffic to each threshold.

    Parameters
    ----------
    spec : the analysis
    records : one design's sample records

    Returns
    -------
    stats : ``grid_mgt`` and, per quantity (``max_sr_mm``, ``max_gap_mm``), P10/P50/P90
        against traffic; ``p_exceed`` per threshold against traffic with its Monte Carlo
        standard error; ``to_threshold`` per threshold: P10/P50/P90 of the traffic [MGT]
        (and years with a traffic rate; inf: not reached within the run) with
        bootstrap standard errors; ``convergence``: running P50/P90 of the final
        largest SR against the number of samples
    """
    from ..units import AXLE_LOAD_TONNES

    ok = [r for r in records if not r.get("error") and r.get("history")]
    horizon = max((r["history"]["axle_loads"][-1] for r in ok), default=1.0)
    grid = np.linspace(0.0, horizon, GRID_POINTS)
    to_mgt = AXLE_LOAD_TONNES * 1e3 / 1e9
    speed = speed_from(spec.base.get("speeds", [300])[0])
    limits = sr_thresholds(speed)
    out: dict[str, Any] = {
        "grid_mgt": grid * to_mgt,
        "n": len(ok),
        "failed": len(records) - len(ok),
        "thresholds_mm": {k: 1e3 * limits[k] for k in SR_THRESHOLD_NAMES},
    }
    for key in ("max_sr_mm", "max_gap_mm"):
        a = np.array([_on_grid(r, key, grid) for r in ok]) if ok else np.full((0, grid.size), 0.0)
        out[key] = {
            f"P{q}": np.nanpercentile(a, q, axis=0) if ok else np.full(grid.size, np.nan)
            for q in (10, 50, 90)
        }
        if key == "max_sr_mm":
            sr = a
    out["p_exceed"], out["p_exceed_se"], out["to_threshold"] = {}, {}, {}
    n = max(len(ok), 1)
    for k in SR_THRESHOLD_NAMES:
        lim = out["thresholds_mm"][k]
        p = np.mean(sr > lim, axis=0) if ok else np.full(grid.size, np.nan)
        out["p_exceed"][k] = p
        out["p_exceed_se"][k] = np.sqrt(p * (1 - p) / n)
        t = np.array([(r["summary"] or {}).get(f"{k}_exceeded_at_mgt") for r in ok], object)
        t = np.array([math.inf if v is None else float(v) for v in t])
        row = {}
        for q in (10, 50, 90):
            row[f"P{q}_mgt"] = _percentile(t, q)
            row[f"P{q}_mgt_se"] = (
                _bootstrap_se(t[np.isfinite(t)], lambda v, q=q: _percentile(v, q))
                if np.isfinite(_percentile(t, q))
                else math.nan
            )
            if spec.traffic_rate:
                per_year = spec.traffic_rate * to_mgt  # MGT per year
                row[f"P{q}_years"] = row[f"P{q}_mgt"] / per_year
        row["p_reached"] = float(np.mean(np.isfinite(t))) if ok else math.nan
        out["to_threshold"][k] = row
    final = np.array([r["summary"]["max_sr_mm"] for r in ok], float)
    out["final_max_sr_mm"] = final
    counts = np.arange(1, final.size + 1)
    out["convergence"] = {
        "n": counts,
        "P50": np.array([np.percentile(final[:m], 50) for m in counts]),
        "P90": np.array([np.percentile(final[:m], 90) for m in counts]),
        "mean": np.cumsum(final) / counts,
        "se_mean": np.array(
            [final[:m].std(ddof=1) / math.sqrt(m) if m > 1 else math.nan for m in counts]
        ),
    }
    out["P90_final_max_sr_mm_se"] = _bootstrap_se(final, lambda v: np.percentile(v, 90))
    return out
