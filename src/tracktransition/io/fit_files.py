"""Result files of a law fitted to a settlement test: summary.json, fit.nc, the scatter.

``summary.json`` (strict JSON: a number that is not finite is ``null``) holds the
test, the law and what was freed, per curve every parameter in its display unit (value,
standard error, interval, identified, shared), the residuals' sigma and rms, the
posterior's statistics and diagnostics where sampled, and the spread of each
parameter between the curves. ``fit.nc`` holds the same in SI units with the points,
the fitted curves on a fine grid and the posterior draws. ``gamma_scatter.toml``
(two curves or more, gamma free and not shared) is a ``[settlement]`` table that an
uncertainty file takes as it stands: the log-normal CV of gamma between the
repetitions.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .._atomic import atomic_write_text
from .._version import __version__
from ..errors import InputError
from ..settlement.fit import LawFit, parameter_unit
from ..settlement.measured import SettlementTest
from .names import FIT_NC, GAMMA_SCATTER_TOML, SUMMARY_JSON
from .provenance import described, provenance_json

__all__ = [
    "fit_summary",
    "fit_dataset",
    "write_fit_results",
    "gamma_scatter_toml",
    "model_cycles",
    "strict_json",
    "read_fit_summary",
    "fitted_gamma_level",
    "GAMMA_SCALE_PARAMETERS",
]


def _finite(x):
    """Floats made JSON-safe: nan and inf become None, numpy scalars plain Python."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_finite(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def strict_json(data: dict) -> str:
    """The dict as strict JSON text (no NaN or Infinity: they are written as null).

    Parameters
    ----------
    data : plain data (numpy scalars and arrays allowed)
    """
    return json.dumps(_finite(data), indent=2, allow_nan=False) + "\n"


def _scale(law_cls, name):
    """(factor from SI to the display unit, display unit) of a parameter."""
    spec = parameter_unit(law_cls, name)
    return (1.0, "-") if spec is None else (1.0 / spec.scale(), spec.display_unit)


def _parameter_rows(fit: LawFit, c) -> dict:
    cls = type(fit.start)
    out = {}
    for k, n in enumerate(c.names):
        f, unit = _scale(cls, n)
        out[n] = {
            "value": c.value[k] * f,
            "unit": unit,
            "standard_error": c.standard_error[k] * f,
            "lower": c.interval[k, 0] * f,
            "upper": c.interval[k, 1] * f,
            "identified": bool(c.identified[k]),
            "shared": bool(c.shared[k]),
        }
    return out


def _posterior_rows(fit: LawFit, curve: str) -> dict | None:
    post = next((p for p in fit.posterior if curve in p.curves), None)
    if post is None:
        return None
    cls = type(fit.start)
    out = {}
    for lab, st in post.stats.items():
        name = lab.split("[")[0]
        if lab != name and not lab.endswith(f"[{curve}]"):
            continue
        f, unit = (1e3, "mm") if name == "sigma" else _scale(cls, name)
        out[name] = {
            k: (v * f if k in ("mean", "sd", "median", "lower", "upper") else v)
            for k, v in st.items()
        } | {"unit": unit}
    return out


def _test_rows(test: SettlementTest) -> dict:
    return {
        "name": test.name,
        "description": test.description,
        "phases": [{"cycles": p.cycles, "force_kN": p.force / 1e3} for p in test.phases],
        "bedding_N_per_mm3": test.bedding / 1e9,
        "curves": [
            {"name": c.name, "points": int(c.cycles.size), "source": c.source} for c in test.curves
        ],
    }


def fit_summary(fit: LawFit, provenance: dict | None = None) -> dict:
    """The fit as plain data for summary.json (display units, see the module text).

    Parameters
    ----------
    fit : the fit
    provenance : what it was computed from; None: left out

    Returns
    -------
    summary : JSON-ready data (nan and inf still in it: :func:`strict_json` writes them)
    """
    cls = type(fit.start)
    fixed = {}
    groups = getattr(cls, "fit_parameters", {})
    for n in groups:
        if n not in fit.free:
            f, unit = _scale(cls, n)
            fixed[n] = {
                "value": float(getattr(fit.start, groups[n][0])) * f,
                "unit": unit,
            }
    curves = []
    for c in fit.curves:
        curves.append(
            {
                "name": c.curve,
                "parameters": _parameter_rows(fit, c),
                "sigma_mm": c.sigma * 1e3,
                "rms_mm": float(np.sqrt(np.mean(c.residual**2))) * 1e3,
                "points": int(c.cycles.size),
                "correlation": {"names": list(c.names), "matrix": c.correlation.tolist()},
                "evaluations": c.evaluations,
                "message": c.message,
                "posterior": _posterior_rows(fit, c.curve),
            }
        )
    scatter = {}
    for n, s in fit.scatter.items():
        f, unit = _scale(cls, n)
        scatter[n] = {
            "n": s.n,
            "unit": unit,
            "values": list(s.values * f),
            "mean": s.mean * f,
            "sd": s.sd * f,
            "cv": s.cv,
            "log_mean": s.log_mean,
            "log_sd": s.log_sd,
            "log_sd_between": s.log_sd_between,
            "cv_lognormal": s.cv_lognormal,
            "cv_interval_90": list(s.cv_interval),
        }
    missing = [
        f"{c.curve}: {', '.join(n for n, ok in zip(c.names, c.identified) if not ok)}"
        for c in fit.curves
        if not c.identified.all()
    ]
    data = {
        "kind": "fit-law",
        "test": _test_rows(fit.test),
        "law": fit.law_name,
        "free": list(fit.free),
        "shared": list(fit.shared),
        "level": fit.curves[0].level,
        "fixed": fixed,
        "curves": curves,
        "scatter": scatter,
        "not_identified": missing,
        "posterior": [_sampler_rows(p) for p in fit.posterior],
        "tracktransition_version": __version__,
    }
    if provenance:
        data["provenance"] = provenance
    return data


def _sampler_rows(p) -> dict:
    return {
        "curves": list(p.curves),
        "walkers": int(p.samples.shape[0]),
        "steps": p.steps,
        "burn": p.burn,
        "acceptance": p.acceptance,
        "converged": p.converged,
        "autocorrelation_steps": dict(zip(p.labels, p.autocorrelation.tolist())),
    }


def model_cycles(test: SettlementTest, per_phase: int = 120) -> np.ndarray:
    """A fine grid of cycles for drawing the fitted law: even and geometric in each phase.

    Parameters
    ----------
    test : the settlement test
    per_phase : points of each kind per phase [-]
    """
    grid, start = [np.zeros(1)], 0.0
    for p in test.phases:
        grid += [
            start + np.linspace(0, p.cycles, per_phase)[1:],
            start + np.geomspace(1.0, p.cycles, per_phase),
        ]
        start += p.cycles
    return np.unique(np.concatenate(grid))


def fit_dataset(fit: LawFit, grid: np.ndarray, model: np.ndarray, band=None):
    """The fit as an xarray Dataset (SI units in the variables' attributes).

    Parameters
    ----------
    fit : the fit
    grid : cycles of the fitted curves [-]
    model : the fitted law of each curve on ``grid``, (curves, grid) [m]
    band : the posterior band on ``grid``, (curves, 2, grid) [m]; None: none

    Returns
    -------
    dataset : points along (``curve``, ``point``), NaN-padded; parameters along
        (``curve``, ``parameter``); fitted curves along (``curve``, ``grid``)
    """
    import xarray as xr

    cs = fit.curves
    npt = max(c.cycles.size for c in cs)
    pad = lambda a: np.pad(np.asarray(a, float), (0, npt - len(a)), constant_values=np.nan)  # noqa: E731
    cls = type(fit.start)
    units = [("1" if (u := parameter_unit(cls, n)) is None else u.si_unit) for n in fit.free]
    m = {"units": "m"}
    data = {
        "cycles": (("curve", "point"), np.array([pad(c.cycles) for c in cs])),
        "measured": (("curve", "point"), np.array([pad(c.measured) for c in cs]), m),
        "fitted": (("curve", "point"), np.array([pad(c.fitted) for c in cs]), m),
        "residual": (("curve", "point"), np.array([pad(c.residual) for c in cs]), m),
        "value": (("curve", "parameter"), np.array([c.value for c in cs])),
        "standard_error": (("curve", "parameter"), np.array([c.standard_error for c in cs])),
        "lower": (("curve", "parameter"), np.array([c.interval[:, 0] for c in cs])),
        "upper": (("curve", "parameter"), np.array([c.interval[:, 1] for c in cs])),
        "identified": (("curve", "parameter"), np.array([c.identified for c in cs])),
        "shared": (("curve", "parameter"), np.array([c.shared for c in cs])),
        "log_covariance": (
            ("curve", "parameter", "parameter_"),
            np.array([c.log_covariance for c in cs]),
        ),
        "sigma": (("curve",), np.array([c.sigma for c in cs]), m),
        "model_settlement": (("curve", "grid"), np.asarray(model), m),
        "model_cycles": (("grid",), np.asarray(grid)),
        "parameter_unit": (("parameter",), np.array(units)),
    }
    if band is not None:
        data["posterior_lower"] = (("curve", "grid"), np.asarray(band)[:, 0], m)
        data["posterior_upper"] = (("curve", "grid"), np.asarray(band)[:, 1], m)
    if fit.posterior:
        draws = [
            p.curve_samples(c.curve, fit.free)
            for c in cs
            for p in fit.posterior
            if c.curve in p.curves
        ]
        n = min(len(d) for d in draws)
        data["posterior_samples"] = (
            ("curve", "sample", "parameter"),
            np.array([d[:n] for d in draws]),
        )
    return xr.Dataset(
        data,
        coords={
            "curve": [c.curve for c in cs],
            "parameter": list(fit.free),
            "parameter_": list(fit.free),
        },
        attrs={
            "test": fit.test.name,
            "settlement_law": fit.law_name,
            "start_law_json": json.dumps(described(fit.start)),
            "free": ",".join(fit.free),
            "shared": ",".join(fit.shared),
            "level": fit.curves[0].level,
            "tracktransition_version": __version__,
            "parameter_values": "SI, in the unit of parameter_unit",
        },
    )


def gamma_scatter_toml(fit: LawFit) -> str | None:
    """The spread of gamma between the curves as an uncertainty file's ``[settlement]``.

    Parameters
    ----------
    fit : the fit

    Returns
    -------
    text : the TOML text, or None without a spread of gamma
    """
    s = fit.scatter.get("gamma")
    if s is None:
        return None
    lo, hi = s.cv_interval
    return (
        f"# The spread of gamma between the {s.n} curves of the settlement test "
        f"'{fit.test.name}'\n"
        f"# (tracktransition fit-law, law '{fit.law_name}', free {', '.join(fit.free)}"
        f"{', shared ' + ', '.join(fit.shared) if fit.shared else ''}):\n"
        f"# fitted gamma {', '.join(f'{v * 1e3:.4g}' for v in s.values)} mm, mean "
        f"{s.mean * 1e3:.4g} mm;\n"
        f"# log-normal CV between the curves {s.cv_lognormal:.4g} (90 % interval "
        f"{lo:.3g} to {hi:.3g}, from {s.n} curves).\n"
        "# An uncertainty file takes this table as it stands: gamma_cv scatters each\n"
        "# sleeper's gamma by a log-normal factor of mean 1 around the design's own gamma.\n"
        "[settlement]\n"
        f"gamma_cv = {s.cv_lognormal:.6g}\n"
    )


def write_fit_results(
    out: Path, fit: LawFit, dataset, provenance: dict | None = None
) -> list[Path]:
    """Write summary.json, fit.nc and (with a spread of gamma) gamma_scatter.toml.

    Parameters
    ----------
    out : output folder (created if missing)
    fit : the fit
    dataset : :func:`fit_dataset`'s dataset
    provenance : what the fit was computed from

    Returns
    -------
    files : the files written
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if provenance:
        dataset.attrs["provenance_json"] = provenance_json(provenance)
    tmp = out / ".fit.nc.part"
    dataset.to_netcdf(tmp, engine="h5netcdf")
    tmp.replace(out / FIT_NC)
    atomic_write_text(out / SUMMARY_JSON, strict_json(fit_summary(fit, provenance)))
    files = [out / SUMMARY_JSON, out / FIT_NC]
    toml = gamma_scatter_toml(fit)
    if toml is not None:
        atomic_write_text(out / GAMMA_SCATTER_TOML, toml)
        files.append(out / GAMMA_SCATTER_TOML)
    return files


#: The law parameters that fix what gamma means: the settlement after N0 cycles of the
#: load f0 (eq. 12 at K = N0, F = f0, whatever alpha and beta), so that a fitted gamma
#: is another law's unless the fit held them at the assimilation law's values.
GAMMA_SCALE_PARAMETERS = ("f0", "n0")


def read_fit_summary(folder: str | Path, field: str = "prior_fit") -> dict:
    """The summary.json of a ``fit-law`` result folder.

    Parameters
    ----------
    folder : the folder ``tracktransition fit-law --out`` wrote (or its summary.json)
    field : the option that named it (for the messages)

    Raises
    ------
    InputError
        Naming ``field``: no such file, or not a fit-law run's summary.
    """
    f = Path(folder)
    f = f if f.suffix == ".json" else f / SUMMARY_JSON
    try:
        data = json.loads(f.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        raise InputError(f"{field}: {f} is not the summary of a fit-law run") from None
    if not isinstance(data, dict) or data.get("kind") != "fit-law":
        raise InputError(f"{field}: {f} is not the summary of a fit-law run")
    return data


def fitted_gamma_level(summary: dict, law, field: str = "prior_level") -> float:
    """gamma's level fitted to a settlement test: the geometric mean of the curves'
    gamma (exp of the mean log, the median of the log-normal the spread describes), or
    the one curve's [m].

    Parameters
    ----------
    summary : a fit-law run's summary.json (:func:`read_fit_summary`)
    law : the settlement law the level is taken into
    field : the option the level was asked by (for the messages)

    Raises
    ------
    InputError
        Naming ``field``: the fit did not free gamma, or its law is not ``law``'s kind,
        or it freed or fixed f0 or N0 other than ``law`` has (:data:`GAMMA_SCALE_PARAMETERS`).
    """
    name = getattr(law, "law", type(law).__name__)
    if summary.get("law") != name:
        raise InputError(
            f"{field}: the fit's law is '{summary.get('law')}', not the assimilation's "
            f"'{name}': its gamma is another law's parameter"
        )
    free = list(summary.get("free") or [])
    if "gamma" not in free:
        raise InputError(
            f"{field}: the fit did not fit gamma (free: {', '.join(free) or 'nothing'}): "
            "it has no level of gamma to take"
        )
    for p in GAMMA_SCALE_PARAMETERS:
        if p in free:
            raise InputError(
                f"{field}: the fit freed {p}: its gamma is the settlement at its own {p}, "
                f"not at the law's; fit with {p} fixed at the law's value"
            )
        spec = parameter_unit(type(law), p)
        scale = 1.0 if spec is None else spec.scale()
        row = (summary.get("fixed") or {}).get(p) or {}
        got = row.get("value")
        want = float(getattr(law, p))
        if not isinstance(got, (int, float)) or not math.isclose(got * scale, want, rel_tol=1e-9):
            unit = "" if row.get("unit") in (None, "-") else f" {row['unit']}"
            shown = f"{got:g}" if isinstance(got, (int, float)) else repr(got)
            raise InputError(
                f"{field}: the fit's {p} is {shown}{unit}, the law's {want / scale:g}{unit}: "
                f"its gamma is the settlement at another {p}"
            )
    return _gamma_level(summary, type(law), field)


def _gamma_level(summary: dict, law_cls, field: str) -> float:
    """The fitted level of gamma [m] (see :func:`fitted_gamma_level`)."""
    s = (summary.get("scatter") or {}).get("gamma") or {}
    level = s.get("log_mean")
    if isinstance(level, (int, float)) and math.isfinite(level):
        return math.exp(level)  # the log of the SI values
    curves = summary.get("curves") or []
    if len(curves) == 1:
        row = (curves[0].get("parameters") or {}).get("gamma") or {}
        spec = parameter_unit(law_cls, "gamma")
        v = row.get("value")
        if isinstance(v, (int, float)) and math.isfinite(v) and v > 0:
            return float(v) * (1.0 if spec is None else spec.scale())
    raise InputError(f"{field}: the fit holds no positive fitted gamma to take its level from")
