"""One self-contained HTML report per result folder (a run, a long-term run, a study,
a search or a reproduction of the dissertation).

Everything is inlined (figures as base64 PNG, no scripts, no external links), so the
file opens offline in any browser. Key figures carry readable names with units and
are checked against the limits the code knows (SR thresholds of Table 6-3, DIN EN
16432-2); every figure has a caption; wide tables scroll inside their wrapper.
"""

from __future__ import annotations

import csv
import html
import json
from pathlib import Path

from .._atomic import atomic_write_text
from .._version import __version__
from ..errors import InputError
from ..inputs import design_from_dict, read_toml
from ..io import names
from ..plots.captions import CAPTIONS, DESIGN_CAPTION, caption
from .assumptions import assumptions, provenance_details
from .keyfigures import checked_table, key_figures
from .markup import figure, page, png

__all__ = ["write_report"]

#: What a folder holds, by a file only that kind writes (the first found names it).
_KINDS = (
    (names.COMPARISON_JSON, "a study of the dissertation, reproduced"),
    (names.LIFECYCLE_NC, "a service life with maintenance"),
    (names.LONGTERM_NC, "a long-term run (Modules I-IV)"),
    (names.PASS_NC, "one train run (Module II)"),
    (names.STATIC_CSV, "a static analysis (Module I)"),
    (names.CALIBRATED_CSV, "a calibration of the subgrade (§3.4)"),
    (names.RECEPTANCE_CSV, "a rail receptance"),
    (names.TRIALS_CSV, "an optimisation"),
    (names.INDICES_CSV, "a sensitivity analysis"),
    (names.UNCERTAINTY_CSV, "an uncertainty analysis"),
    (names.SUMMARY_CSV, "a study"),
)
#: Tables of optimisation, sensitivity, uncertainty and minimum-length folders.
_TABLES = (
    (names.UNCERTAINTY_CSV, "Traffic to each SR threshold (percentiles over the samples)"),
    (names.INDICES_CSV, "Sobol indices (first order S1, total ST, confidence half-widths)"),
    (names.TRIALS_CSV, "Trials"),
    (
        names.MINIMUM_LENGTH_CSV,
        "Minimum length against speed, beside Table 6-10 and DIN EN 16432-2",
    ),
)


def _read_csv(path: Path) -> list[list[str]]:
    try:
        with path.open(newline="", encoding="utf-8") as f:
            return [r for r in csv.reader(f) if r]
    except (UnicodeDecodeError, csv.Error) as exc:
        raise InputError(f"{path}: not a readable table ({exc})") from None


def _read_summary(path: Path) -> dict:
    try:
        s = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a readable summary ({exc})") from None
    if not isinstance(s, dict):
        raise InputError(f"{path}: not a readable summary (expected a JSON object)")
    return s


def _tables(folder: Path) -> list[str]:
    from .search import readable_indices, variable_names

    parts = []
    for name, heading in _TABLES:
        f = folder / name
        rows = _read_csv(f) if f.exists() else []
        if name == names.INDICES_CSV:
            rows = readable_indices(rows)
        if rows:
            t, note = checked_table(
                rows, variable_names(folder) if name == names.TRIALS_CSV else None
            )
            parts.append(f"<h2>{html.escape(heading)}</h2>" + t + note)
    return parts


def _design(folder: Path) -> str:
    dfile = folder / names.DESIGN_TOML
    if not dfile.exists():
        return ""
    from ..plots.design import design_figure

    design = design_from_dict(read_toml(dfile), str(dfile))
    return (
        "<h2>Design</h2>"
        + figure(png(design_figure(design)), DESIGN_CAPTION)
        + "<details><summary>design file</summary><pre>"
        + html.escape(dfile.read_text(encoding="utf-8"))
        + "</pre></details>"
    )


def _figures(folder: Path) -> str:
    """The folder's PNG files, those the plots write in their order, then the others."""
    order = {name: i for i, name in enumerate(CAPTIONS)}
    figs = sorted(folder.glob("*.png"), key=lambda p: (order.get(p.name, len(order)), p.name))
    if not figs:
        return ""
    return "<h2>Figures</h2>" + "".join(figure(p.read_bytes(), caption(p.name)) for p in figs)


def _index(folder: Path, runs: list[Path], out: Path | None) -> Path:
    """A folder of runs (reproduce, examples): a report for each and an index page."""
    items = []
    for d in runs:
        target = write_report(d)
        items.append(f'<li><a href="{html.escape(target.relative_to(folder).as_posix())}">'
                     f"{html.escape(d.name)}</a> ({html.escape(_kind(d))})</li>")  # fmt: skip
    lead = f"tracktransition {__version__}: {len(runs)} result folders"
    text = page(folder.name, lead, "<ul>" + "".join(items) + "</ul>")
    target = Path(out) if out else folder / names.INDEX_HTML
    atomic_write_text(target, text)
    return target


def _kind(folder: Path) -> str:
    return next((k for f, k in _KINDS if (folder / f).exists()), "a run")


def _is_result(d: Path) -> bool:
    return (d / names.SUMMARY_JSON).exists() or (d / names.SUMMARY_CSV).exists()


def write_report(folder: Path, out: Path | None = None) -> Path:
    """Write report.html in ``folder`` (or ``out``) from what the folder holds.

    The key figures (summary.json of a run, summary.csv of a study) with readable
    names and units and their checks against the SR thresholds and DIN EN 16432-2,
    the comparison with the dissertation as a table, the design, and the figures with
    captions, all inlined.

    Parameters
    ----------
    folder : a result folder (a run, a long-term run, a study, a search, a
        reproduction)
    out : the HTML file; None: ``folder/report.html``

    Returns
    -------
    path : the file written

    A folder that holds result folders (``reproduce``'s, say) gets a report in each and
    an index page (``index.html``) linking them.

    Raises
    ------
    InputError
        For a missing folder, or one with neither summary.json nor summary.csv nor
        result folders.
    """
    # the pages of every kind of folder, imported here: a command that writes no report
    # does not pay for them
    from ..studies.line import RANKINGS
    from .comparison import comparison_html
    from .lifecycle import COST_ENTRIES, cost_tables
    from .line import write_line_report
    from .search import search_summary, sensitivity_warnings, variable_names, warnings_html
    from .study import study_sections

    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: no such folder")
    if (folder / names.LINE_CSV).is_file() and (folder / names.SUMMARY_JSON).is_file():
        s = _read_summary(folder / names.SUMMARY_JSON)  # a line run: its own pages
        by = str(s["rank_by"]) if s.get("rank_by") in RANKINGS else "tamping"
        records, horizon = list(s.get("records") or []), str(s.get("horizon"))
        return write_line_report(folder, records, horizon, by, out)
    if not _is_result(folder):
        runs = sorted(d for d in folder.iterdir() if d.is_dir() and _is_result(d))
        if runs:
            return _index(folder, runs, out)
        raise InputError(f"{folder}: neither summary.json (a run) nor summary.csv (a study)")
    title, parts, end = folder.name, [], ""
    if (folder / names.SUMMARY_JSON).exists():
        s = _read_summary(folder / names.SUMMARY_JSON)
        title = str(s.get("case") or s.get("design") or folder.name)
        shown = {k: v for k, v in s.items() if k != "provenance" and k not in COST_ENTRIES}
        if (folder / names.INDICES_CSV).exists():
            parts.append(
                warnings_html(sensitivity_warnings(s, _read_csv(folder / names.INDICES_CSV)))
            )
        shown = search_summary(shown, variable_names(folder))
        parts += [assumptions(s), key_figures(shown), cost_tables(s)]
        end = provenance_details(s)
    else:
        parts += study_sections(folder, _read_csv(folder / names.SUMMARY_CSV))
    parts += _tables(folder)
    parts += [comparison_html(folder), _design(folder), _figures(folder), end]
    kind = _kind(folder)
    lead = (f"{html.escape(kind[:1].upper() + kind[1:])}; tracktransition {__version__}, from "
            f"{html.escape(str(folder))}")  # fmt: skip
    target = Path(out) if out else folder / names.REPORT_HTML
    atomic_write_text(target, page(title, lead, "".join(parts)))
    return target
