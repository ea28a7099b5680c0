"""The HTML pieces of a report: the page, tables that scroll, figures with captions.

Everything is inlined (figures as base64 PNG, no scripts, no external links), so a
page opens offline in any browser.
"""

from __future__ import annotations

import base64
import html
import io

from ..plots.figure import lay_out, pyplot

__all__ = ["STYLE", "Cell", "png", "figure", "table", "verdict", "page"]

STYLE = (
    "body{font-family:sans-serif;max-width:1100px;margin:auto;padding:0 12px;color:#222}"
    "h2{border-bottom:1px solid #ddd;padding-bottom:2px;margin-top:1.6em}"
    ".scroll{overflow-x:auto;max-width:100%;margin:0.5em 0}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
    "font-size:13px;vertical-align:top}td{white-space:nowrap}"
    "th{background:#f3f3f3;text-align:left;min-width:5em}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}"
    "td.wrap{white-space:normal;min-width:24em;max-width:60em}"
    "td.pass{background:#dff3df;color:#14501a;font-weight:bold}"
    "td.fail{background:#f8dcdc;color:#7a1010;font-weight:bold}"
    "figure{margin:1.2em 0}img{max-width:100%;height:auto}"
    "figcaption{font-size:13px;color:#444;max-width:900px}"
    "pre{overflow-x:auto;background:#f7f7f7;padding:6px}p.note{font-size:13px;color:#444}"
    "div.warn{background:#fff4d6;border-left:4px solid #e0a000;padding:4px 12px;margin:1em 0}"
)


class Cell(str):
    """Table cell text with a CSS class (``pass``, ``fail``, ``num``)."""

    css: str = ""

    def __new__(cls, text: str, css: str = ""):
        obj = super().__new__(cls, text)
        obj.css = css
        return obj


def verdict(ok: bool | None) -> Cell:
    """The pass/fail cell of a check ("-" where it cannot be judged).

    Parameters
    ----------
    ok : whether the check is met; None: not known
    """
    if ok is None:
        return Cell("-")
    return Cell("pass", "pass") if ok else Cell("fail", "fail")


def png(fig) -> bytes:
    """The figure as PNG bytes, laid out as :func:`~tracktransition.plots.figure.save`
    lays it out; the figure is closed.

    Parameters
    ----------
    fig : a matplotlib figure
    """
    lay_out(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    pyplot().close(fig)
    return buf.getvalue()


def figure(data: bytes, caption: str) -> str:
    """An inlined PNG with its caption.

    Parameters
    ----------
    data : the PNG bytes
    caption : what the figure shows
    """
    b = base64.b64encode(data).decode()
    c = html.escape(caption)
    return (
        f'<figure><img alt="{c}" src="data:image/png;base64,{b}">'
        f"<figcaption>{c}</figcaption></figure>"
    )


def _td(x) -> str:
    css = getattr(x, "css", "")
    if not css and isinstance(x, str):
        try:
            float(x.replace(",", ""))
            css = "num"
        except ValueError:
            pass
    attr = f' class="{css}"' if css else ""
    return f"<td{attr}>{html.escape(str(x))}</td>"


def table(rows: list[list], head: list[str]) -> str:
    """A table in a wrapper that scrolls sideways when the table is wider than the page.

    Parameters
    ----------
    rows : the cells (strings or :class:`Cell`), one list per row
    head : the column headers
    """
    h = "".join(f"<th>{html.escape(x)}</th>" for x in head)
    body = "".join("<tr>" + "".join(_td(x) for x in r) + "</tr>" for r in rows)
    return (
        f'<div class="scroll"><table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table></div>'
    )


def page(title: str, lead: str, body: str) -> str:
    """The whole HTML document.

    Parameters
    ----------
    title : the page's title and heading
    lead : the line below the heading (HTML)
    body : the sections (HTML)
    """
    t = html.escape(title)
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{t}</title>"
        f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<style>{STYLE}</style></head><body><h1>{t}</h1><p>{lead}</p>{body}</body></html>"
    )
