"""The limits as data: the SR levels are one table (Table 6-3, a row per level), and
a new level is one more row, which every figure, trigger and output then has."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import tracktransition
from tracktransition import catalog
from tracktransition.evaluation.limits import (
    SR_LEVELS,
    SR_SPEED_BANDS_KMH,
    SR_THRESHOLD_NAMES,
    sr_thresholds,
)

SRC = Path(tracktransition.__file__).resolve().parents[1]

#: Table 6-3 of the dissertation as printed (§6.2.2) [mm], by the bands' upper speed.
TABLE_6_3 = {80: (12, 15, 21), 120: (10, 13, 17), 160: (8, 11, 14), 230: (6, 9, 11),
             400: (5, 7, 9)}  # fmt: skip


def test_table_6_3_one_row_per_level():
    assert SR_THRESHOLD_NAMES == ("SR_A", "SR_100", "SR_lim")
    assert SR_SPEED_BANDS_KMH[-1] == float("inf")
    for kmh, values in TABLE_6_3.items():
        got = sr_thresholds(kmh / 3.6)  # the band's upper speed belongs to it
        assert [got[n] for n in SR_THRESHOLD_NAMES] == pytest.approx([v * 1e-3 for v in values])
    assert all(lv.source and lv.label for lv in SR_LEVELS)


def test_a_new_level_is_one_row():
    """A fifth row of the file, in a fresh interpreter: the thresholds, the summary's
    fields, the maintenance trigger, the stop of the loop and the search output."""
    script = textwrap.dedent(
        """
        import json
        from tracktransition import catalog

        read = catalog.read
        def with_level(kind, name):
            data = read(kind, name)
            if (kind, name) == ("reference", "table-6-3"):
                data["levels"].append({"name": "SR_test", "label": "a test level",
                                       "values_mm": [30, 25, 20, 15, 12], "source": "a test"})
            return data
        catalog.read = with_level

        from dataclasses import fields
        import numpy as np
        from tracktransition.evaluation.limits import sr_thresholds
        from tracktransition.evaluation.summaries import LongTermSummary, STUDY_COLUMNS
        from tracktransition.longterm.loop import LongTermOptions, LongTermResult
        from tracktransition.longterm.maintenance import policy_from_text
        from tracktransition.studies.search import OUTPUTS

        res = LongTermResult("case", np.arange(3), np.arange(3.0), traffic=[0.0, 1e6],
                             max_settlement=[0, 0], max_gap=[0, 0], unsupported=[0, 0],
                             dynamic_factor=[1, 1], cv=[1, 1], max_sr=[0.0, 24e-3],
                             thresholds=sr_thresholds(300 / 3.6))
        s = res.summary().to_dict()
        print(json.dumps({
            "threshold": sr_thresholds(300 / 3.6)["SR_test"],
            "fields": [f.name for f in fields(LongTermSummary) if "SR_test" in f.name],
            "exceeded_at": s["SR_test_exceeded_at_axle_loads"],
            "trigger": policy_from_text("SR_test").trigger,
            "stop_at": LongTermOptions(stop_at="SR_test").stop_at,
            "output": "mgt_to_SR_test" in OUTPUTS,
            "column": "SR_test_exceeded_at_axle_loads" in STUDY_COLUMNS,
        }))
        """
    )
    env = dict(os.environ, PYTHONPATH=str(SRC))
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env=env, timeout=300, check=False)  # fmt: skip
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["threshold"] == pytest.approx(12e-3)
    assert got["fields"] == [
        "SR_test_exceeded_at_axle_loads",
        "SR_test_exceeded_at_mgt",
        "SR_test_mm",
        "SR_test_exceeded_at_years",
    ]
    assert got["exceeded_at"] == pytest.approx(0.5e6)  # 12 mm of 24 mm, linear
    assert got["trigger"] == got["stop_at"] == "SR_test"
    assert got["output"] and got["column"]


def test_the_catalogue_file_is_the_table():
    table = catalog.read("reference", "table-6-3")
    assert [lv["name"] for lv in table["levels"]] == list(SR_THRESHOLD_NAMES)


@pytest.mark.parametrize("band", range(len(SR_SPEED_BANDS_KMH)))
def test_table_6_3_thresholds_read_back_in_mm_exactly(band):
    """What a summary reports is the table's value as printed (9.0, not
    9.000000000000002): each threshold is the nearest float to its value in mm."""
    top = SR_SPEED_BANDS_KMH[band]
    kmh = 400.0 if top == float("inf") else top  # the band's upper speed is inclusive
    thr = sr_thresholds(kmh / 3.6)
    for lv in SR_LEVELS:
        assert thr[lv.name] * 1e3 == lv.values_mm[band], (lv.name, thr[lv.name] * 1e3)
