"""An assimilation's files: the members' runs as they finish, the posterior ensemble
(assimilation.nc), its key figures (summary.json) and the measurements beside the
posterior predictive (predictive.csv).

The members' runs are kept under ``OUT/ensemble/<key>/stage-SS/member-MMMM.npz``, each
written whole or not at all, so that an assimilation run again (or after it was killed)
computes only what is missing; ``<key>`` hashes every input.
"""

from __future__ import annotations

import datetime as dt
import io
import json
import math
from dataclasses import asdict
from pathlib import Path

import numpy as np

from .._atomic import atomic_write_bytes, atomic_write_text, strict_json
from .._version import __version__
from ..assimilation import Assimilation, MemberRun
from ..assimilation.calibrated import (
    CalibratedTrack,
    CalibratedTrackError,
    design_sha1,
    pass_options_sha1,
    vehicle_sha1,
)
from ..assimilation.forecast import forecast, sr_band
from ..assimilation.run import DEFAULT_SUBGRADE_SD
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..longterm.loop import LongTermOptions
from ..model.design import fingerprint
from ..settlement.contract import make_law
from ..track.layout import resolve_layout
from ..units import AXLE_LOAD_TONNES
from .names import ASSIMILATION_NC, ENSEMBLE_DIR, PREDICTIVE_CSV, SUMMARY_JSON
from .netcdf import Contents
from .provenance import provenance_json
from .results import write_csv, write_netcdf

__all__ = [
    "NpzMemberStore",
    "read_calibration",
    "assimilation_contents",
    "assimilation_summary",
    "write_assimilation_results",
    "ENSEMBLE",
]

#: The folder of the members' runs inside an output folder.
ENSEMBLE = ENSEMBLE_DIR
_MGT = AXLE_LOAD_TONNES / 1e6


class NpzMemberStore:
    """Members' runs as .npz files under a folder (see the module text).

    Parameters
    ----------
    folder : the folder (``OUT/ensemble``)
    """

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    def _path(self, key: str, stage: int, member: int) -> Path:
        return self.folder / key / f"stage-{stage:02d}" / f"member-{member:04d}.npz"

    def __repr__(self) -> str:
        return f"NpzMemberStore({str(self.folder)!r})"

    def load(self, key: str, stage: int, member: int, params: np.ndarray) -> MemberRun | None:
        """The stored run of these parameters, None when there is none or it is damaged.

        Parameters
        ----------
        key, stage, member : where it is kept
        params : the member's parameters (a run of others is not taken)
        """
        p = self._path(key, stage, member)
        if not p.is_file():
            return None
        try:
            with np.load(p, allow_pickle=False) as f:
                if not np.array_equal(f["params"], params):
                    return None
                names = [str(n) for n in f["exceeded_names"]]
                return MemberRun(
                    at_surveys=f["at_surveys"],
                    traffic=f["traffic"],
                    max_sr=f["max_sr"],
                    max_settlement=f["max_settlement"],
                    exceeded=dict(zip(names, map(float, f["exceeded_values"]))),
                    train_runs=int(f["train_runs"]),
                    wall_s=float(f["wall_s"]),
                    error=str(f["error"]),
                    level_at_surveys=f["level_at_surveys"] if "level_at_surveys" in f else None,
                )
        except (OSError, ValueError, KeyError):
            return None  # a damaged file is run again

    def save(self, key: str, stage: int, member: int, params: np.ndarray, run: MemberRun) -> None:
        """Store a run (complete or absent).

        Parameters
        ----------
        key, stage, member : where it is kept
        params : the member's parameters
        run : its run
        """
        buf = io.BytesIO()
        names = list(run.exceeded)
        arrays: dict = (
            {} if run.level_at_surveys is None else {"level_at_surveys": run.level_at_surveys}
        )
        np.savez(
            buf,
            **arrays,
            params=params,
            at_surveys=run.at_surveys,
            traffic=run.traffic,
            max_sr=run.max_sr,
            max_settlement=run.max_settlement,
            exceeded_names=np.array(names, dtype=str),
            exceeded_values=np.array([run.exceeded[n] for n in names], float),
            train_runs=run.train_runs,
            wall_s=run.wall_s,
            error=run.error,
        )
        atomic_write_bytes(self._path(key, stage, member), buf.getvalue())


def _q(a: np.ndarray, level: float, axis=0):
    lo = (1 - level) / 2
    return (
        np.nanquantile(a, lo, axis=axis),
        np.nanquantile(a, 0.5, axis=axis),
        np.nanquantile(a, 1 - lo, axis=axis),
    )


def assimilation_contents(a: Assimilation, provenance: dict | None = None) -> Contents:
    """The posterior ensemble and what it predicts, as NetCDF contents (SI units).

    Parameters
    ----------
    a : the assimilation
    provenance : what it was computed from (a JSON attribute)
    """
    lay = resolve_layout(a.problem.design)
    s, n, sub = a.problem.settles, a.n_sleepers, a.problem.subgrade
    sv = a.surveys
    obs = sv.observed
    k = len(a.problem.free)
    band = sr_band(a)
    fc = forecast(a)
    post_runs = list(a.posterior)
    exceeded = np.array(
        [
            [r.exceeded.get(t, math.inf) if not r.error else math.nan for t in SR_THRESHOLD_NAMES]
            for r in post_runs
        ]
    )
    data: dict[str, tuple] = {
        "gamma_prior": (("member", "sleeper"), a.gamma(0), {"units": "m"}),
        "gamma_posterior": (("member", "sleeper"), a.gamma(-1), {"units": "m"}),
        "gamma_table_4_3": ("sleeper", a.gamma_base, {"units": "m"}),
        "spread_ratio": ("sleeper", a.spread_ratio[:n], {"units": "1"}),
        "log_params": (("stage", "member", "parameter"), a.params, {"units": "1"}),
        "measured": ("observation", sv.value[obs], {"units": "m"}),
        "sigma": ("observation", sv.sigma[obs], {"units": "m"}),
        "predicted": (("stage", "member", "observation"), a.predicted, {"units": "m"}),
        "max_sr_low": ("grid", band["low"], {"units": "m"}),
        "max_sr_median": ("grid", band["median"], {"units": "m"}),
        "max_sr_high": ("grid", band["high"], {"units": "m"}),
        "first_exceedance": (("member", "threshold"), exceeded, {"units": "axle loads"}),
        "failed": ("stage", a.failed, {"units": "1"}),
    }
    data["settlement_posterior"] = (("member", "survey", "sleeper"),
                                    _at_surveys(a, post_runs), {"units": "m"})  # fmt: skip
    for j, name in enumerate(a.problem.free):
        base = getattr(a.problem.law, name)
        data[f"{name}_posterior"] = ("member", base * np.exp(a.params[-1][:, n + j]))
        data[f"{name}_prior"] = ("member", base * np.exp(a.params[0][:, n + j]))
    coords = {
        "seat": ("sleeper", lay.number[s]),
        "x": ("sleeper", lay.x[s], {"units": "m"}),
        "observation_seat": ("observation", lay.number[sv.seat[obs]]),
        "observation_traffic": ("observation", sv.traffic[sv.survey[obs]], {"units": "axle loads"}),
        "grid": ("grid", band["traffic"], {"units": "axle loads"}),
        "survey_traffic": ("survey", sv.traffic, {"units": "axle loads"}),
    }
    if sv.has_level:  # a recording car's level: where each observation was, and what
        assert sv.is_level is not None and sv.x is not None
        coords["observation_x"] = ("observation", sv.x[obs], {"units": "m"})
        coords["observation_is_level"] = ("observation", sv.is_level[obs].astype(np.int8))
    attrs = {
        "tracktransition_version": __version__,
        "design": a.problem.design.name,
        "reference": sv.reference,
        "members": a.settings.members,
        "iterations": a.settings.iterations,
        "horizon_axle_loads": fc["horizon"],
        "free_law_parameters": ",".join(a.problem.free) or "none",
        "thresholds": ",".join(SR_THRESHOLD_NAMES),
        "parameters": "z per sleeper (log gamma over Table 4-3's), then "
        + (", ".join(f"ln {f}" for f in a.problem.free) or "nothing else")
        + (", then ln k_subgrade over the design's per freed section" if sub else ""),
        "provenance": provenance_json(provenance),
        "key": a.key,
        "scalars": k,
        **_inputs(a),
    }
    if sv.has_level:
        attrs["level_filter"] = str(sv.level_filter)
    if a.prior.gamma_median is not None:  # only then: the files without it stay theirs
        attrs["prior_gamma_median_m"] = float(a.prior.gamma_median)
    _subgrade_contents(a, data, coords, attrs)
    return Contents(data, coords, attrs)


def _subgrade_contents(a: Assimilation, data: dict, coords: dict, attrs: dict) -> None:
    """Add the freed sections' subgrade moduli (prior and posterior members, the
    design's) over ``section`` (the design's index); nothing when none is freed, so
    that the files without them stay theirs."""
    sub = a.problem.subgrade
    if not sub:
        return
    for stage, tag in ((0, "prior"), (-1, "posterior")):
        data[f"subgrade_{tag}"] = (("member", "section"), a.subgrade_modulus(stage),
                                   {"units": "N/m^3"})  # fmt: skip
    data["subgrade_design"] = ("section", a.problem.subgrade_base, {"units": "N/m^3"})
    coords["section"] = ("section", np.array(sub, np.int64))
    attrs["free_subgrade_sections"] = ",".join(map(str, sub))
    attrs["subgrade_section_names"] = json.dumps(a.problem.subgrade_names)


def _inputs(a: Assimilation) -> dict:
    """The inputs a decision on the calibrated track checks and reuses (attributes):
    the design's and the vehicle's digests (as the provenance's ``design_sha1``), the
    train (a mix's line member's), the law, the loop's and the train runs' options, and
    under a traffic mix the mix (``traffic_mix``, its ``describe()`` as JSON)."""
    p = a.problem
    mix = {} if p.mix is None else {"traffic_mix": json.dumps(p.mix.describe(), sort_keys=True)}
    return mix | {
        "design_sha1": design_sha1(p.design),
        "vehicle": p.vehicle.name,
        "vehicle_sha1": vehicle_sha1(p.vehicle),
        "speed_m_s": float(p.speed),
        "direction": p.direction,
        "settlement_law": fingerprint(p.law),
        "longterm_options": json.dumps(asdict(p.options), sort_keys=True),
        "pass_options_sha1": pass_options_sha1(p.pass_content),
    }


def _at_surveys(a: Assimilation, runs: list[MemberRun]) -> np.ndarray:
    """Each posterior member's settlement of the settling sleepers at each survey
    (members, surveys, sleepers) [m]; NaN for a member whose run failed."""
    lay = a.problem.layout
    j = a.problem.settles - int(np.flatnonzero(lay.in_design)[0])
    out = np.full((len(runs), len(a.surveys.traffic), a.n_sleepers), np.nan)
    for m, r in enumerate(runs):
        if not r.error:
            out[m] = r.at_surveys[:, j]
    return out


def _mgt(t: float):
    return None if not math.isfinite(t) else t * _MGT


def _date(opened: str | None, rate: float | None, t: float):
    if not opened or not rate or not math.isfinite(t):
        return None
    return (dt.date.fromisoformat(opened) + dt.timedelta(days=t / rate * 365.25)).isoformat()


def _forecast_rows(a: Assimilation, by, rate, opened) -> dict:
    """The forecast in MGT (and years and dates at a rate), per SR level."""
    fc = forecast(a, by)
    out = {"horizon_mgt": fc["horizon"] * _MGT, "by_mgt": fc["by"] * _MGT,
           "by_date": _date(opened, rate, fc["by"])}  # fmt: skip
    for name in SR_THRESHOLD_NAMES:
        row = fc[name]
        item = {"threshold_mm": row["threshold"] * 1e3}
        for q in (10, 50, 90):
            t = row[f"P{q}"]
            item[f"P{q}_mgt"] = _mgt(t)
            if rate:
                item[f"P{q}_years"] = None if not math.isfinite(t) else t / rate
                item[f"P{q}_date"] = _date(opened, rate, t)
        item["p_exceeded_by"] = row["p_exceeded_by"]
        item["p_within_horizon"] = row["p_within_horizon"]
        out[name] = item
    return out


def _fit_rows(a: Assimilation) -> dict:
    """How the posterior predictive meets the data: residuals and the band's coverage."""
    sv, obs = a.surveys, a.surveys.observed
    g = a.predicted[-1]
    g = g[~np.isnan(g).any(axis=1)]
    noisy = g + sv.sigma[obs] * np.random.default_rng(0).standard_normal(g.shape)
    qlo, _, qhi = _q(noisy, a.settings.level)
    d, med = sv.value[obs], np.median(g, axis=0)
    return {
        "rms_residual_mm": float(np.sqrt(np.mean((med - d) ** 2)) * 1e3),
        "rms_normalised": float(np.sqrt(np.mean(((med - d) / sv.sigma[obs]) ** 2))),
        "predictive_coverage": float(np.mean((d >= qlo) & (d <= qhi))),
    }


def _gamma_rows(a: Assimilation, diag: dict) -> dict:
    lay, s = resolve_layout(a.problem.design), a.problem.settles
    lo, med, hi = _q(a.gamma(-1), a.settings.level)
    plo, _, phi = _q(a.gamma(0), a.settings.level)
    return {
        "seat": [int(v) for v in lay.number[s]],
        "x_m": [float(v) for v in lay.x[s]],
        "P50_mm": (med * 1e3).tolist(),
        "low_mm": (lo * 1e3).tolist(),
        "high_mm": (hi * 1e3).tolist(),
        "prior_low_mm": (plo * 1e3).tolist(),
        "prior_high_mm": (phi * 1e3).tolist(),
        "spread_ratio": diag["spread_ratio"].tolist(),
        "mean_P50_mm": float(np.median(a.gamma(-1).mean(axis=1)) * 1e3),
    } | _common_level_item(diag)


def _common_level_item(diag: dict) -> dict:
    """Whether gamma's common level is identified (only said with a recording car's level)."""
    if "common_level" not in diag:
        return {}
    return {"common_level_identified": diag["common_level"]["identified"]}


def _level_items(sv) -> dict:
    """The level's filter and its number of observations (nothing without a level)."""
    if not sv.has_level:
        return {}
    n = int(np.asarray(sv.is_level)[sv.observed].sum())
    return {"level_filter": sv.level_filter, "level_observations": n}


def _case(a: Assimilation) -> str:
    """The case's name: vehicle-speed-side, or under a mix the mix's name."""
    p = a.problem
    if p.mix is not None:
        return p.mix.name
    return f"{p.vehicle.name}-{p.speed * 3.6:.0f}-{p.direction}"


def _mix_items(a: Assimilation) -> dict:
    """The traffic mix of the forward model (nothing without one)."""
    mix = a.problem.mix
    if mix is None:
        return {}
    shares = mix.axle_shares()
    return {
        "traffic_mix": {
            "name": mix.name,
            "line_member": mix.line_member.label,
            "members": [
                {"member": m.label, "vehicle": m.vehicle.name, "speed_kmh": m.speed * 3.6,
                 "direction": m.direction, "axle_share": shares[i]}
                for i, m in enumerate(mix.members)
            ],
        }
    }  # fmt: skip


def _subgrade_items(a: Assimilation, diag: dict) -> dict:
    """Each freed section's subgrade modulus: the design's, the posterior's median and
    band, the prior's band, identified or not [N/mm^3] (nothing when none is freed)."""
    p = a.problem
    if not p.subgrade:
        return {}
    lo, med, hi = _q(a.subgrade_modulus(-1), a.settings.level)
    plo, _, phi = _q(a.subgrade_modulus(0), a.settings.level)
    rows = {}
    for j, name in enumerate(p.subgrade_names):
        rows[name] = {
            "section_index": int(p.subgrade[j]),
            "design_N_per_mm3": float(p.subgrade_base[j]) / 1e9,
            "P50_N_per_mm3": float(med[j]) / 1e9,
            "low_N_per_mm3": float(lo[j]) / 1e9,
            "high_N_per_mm3": float(hi[j]) / 1e9,
            "prior_low_N_per_mm3": float(plo[j]) / 1e9,
            "prior_high_N_per_mm3": float(phi[j]) / 1e9,
            **diag["scalars"][f"subgrade:{name}"],
        }
    return {"subgrade_modulus": rows}


def _prior_items(a: Assimilation) -> dict:
    """The prior as summary.json describes it (its median of gamma said where it is not
    the design's law)."""
    sd = {f: a.prior.scalar_sd.get(f) for f in a.problem.free}
    if a.problem.subgrade:
        sd["subgrade"] = a.prior.scalar_sd.get("subgrade", DEFAULT_SUBGRADE_SD)
    out: dict = {
        "level_cv": a.prior.level_cv,
        "sleeper_cv": a.prior.sleeper_cv,
        "correlation_length_m": a.prior.correlation_length,
        "gamma_source": "the design's settlement law (Table 4-3 classes)",
        "scalar_sd": sd,
    }
    if a.prior.gamma_median is not None:
        out["gamma_source"] = "gamma_median: the level of gamma fitted to a settlement test"
        out["gamma_median_mm"] = a.prior.gamma_median * 1e3
    return out


def assimilation_summary(
    a: Assimilation, by: float | None = None, rate: float | None = None, opened: str | None = None
) -> dict:
    """The key figures of an assimilation, in display units (MGT, mm, years, dates).

    Parameters
    ----------
    a : the assimilation
    by : the traffic of P(exceeded) [axle loads]; None: the horizon
    rate : traffic per year [axle loads/year], for years and dates; None: none
    opened : the date of traffic zero (ISO), for dates; None: none
    """
    n, sv, diag = a.n_sleepers, a.surveys, a.diagnostics()
    law = a.problem.law
    return {
        "design": a.problem.design.name,
        "case": _case(a),
        **_mix_items(a),
        "members": a.settings.members,
        "iterations": a.settings.iterations,
        "failed_members": [int(v) for v in a.failed],
        "reference": sv.reference,
        **_level_items(sv),
        "surveys_mgt": [float(v) for v in sv.mgt],
        "survey_dates": list(sv.dates) if sv.dates else None,
        "observations": int(sv.observed.sum()),
        "sleepers": n,
        "measured_sleepers": int(np.isin(a.problem.settles, sv.seat).sum()),
        "free": ["gamma", *a.problem.free, *(["subgrade"] if a.problem.subgrade else [])],
        "prior": _prior_items(a),
        "credible_level": a.settings.level,
        "gamma": _gamma_rows(a, diag),
        "law_parameters": {
            name: {
                "prior_value": float(getattr(law, name)),
                "P50": float(np.median(getattr(law, name) * np.exp(a.params[-1][:, n + j]))),
                **diag["scalars"][name],
            }
            for j, name in enumerate(a.problem.free)
        },
        **_subgrade_items(a, diag),
        "fit": _fit_rows(a),
        "forecast": _forecast_rows(a, by, rate, opened),
        "not_identified": diag["not_identified"],
        "traffic_rate_mgt_per_year": rate * _MGT if rate else None,
        "opened": opened,
    }


def predictive_rows(a: Assimilation) -> list[list]:
    """Rows of predictive.csv: each observation with the posterior's band."""
    lay = resolve_layout(a.problem.design)
    sv, obs = a.surveys, a.surveys.observed
    g = a.predicted[-1]
    g = g[~np.isnan(g).any(axis=1)]
    lo, med, hi = _q(g, a.settings.level)
    rows = []
    x = lay.x[sv.seat] if sv.x is None else sv.x  # a recording car's level: where measured
    for k, o in enumerate(np.flatnonzero(obs)):
        rows.append(
            [
                int(lay.number[sv.seat[o]]),
                f"{x[o]:.6g}",
                f"{sv.mgt[sv.survey[o]]:.6g}",
                f"{sv.value[o] * 1e3:.6g}",
                f"{sv.sigma[o] * 1e3:.6g}",
                f"{med[k] * 1e3:.6g}",
                f"{lo[k] * 1e3:.6g}",
                f"{hi[k] * 1e3:.6g}",
            ]
        )
    return rows


PREDICTIVE_COLUMNS = (
    "seat",
    "x_m",
    "traffic_mgt",
    "measured_mm",
    "sigma_mm",
    "P50_mm",
    "low_mm",
    "high_mm",
)


def write_assimilation_results(
    out: Path,
    a: Assimilation,
    provenance: dict | None = None,
    by: float | None = None,
    rate: float | None = None,
    opened: str | None = None,
) -> list[Path]:
    """Write assimilation.nc, summary.json and predictive.csv into ``out``.

    Parameters
    ----------
    out : the folder
    a : the assimilation
    provenance : what it was computed from
    by, rate, opened : as :func:`assimilation_summary`

    Returns
    -------
    files : the paths written
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_netcdf(assimilation_contents(a, provenance), out / ASSIMILATION_NC)
    summary = assimilation_summary(a, by, rate, opened) | {"tracktransition_version": __version__}
    if provenance:
        summary["provenance"] = provenance
    atomic_write_text(out / SUMMARY_JSON, strict_json(summary, indent=2) + "\n")
    write_csv(out / PREDICTIVE_CSV, PREDICTIVE_COLUMNS, predictive_rows(a))
    return [out / ASSIMILATION_NC, out / SUMMARY_JSON, out / PREDICTIVE_CSV]


#: What a decision reads of assimilation.nc: variables, then attributes.
_NEEDED = (
    ("log_params", "settlement_posterior", "gamma_posterior", "seat", "x", "survey_traffic"),
    ("key", "design", "design_sha1", "vehicle", "vehicle_sha1", "speed_m_s", "direction",
     "settlement_law", "longterm_options", "pass_options_sha1", "free_law_parameters"),
)  # fmt: skip


def _nc(folder: Path) -> tuple[dict, dict]:
    """The variables and attributes of an assimilation folder's assimilation.nc."""
    import h5netcdf

    if not folder.is_dir():
        raise CalibratedTrackError(f"calibration: {folder}: no such folder")
    path = folder / ASSIMILATION_NC
    if not path.is_file():
        if (folder / ENSEMBLE).is_dir():
            raise CalibratedTrackError(
                f"calibration: {folder}: an assimilation that did not finish (the members' "
                f"runs are in {ENSEMBLE}/, there is no assimilation.nc): run `tracktransition "
                f"assimilate` again with --out {folder} to finish it"
            )
        raise CalibratedTrackError(
            f"calibration: {folder}: not the output folder of an assimilation (no "
            "assimilation.nc; `tracktransition assimilate` writes one)"
        )
    try:
        with h5netcdf.File(path, "r") as f:
            data = {k: np.asarray(f.variables[k][...]) for k in _NEEDED[0] if k in f.variables}
            attrs = {k: f.attrs[k] for k in f.attrs}
    except (OSError, ValueError) as exc:
        raise CalibratedTrackError(
            f"calibration: {path}: not a readable NetCDF file ({exc})"
        ) from None
    if "log_params" not in data or "key" not in attrs:
        raise CalibratedTrackError(f"calibration: {path}: not an assimilation's posterior")
    missing = [k for k in _NEEDED[0] if k not in data] + [k for k in _NEEDED[1] if k not in attrs]
    if missing:
        version = attrs.get("tracktransition_version", "an older version")
        raise CalibratedTrackError(
            f"calibration: {path}: written by tracktransition {version}, without "
            f"'{missing[0]}' that a decision needs: run `tracktransition assimilate` again"
        )
    return data, attrs


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _mix_attr(attrs: dict, folder: Path) -> dict | None:
    """The traffic mix an assimilation ran under (its ``describe()``), None: one train."""
    if "traffic_mix" not in attrs:
        return None
    try:
        mix = json.loads(_text(attrs["traffic_mix"]))
        if not isinstance(mix, dict) or not isinstance(mix["members"], list):
            raise ValueError("not a table of members")
        return mix
    except (ValueError, KeyError, TypeError) as exc:
        raise CalibratedTrackError(f"calibration: {folder}: its traffic mix ({exc})") from None


def _subgrade_attr(attrs) -> tuple[int, ...]:
    """The freed subgrade sections of a calibration (none in a file without them)."""
    text = attrs.get("free_subgrade_sections")
    return () if not text else tuple(int(v) for v in _text(text).split(","))


def read_calibration(folder: str | Path) -> CalibratedTrack:
    """The posterior of an assimilation's output folder, for the decisions on it.

    Parameters
    ----------
    folder : the folder ``tracktransition assimilate --out`` wrote

    Raises
    ------
    CalibratedTrackError
        For a missing folder, a folder that is not an assimilation's, an assimilation
        that did not finish (no assimilation.nc beside its members' runs), a file of an
        older version or one whose law cannot be rebuilt, a posterior without a member
        that ran.
    """
    folder = Path(folder)
    data, attrs = _nc(folder)
    text = {k: _text(attrs[k]) for k in _NEEDED[1] if k != "speed_m_s"}
    spec = json.loads(text["settlement_law"])
    try:
        law = make_law(spec.pop("law"), None, **spec)
    except (ValueError, TypeError, KeyError) as exc:
        raise CalibratedTrackError(f"calibration: {folder}: its settlement law ({exc})") from None
    if fingerprint(law) != text["settlement_law"]:
        raise CalibratedTrackError(f"calibration: {folder}: its settlement law cannot be rebuilt")
    free = () if text["free_law_parameters"] == "none" else tuple(
        text["free_law_parameters"].split(","))  # fmt: skip
    cal = CalibratedTrack(
        origin=str(folder),
        key=text["key"],
        design=text["design"],
        design_sha1=text["design_sha1"],
        law=law,
        free=free,
        params=np.asarray(data["log_params"], float)[-1],
        gamma=np.asarray(data["gamma_posterior"], float),
        seat=np.asarray(data["seat"]),
        x=np.asarray(data["x"], float),
        surveys=np.asarray(data["survey_traffic"], float),
        settlement=np.asarray(data["settlement_posterior"], float),
        vehicle=text["vehicle"],
        vehicle_sha1=text["vehicle_sha1"],
        speed=float(attrs["speed_m_s"]),
        direction=text["direction"],
        options=LongTermOptions(**json.loads(text["longterm_options"])),
        pass_options_sha1=text["pass_options_sha1"],
        mix=_mix_attr(attrs, folder),
        subgrade=_subgrade_attr(attrs),
    )
    if cal.ran.size == 0:
        raise CalibratedTrackError(f"calibration: {folder}: no posterior member's run finished")
    return cal
