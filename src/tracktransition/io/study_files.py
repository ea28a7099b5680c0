"""A study's gathered results: ``study.nc`` (xarray along ``case``) and ``summary.csv``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import tomli_w

from .._atomic import atomic_write_text, strict_json
from .._version import __version__
from ..evaluation.summaries import STUDY_COLUMNS as SUMMARY_COLUMNS
from ..studies.spec import KINDS as STUDY_KINDS
from . import names
from .provenance import provenance_json
from .results import write_netcdf

__all__ = ["gather"]


def _write_study_toml(out: Path, study: dict | None) -> None:
    """study.toml: the study table, as ``tracktransition rerun`` runs it again."""
    if study:
        try:
            atomic_write_text(out / names.STUDY_TOML, tomli_w.dumps(study))
        except (TypeError, ValueError):  # a table built in Python with non-TOML values
            pass


def _number(x) -> float:
    return np.nan if x is None else float(x)


def _kind_columns(records: list[dict], known: list[str]) -> list[str]:
    """The numeric key figures of the cases of a registered run kind (a plug-in's)
    that are not among the built-in columns, in the order they first appear."""
    out: list[str] = []
    for r in records:
        if r.get("kind") in STUDY_KINDS:
            continue
        for k, v in (r.get("summary") or {}).items():
            number = isinstance(v, (int, float)) and not isinstance(v, bool)
            if number and k not in known and k not in out:
                out.append(k)
    return out


def _coords(records: list[dict], pnames: list[str]) -> dict:
    """The coordinates along ``case``: what identifies each case, its parameter values,
    a traffic mix's name and a minimum-length case's ramp (where a case has them)."""
    coords = {
        "case": [r["name"] for r in records],
        "design": ("case", [r["design"] for r in records]),
        "vehicle": ("case", [r["vehicle"] for r in records]),
        "speed_kmh": ("case", [_number(r["speed_kmh"]) for r in records]),
        "direction": ("case", [r["direction"] for r in records]),
    }
    for p in pnames:  # netCDF names take no spaces: the path itself goes in the attributes
        coords[p.replace(" ", "_")] = ("case", [r.get("params", {}).get(p, "") for r in records],
                                       {"parameter_path": p})  # fmt: skip
    if any("mix" in r for r in records):  # a traffic mix: its name (cases/ hold it whole)
        coords["mix"] = ("case", [(r.get("mix") or {}).get("name", "") for r in records])
    if any("ramp" in r for r in records):  # minimum-length: where the ramp lies
        coords["ramp"] = ("case", [r.get("ramp", "") for r in records])
    return coords


def gather(
    records: list[dict], out: Path, study: dict | None = None, provenance: dict | None = None
):
    """Write study.nc (xarray along ``case``) and summary.csv from the records, and the
    study table as study.toml (what ``tracktransition rerun`` runs again).

    Parameters
    ----------
    records : one record per case, as :func:`tracktransition.studies.runner.run_study`
        returns them
    out : output folder
    study : the study table, kept as JSON in the attributes
    provenance : what the study was computed from (:mod:`.provenance`), in the
        attribute ``provenance_json``

    Returns
    -------
    dataset : the key figures (and long-term histories) along ``case``
    """
    import xarray as xr  # heavy: imported when a study is gathered

    out = Path(out)
    n = len(records)
    pnames = sorted({p for r in records for p in r.get("params", {})})
    cols = [c for c in SUMMARY_COLUMNS if any(c in (r.get("summary") or {}) for r in records)]
    cols += _kind_columns(records, cols)
    coords = _coords(records, pnames)
    data: dict[str, tuple] = {}
    for c in cols:
        data[c] = (
            "case",
            np.array(
                [
                    np.nan if (r.get("summary") or {}).get(c) is None else float(r["summary"][c])
                    for r in records
                ]
            ),
        )
    data["error"] = ("case", [r.get("error") or "" for r in records])
    data["wall_s"] = ("case", np.array([r.get("wall_s", np.nan) for r in records], float))
    hist = [r.get("history") for r in records]
    if any(hist):
        m = max(len(h["axle_loads"]) for h in hist if h)
        for k in (
            "axle_loads",
            "max_sr_mm",
            "max_settlement_mm",
            "max_gap_mm",
            "dynamic_factor_percent",
        ):
            a = np.full((n, m), np.nan)
            for i, h in enumerate(hist):
                if h:
                    a[i, : len(h[k])] = h[k]
            data[f"history_{k}"] = (("case", "reevaluation"), a)
    ds = xr.Dataset(
        data,
        coords=coords,
        attrs={
            "tracktransition_version": __version__,
            "study": strict_json(study or {}, default=str),
            "provenance_json": provenance_json(provenance),
        },
    )
    _write_study_toml(out, study)
    write_netcdf(ds, out / names.STUDY_NC)
    head = ["case", "design", "vehicle", "speed_kmh", "direction", *pnames, *cols, "error"]
    lines = [",".join(head)]
    for r in records:
        s = r.get("summary") or {}
        row = [
            r["name"],
            r["design"],
            r["vehicle"],
            "" if r["speed_kmh"] is None else f"{r['speed_kmh']:.0f}",
            r["direction"],
            *[str(r.get("params", {}).get(p, "")) for p in pnames],
            *["" if s.get(c) is None else f"{s[c]:.6g}" for c in cols],
            (r.get("error") or "").replace(",", ";").replace("\n", " "),
        ]
        lines.append(",".join(f'"{x}"' if "," in x or " " in x else x for x in row))
    atomic_write_text(out / names.SUMMARY_CSV, "\n".join(lines) + "\n")
    return ds
