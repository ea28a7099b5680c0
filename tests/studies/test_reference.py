"""Structure of the dissertation's reference numbers (studies/reference.py).

Structural checks only: valid case keys, finite positive values, a source for every
value, and the tables agreeing with the merged per-case dictionaries.
"""

import math

import pytest

from tracktransition import catalog
from tracktransition.studies import reference as ref

DESIGNS = set(catalog.names("designs"))
VEHICLES = set(catalog.names("vehicles"))
DIRECTIONS = {"B", "S"}


def _positive_finite(values: dict):
    for q, v in values.items():
        assert isinstance(q, str) and q, q
        assert isinstance(v, (int, float)) and not isinstance(v, bool), (q, v)
        assert math.isfinite(v) and v > 0, (q, v)


def _same_shape(values: dict, sources: dict):
    assert values.keys() == sources.keys()
    for key in values:
        assert values[key].keys() == sources[key].keys(), key
        for q, where in sources[key].items():
            assert isinstance(where, str) and ("l. " in where), (key, q, where)


def test_summary_keys_match_our_summaries():
    from tracktransition.studies.runner import SUMMARY_COLUMNS

    used = {
        q
        for d in (*ref.SHORT_TERM.values(), *ref.LONG_TERM.values(), *ref.SCENARIOS.values())
        for q in d
    }
    ours = {
        "dynamic_factor_percent",
        "cv_percent",
        "dynamic_loss_factor_percent",
        "max_wrc_force_kN",
        "min_wrc_force_kN",
        "max_sr_mm",
        "max_gap_mm",
        "max_settlement_mm",
        "SR_lim_exceeded_at_axle_loads",
    }
    assert ours <= set(SUMMARY_COLUMNS)
    assert ours <= used


def test_short_term():
    assert ref.SHORT_TERM
    for (vehicle, speed, direction, design), values in ref.SHORT_TERM.items():
        assert vehicle in VEHICLES
        assert speed in (300, 230, 160)
        assert direction in DIRECTIONS
        assert design in DESIGNS and design in ("standard", "no-intervention")
        _positive_finite(values)
    _same_shape(ref.SHORT_TERM, ref.SHORT_TERM_SOURCES)
    _positive_finite(
        {
            "no_intervention": ref.NO_INTERVENTION_DYNAMIC_FACTOR_PERCENT,
            **ref.LIU_2015_DYNAMIC_FACTOR_PERCENT,
            **ref.STANDARD_STATIC_5_3,
        }
    )


def test_long_term():
    assert ref.LONG_TERM
    for (design, direction), values in ref.LONG_TERM.items():
        assert design in DESIGNS
        assert direction in DIRECTIONS
        _positive_finite(values)
    _same_shape(ref.LONG_TERM, ref.LONG_TERM_SOURCES)
    for key, variants in ref.LONG_TERM_TEXT_VARIANTS.items():
        assert key in ref.LONG_TERM
        for q, (value, where) in variants.items():
            assert q in ref.LONG_TERM[key], (key, q)
            assert math.isfinite(value) and value > 0 and value != ref.LONG_TERM[key][q]
            assert "l. " in where


@pytest.mark.parametrize("table, direction", [(ref.TABLE_6_11, "S"), (ref.TABLE_6_12, "B")])
def test_tables_6_11_6_12_agree_with_long_term(table, direction):
    assert set(table) == {"benchmark", "L123_U2"}
    for design, values in table.items():
        assert values.keys() == {"dynamic_factor_percent", "cv_percent", "max_sr_mm", "max_gap_mm"}
        _positive_finite(values)
        for q, v in values.items():
            assert ref.LONG_TERM[(design, direction)][q] == v


def test_table_6_9_agrees_with_long_term():
    for design, values in ref.TABLE_6_9_WRC_STATISTICS.items():
        assert design in DESIGNS
        _positive_finite(values)
        for q, v in values.items():
            assert ref.LONG_TERM[(design, "S")][q] == v


def test_scenarios():
    assert set(ref.SCENARIOS) == {"scenario-1", "scenario-2", "scenario-3"} <= DESIGNS
    assert set(ref.TABLE_6_4_SCENARIO_PADS) == set(ref.SCENARIOS)
    assert set(ref.TABLE_6_5_SCENARIO_STATIC) == set(ref.SCENARIOS)
    for table in (ref.SCENARIOS, ref.TABLE_6_4_SCENARIO_PADS, ref.TABLE_6_5_SCENARIO_STATIC):
        for values in table.values():
            _positive_finite(values)
    _same_shape(ref.SCENARIOS, ref.SCENARIOS_SOURCES)
    assert ref.SCENARIO_SR_LIM_MM > 0


def test_sr_thresholds_and_static_deflection():
    for values in ref.TABLE_6_3_SR_THRESHOLDS_MM.values():
        assert values.keys() == {"SR_A", "SR_100", "SR_lim"}
        _positive_finite(values)
    for values in ref.TABLE_6_6_STATIC_DEFLECTION_MM.values():
        _positive_finite({q: v for q, v in values.items() if v is not None})


def test_min_transition_length():
    keys = {(v, dh) for v in (300, 230, 160, 100) for dh in (5, 10, 15)}
    assert set(ref.TABLE_6_10_MIN_LENGTH_M) == keys
    _positive_finite({str(k): v for k, v in ref.TABLE_6_10_MIN_LENGTH_M.items()})
    assert ref.TABLE_7_1_MIN_LENGTH_M == ref.TABLE_6_10_MIN_LENGTH_M
    assert ref.MIN_LENGTH_DYNAMIC_FACTOR_LIMIT > 1


def test_transition_length_study():
    s = ref.TRANSITION_LENGTH_STUDY
    assert s["design"] in DESIGNS and s["vehicle"] in VEHICLES
    assert s["direction"] in DIRECTIONS
    assert all(x > 0 for x in s["subsection_lengths_m"]) and s["axle_loads"] > 0


def test_ranking():
    order = [d for tier in ref.RANKING["order"] for d in tier]
    assert len(order) == len(set(order))
    assert set(order) <= DESIGNS
    assert ref.RANKING["best"] == ref.RANKING["order"][0][0]
    assert all(isinstance(s, str) and "l. " in s for s in ref.RANKING["statements"])
