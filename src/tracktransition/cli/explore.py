"""Which design, which input, how sure: optimise, sensitivity, uncertainty.

The three share the study machinery (case cache under OUT/cases, a failing case
recorded while the rest go on, --scheduler, --workers, --serial, the progress bar,
``report``).
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path
from typing import Annotated

import typer

from .. import api
from .._lazy import lazy
from .app import Fail, app, out_console, progress, table

# What only some commands use, imported on its first call (see _lazy).
finished_trials = lazy("tracktransition.studies.optimise", "finished_trials")
read_optimisation = lazy("tracktransition.studies.optimise", "read_optimisation")
with_posterior = lazy("tracktransition.studies.optimise", "with_posterior")
load_search = lazy("tracktransition.studies.search", "load_search")
point_count = lazy("tracktransition.studies.sensitivity", "point_count")
read_sensitivity = lazy("tracktransition.studies.sensitivity", "read_sensitivity")
read_uncertainty = lazy("tracktransition.studies.uncertainty", "read_uncertainty")

_CAL_UNC = (
    "an assimilation's output folder: the samples are its posterior members (gamma per "
    "sleeper and the freed law parameters) in place of [settlement] gamma_cv"
)
_CAL_OPT = (
    "an assimilation's output folder: each candidate is built on the calibrated ground "
    "(the posterior mean's gamma per sleeper), a percentile objective taken over the "
    "posterior members"
)
FileArg = Annotated[str, typer.Argument(help="search TOML file or built-in name")]
SchedulerOpt = Annotated[
    str | None, typer.Option(help="address of a running Dask scheduler (tcp://host:8786)")
]
WorkersOpt = Annotated[
    int | None, typer.Option(help="local worker processes (default: one per core)")
]
SerialOpt = Annotated[bool, typer.Option(help="run the cases one after another in this process")]


def _read(file: str, kind: str, read, count):
    """A search file's table and its spec, read once here for the size of the work."""
    from ..studies.spec import StudyError  # the studies' module, for these commands only

    try:
        t = load_search(file, kind)
        return t, read(t, count)
    except StudyError as exc:
        raise Fail(str(exc)) from None


def _with_bar(run, name: str, unit: str, total: int, done: int = 0, counts=None):
    """Run a search with a progress display in its own unit (trials, points, samples).

    ``counts(record)`` says whether a case record finishes one unit (a trial's static
    companion and the reference designs do not); ``done`` units are already finished.
    """
    from ..studies.spec import StudyError  # the studies' module, for these commands only

    with progress(name, total, unit) as bar:
        bar.update(done)
        tally = [done]

        def one(rec: dict) -> None:
            if counts is None or counts(rec):
                tally[0] = min(tally[0] + 1, total)
                bar.update(tally[0])

        try:
            return run(one)
        except StudyError as exc:
            raise Fail(str(exc)) from None


def _is_trial(rec: dict) -> bool:
    name = str(rec.get("name", ""))
    return name.startswith("trial ") and not name.endswith("(static)")


def _check(workers, count, option: str) -> None:
    if workers is not None and workers < 1:
        raise Fail("--workers: must be at least 1")
    if count is not None and count < 1:
        raise Fail(f"{option}: must be at least 1")


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return "not reached" if math.isinf(v) else f"{v:.4g}"
    return str(v)


def _short(label: str) -> str:
    """A variable's label without the path prefix every label shares."""
    for prefix in ("design.sections.", "design.components.", "design."):
        if label.startswith(prefix):
            return label[len(prefix) :]
    return label


def _cells(r, values: dict | None, outputs: dict) -> list[str]:
    """A trial's column: its variables' values (blank for a reference), then its outputs."""
    head = [_fmt(values[v.label]) if values else "" for v in r.spec.variables]
    return head + [_fmt(outputs.get(o.key)) for o in r.spec.objectives]


def _front_tables(r, width: int) -> list:
    """The Pareto front (or the best trial) and the references, one column per trial and
    one row per variable or objective, split into tables that fit ``width`` columns."""
    rows = [f"{_short(v.label)}{f' [{v.unit}]' if v.unit else ''}" for v in r.spec.variables]
    rows += [o.key for o in r.spec.objectives]
    cols = [(f"trial {tr.number}", _cells(r, tr.values, tr.outputs)) for tr in r.front] + [
        (f"ref. {name}", _cells(r, None, outs)) for name, outs in r.references.items()
    ]
    first = min(max(map(len, rows), default=8), max(20, width // 2))
    widths = [max(len(h), *(len(c) for c in cells)) + 3 for h, cells in cols]
    title = "best trial" if len(r.spec.objectives) == 1 else "Pareto front"
    tables: list = []
    start = 0
    while start < len(cols) or not tables:
        room, stop = width - first - 7, start
        while stop < len(cols) and (stop == start or room - widths[stop] >= 0):
            room -= widths[stop]
            stop += 1
        t = table("", *[h for h, _ in cols[start:stop]], title=title if not tables else None)
        t.columns[0].max_width = first
        t.columns[0].overflow = "fold"
        for i, name in enumerate(rows):
            t.add_row(name, *[cells[i] for _, cells in cols[start:stop]])
        tables.append(t)
        start = stop
    return tables


@app.command()
def optimise(
    file: FileArg,
    trials: Annotated[
        int | None, typer.Option(help="number of trials (default: the file's)")
    ] = None,
    scheduler: SchedulerOpt = None,
    workers: WorkersOpt = None,
    serial: SerialOpt = False,
    out: Annotated[Path, typer.Option(help="output folder (run again to continue)")] = Path(
        "results/optimise"
    ),
    calibration: Annotated[Path | None, typer.Option(help=_CAL_OPT)] = None,
) -> None:
    """Search the design space with Optuna; continues an interrupted run in --out."""
    from ..studies.spec import StudyError  # the studies' module, for these commands only

    _check(workers, trials, "--trials")
    cal = None if calibration is None else api.read_calibration(calibration)
    t, spec = _read(file, "optimise", partial(read_optimisation, calibrated=cal is not None),
                    trials)  # fmt: skip
    if cal is not None:
        try:
            spec = with_posterior(spec, cal)
        except StudyError as exc:
            raise Fail(str(exc)) from None
    r = _with_bar(
        lambda p: api.optimise(
            t,
            out,
            trials=trials,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
            calibration=cal,
        ),
        f"optimise {spec.name}",
        "trials",
        spec.trials,
        done=finished_trials(spec, out),
        counts=_is_trial,
    )
    for t in _front_tables(r, out_console.width):
        out_console.print(t)
    n_bad = sum(tr.state == "FAIL" for tr in r.trials)
    searches = r.spec.searches()
    out_console.print(
        f"{len(r.trials)} trials ({n_bad} failed, "
        f"{sum(tr.feasible for tr in r.trials)} feasible)"
        + (f" in {len(searches)} searches of {r.spec.restart_after}" if len(searches) > 1 else "")
        + f"; written: {out}/"
        "trials.csv, trials.nc, summary.json, best/design.toml, figures"
    )
    if not r.front:
        raise Fail("no feasible trial: widen the ranges or relax the constraints", 3)


@app.command()
def sensitivity(
    file: FileArg,
    samples: Annotated[
        int | None, typer.Option(help="N of the Sobol' design (a power of 2)")
    ] = None,
    scheduler: SchedulerOpt = None,
    workers: WorkersOpt = None,
    serial: SerialOpt = False,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/sensitivity"),
) -> None:
    """Sobol indices (first order and total, SALib) of outputs to inputs with ranges."""
    _check(workers, samples, "--samples")
    t, spec = _read(file, "sensitivity", read_sensitivity, samples)
    r = _with_bar(
        lambda p: api.sensitivity(
            t,
            out,
            samples=samples,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
        ),
        f"sensitivity {spec.name}",
        "points",
        point_count(spec),
    )
    t = table("output", "input", "S1", "+/-", "ST", "+/-", title="Sobol indices")
    for ix in r.indices:
        for row in ix.rows():
            t.add_row(
                row["output"],
                row["input"],
                _fmt(row["S1"]),
                _fmt(row["S1_conf"]),
                _fmt(row["ST"]),
                _fmt(row["ST_conf"]),
            )
    out_console.print(t)
    out_console.print(
        f"{r.points.shape[0]} points; written: {out}/indices.csv, sensitivity.nc, sobol_indices.png"
    )


@app.command()
def uncertainty(
    file: FileArg,
    samples: Annotated[int | None, typer.Option(help="samples per design")] = None,
    scheduler: SchedulerOpt = None,
    workers: WorkersOpt = None,
    serial: SerialOpt = False,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/uncertainty"),
    calibration: Annotated[Path | None, typer.Option(help=_CAL_UNC)] = None,
) -> None:
    """Monte Carlo over the scatter of subgrade, ballast and rail: how sure is a design."""
    _check(workers, samples, "--samples")
    cal = None if calibration is None else api.read_calibration(calibration)
    t, spec = _read(file, "uncertainty", partial(read_uncertainty, calibrated=cal is not None),
                    samples)  # fmt: skip
    n = spec.samples if cal is None else min(spec.samples, int(cal.ran.size))
    r = _with_bar(
        lambda p: api.uncertainty(
            t,
            out,
            samples=samples,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
            calibration=cal,
        ),
        f"uncertainty {spec.name}",
        "samples",
        n * len(spec.designs),
    )
    t = table(
        "design",
        "threshold",
        "P(reached)",
        "P10 [MGT]",
        "P50 [MGT]",
        "P90 [MGT]",
        title="traffic until the largest SR value exceeds each threshold",
    )
    for d, st in r.stats.items():
        for k, row in st["to_threshold"].items():
            t.add_row(
                d,
                k,
                _fmt(row["p_reached"]),
                _fmt(row["P10_mgt"]),
                _fmt(row["P50_mgt"]),
                _fmt(row["P90_mgt"]),
            )
    out_console.print(t)
    out_console.print(f"written: {out}/uncertainty.csv, uncertainty.nc, summary.json, figures")
