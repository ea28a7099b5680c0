"""The dissertation's published numbers that our studies are compared against.

The numbers are TOML data files of the catalogue, kind ``"reference"``
(``tracktransition/catalog/reference/``); this module only reads them into the
Python shapes below, it computes nothing. Every number is copied from the text of
the dissertation "Evaluation of the short-term and long-term behaviour of
vehicle-track-system at track transitions based on numerical simulations"
(TU München, 2022); a source "l. N" is line N of the dissertation's text as
distributed with the project's specification. Its figures are lost, so a value that
only a figure showed is left out and the place is marked in a comment of the data
file; those comments also say where a number is only implied by the text.

Files
-----
short-term
    Chapter 5 (§5.3, §5.4, §5.6): STATIC_WHEEL_LOAD_KN, SHORT_TERM(_SOURCES),
    NO_INTERVENTION_DYNAMIC_FACTOR_PERCENT, LIU_2015_DYNAMIC_FACTOR_PERCENT,
    STANDARD_STATIC_5_3.
table-6-3
    TABLE_6_3_SR_THRESHOLDS_MM.
scenarios
    §6.5.1: TABLE_6_4_SCENARIO_PADS, TABLE_6_5_SCENARIO_STATIC, SCENARIO_SR_LIM_MM,
    SCENARIOS(_SOURCES).
table-6-6
    TABLE_6_6_STATIC_DEFLECTION_MM.
long-term
    Chapter 6: TABLE_6_9_WRC_STATISTICS, TABLE_6_11, TABLE_6_12, LONG_TERM(_SOURCES),
    LONG_TERM_TEXT_VARIANTS, LONG_TERM_NOT_GIVEN.
minimum-length
    §6.8, §7: MIN_LENGTH_DYNAMIC_FACTOR_LIMIT, TABLE_6_10_MIN_LENGTH_M,
    TABLE_7_1_MIN_LENGTH_M, TRANSITION_LENGTH_STUDY.
ranking
    RANKING.

Conventions, matching the key figures of our summaries
(``tracktransition.studies.runner.SUMMARY_COLUMNS``):

* cases are ``(vehicle, speed_kmh, direction, design)`` for chapter 5 and
  ``(design, direction)`` for chapter 6; ``direction`` is the start side,
  ``"S"`` = from the ballastless track to the ballasted track, ``"B"`` = from the
  ballasted track to the ballastless track (Table 5-1, l. 887-890);
* ``dynamic_factor_percent``: maximum wheel-rail contact (WRC) force above the
  static wheel load [%] ("2.6 %" = 2.6 % above 95.6 kN);
  ``dynamic_loss_factor_percent``: minimum WRC force below it [%];
* ``cv_percent``: coefficient of variation of the WRC force [%] (Table 6-9,
  l. 1510-1518, defines it as standard deviation / mean and prints it in %;
  Tables 6-11/6-12 print it without a unit, and their 'L123_U2' value 1.22 is
  Table 6-9's 1.22 %, so those are percent too);
* ``max_wrc_force_kN`` / ``min_wrc_force_kN`` [kN], ``max_sr_mm``,
  ``max_gap_mm`` and ``max_settlement_mm`` [mm];
* the static wheel load of the passenger power car is 95.6 kN (l. 881, 1032).

Each keyed table has a twin ``*_SOURCES`` mapping the same keys to, per
quantity, where the value was read (in the files, each such quantity is written
``{ value = ..., source = "..." }``).
"""

from __future__ import annotations

from typing import Any

from .. import catalog

__all__ = [
    "STATIC_WHEEL_LOAD_KN",
    "SHORT_TERM",
    "SHORT_TERM_SOURCES",
    "NO_INTERVENTION_DYNAMIC_FACTOR_PERCENT",
    "LIU_2015_DYNAMIC_FACTOR_PERCENT",
    "STANDARD_STATIC_5_3",
    "TABLE_6_3_SR_THRESHOLDS_MM",
    "TABLE_6_4_SCENARIO_PADS",
    "TABLE_6_5_SCENARIO_STATIC",
    "SCENARIO_SR_LIM_MM",
    "SCENARIOS",
    "SCENARIOS_SOURCES",
    "TABLE_6_6_STATIC_DEFLECTION_MM",
    "TABLE_6_9_WRC_STATISTICS",
    "TABLE_6_11",
    "TABLE_6_12",
    "LONG_TERM",
    "LONG_TERM_SOURCES",
    "LONG_TERM_TEXT_VARIANTS",
    "LONG_TERM_NOT_GIVEN",
    "MIN_LENGTH_DYNAMIC_FACTOR_LIMIT",
    "TABLE_6_10_MIN_LENGTH_M",
    "TABLE_7_1_MIN_LENGTH_M",
    "TRANSITION_LENGTH_STUDY",
    "RANKING",
]


def _read(name: str) -> dict:
    return catalog.read("reference", name)


def _keyed(rows: list[dict], *fields: str) -> dict[tuple, dict]:
    """``[[rows]]`` -> {tuple of the ``fields``: the rest of the row}."""
    return {
        tuple(r[f] for f in fields): {q: v for q, v in r.items() if q not in fields} for r in rows
    }


def _split(table: dict) -> tuple[dict, dict]:
    """{key: {quantity: {value, source}}} -> ({key: {quantity: value}}, same with source)."""
    return (
        {k: {q: e["value"] for q, e in row.items()} for k, row in table.items()},
        {k: {q: e["source"] for q, e in row.items()} for k, row in table.items()},
    )


def _grid(t: dict) -> dict[tuple[int, int], float]:
    """A speed [km/h] x ΔH [mm] table -> {(speed_kmh, dH_mm): min_length_m}."""
    return {
        (v, dh): length
        for v, row in zip(t["speed_kmh"], t["min_length_m"])
        for dh, length in zip(t["dH_mm"], row)
    }


# -- chapter 5 -------------------------------------------------------------------
_short = _read("short-term")
#: Static wheel load of the passenger power car [kN] (Appendix 3-1; l. 881, 1032).
STATIC_WHEEL_LOAD_KN: float = _short["static_wheel_load_kN"]
#: §5.4, §5.6: {(vehicle, speed_kmh, direction, design): {quantity: value}} and sources.
SHORT_TERM, SHORT_TERM_SOURCES = _split(
    _keyed(_short["short_term"], "vehicle", "speed_kmh", "direction", "design")
)
#: §5.6 l. 985: dynamic factor without countermeasures [%], case not stated.
NO_INTERVENTION_DYNAMIC_FACTOR_PERCENT: float = _short["no_intervention_dynamic_factor_percent"]
#: D. Liu (2015), measured open track [%] (§5.6 l. 985, §7 l. 1681).
LIU_2015_DYNAMIC_FACTOR_PERCENT: dict[str, float] = _short["liu_2015_dynamic_factor_percent"]
#: §5.3: static deflection [mm] and track stiffness [kN/mm] of the standard design.
STANDARD_STATIC_5_3: dict[str, float] = _short["standard_static_5_3"]

# -- §6.2.2 Table 6-3 ----------------------------------------------------------
#: SR_A, SR_100, SR_lim [mm] keyed by the band's upper speed [km/h] (inclusive;
#: None = v > 230 km/h, "inf" in the file).
_sr = _read("table-6-3")
TABLE_6_3_SR_THRESHOLDS_MM: dict[int | None, dict[str, float]] = {
    (None if v == "inf" else v): {lv["name"]: lv["values_mm"][i] for lv in _sr["levels"]}
    for i, v in enumerate(_sr["speed_kmh_max"])
}

# -- §6.5.1 scenarios 1-3 --------------------------------------------------------
_scen = _read("scenarios")
#: Table 6-4: pad stiffness [kN/mm] per scenario.
TABLE_6_4_SCENARIO_PADS: dict[str, dict[str, float]] = _scen["table_6_4"]
#: Table 6-5: static track stiffness [kN/mm] and deflection under 95.6 kN [mm].
TABLE_6_5_SCENARIO_STATIC: dict[str, dict[str, float]] = _scen["table_6_5"]
#: SR_lim used for the scenarios [mm] (Figure 6-22 caption, l. 1340).
SCENARIO_SR_LIM_MM: float = _scen["sr_lim_mm"]
#: Axle loads until the maximum SR exceeds SR_lim, per scenario, and sources.
SCENARIOS, SCENARIOS_SOURCES = _split(_scen["sr_lim_crossings"])

# -- §6.5.3 Table 6-6 ------------------------------------------------------------
#: per section: deflection [mm], pad [kN/mm], bedding modulus [N/mm³], length [m]
#: (None: the table's "-").
TABLE_6_6_STATIC_DEFLECTION_MM: dict[str, dict[str, float | None]] = {
    s: {q: (None if v == "-" else v) for q, v in row.items()}
    for (s,), row in _keyed(_read("table-6-6")["rows"], "section").items()
}

# -- chapter 6: long-term behaviour after 80 MGT ---------------------------------
_long = _read("long-term")
#: Table 6-9: mean, standard deviation [kN] and CV [%] of the WRC force, P-300-S.
TABLE_6_9_WRC_STATISTICS: dict[str, dict[str, float]] = _long["table_6_9"]
#: Table 6-11 (direction 'S') and Table 6-12 (direction 'B').
TABLE_6_11: dict[str, dict[str, float]] = _long["table_6_11"]
TABLE_6_12: dict[str, dict[str, float]] = _long["table_6_12"]
#: {(design, direction): {quantity: value}} merged from tables and text, and sources.
LONG_TERM, LONG_TERM_SOURCES = _split(_keyed(_long["long_term"], "design", "direction"))
#: {(design, direction): {quantity: (value, source)}}: the text's other printed values.
LONG_TERM_TEXT_VARIANTS: dict[tuple[str, str], dict[str, tuple[float, str]]] = {
    k: {
        r["quantity"]: (r["value"], r["source"])
        for r in _long["long_term_text_variants"]
        if (r["design"], r["direction"]) == k
    }
    for k in dict.fromkeys((r["design"], r["direction"]) for r in _long["long_term_text_variants"])
}
#: What the text gives for no chapter 6 case, or only in a lost figure.
LONG_TERM_NOT_GIVEN: dict[str, str] = _long["long_term_not_given"]

# -- §6.8 transition length ------------------------------------------------------
_min = _read("minimum-length")
#: Largest dynamic factor as a ratio (1.25 = WRC force 25 % above the static load).
MIN_LENGTH_DYNAMIC_FACTOR_LIMIT: float = _min["min_length_dynamic_factor_limit"]
#: Tables 6-10 and 7-1: minimum length [m] keyed (speed_kmh, dH_mm).
TABLE_6_10_MIN_LENGTH_M: dict[tuple[int, int], float] = _grid(_min["table_6_10"])
TABLE_7_1_MIN_LENGTH_M: dict[tuple[int, int], float] = _grid(_min["table_7_1"])
#: §6.8 subsection-length study (lists as tuples).
TRANSITION_LENGTH_STUDY: dict[str, object] = {
    k: (tuple(v) if isinstance(v, list) else v) for k, v in _min["transition_length_study"].items()
}

# -- ranking of the chapter 6 designs --------------------------------------------
_rank = _read("ranking")
#: ``best``, ``order`` (best-to-worst tiers, tuples of designs) and ``statements``.
RANKING: dict[str, Any] = {
    "best": _rank["best"],
    "order": tuple(tuple(t) for t in _rank["order"]),
    "statements": tuple(_rank["statements"]),
}

del _short, _scen, _long, _min, _rank
