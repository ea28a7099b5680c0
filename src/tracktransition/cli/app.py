"""The typer application, its consoles and what every command group shares: parsing
options with units into SI numbers, and printing key figures."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import (
    BarColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table

from .. import api
from ..errors import InputError
from ..evaluation.summaries import Summary, describe
from ..io.provenance import file_sha1
from ..units import speed_from, to_si, traffic_axles_from

#: Arguments and options that several commands share.
DesignArg = Annotated[str, typer.Argument(help="catalogue design name or TOML file")]
VehicleOpt = Annotated[
    str, typer.Option(help="catalogue vehicle (P, G, SIMPACK-coach) or TOML file")
]
SpeedOpt = Annotated[
    str, typer.Option("--speed", help="speed: km/h as a bare number, or e.g. '83.3 m/s'")
]
DirectionOpt = Annotated[
    str, typer.Option("--direction", help="start side: B (ballasted) or S (ballastless)")
]
OutOpt = Annotated[Path, typer.Option(help="output folder")]
RailBeamOpt = Annotated[
    str,
    typer.Option(
        "--rail-beam",
        help="main rail: euler-bernoulli (the dissertation's) or timoshenko (with shear "
        "and rotary inertia, which matter above about 500 Hz)",
    ),
]
PlotsOpt = Annotated[bool, typer.Option(help="write the figures")]
IrregularityOpt = Annotated[
    Path | None, typer.Option(help="rail irregularity: CSV with columns x_m, eta_mm (down +)")
]
SpectrumOpt = Annotated[
    str | None,
    typer.Option(help="random irregularity from a PSD: german-low, german-high, fra-1 .. fra-6"),
]
SeedOpt = Annotated[int, typer.Option(help="seed of the random irregularity")]

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Design and assess railway track transitions.",
)


def _version(value: bool) -> None:
    if value:
        from .._version import __version__

        out_console.print(__version__)
        raise typer.Exit()


@app.callback()
def _options(
    strict: Annotated[
        bool, typer.Option(help="unusual values (outside the usual range) are errors")
    ] = False,
    version: Annotated[
        bool,
        typer.Option(
            "--version", help="print the version and exit", is_eager=True, callback=_version
        ),
    ] = False,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite",
            help="replace the results of another run in --out (also after the command)",
        ),
    ] = False,
) -> None:
    """Design and assess railway track transitions."""
    import warnings

    from ..model.bounds import BoundsWarning

    if strict:
        warnings.simplefilter("error", BoundsWarning)


out_console = Console()
err_console = Console(stderr=True)

#: Exit codes: bad input (2), a numerical failure of the model (3), a file system that
#: refused to write (4: full, read-only, no permission); 1 is left to unexpected errors
#: (a bug: please report the traceback).
EXIT_INPUT, EXIT_SOLVER, EXIT_WRITE = 2, 3, 4


class Fail(Exception):
    """End the command with a message and an exit code."""

    def __init__(self, message: str, code: int = EXIT_INPUT):
        super().__init__(message)
        self.code = code


def parsed(parse: Callable[[Any], float], value: Any, option: str) -> float:
    """``parse(value)``, a ValueError becoming a message that names the option."""
    try:
        return parse(value)
    except ValueError as exc:
        raise Fail(f"{option}: {exc}") from None


def quantity(value: str, si_unit: str, option: str, positive: bool = True) -> float:
    """An option with a unit, in SI; positive unless told otherwise."""
    v = parsed(lambda x: to_si(x, si_unit), value, option)
    if positive and not v > 0:
        raise Fail(f"{option}: must be positive")
    return v


def speed(value: str) -> float:
    """A speed: a bare number is km/h (railway usage), else a quantity ('83.3 m/s')."""
    return parsed(speed_from, value, "--speed")


def traffic(value: str) -> float:
    """Traffic: axle loads as a bare number, or a mass ('80 MGT') at 19.5 t per axle."""
    return parsed(traffic_axles_from, value, "--traffic")


def direction(value: str) -> str:
    d = value.upper()
    if d not in ("B", "S"):
        raise Fail("--direction: must be B or S")
    return d


def irregularity(design, profile, spectrum, seed: int, scale: float):
    """The rail irregularity of --irregularity FILE or --spectrum NAME (x, eta) or None."""
    if profile is not None and spectrum is not None:
        raise Fail("--irregularity and --spectrum: give one of them")
    if not math.isfinite(scale) or scale < 0:
        raise Fail("--irregularity-scale: must be a finite number >= 0")
    try:
        return api.rail_irregularity(design, profile, spectrum, seed, scale)
    except InputError as exc:
        if spectrum is not None:
            raise Fail(f"--spectrum: {str(exc).removeprefix('spectrum: ')}") from None
        raise


def irregularity_source(profile, spectrum, seed: int, scale: float) -> dict:
    """Where a run's rail irregularity came from, for its provenance: the file (and the
    SHA-1 of its bytes), or the spectrum, seed and scale; {"none": True} for none."""
    if profile is not None:
        return {"file": str(Path(profile).resolve()), "sha1": file_sha1(profile),
                "scale": scale}  # fmt: skip
    if spectrum is not None:
        return {"spectrum": spectrum, "seed": seed, "scale": scale}
    return {"none": True}


def labelled(run, source: dict):
    """The run (a TrainRun or LongTerm) with its case named after a rail irregularity,
    such as 'P-300-B-standard [german-high seed 4]', so that it is not the smooth run's."""
    if source.get("spectrum"):
        label = f"{source['spectrum']} seed {source['seed']}"
        label += "" if source.get("scale", 1.0) == 1.0 else f" x{source['scale']:g}"
    elif source.get("file"):
        label = f"profile {Path(source['file']).name}"
    else:
        return run
    res = run.result
    return dataclasses.replace(run, result=dataclasses.replace(res, case=f"{res.case} [{label}]"))


def table(*headers: str, title: str | None = None, **kw) -> Table:
    """A rich table whose headers and title are shown as written: rich would read a unit
    in brackets ('[mm]') as markup and drop it."""
    return Table(*(escape(h) for h in headers), title=None if title is None else escape(title),
                 **kw)  # fmt: skip


def summary_table(summary: Summary, title: str, names=None) -> Table:
    """Key figures as a table: field, value and unit."""
    data = summary.to_dict()
    t = table("quantity", "value", "unit", title=title)
    for k in names or data:
        if k == "case":
            continue
        v = data[k]
        if isinstance(v, list):
            continue
        unit, _ = describe(type(summary), k)
        t.add_row(k, "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v)), unit)
    return t


def guard_checkpoint(ckpt: Path, resume: bool, restart: bool) -> None:
    """Refuse to start over an unfinished run's checkpoint without --resume or --restart.

    Nothing is deleted here: with --restart the new run replaces the checkpoint when it
    writes its own, so a run that fails before that leaves the old one intact.
    """
    from ..io.checkpoint import NpzCheckpoint
    from ..longterm.loop import CheckpointError

    if resume and restart:
        raise Fail("--resume, --restart: give one of them, not both")
    if resume or restart or not ckpt.exists():
        return
    try:
        cp = NpzCheckpoint(ckpt).load()
    except CheckpointError as exc:
        raise Fail(restart_hint(exc)) from None
    if cp is None or cp.completed:
        return
    done = cp.history["traffic"][-1] if len(cp.history["traffic"]) else 0.0
    raise Fail(
        f"{ckpt}: the checkpoint of an unfinished run (at {done:,.0f} axle loads) is there: "
        "give --resume to continue it, or --restart to start afresh"
    )


def restart_hint(exc: Exception) -> str:
    """The message of a checkpoint that cannot be continued, with what to do."""
    return (f"{exc}; give --restart to start afresh (the checkpoint is replaced once the "
            "new run has written its own)")  # fmt: skip


class _Lines:
    """Progress as plain lines on stderr (no terminal: a log, CI, a batch job): one at
    every tenth of the work, with the elapsed time and an estimate of what is left."""

    def __init__(self, description: str, total: float | None, unit: str):
        import time

        self.description, self.total, self.unit = description, total, unit
        self.done, self.t0, self.next = 0.0, time.monotonic(), 0.1
        self._time = time.monotonic

    def update(self, completed: float) -> None:
        self.done = completed
        if not self.total:
            return
        share = self.done / self.total
        if share + 1e-12 >= self.next or share >= 1.0:
            el = self._time() - self.t0
            left = el * (1 - share) / share if share > 0 else float("nan")
            err_console.print(
                f"{self.description}: {self.done:,.0f} of {self.total:,.0f} {self.unit}, "
                f"{el / 60:.1f} min elapsed, about {left / 60:.1f} min left",
                markup=False, highlight=False,
            )  # fmt: skip
            while self.next <= share:
                self.next += 0.1


@contextmanager
def progress(description: str, total: float | None, unit: str):
    """A progress display for a long command: a bar with the elapsed time and an
    estimate of the time left on a terminal, plain lines otherwise.

    Yields ``update(completed)``; ``advance()`` adds one.
    """
    if not err_console.is_terminal:
        lines = _Lines(description, total, unit)

        class _P:
            def update(self, completed):
                lines.update(completed)

            def advance(self):
                lines.update(lines.done + 1)

        yield _P()
        return
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn(f"{{task.completed:,.0f}} / {{task.total:,.0f}} {unit}"),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
        console=err_console,
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=total)

        class _B:
            def update(self, completed):
                bar.update(task, completed=completed)

            def advance(self):
                bar.advance(task)

        yield _B()


def written(out, files) -> None:
    """Say which files a command wrote."""
    out_console.print(f"written: {out}/" + ", ".join(p.name for p in files))


__all__ = [
    "app",
    "out_console",
    "err_console",
    "Fail",
    "guard_checkpoint",
    "restart_hint",
    "EXIT_INPUT",
    "EXIT_SOLVER",
    "EXIT_WRITE",
    "parsed",
    "quantity",
    "speed",
    "traffic",
    "direction",
    "irregularity",
    "summary_table",
    "written",
    "InputError",
]
