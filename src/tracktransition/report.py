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

__all__ = ["write_report", "design_drawing"]


def design_drawing(design) -> bytes:
    """PNG of the design along the track: sections, pads, bound layer, aux rail, USP."""
    from .plots.static import _plt
    from .track.layout import resolve_layout

    plt = _plt()
    lay = resolve_layout(design)
    d = lay.in_design
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 4), sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
    x0 = 0.0
    colours = {"BallastedSection": "#c8b48c", "BallastlessSection": "#9aa4ad",
               "SpringSection": "#8fb996"}
    for s in design.sections:
        ax.axvspan(x0, x0 + s.length, 0.0, 0.35, color=colours.get(type(s).__name__, "#ddd"))
        ax.text(x0 + s.length / 2, 0.17, s.name, ha="center", va="center", fontsize=7)
        x0 += s.length
    for i, c in enumerate(design.components):
        y = 0.45 + 0.12 * (i % 4)
        ax.plot([c.start, c.end], [y, y], lw=5, solid_capstyle="butt")
        ax.text(0.5 * (c.start + c.end), y + 0.05, c.name, ha="center", fontsize=7)
    ax.set(ylim=(0, 1), yticks=[], title=design.name)
    ax2.step(lay.x[d], lay.pad_k[d] / 1e6, where="mid")
    ax2.set(xlabel="x [m]", ylabel="pad [kN/mm]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    png = _png(fig)
    plt.close(fig)
    return png


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def study_figures(path: Path) -> list[tuple[bytes, str]]:
    """Figures of a study from its study.nc: histories (settlement growth, gaps, SR
    development against the thresholds, dynamic factor), the minimum length against
    speed beside DIN EN 16432-2, or the dynamic factor per case."""
    import numpy as np
    import xarray as xr

    from .plots.static import _plt

    plt = _plt()
    out = []
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        names = [str(c) for c in ds["case"].values]
        if "history_axle_loads" in ds:
            for var, label in (("history_max_settlement_mm", "largest settlement [mm]"),
                               ("history_max_gap_mm", "largest gap [mm]"),
                               ("history_max_sr_mm", "largest SR value [mm]"),
                               ("history_dynamic_factor_percent", "dynamic factor [%]")):
                fig, ax = plt.subplots(figsize=(9, 4))
                for i, n in enumerate(names):
                    ax.plot(ds["history_axle_loads"].values[i] / 1e6, ds[var].values[i],
                            label=n)
                ax.set(xlabel="axle loads [million]", ylabel=label)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
                fig.tight_layout()
                out.append((_png(fig), label + " against traffic"))
                plt.close(fig)
        if "minimum_length_m" in ds:
            fig, ax = plt.subplots(figsize=(7, 4))
            from .studies.reference import TABLE_6_10_MIN_LENGTH_M

            sp = ds["speed_kmh"].values
            dh = ds["settlement_difference_mm"].values
            ramp = ds["ramp"].values if "ramp" in ds.coords else np.full(sp.shape, "ballast")
            for j, h in enumerate(np.unique(dh)):
                for r, style in (("ballast", "o-"), ("rail", "s:")):
                    m = (dh == h) & (ramp == r)
                    if not m.any():
                        continue
                    o = np.argsort(sp[m])
                    ax.plot(sp[m][o], ds["minimum_length_m"].values[m][o], style,
                            color=f"C{j}", label=f"dH = {h:g} mm, ramp in the {r}")
                ref = sorted((s_, v) for (s_, h_), v in TABLE_6_10_MIN_LENGTH_M.items()
                             if h_ == round(h))
                if ref:
                    ax.plot(*zip(*ref), "x--", color=f"C{j}", alpha=0.6,
                            label=f"dH = {h:g} mm, dissertation (Table 6-10)")
            o = np.argsort(sp)
            ax.plot(sp[o], ds["din_en_16432_2_m"].values[o], "k--", label="DIN EN 16432-2: 0.5 V")
            ax.set(xlabel="speed [km/h]", ylabel="minimum length [m]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            out.append((_png(fig), "minimum transition length (Table 6-10, Fig. 6-43)"))
            plt.close(fig)
        elif "dynamic_factor_percent" in ds and "history_axle_loads" not in ds:
            fig, ax = plt.subplots(figsize=(9, 0.3 * len(names) + 1.5))
            ax.barh(names, ds["dynamic_factor_percent"].values)
            ax.set(xlabel="dynamic factor [%]")
            ax.tick_params(axis="y", labelsize=7)
            fig.tight_layout()
            out.append((_png(fig), "dynamic factor per case"))
            plt.close(fig)
    return out


def _img(data: bytes, caption: str) -> str:
    b = base64.b64encode(data).decode()
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{b}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def _table(rows: list[list[str]], head: list[str]) -> str:
    h = "".join(f"<th>{html.escape(x)}</th>" for x in head)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in r) + "</tr>"
                   for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"


def write_report(folder: Path, out: Path | None = None) -> Path:
    """report.html in ``folder`` (or ``out``) from what the folder holds."""
    from .io.files import InputError, design_from_dict, read_toml

    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: no such folder")
    parts = []
    title = folder.name
    summary = folder / "summary.json"
    study = folder / "summary.csv"
    if summary.exists():
        s = json.loads(summary.read_text())
        title = str(s.get("case", title))
        parts.append("<h2>Key figures</h2>" + _table(
            [[k, "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else v)]
             for k, v in s.items() if not isinstance(v, (dict, list))], ["quantity", "value"]))
    elif study.exists():
        with study.open(newline="") as f:
            rows = list(csv.reader(f))
        if rows:
            parts.append("<h2>Cases</h2>" + _table(rows[1:], rows[0]))
        if (folder / "study.nc").exists():
            parts.append("<h2>Study figures</h2>" + "".join(
                _img(png, cap) for png, cap in study_figures(folder / "study.nc")))
    else:
        raise InputError(f"{folder}: neither summary.json (a run) nor summary.csv (a study)")
    dfile = folder / "design.toml"
    if dfile.exists():
        design = design_from_dict(read_toml(dfile), str(dfile))
        parts.insert(0, "<h2>Design</h2>" + _img(design_drawing(design), "the design along "
                     "the track: sections, components (bars), rail-pad stiffness")
                     + f"<details><summary>design file</summary><pre>"
                       f"{html.escape(dfile.read_text())}</pre></details>")
    figs = sorted(p for p in folder.glob("*.png"))
    if figs:
        parts.append("<h2>Figures</h2>" + "".join(_img(p.read_bytes(), p.stem.replace("_", " "))
                                                  for p in figs))
    cmp_ = folder / "comparison.md"
    if cmp_.exists():
        parts.append("<h2>Beside the dissertation</h2><pre>" + html.escape(cmp_.read_text())
                     + "</pre>")
    from . import __version__

    page = (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
            "</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
            "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
            "font-size:13px}img{max-width:100%}</style></head><body>"
            f"<h1>{html.escape(title)}</h1><p>tracktransition {__version__}, from "
            f"{html.escape(str(folder))}</p>" + "".join(parts) + "</body></html>")
    target = Path(out) if out else folder / "report.html"
    from .io.results import atomic_write_text

    atomic_write_text(target, page)
    return target
