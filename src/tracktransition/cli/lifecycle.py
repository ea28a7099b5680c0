"""The lifecycle command: a service life with maintenance, and its cost."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import api
from ..dynamics.setup import PassInputError, PassOptions
from ..errors import InputError
from ..evaluation.en13848 import SpeedClass
from ..evaluation.limits import SR_THRESHOLD_NAMES
from ..longterm.maintenance import D1_SD_TRIGGERS, D1_TRIGGERS
from ..model.limits import check_limit
from .app import (
    DesignArg,
    DirectionOpt,
    Fail,
    OutOpt,
    PlotsOpt,
    SpeedOpt,
    VehicleOpt,
    app,
    as_option,
    guard_checkpoint,
    out_console,
    progress,
    quantity,
    restart_hint,
    table,
    written,
)
from .longterm import LIMITS_HELP, geometry_limits_option, read_mix_option, vehicle_run
from .longterm import MIX_HELP as _MIX
from .outfolder import checkpoint_path, finish_run, named_in

_MAINT = (
    f"when to tamp: never, {', '.join(SR_THRESHOLD_NAMES)} (the largest SR exceeds it), an SR "
    f"value ('3 mm'), {', '.join(D1_TRIGGERS)} (the largest EN 13848 D1 defect reaches that "
    f"limit of --geometry-limits), {', '.join(D1_SD_TRIGGERS)} (its largest standard "
    "deviation over 200 m reaches that sd_ limit of --geometry-limits), or an interval "
    "('50 MGT', '4 years'); an SR, a D1 and a D1 SD trigger joined by '+'"
)
_CAL = (
    "an assimilation's output folder: the life of that measured transition from its last "
    "survey, in the posterior's state there (years from there, no construction cost); "
    "under the traffic it was made with: the same --mix, or its train without one"
)
_RATE = "traffic rate: a mass per time ('25 MGT/year') or axle loads per time ('3000 / day')"


def _policy(
    maintenance: str,
    rate: float,
    start: str | None,
    end: str | None,
    extra: str,
    limits: SpeedClass | None = None,
):
    if limits is None and any(t in maintenance for t in D1_TRIGGERS + D1_SD_TRIGGERS):
        raise Fail(
            f"--maintenance: {maintenance} needs --geometry-limits FILE, the EN 13848-5 limits "
            "(the tool ships none)"
        )
    extent = {}
    for name, value in (("start", start), ("end", end)):
        if value is not None:
            extent[name] = quantity(value, "m", f"--tamp-{name}", positive=False)
    extent["extra_settlement"] = quantity(extra, "m", "--extra-settlement", positive=False)
    return api.maintenance_policy(maintenance, rate, limits, **extent)


@app.command()
def lifecycle(
    design: DesignArg = "benchmark",
    costs: Annotated[str, typer.Option(help="cost file (TOML) or a shipped one")] = "example",
    traffic_rate: Annotated[str, typer.Option(help=_RATE)] = "25 MGT/year",
    years: Annotated[float, typer.Option(help="service life [years]")] = 30.0,
    maintenance: Annotated[str, typer.Option(help=_MAINT)] = "SR_100",
    tamp_start: Annotated[str | None, typer.Option(help="tamped extent from x")] = None,
    tamp_end: Annotated[str | None, typer.Option(help="tamped extent to x")] = None,
    extra_settlement: Annotated[
        str, typer.Option(help="settlement of the loosened ballast right after tamping")
    ] = "0 mm",
    vehicle: VehicleOpt = "P",
    speed_: SpeedOpt = "300",
    direction_: DirectionOpt = "S",
    out: OutOpt = Path("results/lifecycle"),
    resume: Annotated[bool, typer.Option(help="continue from the checkpoint in --out")] = False,
    restart: Annotated[
        bool, typer.Option(help="start afresh over an unfinished run's checkpoint")
    ] = False,
    plots: PlotsOpt = True,
    mix: Annotated[Path | None, typer.Option("--mix", help=_MIX)] = None,
    calibration: Annotated[Path | None, typer.Option(help=_CAL)] = None,
    calibration_members: Annotated[
        int, typer.Option(help="posterior members run besides the mean, for P10/P50/P90")
    ] = 0,
    geometry_limits: Annotated[
        Path | None, typer.Option("--geometry-limits", help=LIMITS_HELP)
    ] = None,
) -> None:
    """Life-cycle cost: the long term over a service life, tamping by a policy."""
    from ..longterm.loop import (
        CheckpointError,
        LongTermOptions,
        MaintenanceError,
        require_settling_seats,
    )

    d = api.load_design(design)
    require_settling_seats(d)
    traffic_mix = None if mix is None else read_mix_option(mix)
    # with a mix, --vehicle, --speed and --direction are not used (nor read): the kind's
    # line (its line member's) is what the limits and the calibration are checked against
    run = {} if traffic_mix is not None else vehicle_run(vehicle, speed_, direction_)
    from ..runs.lifecycle import LifecycleSpec  # this command's kind, imported on its call

    v, sp, di = LifecycleSpec.build(design=d, mix=traffic_mix, **run).line()
    cal = _calibration(calibration, calibration_members, d, v, sp, di, traffic_mix)
    try:
        rate = api.traffic_rate_from(traffic_rate)
    except ValueError as exc:
        raise Fail(f"--traffic-rate: {exc}") from None
    if not (years > 0 and years < 1e3):
        raise Fail("--years: the horizon must be positive (and below 1000 years)")
    check_limit("traffic_axles", rate * years, "--traffic-rate x --years",
                "a lower traffic rate or fewer years")  # fmt: skip
    limits = geometry_limits_option(geometry_limits, sp)
    speed_class = None if limits is None else limits.for_speed(sp)
    policy = _policy(maintenance, rate, tamp_start, tamp_end, extra_settlement, speed_class)
    if policy.interval is not None:
        check_limit("tampings", rate * years / policy.interval, "--maintenance",
                    "a longer interval between tampings")  # fmt: skip
    cost = api.read_costs(costs)
    ckpt = checkpoint_path(out, resume)
    guard_checkpoint(ckpt, resume, restart)
    try:
        with progress(f"{d.name}: {years:g} years", rate * years, "axle loads") as bar:
            lc = api.lifecycle(d, v, sp, di, rate, years, policy, cost, LongTermOptions(),
                               PassOptions(), checkpoint=ckpt, resume=resume,
                               progress=lambda a, b: bar.update(a), mix=traffic_mix,
                               calibration=cal, calibration_members=calibration_members,
                               geometry_limits=limits)  # fmt: skip
    except (PassInputError, MaintenanceError) as exc:
        raise Fail(as_option(str(exc))) from None
    except CheckpointError as exc:
        raise Fail(restart_hint(exc)) from None
    with named_in(out, ckpt.parent):
        lc.save(ckpt.parent, plots=plots)
    files = finish_run(ckpt.parent, out)
    out_console.print(_table(lc.summary.to_dict()))
    written(out, files)


def _calibration(folder, members: int, d, v, sp, di, mix):
    """The calibration of --calibration, checked against the design and the train or
    the traffic mix before anything runs or is written (None without the option)."""
    if folder is None:
        if members:
            raise Fail("--calibration-members: needs --calibration")
        return None
    if not 0 <= members <= 1000:
        raise Fail(f"--calibration-members: from 0 to 1000, not {members}")
    cal = api.read_calibration(folder)
    try:
        cal.check_design(d, "DESIGN")
        cal.check_train(v, sp, di, mix)
    except InputError as exc:
        raise Fail(as_option(str(exc))) from None
    return cal


def _table(s: dict):
    t = table("quantity", "value", title=f"{s['case']}: {s['maintenance']}")
    cur = s.get("currency", "")
    rows = [
        ("years", f"{s['years']:g}"),
        ("traffic", f"{s['traffic_rate_mgt_per_year']:g} MGT/year"),
        ("interventions", str(s["interventions"])),
        ("mean interval", "-" if s["mean_interval_years"] is None
         else f"{s['mean_interval_years']:.2f} years ({s['mean_interval_mgt']:.0f} MGT)"),
        ("largest SR at the end", f"{s['final']['max_sr_mm']:.3f} mm"),
    ]  # fmt: skip
    c = s.get("calibration")
    if c is not None:
        first = c["first_tamping_years"]
        rows[:0] = [
            ("starts at (last survey)", f"{c['start_mgt']:.4g} MGT, largest SR "
             f"{c['start_max_sr_mm']:.3f} mm, settlement {c['start_max_settlement_mm']:.3f} mm"),
            ("first tamping", "not within the life" if first is None else f"in {first:.2f} years"),
        ]  # fmt: skip
        spread = c.get("first_tamping_years_spread")
        if spread:
            rows.insert(2, (f"first tamping P10/P50/P90 ({c['members']} members)",
                            " / ".join("-" if spread[q] is None else f"{spread[q]:.2f}"
                                       for q in ("P10", "P50", "P90")) + " years"))  # fmt: skip
    if cur:
        rows += [
            ("construction", f"{s['construction_cost']:,.0f} {cur}"),
            ("maintenance (discounted)", f"{s['maintenance_cost_discounted']:,.0f} {cur}"),
            ("NPV of the life-cycle cost", f"{s['npv']:,.0f} {cur}"),
        ]
    for k, v in rows:
        t.add_row(k, v)
    return t


__all__ = ["lifecycle"]
