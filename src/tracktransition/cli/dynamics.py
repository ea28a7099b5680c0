"""Module II commands: train-run (one train run; alias pass), receptance (the rail's
frequency response)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from .. import api
from ..dynamics.setup import PassInputError, PassOptions
from .app import (
    DesignArg,
    DirectionOpt,
    Fail,
    IrregularityOpt,
    OutOpt,
    PlotsOpt,
    RailBeamOpt,
    SeedOpt,
    SpectrumOpt,
    SpeedOpt,
    VehicleOpt,
    app,
    as_option,
    dips,
    direction,
    err_console,
    flat_label,
    flats,
    irregularity_source,
    labelled,
    out_console,
    quantity,
    speed,
    status,
    summary_table,
    table,
    written,
)
from .app import irregularity as irregularity_option
from .outfolder import publish

_ALGORITHM = "newmark (algorithm 2) or zhai (algorithm 1)"
_TIME_STEP = "time step, e.g. '0.2 ms'; default from accuracy / stability"
_MONITOR = "seats with sleeper histories, e.g. 25,26,31"
_MODES = "zhai only: the rail by its modes up to this frequency, e.g. '1000 Hz'"
_SCALE = "factor on the irregularity amplitude"
_FLAT = (
    "a wheel flat (rounded): 'LENGTH, DEPTH[, WHEEL[, POSITION]]' (wheel 0 the leading "
    "one; POSITION where its middle meets the rail once, the design's middle unless "
    "given), e.g. '50 mm, 1 mm'; give it again for another"
)
_DIP = (
    "a dipped joint or weld: 'POSITION, ANGLE[, RAMP LENGTH]' (the total angle; ramps "
    "of 1 m unless given), e.g. '75 m, 10 mrad'; give it again for another"
)

#: What the console shows of a run's summary.
SHOWN = (
    "static_wheel_load_kN",
    "max_wrc_force_kN",
    "min_wrc_force_kN",
    "dynamic_factor_percent",
    "dynamic_loss_factor_percent",
    "cv_percent",
    "max_wrc_force_at_m",
    "min_wrc_force_at_m",
    "time_step_s",
)


def monitor_seats(value: str | None):
    if value is None:
        return None
    try:
        return tuple(int(x) for x in value.split(",") if x.strip())
    except ValueError:
        raise Fail("--monitor: give seat numbers separated by commas, e.g. 25,26,31") from None


@app.command("train-run")
def pass_cmd(
    design: DesignArg = "standard",
    vehicle: VehicleOpt = "P",
    speed_: SpeedOpt = "300",
    direction_: DirectionOpt = "B",
    algorithm: Annotated[str, typer.Option(help=_ALGORITHM)] = "newmark",
    time_step: Annotated[str | None, typer.Option(help=_TIME_STEP)] = None,
    elements_per_bay: Annotated[int, typer.Option(help="rail elements per seat bay")] = 1,
    rail_beam: RailBeamOpt = "euler-bernoulli",
    monitor: Annotated[str | None, typer.Option(help=_MONITOR)] = None,
    rail_modes: Annotated[str | None, typer.Option(help=_MODES)] = None,
    irregularity: IrregularityOpt = None,
    spectrum: SpectrumOpt = None,
    seed: SeedOpt = 1,
    irregularity_scale: Annotated[float, typer.Option(help=_SCALE)] = 1.0,
    dip: Annotated[list[str] | None, typer.Option(help=_DIP)] = None,
    flat: Annotated[list[str] | None, typer.Option(help=_FLAT)] = None,
    out: OutOpt = Path("results/pass"),
    plots: PlotsOpt = True,
) -> None:
    """One train run (Module II; alias: pass): wheel-rail forces, wheel level, sleeper forces."""
    d = api.load_design(design)
    v = api.load_vehicle(vehicle)
    dt = None if time_step is None else quantity(time_step, "s", "--time-step")
    sp, di = speed(speed_), direction(direction_)
    modes = None if rail_modes is None else quantity(rail_modes, "1/s", "--rail-modes")
    dips_ = dips(dip)
    flats_ = flats(flat)
    irr = irregularity_option(d, irregularity, spectrum, seed, irregularity_scale, dips_)
    source = irregularity_source(irregularity, spectrum, seed, irregularity_scale, dips_)
    try:
        opts = PassOptions(
            algorithm=algorithm,
            time_step=dt,
            elements_per_bay=elements_per_bay,
            rail_beam=rail_beam,
            monitor_seats=monitor_seats(monitor),
            rail_modes_hz=modes,
            wheel_flats=flats_,
        )
    except PassInputError as exc:
        raise Fail(as_option(str(exc))) from None
    try:
        with Progress(
            TextColumn("{task.description}", markup=False),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}%"),
            TimeRemainingColumn(),
            console=err_console,
            transient=True,
        ) as bar:
            task = bar.add_task(f"{d.name}: {v.name} at {sp * 3.6:.0f} km/h", total=None)
            run = api.train_run(
                d,
                v,
                sp,
                di,
                opts,
                progress=lambda i, n: bar.update(task, completed=i, total=n),
                notes={"irregularity_source": source},
                irregularity=irr,
            )
            run = flat_label(labelled(run, source), flats_)
    except (PassInputError, KeyError) as exc:
        raise Fail(as_option(str(exc).strip("'\""))) from None
    files = publish(out, lambda d: run.save(d, plots=plots))
    out_console.print(summary_table(run.summary, run.summary.case, SHOWN))
    out_console.print(summary_table(run.component_loads, "component loads"))
    if run.deck is not None:
        out_console.print(summary_table(run.deck, "bridge deck"))
    s = run.summary
    if s.contact_lost_ms > 0:
        err_console.print(
            f"warning: a wheel lost contact with the rail for {s.contact_lost_ms:.1f} ms "
            f"between x = {s.contact_lost_from_m:.1f} and {s.contact_lost_to_m:.1f} m; the "
            "dynamic factor includes the impact on landing"
        )
    written(out, files)


# the former name, kept: scripts and study notes that say `tracktransition pass` still run
app.command("pass", hidden=True, help="Alias of train-run: one train run (Module II).")(pass_cmd)

__all__ = ["pass_cmd", "monitor_seats"]


@app.command()
def receptance(
    design: DesignArg,
    seat: Annotated[int, typer.Option(help="design seat number (1..N)")],
    at: Annotated[str, typer.Option(help="seat (over the seat) or midspan (after it)")] = "seat",
    rail_beam: RailBeamOpt = "euler-bernoulli",
    out: OutOpt = Path("results/receptance"),
    plots: PlotsOpt = True,
) -> None:
    """Rail receptance, point and transfer, 10 Hz to 3 kHz, with the resonances."""
    d = api.load_design(design)
    with status(f"receptance of '{d.name}' at seat {seat}"):
        res = api.rail_receptance(d, seat, at, rail_beam=rail_beam)
    files = publish(out, lambda folder: res.save(folder, plots=plots))
    rec = res.result
    t = table("resonance", "frequency [Hz]", "receptance [m/N]",
              title=f"{d.name}, seat {seat} ({at})")  # fmt: skip
    for name, f, h in rec.resonances:
        t.add_row(name, f"{f:.0f}", f"{h:.3g}")
    out_console.print(t)
    out_console.print(f"pinned-pinned frequency, closed form ({rail_beam}): "
                      f"{rec.pinned_pinned_hz:.0f} Hz")  # fmt: skip
    written(out, files)
