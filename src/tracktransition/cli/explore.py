"""Which design, which input, how sure: optimise, sensitivity, uncertainty.

The three share the study machinery (case cache under OUT/cases, a failing case
recorded while the rest go on, --scheduler, --workers, --serial, the progress bar,
``report``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from .. import api
from ..studies.spec import StudyError
from .app import Fail, app, out_console, progress, table

FileArg = Annotated[str, typer.Argument(help="search TOML file or built-in name")]
SchedulerOpt = Annotated[
    str | None, typer.Option(help="address of a running Dask scheduler (tcp://host:8786)")
]
WorkersOpt = Annotated[
    int | None, typer.Option(help="local worker processes (default: one per core)")
]
SerialOpt = Annotated[bool, typer.Option(help="run the cases one after another in this process")]


def _with_bar(run, name: str, total: int | None = None):
    with progress(name, total, "cases") as bar:
        try:
            return run(lambda rec: bar.advance())
        except StudyError as exc:
            raise Fail(str(exc)) from None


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
) -> None:
    """Search the design space with Optuna; continues an interrupted run in --out."""
    _check(workers, trials, "--trials")
    r = _with_bar(
        lambda p: api.optimise(
            file,
            out,
            trials=trials,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
        ),
        "trials",
    )
    t = table(
        "trial",
        *[v.label for v in r.spec.variables],
        *[o.output for o in r.spec.objectives],
        title="best trial" if len(r.spec.objectives) == 1 else "Pareto front",
    )
    for tr in r.front:
        t.add_row(
            str(tr.number),
            *[_fmt(tr.values[v.label]) for v in r.spec.variables],
            *[_fmt(tr.outputs[o.output]) for o in r.spec.objectives],
        )
    for name, outs in r.references.items():
        t.add_row(
            f"ref. {name}",
            *["" for _ in r.spec.variables],
            *[_fmt(outs.get(o.output)) for o in r.spec.objectives],
        )
    out_console.print(t)
    n_bad = sum(tr.state == "FAIL" for tr in r.trials)
    out_console.print(
        f"{len(r.trials)} trials ({n_bad} failed, "
        f"{sum(tr.feasible for tr in r.trials)} feasible); written: {out}/"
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
    r = _with_bar(
        lambda p: api.sensitivity(
            file,
            out,
            samples=samples,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
        ),
        "points",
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
) -> None:
    """Monte Carlo over the scatter of subgrade, ballast and rail: how sure is a design."""
    _check(workers, samples, "--samples")
    r = _with_bar(
        lambda p: api.uncertainty(
            file,
            out,
            samples=samples,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            progress=p,
        ),
        "samples",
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
