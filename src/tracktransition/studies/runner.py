"""Running a study: each case by itself (pure), serially or on dask.distributed.

Finished cases are written to ``OUT/cases/<key>.json`` as they complete (the key hashes
the case's full input and the package version), so that a study run again, or after an
interruption, computes only what is missing. A failing case is recorded with its error
and does not stop the others. The gathered results are one xarray dataset along a
``case`` dimension (``study.nc``) and a table of every case's key figures
(``summary.csv``).
"""

from __future__ import annotations

import json
import math
import os
import time
import traceback
from pathlib import Path
from typing import Callable

import numpy as np

from .spec import Case, StudyError

__all__ = ["run_case", "run_study", "gather", "SUMMARY_COLUMNS"]

#: key figures in summary.csv, in this order (those a case kind has)
SUMMARY_COLUMNS = ("dynamic_factor_percent", "cv_percent", "dynamic_loss_factor_percent",
                   "max_wrc_force_kN", "min_wrc_force_kN", "axle_loads", "max_settlement_mm",
                   "max_gap_mm", "unsupported_sleepers", "max_sr_mm", "reevaluations",
                   "SR_A_exceeded_at_axle_loads", "SR_100_exceeded_at_axle_loads",
                   "SR_lim_exceeded_at_axle_loads", "settlement_difference_mm",
                   "minimum_length_m", "din_en_16432_2_m", "evaluations")


def _finite(x):
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    return x


def run_case(case: Case) -> dict:
    """Compute one case; never raises: an error is returned in the record."""
    t0 = time.perf_counter()
    rec = _record(case)
    try:
        rec.update(_compute(case))
    except Exception as exc:  # a failing case is a result, not a crash of the study
        rec["error"] = f"{exc.__class__.__name__}: {exc}"
        rec["traceback"] = traceback.format_exc(limit=6)
    rec["wall_s"] = time.perf_counter() - t0
    return rec


def _record(case: Case, error: str | None = None) -> dict:
    """What identifies a case in its record."""
    return {"key": case.key, "name": case.name, "kind": case.kind, "design": case.design,
            "vehicle": case.vehicle, "speed_kmh": case.speed * 3.6, "direction": case.direction,
            "params": dict(case.params), "error": error}


def _compute(case: Case) -> dict:
    import tomllib

    from ..dynamics.run import PassOptions, PassScenario, run_pass
    from ..io.files import design_from_dict, vehicle_from_dict
    from ..settlement.longterm import SettlementOptions, run_longterm

    design = design_from_dict(tomllib.loads(case.design_toml), case.design)
    vehicle = vehicle_from_dict(json.loads(case.vehicle_toml), case.vehicle)
    popt = PassOptions(**dict(case.passopt))
    if case.kind == "minimum-length":
        from .minimum_length import din_en_16432_2_length, minimum_length

        ex = dict(case.extra)
        m = minimum_length(design, vehicle, case.speed, ex["depth"], ex["limit_percent"],
                           ex["shape"], options=popt, ramp=ex.get("ramp", "ballast"))
        return {"ramp": ex.get("ramp", "ballast"),
                "summary": {"minimum_length_m": m.length,
                            "settlement_difference_mm": ex["depth"] * 1e3,
                            "limit_percent": ex["limit_percent"],
                            "din_en_16432_2_m": din_en_16432_2_length(case.speed),
                            "evaluations": len(m.evaluations)},
                "evaluations": m.evaluations, "note": m.note}
    if case.kind == "pass":
        r = run_pass(PassScenario(design, vehicle, case.speed, case.direction), popt)
        s = {k: _finite(v) for k, v in r.summary().items() if not isinstance(v, (dict, list))}
        peak = r.peak_contact_force.max(axis=1)
        return {"summary": s, "profile": {"seat_x": r.seat_x.tolist(),
                                          "peak_sleeper_force_kN": (peak / 1e3).tolist()}}
    res = run_longterm(design, vehicle, case.speed, case.direction,
                       SettlementOptions(**dict(case.settlement)), popt)
    s = {k: _finite(v) for k, v in res.summary().items()}
    return {"summary": s,
            "history": {"axle_loads": list(map(float, res.traffic)),
                        "max_sr_mm": [1e3 * x for x in res.max_sr],
                        "max_settlement_mm": [1e3 * x for x in res.max_settlement],
                        "max_gap_mm": [1e3 * x for x in res.max_gap],
                        "dynamic_factor_percent": list(map(float, res.dynamic_factor))},
            "profile": {"seat_x": res.seat_x.tolist(),
                        "settlement_mm": (1e3 * res.settlement[-1]).tolist(),
                        "gap_mm": (1e3 * res.gap[-1]).tolist()}}


def _write_json(path: Path, data: dict) -> None:
    from ..io.results import atomic_write_text

    atomic_write_text(path, json.dumps(data, indent=1, default=_finite))


def cached(out: Path, case: Case) -> dict | None:
    f = Path(out) / "cases" / f"{case.key}.json"
    if not f.exists():
        return None
    try:
        rec = json.loads(f.read_text())
    except (OSError, ValueError):
        return None  # a damaged record is recomputed
    return rec if rec.get("key") == case.key and rec.get("error") is None else None


def _client(scheduler: str | None, workers: int | None):
    import logging

    from distributed import Client, LocalCluster

    logging.getLogger("distributed").setLevel(logging.ERROR)
    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            raise StudyError(f"--scheduler: cannot reach '{scheduler}' ({exc.__class__.__name__}: "
                             f"{exc})") from None
        except ValueError as exc:
            raise StudyError(f"--scheduler: '{scheduler}' is not a scheduler address ({exc})") from None
    n = workers or max(1, os.cpu_count() or 1)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run_study(cases: list[Case], out: Path, *, scheduler: str | None = None,
              workers: int | None = None, serial: bool = False,
              progress: Callable[[dict], None] | None = None) -> list[dict]:
    """All cases' records, in the order of ``cases``; finished ones are reused."""
    out = Path(out)
    records: dict[str, dict] = {}
    todo = []
    for c in cases:
        rec = cached(out, c)
        if rec is not None:
            records[c.key] = rec
            if progress:
                progress(rec)
        else:
            todo.append(c)

    client = cluster = None
    if todo and not serial:
        client, cluster = _client(scheduler, workers)  # an unreachable one: nothing written
    (out / "cases").mkdir(parents=True, exist_ok=True)

    def done(rec):
        records[rec["key"]] = rec
        _write_json(out / "cases" / f"{rec['key']}.json", rec)
        if progress:
            progress(rec)

    if todo and serial:
        for c in todo:
            done(run_case(c))
    elif todo:
        from distributed import as_completed

        try:
            futs = {client.submit(run_case, c, key=f"case-{c.key}", pure=False, retries=1): c
                    for c in todo}
            for fut in as_completed(futs):
                c = futs[fut]
                try:
                    rec = fut.result()
                except Exception as exc:  # e.g. KilledWorker after repeated worker deaths
                    rec = _record(c, f"{exc.__class__.__name__}: {exc}")
                done(rec)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return [records[c.key] for c in cases]


def gather(records: list[dict], out: Path, study: dict | None = None):
    """study.nc (xarray along ``case``) and summary.csv from the records."""
    import xarray as xr

    from .. import __version__
    from ..io.results import atomic_write_text

    out = Path(out)
    n = len(records)
    pnames = sorted({p for r in records for p in r.get("params", {})})
    cols = [c for c in SUMMARY_COLUMNS if any(c in (r.get("summary") or {}) for r in records)]
    coords = {"case": [r["name"] for r in records],
              "design": ("case", [r["design"] for r in records]),
              "vehicle": ("case", [r["vehicle"] for r in records]),
              "speed_kmh": ("case", [r["speed_kmh"] for r in records]),
              "direction": ("case", [r["direction"] for r in records])}
    for p in pnames:
        coords[p] = ("case", [r.get("params", {}).get(p, "") for r in records])
    if any("ramp" in r for r in records):  # minimum-length: where the ramp lies
        coords["ramp"] = ("case", [r.get("ramp", "") for r in records])
    data = {}
    for c in cols:
        data[c] = ("case", np.array([np.nan if (r.get("summary") or {}).get(c) is None
                                     else float(r["summary"][c]) for r in records]))
    data["error"] = ("case", [r.get("error") or "" for r in records])
    data["wall_s"] = ("case", np.array([r.get("wall_s", np.nan) for r in records], float))
    hist = [r.get("history") for r in records]
    if any(hist):
        m = max(len(h["axle_loads"]) for h in hist if h)
        for k in ("axle_loads", "max_sr_mm", "max_settlement_mm", "max_gap_mm",
                  "dynamic_factor_percent"):
            a = np.full((n, m), np.nan)
            for i, h in enumerate(hist):
                if h:
                    a[i, :len(h[k])] = h[k]
            data[f"history_{k}"] = (("case", "reevaluation"), a)
    ds = xr.Dataset(data, coords=coords,
                    attrs={"tracktransition_version": __version__,
                           "study": json.dumps(study or {}, default=str)})
    tmp = out / ".study.nc.tmp"
    ds.to_netcdf(tmp, engine="h5netcdf")
    os.replace(tmp, out / "study.nc")
    head = ["case", "design", "vehicle", "speed_kmh", "direction", *pnames, *cols, "error"]
    lines = [",".join(head)]
    for r in records:
        s = r.get("summary") or {}
        row = [r["name"], r["design"], r["vehicle"], f"{r['speed_kmh']:.0f}", r["direction"],
               *[str(r.get("params", {}).get(p, "")) for p in pnames],
               *["" if s.get(c) is None else f"{s[c]:.6g}" for c in cols],
               (r.get("error") or "").replace(",", ";").replace("\n", " ")]
        lines.append(",".join(f'"{x}"' if "," in x or " " in x else x for x in row))
    atomic_write_text(out / "summary.csv", "\n".join(lines) + "\n")
    return ds
