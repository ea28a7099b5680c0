"""Module II against §3.3 and §5.4 (docs/validation.md shows the same numbers)."""

import pytest

from tracktransition.validation import convergence_study, dynamic_checks

CHECKS = dynamic_checks()
PARAMS = [
    pytest.param(
        c,
        id=f"{c.group}: {c.quantity}",
        marks=[pytest.mark.xfail(strict=True, reason=c.known_miss)] if c.known_miss else [],
    )
    for c in CHECKS
    if c.tolerance is not None
]


@pytest.mark.parametrize("check", PARAMS)
def test_dissertation_number(check):
    assert check.ok, (
        f"{check.quantity}: ours {check.ours:.4g} {check.unit}, dissertation {check.theirs:.4g}"
    )


def test_convergence_in_time_step_and_mesh():
    s = convergence_study()
    base = s["default"][0]
    for key in s:
        assert abs(s[key][0] - base) < 0.2, (key, s[key][0], base)
