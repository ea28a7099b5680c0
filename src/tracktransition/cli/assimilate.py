"""The command that calibrates a measured transition to its level surveys: assimilate."""

from __future__ import annotations

import datetime as dt
import math
from pathlib import Path
from typing import Annotated

import typer

from .. import api
from ..choices import SCALARS, SUBGRADE
from ..errors import InputError, NumericalError
from ..io.names import SUMMARY_JSON
from ..settlement.contract import make_law
from ..units import traffic_rate_from
from .app import (
    EXIT_SOLVER,
    DirectionOpt,
    Fail,
    SpeedOpt,
    VehicleOpt,
    app,
    as_option,
    direction,
    out_console,
    parsed,
    plain,
    progress,
    quantity,
    speed,
    table,
    traffic,
    written,
)
from .longterm import MIX_HELP, read_mix_option
from .outfolder import publish

_MEAS = (
    "level surveys, CSV: seat (or x_m), traffic_mgt (or date with --traffic-rate and "
    "--opened), settlement_mm (positive down) and/or a recording car's level_mm with its "
    "filter, optional sigma_mm"
)
_FILTER = (
    "filter of a level_mm column where the CSV states none ('# level_filter: chord'): "
    "chord (Ril 821.2001) or d1 (EN 13848 D1 band)"
)
_REF = "what settlement_mm is measured from: first-survey (its rows read 0) or as-built"
_FREE = (
    f"parameters freed besides gamma, comma-separated: law parameters ({', '.join(SCALARS)}) "
    "and subgrade (the subgrade modulus of each ballasted section)"
)
_MIX = (
    f"{MIX_HELP}; the calibration records it, and lifecycle, uncertainty and optimise on "
    "it then need the same mix"
)
_LEVEL = (
    "prior: gamma's median, design (the design's law, Table 4-3) or fit (the level fitted "
    "to --prior-fit's settlement test: a laboratory box's gamma, not a field's by default)"
)
#: What --prior-level takes gamma's median from.
PRIOR_LEVELS = ("design", "fit")
_BY = "P(exceeded) by this traffic ('60 MGT') or date (YYYY-MM-DD); default: the horizon"


def _ensemble() -> str:
    from ..io.assimilation_files import ENSEMBLE  # imported by this command only

    return ENSEMBLE


def _free(text: str, design) -> tuple[str, ...]:
    """The names of --free besides gamma, refused unknown (or subgrade on a design
    without a section that has one)."""
    names = tuple(n.strip() for n in text.split(",") if n.strip() and n.strip() != "gamma")
    bad = [n for n in names if n not in (*SCALARS, SUBGRADE)]
    if bad:
        raise Fail(
            f"--free: unknown '{bad[0]}'; gamma and any of {', '.join((*SCALARS, SUBGRADE))}"
        )
    from ..assimilation.forward import subgrade_sections

    if SUBGRADE in names and not subgrade_sections(design):
        raise Fail(
            f"--free: subgrade: the design '{design.name}' has no section with a subgrade "
            "modulus (only ballasted sections have one)"
        )
    return names


def _by(value: str | None, rate: float | None, opened: str | None) -> float | None:
    """The traffic of --by, from a traffic or a date [axle loads]."""
    if value is None:
        return None
    if value[:4].isdigit() and "-" in value:
        if rate is None or opened is None:
            raise Fail("--by: a date needs --traffic-rate and --opened")
        try:
            days = (dt.date.fromisoformat(value) - dt.date.fromisoformat(opened)).days
        except ValueError:
            raise Fail(f"--by: {value!r} is not a date (YYYY-MM-DD)") from None
        if days <= 0:
            raise Fail(f"--by: {value} is not after --opened {opened}")
        return days / 365.25 * rate
    t = parsed(traffic, value, "--by")
    if not math.isfinite(t):
        raise Fail("--by: must be finite")
    return t


def _print(s: dict) -> None:
    g = s["gamma"]
    plain(
        f"gamma: posterior median {g['mean_P50_mm']:.3g} mm on average over {s['sleepers']} "
        f"sleepers ({s['measured_sleepers']} measured), from {len(s['surveys_mgt'])} surveys "
        f"and {s['observations']} points; fit: rms {s['fit']['rms_residual_mm']:.3g} mm, "
        f"{100 * s['fit']['predictive_coverage']:.0f} % of the points inside the "
        f"{100 * s['credible_level']:.0f} % predictive band"
    )
    for name, p in s["law_parameters"].items():
        state = "identified" if p["identified"] else "NOT identified"
        plain(f"{name}: posterior median {p['P50']:.4g} (prior {p['prior_value']:.4g}), {state}")
    for name, p in s.get("subgrade_modulus", {}).items():
        state = "identified" if p["identified"] else "NOT identified"
        plain(
            f"subgrade modulus of section '{name}': posterior median "
            f"{p['P50_N_per_mm3']:.3g} N/mm^3 (design {p['design_N_per_mm3']:.3g}), {state}"
        )
    fc = s["forecast"]
    dates = s.get("opened") and s.get("traffic_rate_mgt_per_year")
    t = table(
        "level",
        "threshold [mm]",
        "P10",
        "P50",
        "P90",
        f"P(exceeded by {fc['by_mgt']:.4g} MGT)",
        title=f"first exceedance [MGT{', date' if dates else ''}], horizon "
        f"{fc['horizon_mgt']:.4g} MGT",
    )

    def cell(row, q):
        v = row[f"P{q}_mgt"]
        if v is None:
            return "beyond horizon"
        return f"{v:.4g}" + (f"\n{row[f'P{q}_date']}" if dates else "")

    for name in ("SR_A", "SR_100", "SR_lim"):
        row = fc[name]
        t.add_row(
            name,
            f"{row['threshold_mm']:g}",
            cell(row, 10),
            cell(row, 50),
            cell(row, 90),
            f"{row['p_exceeded_by']:.2f}",
        )
    out_console.print(t)
    if s["gamma"].get("common_level_identified") is False:
        plain(
            "gamma's level common to the track is NOT identified by the filtered level: "
            "its mean above is the prior's; the differences between sleepers are learnt"
        )
    for line in s["not_identified"]:
        plain(f"warning: not identified: {line}", err=True)


def _fitted_cv(folder: Path | None, given: float) -> float:
    """The sleeper CV of the prior: the spread of gamma between the curves of a
    ``fit-law`` result (its summary.json), else the given one."""
    if folder is None:
        return given
    from ..io.fit_files import read_fit_summary  # this option only

    f = Path(folder) / SUMMARY_JSON
    try:
        cv = read_fit_summary(f, "--prior-fit")["scatter"]["gamma"]["cv_lognormal"]
    except (InputError, KeyError, TypeError):
        raise Fail(
            f"--prior-fit: {f} is not the summary of a fit-law run with a spread of gamma "
            "between several curves (fit gamma to two or more repetitions)"
        ) from None
    if not (isinstance(cv, (int, float)) and math.isfinite(cv) and cv > 0):
        raise Fail(f"--prior-fit: {f}: the spread of gamma is {cv!r}, not a positive CV")
    return float(cv)


def _fitted_level(folder: Path | None, level: str, law) -> float | None:
    """The prior's median gamma of --prior-level [m]: None for the design's law, the
    level fitted in --prior-fit's folder for 'fit'."""
    if level not in PRIOR_LEVELS:
        raise Fail(f"--prior-level: {level!r} is not one of {', '.join(PRIOR_LEVELS)}")
    if level == "design":
        return None
    if folder is None:
        raise Fail("--prior-level: 'fit' takes the level from a fit-law result: give --prior-fit")
    from ..io.fit_files import fitted_gamma_level, read_fit_summary  # this option only

    try:
        return fitted_gamma_level(read_fit_summary(folder, "--prior-fit"), law, "--prior-level")
    except InputError as exc:
        raise Fail(str(exc)) from None


def _rate(traffic_rate: str | None, opened: str | None) -> float | None:
    """--traffic-rate in axle loads per year, after checking --opened is a date."""
    if opened is not None:
        try:
            dt.date.fromisoformat(opened)
        except ValueError:
            raise Fail(f"--opened: {opened!r} is not a date (YYYY-MM-DD)") from None
    if traffic_rate is None:
        return None
    return parsed(traffic_rate_from, traffic_rate, "--traffic-rate")


def _setup(gamma_cv, sleeper_cv, correlation_length, members, iterations, seed, localisation,
           horizon, tolerance, median=None):  # fmt: skip
    """The prior (its median gamma ``median`` [m], None: the design's law), the settings
    and the loop's options from the command line's."""
    from ..assimilation import Prior, Settings
    from ..longterm.loop import LongTermOptions

    try:
        length = quantity(correlation_length, "m", "--correlation-length", positive=False)
        prior = Prior(gamma_cv, sleeper_cv, length, gamma_median=median)
        half = quantity(localisation, "m", "--localisation", positive=False)
        h = None if horizon is None else parsed(traffic, horizon, "--horizon")
        settings = Settings(members, iterations, seed, half, h)
        opt = LongTermOptions(tolerance=quantity(tolerance, "m", "--tolerance"))
    except InputError as exc:
        text = str(exc).replace("level_cv", "gamma-cv").replace("sleeper_cv", "sleeper-cv")
        raise Fail("--" + text.replace("correlation_length", "correlation-length")) from None
    except ValueError as exc:
        raise Fail(as_option(str(exc))) from None
    return prior, settings, opt


def _design(design: str):
    """The design of DESIGN, refused before anything runs without a settling sleeper."""
    from ..longterm.loop import require_settling_seats

    d = api.load_design(design)
    require_settling_seats(d)
    return d


def _traffic(mix: Path | None, vehicle: str, speed_: str, direction_: str):
    """(the mix of --mix or None, the train of --vehicle, --speed, --direction): with a
    mix those are not used (nor read), the forward model takes its line member's."""
    if mix is not None:
        return read_mix_option(mix), ("P", "300 km/h", "S")
    return None, (api.load_vehicle(vehicle), speed(speed_), direction(direction_))


@app.command()
def assimilate(
    design: Annotated[
        str, typer.Argument(help="the transition as built: catalogue design or TOML file")
    ],
    measurements: Annotated[Path, typer.Argument(help=_MEAS)],
    vehicle: VehicleOpt = "P",
    speed_: SpeedOpt = "300",
    direction_: DirectionOpt = "S",
    reference: Annotated[str, typer.Option(help=_REF)] = "first-survey",
    noise: Annotated[str, typer.Option(help="measurement noise of rows without sigma_mm")] = (
        "0.5 mm"
    ),
    traffic_rate: Annotated[
        str | None, typer.Option("--traffic-rate", help="traffic rate, e.g. '25 MGT/year'")
    ] = None,
    opened: Annotated[
        str | None, typer.Option(help="date of traffic zero (YYYY-MM-DD), for dates")
    ] = None,
    level_filter: Annotated[str | None, typer.Option(help=_FILTER)] = None,
    free: Annotated[str, typer.Option(help=_FREE)] = "gamma",
    gamma_cv: Annotated[
        float, typer.Option(help="prior: CV of gamma's level over Table 4-3's")
    ] = 0.5,
    sleeper_cv: Annotated[
        float, typer.Option(help="prior: CV of each sleeper's gamma about the level")
    ] = 0.3,
    prior_fit: Annotated[
        Path | None,
        typer.Option(
            help="prior: the sleeper CV from a fit-law result folder (its spread of "
            "gamma between the repetitions), in place of --sleeper-cv"
        ),
    ] = None,
    prior_level: Annotated[str, typer.Option(help=_LEVEL)] = "design",
    correlation_length: Annotated[
        str, typer.Option(help="prior: correlation length of the sleepers' scatter (0: none)")
    ] = "0 m",
    members: Annotated[int, typer.Option(help="ensemble members")] = 64,
    iterations: Annotated[int, typer.Option(help="ES-MDA assimilations")] = 4,
    seed: Annotated[int, typer.Option(help="seed of the prior and the perturbations")] = 0,
    localisation: Annotated[
        str, typer.Option(help="half-width of the localisation taper (0: none)")
    ] = "3 m",
    horizon: Annotated[
        str | None, typer.Option(help="forecast traffic (default: 5 x the last survey's)")
    ] = None,
    by: Annotated[str | None, typer.Option(help=_BY)] = None,
    tolerance: Annotated[
        str, typer.Option(help="controlled rule's settlement error per step of each run")
    ] = "0.05 mm",
    scheduler: Annotated[str | None, typer.Option(help="address of a Dask scheduler")] = None,
    workers: Annotated[int | None, typer.Option(help="local worker processes")] = None,
    serial: Annotated[bool, typer.Option(help="run the members in this process")] = False,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/assimilate"),
    plots: Annotated[bool, typer.Option(help="write the figures")] = True,
    mix: Annotated[Path | None, typer.Option("--mix", help=_MIX)] = None,
) -> None:
    """Learn gamma per sleeper from repeated level surveys (ES-MDA), and forecast SR."""
    d, (traffic_mix, (v, sp, di)) = _design(design), _traffic(mix, vehicle, speed_, direction_)
    rate, names, sd = _rate(traffic_rate, opened), _free(free, d), quantity(noise, "m", "--noise")
    median = _fitted_level(prior_fit, prior_level, d.settlement or make_law())
    cv = _fitted_cv(prior_fit, sleeper_cv)
    prior, settings, opt = _setup(gamma_cv, cv, correlation_length, members, iterations, seed,
                                  localisation, horizon, tolerance, median)  # fmt: skip
    by_t = _by(by, rate, opened)
    surveys = api.read_surveys(d, measurements, reference, sd, rate, opened, names,
                               level_filter=level_filter)  # fmt: skip
    run = dict(traffic_rate=rate, opened=opened, free=names, prior=prior, settings=settings,
               by=by_t, options=opt, cache=out / _ensemble(), scheduler=scheduler,
               workers=workers, serial=serial, mix=traffic_mix)  # fmt: skip
    total = members * (iterations + 1)
    with progress(f"{d.name}: {members} members x {iterations + 1} stages", total, "runs") as bar:
        try:
            res = api.assimilate(d, surveys, v, sp, di, progress=lambda s, j, r: bar.advance(),
                                 **run)  # fmt: skip
        except NumericalError as exc:
            raise Fail(f"numerical failure: {exc}", EXIT_SOLVER) from None
    files = publish(out, lambda w: res.save(w, plots=plots))
    _print(res.summary)
    written(out, files)
