"""A long-term summary carries the SR thresholds it was judged by (Table 6-3 at its speed),
so that a report can check the largest SR value against them."""

import numpy as np
import pytest

from tracktransition.evaluation.limits import SR_THRESHOLD_NAMES, sr_thresholds
from tracktransition.longterm.loop import LongTermResult


@pytest.mark.parametrize("speed_kmh", [120, 300])
def test_the_summary_carries_the_thresholds_and_the_crossings(speed_kmh):
    thr = sr_thresholds(speed_kmh / 3.6)
    sr = np.array([0.0, thr["SR_A"] * 0.5, thr["SR_A"] * 1.2])  # crosses SR_A only
    res = LongTermResult(case="c", seat_number=np.arange(1, 4), seat_x=np.zeros(3),
                         traffic=[0.0, 1e5, 2e5], max_sr=list(sr), max_settlement=[0.0] * 3,
                         max_gap=[0.0] * 3, unsupported=[0] * 3, dynamic_factor=[0.0] * 3,
                         cv=[0.0] * 3, thresholds=thr)  # fmt: skip
    s = res.summary()
    for n in SR_THRESHOLD_NAMES:
        assert getattr(s, f"{n}_mm") == pytest.approx(thr[n] * 1e3)
    assert 1e5 < s.SR_A_exceeded_at_axle_loads <= 2e5
    assert s.SR_100_exceeded_at_axle_loads is None and s.SR_lim_exceeded_at_axle_loads is None
