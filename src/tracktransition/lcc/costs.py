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

The file is validated by typed specs (pydantic dataclasses: :class:`TampingPrices`,
:class:`RailPadPrice`, the ``[construction]`` table one field per component type), so a
bad file is refused as a design file is: ``invalid input in FILE:`` then one line per
problem naming the field, an unknown key with the closest field. A duration or a
stiffness carries its unit (a bare number is refused, as in every file).
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field
from dataclasses import field as dc_field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import BeforeValidator, Field
from pydantic.dataclasses import dataclass as pydantic_dataclass

from .. import catalog
from ..errors import InputError
from ..inputs import read_toml, validate_or_refuse
from ..model.design import COMPONENTS, CONFIG, Design
from ..track.layout import resolve_layout
from ..units import FROM_FILE, Quantity, to_si, unit_problem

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


def _price(value, currency: str | None, per: tuple[str | None, ...]) -> Price:
    """Read '250 EUR/m' as a Price, checking the currency and what it is per.

    Raises
    ------
    ValueError
        The problem, without the field (the validation error names it).
    """
    cur_ = currency or "EUR"
    if not isinstance(value, str):
        raise ValueError(f"expected a price such as '100 {cur_}', not {value!r}")
    m = _MONEY.match(value)
    if not m:
        raise ValueError(
            f"cannot read {value!r} as a price (a number, the currency "
            f"{cur_} and, for a rate, '/unit': '180 {cur_}/m')"
        )
    amount, cur, unit = float(m.group(1)), m.group(2), m.group(3)
    if currency is not None and cur != currency:
        raise ValueError(f"the price is in {cur}, the file's currency is {currency}")
    if not (math.isfinite(amount) and amount >= 0):
        raise ValueError(f"a price must be finite and >= 0 (got {amount})")
    if unit is None:
        if None not in per:
            raise ValueError(f"give the price per {' or '.join(map(str, per))}")
        return Price(amount)
    if unit.strip() in _COUNTS and _COUNTS[unit.strip()] in per:
        return Price(amount, _COUNTS[unit.strip()])
    for si, dim in (("m", "m"), ("s", "s")):
        if dim in per and unit_problem(unit, si):
            raise ValueError(
                f"{unit_problem(unit, si)}; write a price per {dim} such as '180 {cur_}/{dim}'"
            )
        if dim in per:
            try:
                return Price(amount / to_si(f"1 {unit}", si), dim)
            except ValueError:
                pass
    raise ValueError(f"a price per {unit!r}; expected per {' or '.join(map(str, per))}")


def _priced(*per: str | None) -> Any:
    """Annotation of a price field per one of ``per`` (None: a lump sum)."""
    return Annotated[
        Price,
        BeforeValidator(
            lambda v, info: (
                v if isinstance(v, Price) else _price(v, (info.context or {}).get("currency"), per)
            )
        ),
    ]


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


def _rate(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"expected a rate such as '3 %' or 0.03, not {value!r}")
    if isinstance(value, str):
        v = value.strip()
        try:
            r = float(v[:-1]) / 100 if v.endswith("%") else float(v)
        except ValueError:
            raise ValueError(f"cannot read {value!r} as a rate ('3 %')") from None
    else:
        r = float(value)
    if not math.isfinite(r) or r <= -1:
        raise ValueError(f"must be finite and above -100 % (got {value!r})")
    return r


if TYPE_CHECKING:  # a type checker reads no call as a type: to it, these are floats
    _Hours = float
    _MaxStiffness = float
    _Rate = float
    _ByMetreOrSleeper = Price
    _BySeat = Price
    _ByMetre = Price
    _ByHour = Price
    _LumpSum = Price
else:
    _Hours = Annotated[Quantity("s", "h"), Field(ge=0)]
    _MaxStiffness = Annotated[Quantity("N/m", "kN/mm"), Field(gt=0)]
    _Rate = Annotated[float, BeforeValidator(_rate)]
    _ByMetreOrSleeper = _priced("m", "sleeper")
    _BySeat = _priced("seat")
    _ByMetre = _priced("m")
    _ByHour = _priced("s")
    _LumpSum = _priced(None, "event")


@pydantic_dataclass(frozen=True, config=CONFIG)
class RailPadPrice:
    """An entry of ``rail_pads``: the price per rail seat of pads up to a stiffness."""

    cost: _BySeat
    max_stiffness: _MaxStiffness = math.inf


@pydantic_dataclass(frozen=True, config=CONFIG)
class TampingPrices:
    """The ``[tamping]`` table: the prices of one tamping event."""

    fixed: _LumpSum = Price(0.0)
    per_metre: _ByMetre = Price(0.0, "m")
    possession_hours: _Hours = 0.0
    possession_hour: _ByHour = Price(0.0, "s")
    speed_restriction: _LumpSum = Price(0.0)


def _spec(name: str, doc: str, fields: list[tuple[str, Any, Any]]) -> type:
    """A frozen pydantic dataclass of ``fields`` (name, annotation, default)."""
    ns: dict[str, Any] = {"__module__": __name__, "__doc__": doc, "__qualname__": name}
    ns["__annotations__"] = {n: tp for n, tp, _ in fields}
    ns.update({n: d for n, _, d in fields if d is not _REQUIRED})
    return pydantic_dataclass(type(name, (), ns), frozen=True, config=CONFIG)


_REQUIRED = object()


@functools.cache
def _cost_file(names: tuple[str, ...]) -> type:
    """The spec of a cost file, its ``[construction]`` one price per component type."""
    construction = _spec(
        "ConstructionPrices",
        "The ``[construction]`` table: a price per component type, and the rail pads'.",
        [("rail_pads", list[RailPadPrice], dc_field(default_factory=list))]
        + [(n, _ByMetreOrSleeper | None, None) for n in names],
    )
    return _spec(
        "CostFile",
        "A cost file: the currency, the discount rate, construction and tamping prices.",
        [("currency", Annotated[str, Field(pattern=r"^[A-Z]{3}$")], _REQUIRED),
         ("discount_rate", _Rate, 0.0),
         ("construction", construction, dc_field(default_factory=construction)),
         ("tamping", TampingPrices, dc_field(default_factory=TampingPrices)),
         ("name", Annotated[str, Field(max_length=200)], ""),
         ("description", Annotated[str, Field(max_length=2000)], "")],
    )  # fmt: skip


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
    spec = _cost_file(tuple(COMPONENTS.names()))
    origin = source or "cost file"
    if not isinstance(data, dict):
        raise InputError(f"{origin}: expected a table of prices")
    cur = data.get("currency")
    context = {**FROM_FILE, "currency": cur if isinstance(cur, str) else None}
    f = validate_or_refuse(spec, data, origin, context=context)
    c, t = f.construction, f.tamping
    written = [n for n in data.get("construction", {}) if n != "rail_pads"]  # in the file's order
    constr = {n: getattr(c, n) for n in written if getattr(c, n) is not None}
    return CostModel(
        currency=f.currency, discount_rate=f.discount_rate, construction=constr,
        rail_pads=tuple((p.max_stiffness, p.cost.amount) for p in c.rail_pads),
        tamping_fixed=t.fixed.amount, tamping_per_metre=t.per_metre.amount,
        possession_hours=t.possession_hours, possession_hour=t.possession_hour.amount,
        speed_restriction=t.speed_restriction.amount, source=source,
    )  # fmt: skip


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
