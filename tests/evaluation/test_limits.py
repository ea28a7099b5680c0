"""The limits as published: Table 6-3's thresholds read back in mm as printed."""

import pytest

from tracktransition import catalog
from tracktransition.evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds

ROWS = catalog.read("reference", "table-6-3")["rows"]


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"up to {r['speed_kmh_max']} km/h")
def test_table_6_3_thresholds_read_back_in_mm_exactly(row):
    top = row["speed_kmh_max"]
    kmh = 400.0 if top == "inf" else float(top)  # the band's upper speed is inclusive
    thr = sr_thresholds(kmh / 3.6)
    for name in SR_THRESHOLD_NAMES:
        assert thr[name] * 1e3 == row[name], (name, thr[name] * 1e3)  # not 9.000000000000002
