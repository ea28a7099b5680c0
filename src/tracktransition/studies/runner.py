"""Running a study: each case by itself (pure), serially or on dask.distributed.

Finished cases are written to ``OUT/cases/<key>.json`` as they complete (the key hashes
the case's full input and the package version), so that a study run again, or after an
interruption, computes only what is missing. A failing case is recorded with its error
and does not stop the others. :func:`tracktransition.io.study_files.gather` turns the
records into one xarray dataset along a ``case`` dimension (``study.nc``) and a table
of every case's key figures (``summary.csv``).
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import time
import traceback
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .._atomic import atomic_write_text, strict_json
from ..dynamics.run import run_pass
from ..dynamics.setup import PassScenario
from ..errors import InputError
from ..evaluation.limits import din_minimum_transition_length
from ..evaluation.static import static_summary
from ..evaluation.summaries import STUDY_COLUMNS, MinimumLengthSummary
from ..evaluation.wheel_rail import pass_summary
from ..filenames import CASES_DIR
from ..lcc.run import run_lifecycle
from ..longterm.loop import LongTermOptions, run_longterm
from ..model.limits import limit
from ..plausibility import check_static
from ..static.stiffness import track_stiffness
from ..track.assembly import build_track
from .minimum_length import minimum_length
from .spec import Case, StudyError

__all__ = ["run_case", "run_study", "open_cluster", "SUMMARY_COLUMNS"]

#: key figures in summary.csv, in this order (those a case kind has)
SUMMARY_COLUMNS = STUDY_COLUMNS


def _finite(x):
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    return x


def run_case(case: Case) -> dict:
    """Compute one case; never raises: an error is returned in the record.

    Parameters
    ----------
    case : the case

    Returns
    -------
    record : what identifies the case, its key figures (and histories or profiles),
        or ``error`` and ``traceback``, and ``wall_s``
    """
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
    """What identifies a case in its record (under a traffic mix, the mix too: its
    ``describe()``; the vehicle, speed and side are its line member's)."""
    mix = {} if case.mix is None else {"mix": case.mix.describe()}
    return mix | {
        "key": case.key,
        "name": case.name,
        "kind": case.kind,
        "design": case.design_name,
        "vehicle": case.vehicle_name,
        "speed_kmh": None if math.isnan(case.speed) else case.speed * 3.6,
        "direction": case.direction,
        "params": dict(case.params),
        "error": error,
    }


def _static(case: Case) -> dict:
    """A static case: the track stiffness analysis (Module I) and its summary."""
    system = build_track(case.design)
    if case.load is None:
        raise StudyError(f"{case.name}: a static case needs its load")
    res = track_stiffness(system, case.load)
    check_static(res.deflection, res.stiffness, system.layout.x[res.seats])
    s = static_summary(case.design.name, system, res,
                       rail_mass=case.design.rail.mass_per_length).to_dict()  # fmt: skip
    return {
        "summary": {k: _finite(v) for k, v in s.items() if not isinstance(v, list)},
        "profile": {
            "seat_x": system.layout.x.tolist(),
            "deflection_mm": (1e3 * np.asarray(res.deflection)).tolist(),
        },
    }


def _loop(case: Case) -> LongTermOptions:
    """The loop options of a long-term or life-cycle case (which always has them)."""
    if case.options is None:
        raise StudyError(f"{case.name}: a {case.kind} case needs its loop options")
    return case.options


def _compute(case: Case) -> dict:
    if case.run_kind is not None:  # a registered kind: its run and what a study keeps of it
        kind = case.run_kind()
        return kind.study_record(kind.run(case.spec))
    if case.kind == "static":
        return _static(case)
    if case.kind == "minimum-length":
        ramp = case.ramp
        if ramp is None:
            raise StudyError(f"{case.name}: a minimum-length case needs its ramp")
        m = minimum_length(case.design, case.vehicle, case.speed, ramp.depth,
                           ramp.limit_percent, ramp.shape, options=case.pass_options,
                           ramp=ramp.ramp, irregularity=case.profile)  # fmt: skip
        ms = MinimumLengthSummary(
            minimum_length_m=m.length,
            settlement_difference_mm=ramp.depth * 1e3,
            limit_percent=ramp.limit_percent,
            din_en_16432_2_m=din_minimum_transition_length(case.speed),
            evaluations=len(m.evaluations),
        )
        return {
            "ramp": ramp.ramp,
            "summary": ms.to_dict(),
            "evaluations": m.evaluations,
            "note": m.note,
        }
    if case.kind == "pass":
        r = run_pass(
            PassScenario(
                case.design, case.vehicle, case.speed, case.direction, irregularity=case.profile
            ),
            case.pass_options,
        )
        s = {k: _finite(v) for k, v in pass_summary(r).to_dict().items()}
        peak = r.peak_contact_force.max(axis=1)
        return {
            "summary": s,
            "profile": {
                "seat_x": r.seat_x.tolist(),
                "peak_sleeper_force_kN": (peak / 1e3).tolist(),
            },
        }
    if case.kind == "lifecycle":
        lc = run_lifecycle(case.design, *case.loop_train, case.life, case.costs, _loop(case),
                           case.pass_options, law=case.law, mix=case.mix,
                           irregularity=case.profile)  # fmt: skip
        res = lc.longterm
        figures = lc.figures().to_dict()
        extra = {
            "lifecycle": lc.summary(),
            "years": lc.years(res.traffic).tolist(),
        }
    else:
        res = run_longterm(case.design, *case.loop_train, _loop(case), case.pass_options,
                           law=case.law, mix=case.mix, irregularity=case.profile)  # fmt: skip
        figures, extra = {}, {}
    s = {k: _finite(v) for k, v in (res.summary().to_dict() | figures).items()}
    return extra | {
        "summary": s,
        "history": {
            "axle_loads": list(map(float, res.traffic)),
            "max_sr_mm": [1e3 * x for x in res.max_sr],
            "max_settlement_mm": [1e3 * x for x in res.max_settlement],
            "max_gap_mm": [1e3 * x for x in res.max_gap],
            "dynamic_factor_percent": list(map(float, res.dynamic_factor)),
        },
        "profile": {
            "seat_x": res.seat_x.tolist(),
            "settlement_mm": (1e3 * res.settlement[-1]).tolist(),
            "gap_mm": (1e3 * res.gap[-1]).tolist(),
        },
    }


def _write_json(path: Path, data: dict) -> None:
    atomic_write_text(path, strict_json(data, indent=1, default=_finite))


def cached(out: Path, case: Case) -> dict | None:
    """The finished record of ``case`` under ``out/cases``, or None.

    A missing, damaged or failed record, or one of another key, gives None, so the
    case is computed again.

    Parameters
    ----------
    out : the study's output folder
    case : the case
    """
    f = Path(out) / CASES_DIR / f"{case.key}.json"
    if not f.exists():
        return None
    try:
        rec = json.loads(f.read_text())
    except (OSError, ValueError):
        return None  # a damaged record is recomputed
    return rec if rec.get("key") == case.key and rec.get("error") is None else None


def _distributed():
    """dask.distributed, imported when a study runs in parallel (an optional extra)."""
    try:
        import distributed
    except ImportError:
        raise StudyError(
            "running cases in parallel needs dask.distributed: "
            "pip install 'tracktransition[studies]', or run with --serial"
        ) from None
    logging.getLogger("distributed").setLevel(logging.ERROR)
    return distributed


def _client(scheduler: str | None, workers: int | None):
    distributed = _distributed()
    Client, LocalCluster = distributed.Client, distributed.LocalCluster
    if scheduler:
        try:  # TRACKTRANSITION_SCHEDULER_TIMEOUT, else 10 s
            timeout = limit("scheduler_wait")
        except InputError as exc:
            raise StudyError(str(exc)) from None
        try:
            return Client(scheduler, timeout=timeout), None
        except (OSError, TimeoutError) as exc:
            raise StudyError(
                f"--scheduler: cannot reach '{scheduler}' ({exc.__class__.__name__}: {exc})"
            ) from None
        except ValueError as exc:
            raise StudyError(
                f"--scheduler: '{scheduler}' is not a scheduler address ({exc})"
            ) from None
    n = workers or max(1, os.cpu_count() or 1)
    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    )
    return Client(cluster), cluster


@contextlib.contextmanager
def open_cluster(scheduler: str | None, workers: int | None, serial: bool):
    """A Dask client held over many calls of :func:`run_study` (None when serial).

    Optimisation runs its trials in batches; one cluster for all of them saves
    starting a local one per batch.

    Parameters
    ----------
    scheduler : address of a running dask.distributed scheduler; None: a local cluster
    workers : number of local worker processes; None: one per CPU
    serial : no cluster at all (yields None)
    """
    if serial:
        yield None
        return
    client, cluster = _client(scheduler, workers)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def workers_of(client) -> int:
    """The number of workers of a client (1 for None: serial)."""
    if client is None:
        return 1
    return max(1, len(client.scheduler_info().get("workers", {})))


def run_study(
    cases: list[Case],
    out: Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    serial: bool = False,
    progress: Callable[[dict], None] | None = None,
    client=None,
) -> list[dict]:
    """All cases' records, in the order of ``cases``; finished ones are reused.

    Parameters
    ----------
    cases : the cases of the study
    out : output folder; records go to ``out/cases``
    scheduler : address of a running dask.distributed scheduler; None: a local cluster
    workers : number of local worker processes; None: one per CPU
    serial : compute the cases one after another in this process
    progress : called with each case's record as it is finished or found
    client : a client from :func:`open_cluster` to use (and leave open); it overrides
        ``scheduler``, ``workers`` and ``serial``

    Raises
    ------
    StudyError
        When the cases should run in parallel but dask.distributed is missing or the
        scheduler cannot be reached.
    """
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

    own = client is None
    cluster = None
    if client is not None:
        serial = False
    elif todo and not serial:
        client, cluster = _client(scheduler, workers)  # an unreachable one: nothing written
    (out / CASES_DIR).mkdir(parents=True, exist_ok=True)

    def done(rec):
        records[rec["key"]] = rec
        _write_json(out / CASES_DIR / f"{rec['key']}.json", rec)
        if progress:
            progress(rec)

    if todo and serial:
        for c in todo:
            done(run_case(c))
    elif todo:
        as_completed = _distributed().as_completed

        try:
            futs = {
                client.submit(run_case, c, key=f"case-{c.key}", pure=False, retries=1): c
                for c in todo
            }
            for fut in as_completed(futs):
                c = futs[fut]
                try:
                    rec = fut.result()
                except Exception as exc:  # e.g. KilledWorker after repeated worker deaths
                    rec = _record(c, f"{exc.__class__.__name__}: {exc}")
                done(rec)
        finally:
            if own:
                client.close()
            if cluster is not None:
                cluster.close()
    return [records[c.key] for c in cases]
