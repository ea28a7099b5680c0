"""The dissertation's Module I numbers (§5.3, Tables 6-5, 6-6, eq. 14) within tolerance."""

import pytest

from tracktransition.validation import static_checks

CHECKS = [c for c in static_checks() if c.tolerance is not None]


@pytest.mark.parametrize("check", CHECKS, ids=[f"{c.group}: {c.quantity}" for c in CHECKS])
def test_dissertation_number(check):
    assert abs(check.deviation) <= check.tolerance, (
        f"{check.quantity}: ours {check.ours:.4g} {check.unit}, dissertation "
        f"{check.theirs:.4g} ({100 * check.deviation:+.2f} %, "
        f"tolerance {100 * check.tolerance:g} %)"
    )


def test_standard_design_meets_din_en_16432_2(standard_system):
    from tracktransition.evaluation.static import static_summary
    from tracktransition.static import track_stiffness

    s = static_summary("standard", standard_system, track_stiffness(standard_system))
    assert s.din_en_16432_2_met and s.max_adjacent_deflection_difference_mm < 0.5
