"""Long-term commands (Modules I-IV): longterm, run, settlement-laws."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from pydantic import ValidationError
from rich.table import Table
from rich.text import Text

from .. import api, catalog
from .._lazy import lazy
from ..dynamics.setup import PassInputError
from ..errors import InputError
from ..evaluation.en13848 import GeometryLimits, geometry_limits
from ..inputs import format_validation_error, read_toml
from ..io.names import SETTLEMENT_LAWS_CSV, SETTLEMENT_LAWS_PNG
from ..io.provenance import file_sha1
from ..registry import RegistryError
from ..runkind import RunContext
from ..settlement.contract import make_law
from ..settlement.laws import N0
from ..units import to_si, traffic_rate_from
from .app import (
    DesignArg,
    DirectionOpt,
    Fail,
    IrregularityOpt,
    OutOpt,
    PlotsOpt,
    SeedOpt,
    SpectrumOpt,
    SpeedOpt,
    VehicleOpt,
    app,
    as_option,
    direction,
    guard_checkpoint,
    irregularity_source,
    labelled,
    out_console,
    parsed,
    progress,
    quantity,
    restart_hint,
    speed,
    summary_table,
    table,
    traffic,
    written,
)
from .app import irregularity as irregularity_option
from .outfolder import checkpoint_path, finish_run, named_in, publish

if TYPE_CHECKING:
    from ..runs.longterm import LongTermSpec

# What only some commands use, imported on its first call (see _lazy).
write_settlement_curves = lazy("tracktransition.io.tables", "write_settlement_curves")
plot_settlement_laws = lazy("tracktransition.plots.settlement", "plot_settlement_laws")

_TRAFFIC = "axle loads, or a mass such as '80 MGT' (19.5 t per axle)"
_LAW = "settlement law (default: the design's, else varandas)"
_N0 = "reference cycles N0 of the Varandas law (default 1e6)"
_RESUME = "continue from the checkpoint in --out"
_RESTART = "start afresh over an unfinished run's checkpoint (replaced once this run saves)"
_RULE = (
    "re-evaluation rule: controlled (steps by an error estimate, --tolerance) or literal "
    "(a train run whenever the largest increment reaches --delta-s, 6.2.1), or an "
    "installed plug-in's (entry points tracktransition.reevaluation_rules)"
)
_TOL = "controlled rule: settlement error accepted per step between train runs"
_DS = "literal rule: settlement step between train runs (controlled: the first step)"
_STOP = (
    "end the run once the largest SR value exceeds this threshold of Table 6-3 at the "
    "line speed (SR_A, SR_100 or SR_lim): the maintenance point"
)
MIX_HELP = (
    "traffic mix: a TOML file of [[member]] tables (vehicle, speed, direction, share of "
    "the axle passages) or [[train]] tables (trains_per_day, speed, direction, vehicles); "
    "every member a train run at each state; --vehicle, --speed, --direction are then "
    "not used"
)
_RATE = (
    "traffic rate, e.g. '25 MGT/year' or '3000 / day': the figures get a years axis and "
    "the summary the traffic and the SR crossings in years"
)


def _law(design, name: str | None, n0: float | None):
    """The design's law (or ``name``), with N0 replaced when given."""
    params = {} if n0 is None else {"n0": n0}
    try:
        return make_law(name, design.settlement, **params)
    except RegistryError as exc:
        raise Fail(f"--law: {exc}") from None
    except TypeError:
        raise Fail(f"--n0: the settlement law '{name}' has no N0") from None
    except ValidationError as exc:
        msg = format_validation_error(exc, "the settlement law").replace("\n", " ")
        raise Fail(msg.replace(" n0:", " --n0:") if n0 is not None else msg) from None


def _options(traffic_: str, delta_s: str, rule: str, tolerance: str, stop_at: str | None):
    """The loop's options from the command line's, a bad one named as its option."""
    from ..longterm.loop import LongTermOptions

    ds = quantity(delta_s, "m", "--delta-s")
    tol = quantity(tolerance, "m", "--tolerance")
    try:
        return LongTermOptions(
            traffic_axles=traffic(traffic_),
            delta_s=ds,
            reevaluation=rule,
            tolerance=tol,
            stop_at=stop_at,
        )
    except ValueError as exc:
        raise Fail(as_option(str(exc))) from None


LIMITS_HELP = (
    "EN 13848-5 limits of isolated D1 longitudinal-level defects by speed class, a TOML "
    "file with their source (docs/cli.md); the tool ships none"
)


def geometry_limits_option(path: Path | None, speed: float | None = None) -> GeometryLimits | None:
    """The limits of --geometry-limits FILE, checked against the line speed ``speed``
    [m/s] when it is given (a long-term run checks them at its kind's line speed)."""
    if path is None:
        return None
    try:
        limits = geometry_limits(read_toml(path))
        if speed is not None:
            limits.for_speed(speed)
    except InputError as exc:
        raise Fail(f"--geometry-limits: {exc}") from None
    return limits


def _check_limits(limits: GeometryLimits | None, spec: LongTermSpec) -> None:
    """The limits checked against the line speed (the kind's: a mix's line member's)."""
    if limits is None:
        return
    try:
        limits.for_speed(spec.line()[1])
    except InputError as exc:
        raise Fail(f"--geometry-limits: {exc}") from None


#: Figures of a long-term summary that only a run with a traffic rate has.
_IN_YEARS = (
    "traffic_rate_mgt_per_year",
    "years",
    "SR_A_exceeded_at_years",
    "SR_100_exceeded_at_years",
    "SR_lim_exceeded_at_years",
)


def _longterm(
    design: str,
    vehicle: str,
    speed_: str,
    direction_: str,
    traffic_: str,
    delta_s: str,
    n0: float | None,
    out: Path,
    resume: bool,
    plots: bool,
    irregularity: Path | None = None,
    spectrum: str | None = None,
    seed: int = 1,
    rule: str = "controlled",
    law: str | None = None,
    tolerance: str = "0.02 mm",
    restart: bool = False,
    stop_at: str | None = None,
    traffic_rate: str | None = None,
    mix: Path | None = None,
    limits_file: Path | None = None,
) -> None:
    from ..longterm.loop import CheckpointError, require_settling_seats
    from ..runs.longterm import LongTermKind, LongTermSpec  # this command's kind only

    d = api.load_design(design)
    require_settling_seats(d)
    traffic_mix = None if mix is None else read_mix_option(mix)
    # with a mix, --vehicle, --speed and --direction are not used (nor read)
    run = {} if traffic_mix is not None else vehicle_run(vehicle, speed_, direction_)
    opt = _options(traffic_, delta_s, rule, tolerance, stop_at)
    rate = (
        None if traffic_rate is None else parsed(traffic_rate_from, traffic_rate, "--traffic-rate")
    )
    settlement_law = _law(d, law, n0)
    limits = geometry_limits_option(limits_file)
    irr = irregularity_option(d, irregularity, spectrum, seed, 1.0)
    source = irregularity_source(irregularity, spectrum, seed, 1.0)
    notes: dict = {"irregularity_source": source}
    if limits_file is not None:
        path = Path(limits_file).resolve()
        notes["geometry_limits_file"] = {"file": str(path), "sha1": file_sha1(path)}
    spec = LongTermSpec.build(design=d, **run, traffic=opt.traffic_axles, options=opt,
                              irregularity=irr, law=settlement_law,
                              traffic_rate=rate, mix=traffic_mix,
                              geometry_limits=limits)  # fmt: skip
    _check_limits(limits, spec)
    ckpt = checkpoint_path(out, resume)
    guard_checkpoint(ckpt, resume, restart)
    try:
        # each train run's step of traffic is larger than the last: geometric growth
        with progress(f"{d.name}: {_what(spec)}", opt.traffic_axles, "axle loads",
                      growth="geometric") as bar:  # fmt: skip
            context = RunContext(lambda a, b: bar.update(a), ckpt, resume, notes)
            lt = labelled(LongTermKind().run(spec, context), source)
    except PassInputError as exc:
        raise Fail(as_option(str(exc))) from None
    except CheckpointError as exc:
        raise Fail(restart_hint(exc)) from None
    with named_in(out, ckpt.parent):
        lt.save(ckpt.parent, plots=plots)
    files = finish_run(ckpt.parent, out)
    _print_summary(lt, rate is not None, limits is not None, traffic_mix is not None)
    written(out, files)


def _print_summary(lt, in_years: bool, limits: bool, mix: bool) -> None:
    """The key figures (in years at a rate, the EN 13848-5 level given limits), the
    component loads of the last train run, and a mix's members."""
    shown = [
        k
        for k in lt.summary.to_dict()
        if (in_years or k not in _IN_YEARS) and (limits or not k.startswith("en13848_"))
    ]
    out_console.print(summary_table(lt.summary, lt.summary.case, shown))
    if lt.component_loads is not None:
        title = "component loads of the last train run"
        out_console.print(summary_table(lt.component_loads, title))
    if mix:
        out_console.print(_members_table(lt.summary.members))


def vehicle_run(vehicle: str, speed_: str, direction_: str) -> dict:
    """The spec's vehicle, speed [m/s] and side from --vehicle, --speed, --direction."""
    return {"vehicle": api.load_vehicle(vehicle), "speed": speed(speed_),
            "direction": direction(direction_)}  # fmt: skip


def _what(spec: LongTermSpec) -> str:
    """What the progress bar names: the mix and its members, else the vehicle and speed."""
    if spec.mix is not None:
        return f"{spec.mix.name} ({len(spec.mix.merged().members)} members)"
    return f"{spec.vehicle.name} at {spec.speed * 3.6:.0f} km/h"


def read_mix_option(path: Path):
    """The traffic mix of --mix FILE (a problem named as the file's field)."""
    try:
        from ..longterm.traffic_files import read_mix  # with --mix only

        return read_mix(path)
    except InputError as exc:
        raise Fail(f"--mix: {exc}") from None


def _members_table(members) -> Table:
    """Each member of a traffic mix: share, speed, and its own DF and SR at the end."""
    headers = (
        "member",
        "axle share",
        "speed [km/h]",
        "dynamic factor [%]",
        "largest SR [mm]",
        "SR_A at its speed [mm]",
    )
    t = table(*headers, title="members of the traffic")
    for m in members:
        name = f"{m.member} (line)" if m.line else m.member
        cells = (
            f"{m.axle_share:.3f}",
            f"{m.speed_kmh:.0f}",
            f"{m.dynamic_factor_percent:.3f}",
            f"{m.max_sr_mm:.3f}",
            f"{m.SR_A_mm:.3f}",
        )
        t.add_row(Text(name), *(Text(c) for c in cells))
    return t


@app.command()
def longterm(
    design: DesignArg = "benchmark",
    vehicle: VehicleOpt = "P",
    speed_: SpeedOpt = "300",
    direction_: DirectionOpt = "S",
    traffic_: Annotated[str, typer.Option("--traffic", help=_TRAFFIC)] = "80 MGT",
    delta_s: Annotated[str, typer.Option(help=_DS)] = "0.2 mm",
    law: Annotated[str | None, typer.Option(help=_LAW)] = None,
    n0: Annotated[float | None, typer.Option(help=_N0)] = None,
    out: OutOpt = Path("results/longterm"),
    resume: Annotated[bool, typer.Option(help=_RESUME)] = False,
    restart: Annotated[bool, typer.Option(help=_RESTART)] = False,
    plots: PlotsOpt = True,
    irregularity: IrregularityOpt = None,
    spectrum: SpectrumOpt = None,
    seed: SeedOpt = 1,
    rule: Annotated[str, typer.Option(help=_RULE)] = "controlled",
    tolerance: Annotated[str, typer.Option(help=_TOL)] = "0.02 mm",
    stop_at: Annotated[str | None, typer.Option("--stop-at", help=_STOP)] = None,
    traffic_rate: Annotated[str | None, typer.Option("--traffic-rate", help=_RATE)] = None,
    mix: Annotated[Path | None, typer.Option("--mix", help=MIX_HELP)] = None,
    geometry_limits_: Annotated[
        Path | None, typer.Option("--geometry-limits", help=LIMITS_HELP)
    ] = None,
) -> None:
    """Long-term analysis (Modules I-IV): settlement, gaps, SR values, maintenance interval."""
    _longterm(
        design,
        vehicle,
        speed_,
        direction_,
        traffic_,
        delta_s,
        n0,
        out,
        resume,
        plots,
        irregularity,
        spectrum,
        seed,
        rule,
        law,
        tolerance,
        restart,
        stop_at,
        traffic_rate,
        mix,
        geometry_limits_,
    )


@app.command()
def run(
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/benchmark-P-300-S"),
    resume: Annotated[bool, typer.Option(help=_RESUME)] = False,
    restart: Annotated[bool, typer.Option(help=_RESTART)] = False,
) -> None:
    """The main job: the long-term analysis of the built-in benchmark (P-300-S, 80 MGT)."""
    _longterm("benchmark", "P", "300", "S", "80 MGT", "0.2 mm", None, out, resume, True,
              restart=restart)  # fmt: skip


@app.command("settlement-laws")
def settlement_laws(
    load_path: Annotated[
        str,
        typer.Option(
            help="load path: catalogue name (path-1, path-2) or TOML with "
            "amplitude = [...], cycles = [...]"
        ),
    ] = "path-1",
    gamma: Annotated[str, typer.Option(help="Varandas gamma")] = "5 mm",
    n0: Annotated[
        float, typer.Option(help="Varandas N0 (Table 4-3 prints 1e5; the package's default 1e6)")
    ] = N0,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/settlement-laws"),
) -> None:
    """Settlement curves of the laws of §4 for a load path (Fig. 4-1)."""
    p = Path(load_path)
    try:
        data = (
            read_toml(p)
            if (p.suffix == ".toml" or p.exists())
            else catalog.read("load_paths", load_path)
        )
    except KeyError as exc:
        raise Fail(str(exc.args[0])) from None
    try:
        amps, cycles = data["amplitude"], data["cycles"]
    except (KeyError, TypeError) as exc:
        raise Fail(f"load path: needs lists 'amplitude' and 'cycles' ({exc})") from None
    if isinstance(amps, list):  # a file's amplitudes carry their unit ('30 kN')
        amps = [parsed(lambda x: to_si(x, "N", bare="refused"), x, "load path: amplitude")
                for x in amps]  # fmt: skip
    try:
        curves = api.settlement_curves(amps, cycles, quantity(gamma, "m", "--gamma"), n0)
    except InputError as exc:
        raise Fail(str(exc).replace("n0:", "--n0:", 1)) from None
    title = f"load path {data.get('name', load_path)}"
    files = publish(
        out,
        lambda d: [
            write_settlement_curves(d / SETTLEMENT_LAWS_CSV, curves),
            plot_settlement_laws(curves, title, d / SETTLEMENT_LAWS_PNG),
        ],
    )
    t = table("law", "final settlement [mm]")
    for k, v in curves.items():
        if k != "cycles":
            t.add_row(k, f"{v[-1] * 1e3:.3f}")
    out_console.print(t)
    written(out, files)
