"""The costs of a service life as tables: construction and discounted maintenance by
item, and the discounted cost of each year with the running total (construction in
year 0), every amount in whole units of the run's currency."""

from __future__ import annotations

import html

from .keyfigures import money
from .markup import Cell, table

__all__ = ["COST_ENTRIES", "cost_tables"]

#: The entries of a life-cycle summary that :func:`cost_tables` shows.
COST_ENTRIES = ("construction_items", "maintenance_items_discounted", "cost_by_year_discounted")


def _items(title: str, items: dict, currency: str) -> str:
    rows = [[k, Cell(money(v), "num")] for k, v in items.items()]
    rows.append([Cell("total"), Cell(money(sum(items.values())), "num")])
    return f"<h3>{html.escape(title)}</h3>" + table(rows, ["Item", f"Cost [{currency}]"])


def _years(by_year: list[float], currency: str) -> str:
    rows, total = [], 0.0
    for year, v in enumerate(by_year):
        total += v
        rows.append([str(year), Cell(money(v), "num"), Cell(money(total), "num")])
    head = ["Year", f"Discounted cost [{currency}]", f"Cumulative [{currency}]"]
    return (
        "<h3>Cost by year</h3>"
        + '<p class="note">Year 0 holds the construction and the tampings of the first'
        " year; year i the tampings from i to i + 1 years, discounted to year 0.</p>"
        + table(rows, head)
    )


def cost_tables(s: dict) -> str:
    """The cost tables of a life-cycle summary ("" when it has no costs).

    Parameters
    ----------
    s : the summary (as summary.json holds it)
    """
    cur = str(s.get("currency") or "")
    parts = []
    if s.get("construction_items"):
        parts.append(_items("Construction, by item", s["construction_items"], cur))
    if s.get("maintenance_items_discounted"):
        parts.append(
            _items("Maintenance, discounted, by item", s["maintenance_items_discounted"], cur)
        )
    if s.get("cost_by_year_discounted"):
        parts.append(_years(s["cost_by_year_discounted"], cur))
    return "<h2>Costs</h2>" + "".join(parts) if parts else ""
