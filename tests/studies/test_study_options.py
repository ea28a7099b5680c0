"""Study options are validated when the study file is read, not when a case runs."""

import pytest

from tracktransition.studies.spec import StudyError, expand

BASE = {"name": "x", "kind": "pass", "designs": ["benchmark"], "vehicles": ["P"],
        "speeds": [300], "directions": ["S"]}  # fmt: skip


@pytest.mark.parametrize(
    "change, words",
    [
        ({"pass": {"safety": 5}}, "safety"),
        ({"pass": {"margin": "-1 m"}}, "margin"),
        ({"pass": {"time_step": "nan s"}}, "time_step"),
        ({"pass": {"rail_modes_hz": 1}}, "rail_modes_hz"),
        ({"designs": 5}, "designs"),
        ({"vehicles": [True]}, "vehicles"),
        ({"speeds": [[300]]}, "speeds"),
        ({"speeds": ["1e9 km/h"]}, "600 km/h"),
        ({"kind": "minimum-length", "limit_percent": "abc"}, "limit_percent"),
        ({"settlement": {"delta_s": "inf mm"}}, "delta_s"),
    ],
)
def test_bad_study_options_are_refused_when_read(change, words):
    with pytest.raises(StudyError, match=words):
        expand(BASE | change)
