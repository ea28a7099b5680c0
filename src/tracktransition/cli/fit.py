"""The command that fits a settlement law to a settlement test (§4.2): fit-law."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import api
from .._lazy import lazy
from .app import Fail, app, out_console, plain, table, written

# What only some commands use, imported on its first call (see _lazy).
fit_summary = lazy("tracktransition.io.fit_files", "fit_summary")

_TEST = (
    "settlement test: a TOML test file, a CSV of curves (with --phase), or a catalogue "
    "name (demharter-synthetic)"
)
_FREE = "parameters to fit, comma-separated (varandas: gamma, alpha, beta, n0, f0)"
_SHARED = "of the free parameters, those with one value for all curves (a joint fit)"
_SET = "a start or fixed value NAME=VALUE, with its unit: n0=1e5, 'f0=50 kN' (repeatable)"
_PHASE = "for a CSV: a load phase CYCLES:LOAD, e.g. '500000:0.2 N/mm^2' (one per phase)"


def _names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]


def _settings(values: list[str] | None) -> dict:
    out = {}
    for v in values or ():
        name, sep, value = v.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise Fail(f"--set: write NAME=VALUE, e.g. n0=1e5 or 'f0=50 kN', not {v!r}")
        out[name.strip()] = value.strip()
    return out


def _cell(p: dict) -> str:
    if not p["identified"]:
        return f"{p['value']:.4g} (not identified)"
    return f"{p['value']:.4g} ± {p['standard_error']:.2g}"


def _print(summary: dict) -> None:
    first = summary["curves"][0]["parameters"]
    t = table(
        "curve",
        *(f"{n} [{p['unit']}]" + (" shared" if p["shared"] else "") for n, p in first.items()),
        "sigma [mm]",
        title=f"{summary['law']} law fitted to {summary['test']['name']} (± one standard error)",
    )
    for c in summary["curves"]:
        t.add_row(c["name"], *(_cell(p) for p in c["parameters"].values()), f"{c['sigma_mm']:.3g}")
    out_console.print(t)
    for n, s in summary["scatter"].items():
        lo, hi = s["cv_interval_90"]
        plain(
            f"{n} between the {s['n']} curves: mean {s['mean']:.4g} {s['unit']}, log-normal CV "
            f"{s['cv_lognormal']:.3g} (90 % interval {lo:.3g} to {hi:.3g})"
        )
    for p in summary["posterior"]:
        worst = max(p["autocorrelation_steps"].values())
        state = "converged" if p["converged"] else "NOT converged (run more --steps)"
        plain(
            f"posterior of {', '.join(p['curves'])}: {state}; acceptance {p['acceptance']:.2f}, "
            f"autocorrelation up to {worst:.0f} steps"
        )
    for line in summary["not_identified"]:
        plain(
            f"warning: {line}: not identified by this test (the data determine only a "
            "combination): fix all but one of them with --set",
            err=True,
        )


@app.command("fit-law")
def fit_law(
    test: Annotated[str, typer.Argument(help=_TEST)],
    law: Annotated[
        str | None, typer.Option(help="settlement law (default: the test file's, else varandas)")
    ] = None,
    free: Annotated[str, typer.Option(help=_FREE)] = "gamma,alpha,beta",
    shared: Annotated[str, typer.Option(help=_SHARED)] = "",
    set_: Annotated[list[str] | None, typer.Option("--set", help=_SET)] = None,
    phase: Annotated[list[str] | None, typer.Option(help=_PHASE)] = None,
    contact_area: Annotated[
        str | None, typer.Option(help="for a CSV with pressures: the contact area ('2826 cm^2')")
    ] = None,
    level: Annotated[float, typer.Option(help="level of the intervals")] = 0.95,
    posterior: Annotated[
        bool, typer.Option(help="also sample the posterior (emcee; ArviZ's R-hat and ESS)")
    ] = False,
    walkers: Annotated[int, typer.Option(help="posterior: emcee walkers")] = 32,
    steps: Annotated[
        int, typer.Option(help="posterior: steps per walker (a quarter burn-in)")
    ] = 2000,
    seed: Annotated[int, typer.Option(help="posterior: seed")] = 0,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/fit-law"),
    plots: Annotated[bool, typer.Option(help="write the figure")] = True,
) -> None:
    """Fit a settlement law to a settlement test (§4.2): parameters with their uncertainty."""
    res = api.fit_law(
        test,
        law,
        _names(free),
        _names(shared),
        level=level,
        posterior=posterior,
        walkers=walkers,
        steps=steps,
        seed=seed,
        phases=phase,
        contact_area=contact_area,
        **_settings(set_),
    )
    files = res.save(out, plots=plots)
    _print(fit_summary(res.fit))
    written(out, files)
