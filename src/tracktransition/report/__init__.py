"""One self-contained HTML report per result folder (a run, a long-term run or a study).

Everything is inlined (figures as base64 PNG, no scripts, no external links), so the
file opens offline in any browser.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import json
from pathlib import Path

from ._atomic import atomic_write_text
from ._version import __version__
from .errors import InputError
from .inputs import design_from_dict, read_toml
from .plots.design import design_figure
from .plots.figure import pyplot
from .plots.study import study_figures

__all__ = ["write_report"]

_STYLE = (
    "body{font-family:sans-serif;max-width:1100px;margin:auto}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
    "font-size:13px}img{max-width:100%}"
)


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    pyplot().close(fig)
    return buf.getvalue()


def _img(data: bytes, caption: str) -> str:
    b = base64.b64encode(data).decode()
    return (
        f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{b}">'
        f"<figcaption>{html.escape(caption)}</figcaption></figure>"
    )


def _table(rows: list[list[str]], head: list[str]) -> str:
    h = "".join(f"<th>{html.escape(x)}</th>" for x in head)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in r) + "</tr>" for r in rows
    )
    return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"


def _key_figures(folder: Path) -> tuple[str, list[str]]:
    """The title and the parts from a run's summary.json or a study's summary.csv."""
    summary, study = folder / "summary.json", folder / "summary.csv"
    if summary.exists():
        try:
            s = json.loads(summary.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError) as exc:
            raise InputError(f"{summary}: not a readable summary ({exc})") from None
        if not isinstance(s, dict):
            raise InputError(f"{summary}: not a readable summary (expected a JSON object)")
        return str(s.get("case", folder.name)), [
            "<h2>Key figures</h2>"
            + _table(
                [
                    [k, "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else v)]
                    for k, v in s.items()
                    if not isinstance(v, (dict, list))
                ],
                ["quantity", "value"],
            )
        ]
    if study.exists():
        try:
            with study.open(newline="", encoding="utf-8") as f:
                rows = list(csv.reader(f))
        except (UnicodeDecodeError, csv.Error) as exc:
            raise InputError(f"{study}: not a readable table ({exc})") from None
        parts = ["<h2>Cases</h2>" + _table(rows[1:], rows[0])] if rows else []
        if rows and "npv" in rows[0]:
            parts.insert(0, _ranking(rows))
        if (folder / "study.nc").exists():
            parts.append(
                "<h2>Study figures</h2>"
                + "".join(_img(_png(fig), cap) for fig, cap in study_figures(folder / "study.nc"))
            )
        return folder.name, parts
    raise InputError(f"{folder}: neither summary.json (a run) nor summary.csv (a study)")


#: Tables of optimisation, sensitivity and uncertainty folders, with their headings.
_SEARCH_TABLES = (
    ("uncertainty.csv", "Traffic to each SR threshold (percentiles over the samples)"),
    ("indices.csv", "Sobol indices (first order S1, total ST, confidence half-widths)"),
    ("trials.csv", "Trials"),
)


def _search_tables(folder: Path) -> list[str]:
    parts = []
    for name, heading in _SEARCH_TABLES:
        f = folder / name
        if f.exists():
            with f.open(newline="", encoding="utf-8") as fh:
                rows = list(csv.reader(fh))
            if rows:
                parts.append(f"<h2>{html.escape(heading)}</h2>" + _table(rows[1:], rows[0]))
    return parts


def _ranking(rows: list[list[str]]) -> str:
    """Lifecycle studies: the cases ranked by the NPV of their life-cycle cost."""
    head = rows[0]
    col = {k: head.index(k) for k in head}
    keys = ["construction_cost", "maintenance_cost_discounted", "npv", "interventions",
            "mean_interval_years"]  # fmt: skip

    def npv(r):
        try:
            return float(r[col["npv"]])
        except ValueError:
            return float("inf")

    ranked = sorted(rows[1:], key=npv)
    name = col.get("case", 0)
    body = [[str(i + 1), r[name], *[r[col[k]] if k in col else "" for k in keys]]
            for i, r in enumerate(ranked)]  # fmt: skip
    head = ["rank", "case", "construction", "maintenance (discounted)", "NPV", "tampings",
            "mean interval [years]"]  # fmt: skip
    return "<h2>Ranking by life-cycle cost</h2>" + _table(body, head)


def _index(folder: Path, runs: list[Path], out: Path | None) -> Path:
    """A folder of runs (reproduce, examples): a report for each and an index page."""
    items = []
    for d in runs:
        page = write_report(d)
        items.append(f'<li><a href="{html.escape(page.relative_to(folder).as_posix())}">'
                     f"{html.escape(d.name)}</a></li>")  # fmt: skip
    text = (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(folder.name)}"
        f"</title><style>{_STYLE}</style></head><body><h1>{html.escape(folder.name)}</h1>"
        f"<p>tracktransition {__version__}: {len(runs)} result folders</p><ul>"
        + "".join(items)
        + "</ul></body></html>"
    )
    target = Path(out) if out else folder / "index.html"
    atomic_write_text(target, text)
    return target


def write_report(folder: Path, out: Path | None = None) -> Path:
    """Write report.html in ``folder`` (or ``out``) from what the folder holds.

    The key figures (summary.json of a run, summary.csv of a study), the design, the
    figures and the comparison with the dissertation, all inlined.

    Parameters
    ----------
    folder : a result folder (a run, a long-term run or a study)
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
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: no such folder")
    if not (folder / "summary.json").exists() and not (folder / "summary.csv").exists():
        runs = sorted(d for d in folder.iterdir() if d.is_dir() and (
            (d / "summary.json").exists() or (d / "summary.csv").exists()))  # fmt: skip
        if runs:
            return _index(folder, runs, out)
    title, parts = _key_figures(folder)
    parts += _search_tables(folder)
    dfile = folder / "design.toml"
    if dfile.exists():
        design = design_from_dict(read_toml(dfile), str(dfile))
        parts.insert(
            0,
            "<h2>Design</h2>"
            + _img(
                _png(design_figure(design)),
                "the design along the track: sections, components (bars), rail-pad stiffness",
            )
            + f"<details><summary>design file</summary><pre>"
            f"{html.escape(dfile.read_text())}</pre></details>",
        )
    figs = sorted(p for p in folder.glob("*.png"))
    if figs:
        parts.append(
            "<h2>Figures</h2>"
            + "".join(_img(p.read_bytes(), p.stem.replace("_", " ")) for p in figs)
        )
    cmp_ = folder / "comparison.md"
    if cmp_.exists():
        parts.append(
            "<h2>Beside the dissertation</h2><pre>" + html.escape(cmp_.read_text()) + "</pre>"
        )
    page = (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
        f"</title><style>{_STYLE}</style></head><body>"
        f"<h1>{html.escape(title)}</h1><p>tracktransition {__version__}, from "
        f"{html.escape(str(folder))}</p>" + "".join(parts) + "</body></html>"
    )
    target = Path(out) if out else folder / "report.html"
    atomic_write_text(target, page)
    return target
