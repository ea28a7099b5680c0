"""The typer application, its consoles and what every command group shares: parsing
options with units into SI numbers, and printing key figures."""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from functools import partial
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.progress import (
    BarColumn,
    Progress,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
)
from rich.table import Column, Table
from rich.text import Text

from .. import api
from ..errors import InputError, TrackTransitionError
from ..evaluation.summaries import Summary, label
from ..geometry.defects import DEFAULT_HALF_LENGTH, RailDip, WheelFlat
from ..geometry.irregularity import MAX_SCALE
from ..io.provenance import file_sha1
from ..report.keyfigures import value_text
from ..units import speed_from, to_si, traffic_axles_from
from .eta import CompileWatch, Estimate, TimeLeftColumn, clock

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


def for_command(args: Sequence[str]) -> typer.Typer:
    """The app with only the command that ``args`` name, for a run of that command.

    Typer turns every command's signature into options before it parses a command
    line, a tenth of a second for all of them; a run needs its own command's. Without
    a command (global options, ``--help``) or with a name that is not one, the whole
    app, so that the help and click's "No such command" list every command.

    Parameters
    ----------
    args : the command line after the program's name (global options first)
    """
    name = next((a for a in args if not a.startswith("-")), None)
    chosen = [
        c
        for c in app.registered_commands
        if (c.name or typer.main.get_command_name(getattr(c.callback, "__name__", ""))) == name
    ]
    if len(chosen) != 1:
        return app
    one = copy.copy(app)
    one.registered_commands, one.registered_groups = chosen, []
    return one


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


#: The consoles print text as written: names, paths and messages come from the user and
#: may hold brackets ('[/]', '[mm]') that rich would read as markup; nothing here styles
#: text with markup. A status line or a progress bar's description is markup to rich
#: whatever the console says: :func:`status` and :func:`progress` pass it as plain text.
out_console = Console(markup=False)
err_console = Console(stderr=True, markup=False)


def plain(text: str, *, err: bool = False, **kwargs) -> None:
    """Print ``text`` as written on the output (``err``: the error stream): no markup
    and none of rich's colouring of numbers and paths, for messages and figures whose
    words a user reads as they are. ``kwargs`` go to :meth:`rich.console.Console.print`."""
    (err_console if err else out_console).print(text, markup=False, highlight=False, **kwargs)


def status(text: str):
    """A spinner with ``text`` as written (rich reads a status string as markup)."""
    return out_console.status(Text(text))


#: Exit codes: bad input (2), a numerical failure of the model or failed cases of a
#: study (3), a file system that refused to write (4: full, read-only, no permission);
#: 1 is a rerun that differs (:mod:`.rerun`) or an unexpected error (a bug: please
#: report the traceback); 130 an interrupted command.
EXIT_INPUT, EXIT_SOLVER, EXIT_WRITE = 2, 3, 4


class Fail(TrackTransitionError):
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
    """The start side as given by --direction: B (ballasted) or S (ballastless)."""
    d = value.upper()
    if d not in ("B", "S"):
        raise Fail(
            f"--direction: must be B (start on the ballasted side) or S (on the ballastless "
            f"side), not {value!r}"
        )
    return d


#: The options of the run commands by the library field they set: a library message
#: that starts with the field ("time_step: ...") is shown with the option the user typed.
OPTIONS = {
    "time_step": "--time-step",
    "elements_per_bay": "--elements-per-bay",
    "rail_beam": "--rail-beam",
    "algorithm": "--algorithm",
    "monitor_seats": "--monitor",
    "rail_modes_hz": "--rail-modes",
    "direction": "--direction",
    "speed": "--speed",
    "mix": "--mix",
    "traffic": "--traffic",
    "stop_at": "--stop-at",
    "delta_s": "--delta-s",
    "tolerance": "--tolerance",
    "reevaluation": "--rule",
    "traffic_rate": "--traffic-rate",
    "years": "--years",
    "maintenance": "--maintenance",
    "n0": "--n0",
    "seat": "--seat",
    "at": "--at",
    "flat wheel": "--flat wheel",
    "flat length": "--flat length",
}


def as_option(message: str) -> str:
    """A library message on a command's options, its leading field named as the option.

    Parameters
    ----------
    message : e.g. "time_step: must lie in (0, 0.01]"

    Returns
    -------
    message : e.g. "--time-step: must lie in (0, 0.01]"; unchanged when it starts with
        no field of :data:`OPTIONS`
    """
    field, sep, rest = message.partition(":")
    return f"{OPTIONS[field]}:{rest}" if sep and field in OPTIONS else message


#: The units of an angle in a --dip option, in radians.
_ANGLE_UNITS = {
    "rad": 1.0,
    "mrad": 1e-3,
    "urad": 1e-6,
    "µrad": 1e-6,
    "deg": math.pi / 180,
    "°": math.pi / 180,
}


def _angle(text: str, option: str) -> float:
    """An angle with its unit ('10 mrad', '0.5 deg') in radians."""
    value, _, unit = text.strip().partition(" ")
    factor = _ANGLE_UNITS.get(unit.strip())
    try:
        number = float(value)
    except ValueError:
        number = math.nan
    if factor is None or not math.isfinite(number):
        units = ", ".join(_ANGLE_UNITS)
        raise Fail(f"{option}: '{text.strip()}' is not an angle; give e.g. '10 mrad' ({units})")
    return number * factor


def dips(values: list[str] | None, option: str = "--dip") -> tuple:
    """Dipped joints or welds of --dip 'POSITION, ANGLE[, RAMP LENGTH]' options."""
    out = []
    for text in values or ():
        parts = [p.strip() for p in text.split(",")]
        if len(parts) not in (2, 3):
            raise Fail(
                f"{option}: '{text}' is not 'position, angle[, ramp length]', "
                "e.g. '75 m, 10 mrad' or '75 m, 10 mrad, 0.5 m'"
            )
        x = quantity(parts[0], "m", f"{option} position", positive=False)
        angle = _angle(parts[1], f"{option} angle")
        ramp = DEFAULT_HALF_LENGTH
        if len(parts) == 3:
            ramp = quantity(parts[2], "m", f"{option} ramp length")
        try:
            out.append(RailDip(x, angle, ramp))
        except InputError as exc:
            raise Fail(f"{option}: {exc}") from None
    return tuple(out)


def flats(values: list[str] | None, option: str = "--flat") -> tuple:
    """Wheel flats of --flat 'LENGTH, DEPTH[, WHEEL[, POSITION]]' options."""
    out = []
    for text in values or ():
        parts = [p.strip() for p in text.split(",")]
        if len(parts) not in (2, 3, 4):
            raise Fail(
                f"{option}: '{text}' is not 'length, depth[, wheel[, position]]', e.g. "
                "'50 mm, 1 mm' or '50 mm, 1 mm, 2, 75 m'"
            )
        length = quantity(parts[0], "m", f"{option} length")
        depth = quantity(parts[1], "m", f"{option} depth")
        wheel = 0
        if len(parts) >= 3:
            try:
                wheel = int(parts[2])
            except ValueError:
                raise Fail(
                    f"{option} wheel: '{parts[2]}' is not a wheel number (0 the leading wheel)"
                ) from None
        x = None
        if len(parts) == 4:
            x = quantity(parts[3], "m", f"{option} position", positive=False)
        try:
            out.append(WheelFlat(length, depth, wheel, x))
        except InputError as exc:
            raise Fail(f"--{exc}") from None
    return tuple(out)


def flat_label(run, flats_: tuple):
    """The run (a TrainRun) with its case naming its wheel flats, such as
    'P-300-B-standard [flat 50 x 1 mm on wheel 0]'."""
    if not flats_:
        return run
    text = ", ".join(
        f"flat {f.length * 1e3:g} x {f.depth * 1e3:g} mm on wheel {f.wheel}" for f in flats_
    )
    res = run.result
    case = f"{res.case[:-1]}, {text}]" if res.case.endswith("]") else f"{res.case} [{text}]"
    return dataclasses.replace(run, result=dataclasses.replace(res, case=case))


def irregularity(design, profile, spectrum, seed: int, scale: float, dips_: tuple = ()):
    """The rail irregularity of --irregularity FILE or --spectrum NAME and of --dip
    options (x, eta), or None."""
    if profile is not None and spectrum is not None:
        raise Fail("--irregularity and --spectrum: give one of them")
    if not 0 <= scale <= MAX_SCALE:  # a NaN too
        raise Fail(f"--irregularity-scale: must lie within 0 and {MAX_SCALE:g}, not {scale!r}")
    try:
        return api.rail_irregularity(design, profile, spectrum, seed, scale, dips_)
    except InputError as exc:
        if spectrum is not None:
            raise Fail(f"--spectrum: {str(exc).removeprefix('spectrum: ')}") from None
        raise


def irregularity_source(profile, spectrum, seed: int, scale: float, dips_: tuple = ()) -> dict:
    """Where a run's rail irregularity came from, for its provenance: the file (and the
    SHA-1 of its bytes), or the spectrum, seed and scale, and the dips (position [m],
    angle [rad], ramp length [m]); {"none": True} for none."""
    out: dict = {}
    if profile is not None:
        out = {"file": str(Path(profile).resolve()), "sha1": file_sha1(profile), "scale": scale}
    elif spectrum is not None:
        out = {"spectrum": spectrum, "seed": seed, "scale": scale}
    if dips_:
        out["dips"] = [
            {"position_m": d.position, "angle_rad": d.angle, "ramp_length_m": d.half_length}
            for d in dips_
        ]
    return out or {"none": True}


def labelled(run, source: dict):
    """The run (a TrainRun or LongTerm) with its case named after a rail irregularity,
    such as 'P-300-B-standard [german-high seed 4]', so that it is not the smooth run's."""
    if source.get("spectrum"):
        label = f"{source['spectrum']} seed {source['seed']}"
        label += "" if source.get("scale", 1.0) == 1.0 else f" x{source['scale']:g}"
    elif source.get("file"):
        label = f"profile {Path(source['file']).name}"
    else:
        label = ""
    for d in source.get("dips", ()):
        dip = f"dip {d['angle_rad'] * 1e3:g} mrad at {d['position_m']:g} m"
        label = f"{label}, {dip}" if label else dip
    if not label:
        return run
    res = run.result
    return dataclasses.replace(run, result=dataclasses.replace(res, case=f"{res.case} [{label}]"))


def table(*headers: str, title: str | None = None, **kw) -> Table:
    """A rich table whose headers, title and cells are shown as written (the consoles
    read no markup: a unit in brackets, '[mm]', or a name such as '[/]' stays as it is)."""
    columns = [Column(header=Text(h)) for h in headers]  # Text: never read as markup
    return Table(*columns, title=None if title is None else Text(title), **kw)


def summary_table(summary: Summary, title: str, names=None) -> Table:
    """Key figures as a table: each field's label with its unit (as the report names
    it, "Largest SR value [mm]") and its value."""
    data = summary.to_dict()
    t = table("quantity", "value", title=title)
    for k in names or data:
        if k == "case":
            continue
        v = data[k]
        if isinstance(v, list):
            continue
        t.add_row(Text(label(type(summary), k)), Text(value_text(k, v)))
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


def _note(description: str, text: str) -> None:
    """A line of a progress display on stderr, never wrapped (a log is read by lines)."""
    plain(f"{description}: {text}", err=True, soft_wrap=True)


def restart_hint(exc: Exception) -> str:
    """The message of a checkpoint that cannot be continued, with what to do."""
    return (
        f"{exc}; give --restart to start afresh (the checkpoint is replaced once the "
        "new run has written its own)"
    )


class _Lines:
    """Progress as plain lines on stderr (no terminal: a log, CI, a batch job): one at
    every tenth of the work, with the elapsed time and an estimate of what is left
    (:mod:`.eta`); a note while numba compiles the kernels."""

    def __init__(self, description: str, total: float | None, unit: str, growth="linear"):
        self.description, self.total, self.unit = description, total, unit
        self.done, self.t0, self.next = 0.0, clock(), 1  # next: tenths of the work
        self.next_time = 0.0  # without a total: when the next count is due [s]
        self.estimate = Estimate(total, growth)
        self.watch = CompileWatch(self.say)

    def say(self, text: str) -> None:
        _note(self.description, text)

    def update(self, completed: float) -> None:
        self.done = completed
        if not self.total:
            self._count()
            return
        el = clock() - self.t0
        self.estimate.update(completed, el - self.watch.seconds)
        tenths = self.estimate.share(completed) * 10 + 1e-9
        if tenths >= self.next:
            left = self.estimate.left() or 0.0
            self.say(
                f"{self.estimate.done:,.0f} of {self.total:,.0f} {self.unit}, "
                f"{el / 60:.1f} min elapsed, about {left / 60:.1f} min left"
            )
            self.next = math.floor(tenths) + 1

    def _count(self) -> None:
        """Without a total: the count so far, the first time and then every half minute."""
        el = clock() - self.t0
        if el < self.next_time:
            return
        self.say(f"{self.done:,.0f} {self.unit} done, {el / 60:.1f} min elapsed")
        self.next_time = el + 30.0


#: The description column of a bar gives way first (cut with "…"), so that the
#: count, the elapsed time and the time left always show in 80 columns.
_SHRINKS = Column(no_wrap=True, overflow="ellipsis", min_width=12, ratio=1)


class _Count(ProgressColumn):
    """'done / total unit', or 'done unit' while the total is not known (rich keeps a
    task's total None until it is set, and a format of None fails)."""

    def __init__(self, unit: str):
        super().__init__()
        self.unit = unit

    def render(self, task: Task) -> Text:
        if task.total is None:
            return Text(f"{task.completed:,.0f} {self.unit}")
        return Text(f"{task.completed:,.0f} / {task.total:,.0f} {self.unit}")


@contextmanager
def progress(description: str, total: float | None, unit: str, growth: str = "linear"):
    """A progress display for a long command: a bar with the elapsed time and an
    estimate of the time left on a terminal, plain lines otherwise.

    ``growth``: how the work grows with the count, "linear" or "geometric" (the
    long-term loop's steps: the estimate goes by the log of the count, :mod:`.eta`).
    Yields ``update(completed)``; ``advance()`` adds one.
    """
    if not err_console.is_terminal:
        lines = _Lines(description, total, unit, growth)

        class _P:
            def update(self, completed):
                lines.update(completed)

            def advance(self):
                lines.update(lines.done + 1)

        yield _P()
        return
    with Progress(
        TextColumn("{task.description}", markup=False, table_column=_SHRINKS),
        BarColumn(bar_width=10, table_column=Column(width=10)),
        _Count(unit),
        TimeElapsedColumn(table_column=Column(no_wrap=True, min_width=7)),
        TimeLeftColumn(Estimate(total, growth), CompileWatch(partial(_note, description))),
        console=err_console,
        transient=True,
        expand=True,  # the description takes what is left, and gives way first
    ) as bar:
        task = bar.add_task(description, total=total)

        class _B:
            def update(self, completed):
                bar.update(task, completed=completed if not total else min(completed, total))

            def advance(self):
                bar.advance(task)

        yield _B()


def written(out, files) -> None:
    """Say which files a command wrote."""
    out_console.print(f"written: {out}/" + ", ".join(p.name for p in files))


def say_failed(what: str, failed: list[dict]) -> None:
    """One line on stderr per failed case of a command over many (its name and error).

    Parameters
    ----------
    what : what a case is called ("case", "transition")
    failed : the failed cases' records (``name``, ``error``)
    """
    for rec in failed:
        plain(f"{what} {rec['name']} failed: {rec['error']}", err=True, soft_wrap=True)


def tally(what: str, n: int, failed: int, reused: int, found: str, then: str, table: str) -> None:
    """The closing line of a command over many cases, and exit 3 when any failed.

    Parameters
    ----------
    what : what a case is called, in the plural ("cases", "transitions")
    n : the cases [-]
    failed : how many failed [-]
    reused : how many were found finished [-]
    found : where, after the number ("from the cache in OUT/cases")
    then : what follows, e.g. what was written
    table : the file whose column ``error`` says why each failed
    """
    out_console.print(
        f"{n - failed} of {n} {what} done ({reused} {found}, {n - reused} computed now); {then}",
        markup=False,
    )
    if failed:
        raise Fail(f"{failed} {what[:-1]}(s) failed (see {table}, column error)", EXIT_SOLVER)


__all__ = [
    "app",
    "out_console",
    "err_console",
    "Fail",
    "say_failed",
    "tally",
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
    "as_option",
    "OPTIONS",
    "irregularity",
    "summary_table",
    "written",
    "status",
    "InputError",
]
