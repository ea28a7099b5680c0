"""Commands on many cases: study, reproduce, and report for any result folder."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import api
from .._lazy import lazy
from ..io import names
from .app import Fail, app, out_console, progress, say_failed, tally

# What only some commands use, imported on its first call (see _lazy).
write_report = lazy("tracktransition.report", "write_report")
cached = lazy("tracktransition.studies.runner", "cached")


def _run(run, name: str, total: int):
    """Run a study with a progress display; report the failed cases."""
    from ..studies.spec import StudyError  # the studies' module, for these commands only

    with progress(name, total, "cases") as bar:
        try:
            s = run(lambda rec: bar.advance())
        except StudyError as exc:
            raise Fail(str(exc)) from None
    say_failed("case", s.failed)
    return s


def _check_rule(rule: str) -> None:
    """Refuse a ``--rule`` that no registered re-evaluation rule has (plug-ins' included;
    "settlement" is the older name of "literal")."""
    from ..longterm.rules import REEVALUATION_RULES  # this command's only

    if rule != "settlement" and rule not in REEVALUATION_RULES:
        *rest, last = (repr(n) for n in REEVALUATION_RULES)
        raise Fail(f"--rule: must be {', '.join(rest)} or {last}")


def _cases(source: str):
    from ..studies.spec import StudyError, expand, load_study  # this command's only

    try:
        spec = load_study(source)
        return spec, expand(spec)
    except StudyError as exc:
        raise Fail(str(exc)) from None


@app.command()
def study(
    file: Annotated[str, typer.Argument(help="study TOML file or built-in study name")],
    scheduler: Annotated[
        str | None, typer.Option(help="address of a running Dask scheduler (tcp://host:8786)")
    ] = None,
    workers: Annotated[
        int | None, typer.Option(help="local worker processes (default: one per core)")
    ] = None,
    serial: Annotated[
        bool, typer.Option(help="run the cases one after another in this process")
    ] = False,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/study"),
) -> None:
    """Run a study: every case of designs x vehicles x speeds x directions x parameters."""
    if workers is not None and workers < 1:
        raise Fail("--workers: must be at least 1")
    spec, cases = _cases(file)
    reused = sum(cached(out, c) is not None for c in cases)
    s = _run(
        lambda p: api.study(
            spec, out, scheduler=scheduler, workers=workers, serial=serial, progress=p
        ),
        spec.get("name", "study"),
        len(cases),
    )
    n = len(s.records)
    table = names.SUMMARY_CSV
    wrote = f"written: {out}/{names.STUDY_NC}, {table}, cases/"
    tally("cases", n, len(s.failed), reused, f"from the cache in {out}/cases", wrote, table)


@app.command()
def reproduce(
    name: Annotated[
        str | None,
        typer.Argument(
            help="one of chapter-5, chapter-6, scenarios, transition-length, "
            "minimum-length; all when omitted"
        ),
    ] = None,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("results/reproduce"),
    scheduler: Annotated[
        str | None, typer.Option(help="address of a running Dask scheduler")
    ] = None,
    workers: Annotated[int | None, typer.Option(help="local worker processes")] = None,
    serial: Annotated[bool, typer.Option(help="run in this process")] = False,
    docs: Annotated[
        Path | None,
        typer.Option(
            help="maintainers: the folder of the validation document, to write the "
            "comparison to DOCS/data/reproduce/NAME.json (not written by default)"
        ),
    ] = None,
    rule: Annotated[
        str | None,
        typer.Option(
            help="long-term re-evaluation rule: controlled, literal or an installed "
            "plug-in's (default: the study's)"
        ),
    ] = None,
) -> None:
    """Run the dissertation's studies and compare with its numbers."""
    if rule is not None:
        _check_rule(rule)
    if name is not None and name not in api.REPRODUCIBLE:
        raise Fail(f"reproduce: unknown study '{name}'; known: {', '.join(api.REPRODUCIBLE)}")
    for n in [name] if name else api.REPRODUCIBLE:
        _, cases = _cases(n)
        s = _run(
            lambda p, n=n: api.reproduce(
                n,
                out / n,
                docs,
                scheduler=scheduler,
                workers=workers,
                serial=serial,
                progress=p,
                rule=rule,
            ),
            n,
            len(cases),
        )
        out_console.print(f"{n}: {len(s.records)} cases; written: {out / n}/comparison.md")


@app.command()
def report(
    folder: Annotated[
        Path, typer.Argument(help="result folder of train-run, longterm, run, study or reproduce")
    ],
    out: Annotated[
        Path | None,
        typer.Option(help="HTML file, or a folder for report.html (default: FOLDER/report.html)"),
    ] = None,
) -> None:
    """One self-contained HTML report of a result folder (opens offline)."""
    if out is not None and out.is_dir():
        out = out / names.REPORT_HTML
    out_console.print(f"written: {write_report(folder, out)}")
