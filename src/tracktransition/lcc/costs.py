"""The cost of a design over its life: construction, tamping, discounting.

A cost file (TOML) holds the user's prices, each a number, a currency and, where it
is a rate, the unit it is per::

    currency = "EUR"
    discount_rate = "3 %"            # real, per year

    [construction]                   # by component type, per metre or per sleeper
    auxiliary_rail = "180 EUR/m"
    under_sleeper_pad = "25 EUR/sleeper"
    rail_pads = [{ max_stiffness = "30 kN/mm", cost = "40 EUR/seat" }, { cost = "12 EUR/seat" }]

    [tamping]                        # per tamping event
    fixed = "12000 EUR"
    per_metre = "15 EUR/m"
    possession_hours = "6 h"
    possession_hour = "2500 EUR/h"
    speed_restriction = "3000 EUR"

Per-metre prices are per metre of track (both rails), per-sleeper prices per sleeper
in the component's range, rail-pad prices per rail seat (two per sleeper: the model
is one rail of a symmetric track). The first ``rail_pads`` entry whose
``max_stiffness`` is at least the pad's stiffness prices it (an entry without one
prices every pad). Construction is paid at year 0; a tamping at year t is discounted
by (1 + r)^-t.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import catalog
from ..errors import InputError
from ..inputs import read_toml
from ..model.design import COMPONENTS, Design
from ..track.layout import resolve_layout
from ..units import to_si, unit_problem

__all__ = ["CostModel", "Price", "CostBreakdown", "load_costs", "construction_cost", "life_cost"]

_MONEY = re.compile(
    r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([A-Z]{3})\s*(?:/\s*(\S.*?))?\s*$"
)
_COUNTS = {"sleeper": "sleeper", "sleepers": "sleeper", "seat": "seat", "seats": "seat",
           "rail seat": "seat", "event": "event"}  # fmt: skip


@dataclass(frozen=True)
class Price:
    """A price: an amount of the currency per unit (None: a lump sum).

    Attributes
    ----------
    amount : the amount [currency] (per SI unit of ``per`` where it is a quantity)
    per : "m", "s", "sleeper", "seat", or None for a lump sum
    """

    amount: float
    per: str | None = None


def _price(value, field_: str, currency: str, per: tuple[str | None, ...]) -> Price:
    """Read '250 EUR/m' as a Price, checking the currency and what it is per."""
    if not isinstance(value, str):
        raise InputError(f"{field_}: expected a price such as '100 {currency}', got {value!r}")
    m = _MONEY.match(value)
    if not m:
        raise InputError(
            f"{field_}: cannot read {value!r} as a price (a number, the currency "
            f"{currency} and, for a rate, '/unit': '180 {currency}/m')"
        )
    amount, cur, unit = float(m.group(1)), m.group(2), m.group(3)
    if cur != currency:
        raise InputError(f"{field_}: the price is in {cur}, the file's currency is {currency}")
    if not (math.isfinite(amount) and amount >= 0):
        raise InputError(f"{field_}: a price must be finite and >= 0 (got {amount})")
    if unit is None:
        if None not in per:
            raise InputError(f"{field_}: give the price per {' or '.join(map(str, per))}")
        return Price(amount)
    if unit.strip() in _COUNTS and _COUNTS[unit.strip()] in per:
        return Price(amount, _COUNTS[unit.strip()])
    for si, dim in (("m", "m"), ("s", "s")):
        if dim in per and unit_problem(unit, si):
            raise InputError(
                f"{field_}: {unit_problem(unit, si)}; write a price per {dim} "
                f"such as '180 {currency}/{dim}'"
            )
        if dim in per:
            try:
                return Price(amount / to_si(f"1 {unit}", si), dim)
            except ValueError:
                pass
    raise InputError(f"{field_}: a price per {unit!r}; expected per {' or '.join(map(str, per))}")


@dataclass(frozen=True)
class CostModel:
    """Prices of construction and maintenance, and the discount rate.

    Attributes
    ----------
    currency : ISO 4217 code of every price, e.g. "EUR"
    discount_rate : real discount rate per year [-] (> -1)
    construction : price by component type (per "m" or per "sleeper")
    rail_pads : (max_stiffness [N/m] or inf, price per rail seat), in order
    tamping_fixed : per tamping event (mobilisation) [currency]
    tamping_per_metre : per metre tamped [currency/m]
    possession_hours : track possession per tamping [s]
    possession_hour : cost of a possession hour [currency/s]
    speed_restriction : per tamping event [currency]
    source : the file it was read from
    """

    currency: str
    discount_rate: float
    construction: dict = field(default_factory=dict)
    rail_pads: tuple = ()
    tamping_fixed: float = 0.0
    tamping_per_metre: float = 0.0
    possession_hours: float = 0.0
    possession_hour: float = 0.0
    speed_restriction: float = 0.0
    source: str = ""

    def tamping_cost(self, length: float) -> dict:
        """The cost items of one tamping of ``length`` metres of track [currency].

        Parameters
        ----------
        length : tamped length [m]
        """
        return {
            "tamping (fixed)": self.tamping_fixed,
            "tamping (per metre)": self.tamping_per_metre * length,
            "possession": self.possession_hours * self.possession_hour,
            "speed restriction": self.speed_restriction,
        }


def _rate(value, field_: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(f"{field_}: expected a rate such as '3 %' or 0.03, got {value!r}")
    if isinstance(value, str):
        v = value.strip()
        try:
            r = float(v[:-1]) / 100 if v.endswith("%") else float(v)
        except ValueError:
            raise InputError(f"{field_}: cannot read {value!r} as a rate ('3 %')") from None
    else:
        r = float(value)
    if not math.isfinite(r) or r <= -1:
        raise InputError(f"{field_}: must be finite and above -100 % (got {value!r})")
    return r


def _table(data: dict, key: str) -> dict:
    """The table ``key`` of a cost file ({} if it is not there)."""
    value = data.get(key, {})
    if not isinstance(value, dict):
        what = "a list" if isinstance(value, list) else repr(value)[:40]
        raise InputError(f"{key}: expected a table ([{key}] with one price per item), not {what}")
    return value


def load_costs(data: dict, source: str = "") -> CostModel:
    """A cost model from the contents of a cost file.

    Parameters
    ----------
    data : the parsed TOML
    source : the file's name, for messages

    Raises
    ------
    InputError
        Naming the field: a missing currency, an unknown item, a price in another
        currency or per the wrong unit, a discount rate at or below -100 %.
    """
    known = {"currency", "discount_rate", "construction", "tamping", "name", "description"}
    for k in data:
        if k not in known:
            raise InputError(f"{k}: unknown cost item; known: {', '.join(sorted(known))}")
    cur = data.get("currency")
    if not (isinstance(cur, str) and re.fullmatch(r"[A-Z]{3}", cur)):
        raise InputError("currency: give the currency of the prices as an ISO code ('EUR')")
    rate = _rate(data.get("discount_rate", 0.0), "discount_rate")
    constr, pads = {}, []
    for k, v in _table(data, "construction").items():
        if k == "rail_pads":
            pads = _pads(v, cur)
            continue
        if k not in COMPONENTS.names():
            raise InputError(
                f"construction.{k}: unknown cost item; known: rail_pads, "
                + ", ".join(COMPONENTS.names())
            )
        constr[k] = _price(v, f"construction.{k}", cur, ("m", "sleeper"))
    tamp = _table(data, "tamping")
    items = {"fixed": (None, "event"), "per_metre": ("m",), "possession_hour": ("s",),
             "speed_restriction": (None, "event")}  # fmt: skip
    got = {}
    for k, v in tamp.items():
        if k == "possession_hours":
            try:
                got[k] = to_si(v, "s", bare="refused")  # '6 h', never 6 seconds
            except ValueError as exc:
                raise InputError(f"tamping.possession_hours: {exc}") from None
            if not (math.isfinite(got[k]) and got[k] >= 0):
                raise InputError("tamping.possession_hours: must be finite and >= 0")
        elif k in items:
            got[k] = _price(v, f"tamping.{k}", cur, items[k]).amount
        else:
            raise InputError(
                f"tamping.{k}: unknown cost item; known: possession_hours, {', '.join(items)}"
            )
    return CostModel(
        currency=cur, discount_rate=rate, construction=constr, rail_pads=tuple(pads),
        tamping_fixed=got.get("fixed", 0.0), tamping_per_metre=got.get("per_metre", 0.0),
        possession_hours=got.get("possession_hours", 0.0),
        possession_hour=got.get("possession_hour", 0.0),
        speed_restriction=got.get("speed_restriction", 0.0), source=source,
    )  # fmt: skip


def _pads(value, currency: str) -> list:
    if not isinstance(value, list):
        raise InputError("construction.rail_pads: expected a list of {max_stiffness, cost}")
    out = []
    for i, e in enumerate(value):
        where = f"construction.rail_pads[{i}]"
        if not isinstance(e, dict) or "cost" not in e or set(e) - {"cost", "max_stiffness"}:
            raise InputError(f"{where}: expected {{max_stiffness = '30 kN/mm', cost = '...'}}")
        try:
            kmax = (
                to_si(e["max_stiffness"], "N/m", bare="refused")
                if "max_stiffness" in e
                else math.inf
            )
        except ValueError as exc:
            raise InputError(f"{where}.max_stiffness: {exc}") from None
        out.append((kmax, _price(e["cost"], f"{where}.cost", currency, ("seat",)).amount))
    return out


def read_costs(path: str | Path) -> CostModel:
    """A cost model from a TOML file or a catalogue name (``example``).

    Parameters
    ----------
    path : a .toml file, or the name of a shipped cost file
    """
    p = Path(path)
    try:
        is_file = p.suffix == ".toml" or p.exists()
        data = read_toml(p) if is_file else catalog.read("costs", str(path))
    except KeyError as exc:
        raise InputError(str(exc.args[0])) from None
    return load_costs(data, str(path))


def construction_cost(design: Design, costs: CostModel) -> dict:
    """Construction cost of a design by item [currency].

    Parameters
    ----------
    design : the design
    costs : the prices

    Returns
    -------
    items : item name to cost (components by their name, rail pads by stiffness)
    """
    lay = resolve_layout(design)
    d = lay.in_design
    x0, x1 = lay.x[d].min(), lay.x[d].max()
    out: dict[str, float] = {}
    for c in design.components:
        price = costs.construction.get(c.type)
        if price is None:
            continue
        if price.per == "m":
            qty = max(0.0, min(c.end, x1) - max(c.start, x0))
        else:
            qty = float(np.count_nonzero(d & (lay.x > c.start) & (lay.x <= c.end)))
        out[f"{c.name} ({c.type})"] = out.get(f"{c.name} ({c.type})", 0.0) + price.amount * qty
    for k in lay.pad_k[d]:
        for kmax, price in costs.rail_pads:
            if k <= kmax * (1 + 1e-9):
                label = "rail pads" if math.isinf(kmax) else f"rail pads <= {kmax / 1e6:g} kN/mm"
                out[label] = out.get(label, 0.0) + 2 * price  # two rail seats per sleeper
                break
    return out


@dataclass(frozen=True)
class CostBreakdown:
    """Life-cycle cost of one run.

    Attributes
    ----------
    currency : of every amount
    construction : by item (year 0) [currency]
    maintenance : discounted, by item [currency]
    by_year : discounted cost of each year of the life (construction in year 0) [currency]
    undiscounted_by_year : the same, undiscounted [currency]
    npv : construction plus discounted maintenance [currency]
    """

    currency: str
    construction: dict
    maintenance: dict
    by_year: np.ndarray
    undiscounted_by_year: np.ndarray
    npv: float


def life_cost(construction: dict, events_years: list[tuple[float, float]], costs: CostModel,
              years: float) -> CostBreakdown:  # fmt: skip
    """Discounted life-cycle cost from the construction and the tamping events.

    Parameters
    ----------
    construction : construction cost by item [currency]
    events_years : (year, tamped length [m]) of each tamping
    costs : the prices and the discount rate
    years : the service life [years]
    """
    n_years = max(1, math.ceil(years - 1e-9))
    by_year = np.zeros(n_years)
    plain = np.zeros(n_years)
    total_c = float(sum(construction.values()))
    by_year[0] += total_c
    plain[0] += total_c
    maint: dict[str, float] = {}
    for t, length in events_years:
        disc = (1.0 + costs.discount_rate) ** (-t)
        i = min(n_years - 1, int(t))
        for k, v in costs.tamping_cost(length).items():
            maint[k] = maint.get(k, 0.0) + v * disc
            by_year[i] += v * disc
            plain[i] += v
    return CostBreakdown(costs.currency, construction, maint, by_year, plain,
                         total_c + sum(maint.values()))  # fmt: skip
