"""The command that calibrates and ranks many transitions of a line at once: line."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import api
from ..choices import LINE_OPTIONAL, LINE_REQUIRED, RANKINGS, TAMPING_LEVEL
from ..io.names import LINE_CSV, LINE_MD, RANKING_PNG, REPORT_HTML, SUMMARY_JSON
from ..lcc import read_costs
from .app import Fail, app, out_console, progress, say_failed, tally, written
from .app import table as rich_table
from .assimilate import _setup

_TABLE = (
    f"the line's transitions, .csv or .toml: {', '.join(LINE_REQUIRED)}; optional "
    f"{', '.join(LINE_OPTIONAL)} and design.PATH overrides"
)
_HORIZON = "the risk's horizon: a duration after each last survey ('10 years') or a date"
_COSTS = (
    "prices of the tampings of the rows without a costs cell: a cost file or a shipped one "
    "(example); 'none': no life cycle, no cost"
)
_RANK_BY = f"the order of line.csv and of the table printed: {', '.join(RANKINGS)}"
#: Rows of the ranking printed (all are in line.csv).
_SHOWN = 20


def _when(r: dict, q: int) -> str:
    if r.get(f"{TAMPING_LEVEL}_P{q}_mgt") is None:
        return "beyond horizon"
    if r.get("opened"):
        return str(r[f"{TAMPING_LEVEL}_P{q}_date"])
    return f"{r[f'{TAMPING_LEVEL}_P{q}_years']:.3g} y"


def _first(r: dict) -> str:
    if r.get("cost_error"):
        return "failed"
    if r.get("first_tamping_mgt") is None:
        return "beyond horizon"
    if r.get("opened"):
        return str(r["first_tamping_date"])
    return f"{r['first_tamping_years']:.3g} y"


def _cost_cells(r: dict) -> list[str]:
    from ..studies.line import cost_value

    npv = cost_value(r)
    return ["-" if npv is None else f"{npv:,.0f} {r['currency']}", _first(r)]


def _print(run) -> None:
    done = [r for r in run.records if r.get("status") == "done"]
    costs = any(r.get("life") for r in done)
    ranks = [run.rank_by, *(k for k in RANKINGS if k != run.rank_by and (costs or k != "cost"))]
    t = rich_table(
        *ranks,
        "transition",
        f"{TAMPING_LEVEL} P10",
        "P50",
        "P90",
        "P(by horizon)",
        *(["tamping NPV", "first tamping"] if costs else []),
        title=f"tamping due ({TAMPING_LEVEL} first exceeded); risk: P({TAMPING_LEVEL} "
        f"exceeded by the horizon, {run.horizon})"
        + ("; cost: NPV of tamping alone to the horizon" if costs else "")
        + f"; by {run.rank_by}",
    )
    for r in done[:_SHOWN]:
        p = r.get(f"{TAMPING_LEVEL}_p_by_horizon")
        t.add_row(
            *(str(r.get(f"{k}_rank") or "-") for k in ranks),
            str(r["name"]),
            _when(r, 10),
            _when(r, 50),
            _when(r, 90),
            "-" if p is None else f"{p:.2f}",
            *(_cost_cells(r) if costs else []),
        )
    out_console.print(t)
    if len(done) > _SHOWN:
        out_console.print(f"... and {len(done) - _SHOWN} more in line.csv", markup=False)
    say_failed("transition", run.failed)


def _finish(run, out: Path, n: int, reused: int, plots: bool) -> None:
    """Print the ranking and what was written; exit 3 when a transition failed."""
    _print(run)
    names = [LINE_CSV, SUMMARY_JSON, *([RANKING_PNG] if plots else []), REPORT_HTML]
    written(out, [out / f for f in [*names, LINE_MD]])
    found, then = f"found finished in {out}/transitions", f"a page each in {out}/transitions/"
    tally("transitions", n, len(run.failed), reused, found, then, LINE_CSV)


def _costs(text: str):
    """The line's prices from --costs (None: 'none')."""
    if text.strip().lower() == "none":
        return None
    try:
        return read_costs(text)
    except api.InputError as exc:
        raise Fail(f"--costs: {exc}") from None


def _horizon(text: str):
    """The forecast's horizon of ``--horizon``, a bad one refused naming the option."""
    from ..studies.line import Horizon

    try:
        return Horizon.parse(text)
    except api.InputError as exc:
        raise Fail(f"--{exc}") from None


@app.command()
def line(
    table: Annotated[Path, typer.Argument(help=_TABLE)],
    horizon: Annotated[str, typer.Option(help=_HORIZON)] = "10 years",
    members: Annotated[int, typer.Option(help="ensemble members per transition")] = 64,
    iterations: Annotated[int, typer.Option(help="ES-MDA assimilations")] = 4,
    seed: Annotated[int, typer.Option(help="seed of the prior and the perturbations")] = 0,
    gamma_cv: Annotated[
        float, typer.Option(help="prior: CV of gamma's level over Table 4-3's")
    ] = 0.5,
    sleeper_cv: Annotated[
        float, typer.Option(help="prior: CV of each sleeper's gamma about the level")
    ] = 0.3,
    correlation_length: Annotated[
        str, typer.Option(help="prior: correlation length of the sleepers' scatter (0: none)")
    ] = "0 m",
    localisation: Annotated[
        str, typer.Option(help="half-width of the localisation taper (0: none)")
    ] = "3 m",
    tolerance: Annotated[
        str, typer.Option(help="controlled rule's settlement error per step of each run")
    ] = "0.05 mm",
    scheduler: Annotated[
        str | None, typer.Option(help="address of a running Dask scheduler (tcp://host:8786)")
    ] = None,
    workers: Annotated[
        int | None, typer.Option(help="local worker processes (default: one per core)")
    ] = None,
    serial: Annotated[
        bool, typer.Option(help="run the transitions one after another in this process")
    ] = False,
    costs: Annotated[str, typer.Option(help=_COSTS)] = "example",
    cost_members: Annotated[
        int, typer.Option(help="posterior members whose life cycles run, for the NPV's P10-P90")
    ] = 0,
    rank_by: Annotated[str, typer.Option(help=_RANK_BY)] = "tamping",
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/line"),
    plots: Annotated[bool, typer.Option(help="write the figures")] = True,
) -> None:
    """Calibrate every transition of a line to its surveys, forecast, and rank them."""
    if workers is not None and workers < 1:
        raise Fail("--workers: must be at least 1")
    hz = _horizon(horizon)
    if rank_by not in RANKINGS:
        raise Fail(f"--rank-by: one of {', '.join(RANKINGS)}, not {rank_by!r}")
    if not 0 <= cost_members <= 1000:
        raise Fail(f"--cost-members: from 0 to 1000, not {cost_members}")
    model = _costs(costs)
    if rank_by == "cost" and model is None:
        raise Fail("--rank-by: 'cost' needs costs, and --costs is none")
    given = (gamma_cv, sleeper_cv, correlation_length, members, iterations, seed, localisation)
    prior, settings, opt = _setup(*given, None, tolerance)
    n = len(api.read_line_table(table, hz, model))  # checked, and counted for the progress
    reused = 0

    def seen(rec: dict) -> None:
        nonlocal reused
        reused += bool(rec.get("reused"))
        bar.advance()

    with progress(f"line: {n} transitions x {members} members", n, "transitions") as bar:
        run = api.line(
            table,
            out,
            horizon=hz,
            prior=prior,
            settings=settings,
            options=opt,
            scheduler=scheduler,
            workers=workers,
            serial=serial,
            plots=plots,
            progress=seen,
            costs=model,
            cost_members=cost_members,
            rank_by=rank_by,
        )
    _finish(run, out, n, reused, plots)
