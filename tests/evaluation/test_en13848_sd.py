"""Limits of the D1 level's standard deviation (evaluation.en13848): optional per speed
class in the user's limits, read with units as the isolated limits are, judged against
the largest standard deviation (a limit reached at equality); a long-term summary given
them reports the level its standard deviation reaches."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tracktransition.errors import InputError
from tracktransition.evaluation.en13848 import (
    SpeedClass,
    d1_level,
    geometry_limits,
    judge,
    largest_sd,
    standard_deviation,
)
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.runs.longterm import LongTerm


def _table(**sd):
    row = {"max_speed": "160 km/h", "alert": "4 mm", "intervention": "6 mm",
           "immediate_action": "8 mm", **sd}  # fmt: skip
    return {"source": "test values, not EN 13848's", "speed_class": [row]}


def test_sd_limits_are_read_with_their_units():
    lim = geometry_limits(
        _table(sd_alert="1 mm", sd_intervention="1.5 mm", sd_immediate_action="0.2 cm")
    )
    c = lim.classes[0]
    assert (c.sd_alert, c.sd_intervention, c.sd_immediate_action) == pytest.approx(
        (1e-3, 1.5e-3, 2e-3)
    )
    assert c.sd_limits() == pytest.approx(
        {"alert": 1e-3, "intervention": 1.5e-3, "immediate_action": 2e-3}
    )
    # optional, each on its own; none given: none
    assert geometry_limits(_table(sd_intervention="1.5 mm")).classes[0].sd_limits() == {
        "intervention": pytest.approx(1.5e-3)
    }
    assert geometry_limits(_table()).classes[0].sd_limits() == {}


@pytest.mark.parametrize(
    "sd, words",
    [
        ({"sd_alert": "1"}, "speed_class 1: sd_alert:"),  # bare number
        ({"sd_intervention": "1 km/h"}, "speed_class 1: sd_intervention:"),  # not a length
        ({"sd_alert": "2 mm", "sd_intervention": "1 mm"}, "must rise from sd_alert"),
        ({"sd_alert": "-1 mm"}, "must be positive"),
        ({"sd_alret": "1 mm"}, "speed_class 1: sd_alret is not a limit"),
    ],
)
def test_bad_sd_limits_are_refused_naming_the_field(sd, words):
    with pytest.raises(InputError, match=words):
        geometry_limits(_table(**sd))


def test_the_largest_sd_is_judged_against_the_limits_given():
    sd = {"alert": 1e-3, "intervention": 2e-3}
    assert judge(0.999e-3, sd) == "none"
    assert judge(1e-3, sd) == "alert"  # at equality
    assert judge(2e-3, sd) == judge(5e-3, sd) == "intervention"  # no immediate action given


def test_largest_sd_is_that_of_the_d1_figures():
    # a sine inside the band: its standard deviation over 200 m is a / sqrt(2)
    x = np.arange(0.0, 600.0, 0.6)
    g = 1e-3 * np.sin(2 * np.pi * x / 10.0)
    xs, d1 = d1_level(x, g)
    assert largest_sd(x, g) == standard_deviation(xs, d1)[0]
    assert largest_sd(x, g) == pytest.approx(1e-3 / math.sqrt(2), rel=0.02)
    assert largest_sd(x[:60], g[:60]) is None  # 36 m: too short for the filter


#: A short transition (61 m of design, enough for the D1 filter): train runs of a second.
SHORT = Path(__file__).parents[1] / "data" / "short-transition.toml"


@pytest.fixture(scope="module")
def longterm():
    d = load_design(SHORT)
    opt = LongTermOptions(traffic_axles=2e3, delta_s=0.5e-3, reevaluation="literal")
    return d, run_longterm(d, load_vehicle("P"), 300 / 3.6, "S", opt)


def test_a_summary_judges_the_largest_sd_against_its_limits(longterm):
    d, res = longterm
    sd = res.summary(None).d1_sd_mm * 1e-3
    assert sd == pytest.approx(largest_sd(res.seat_x, res.level[-1]))
    plain = SpeedClass(100.0, 4e-3, 6e-3, 8e-3)
    # alert below, intervention at the standard deviation (reached), immediate action above
    limits = replace(plain, sd_alert=0.5 * sd, sd_intervention=sd, sd_immediate_action=2 * sd)
    s = LongTerm(d, res, geometry_limits=limits).summary
    assert s.en13848_sd_level == "intervention"
    assert (s.en13848_sd_alert_mm, s.en13848_sd_intervention_mm) == (0.5 * sd * 1e3, sd * 1e3)
    assert s.en13848_sd_immediate_action_mm == 2 * sd * 1e3
    assert s.en13848_level == judge(s.d1_max_mm * 1e-3, plain)  # the defect as before
    above = replace(plain, sd_alert=1.001 * sd)
    assert LongTerm(d, res, geometry_limits=above).summary.en13848_sd_level == "none"
    # without standard-deviation limits the summary has none of their figures
    s = LongTerm(d, res, geometry_limits=plain).summary.to_dict()
    assert not any(k.startswith("en13848_sd_") for k in s) and s["en13848_level"] is not None


def test_the_reports_assumptions_name_the_sd_limits():
    from tracktransition.io.provenance import described
    from tracktransition.report.assumptions import _geometry_limits

    lim = geometry_limits(_table(sd_intervention="1.5 mm"))
    text = _geometry_limits({"geometry_limits": described(lim)})
    assert text.endswith("immediate action 8 mm (standard deviation: intervention 1.5 mm)")
    plain = _geometry_limits({"geometry_limits": described(geometry_limits(_table()))})
    assert "standard deviation" not in plain
