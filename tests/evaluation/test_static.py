"""The static figures beyond the section middles: the largest deflection of any seat,
and the step at hanging sleepers judged by DIN EN 16432-2."""

import numpy as np
import pytest

from tracktransition.evaluation.limits import DIN_EN_16432_2_MAX_DEFLECTION_DIFFERENCE as LIMIT
from tracktransition.evaluation.static import static_summary
from tracktransition.static.stiffness import track_stiffness


def _dip(system, depth):
    """Settlement ``depth`` under three adjacent sleepers in the open track: the rail
    bridges them, so they hang."""
    lay = system.layout
    s = np.zeros(lay.n)
    s[[lay.seat_index(n) for n in (40, 41, 42)]] = depth
    return s


@pytest.fixture(scope="module")
def dipped(standard_system):
    return {
        d: track_stiffness(standard_system, settlement=_dip(standard_system, d))
        for d in (0.3e-3, 3e-3)
    }


def test_no_hanging_sleeper_no_step(standard_system):
    res = track_stiffness(standard_system)
    s = static_summary("standard", standard_system, res)
    assert s.din_en_16432_2_met_at_hanging_sleepers is None
    assert s.hanging_deflection_step_mm is None
    assert s.max_deflection_mm == pytest.approx(res.deflection.max() * 1e3)


@pytest.mark.parametrize("depth", [0.3e-3, 3e-3])
def test_the_step_is_the_group_against_the_section_beside_it(standard_system, dipped, depth):
    res = dipped[depth]
    lay = standard_system.layout
    s = static_summary("standard", standard_system, res)
    hanging = res.base.unsupported[res.seats]
    assert hanging.any() and set(lay.number[res.seats][hanging]) <= {39, 40, 41, 42, 43}
    middle = {sec.name: sec.deflection_mm for sec in s.sections}[s.hanging_step_against]
    at = int(np.argmax(np.where(hanging, res.deflection, -np.inf)))
    assert s.hanging_step_at_m == lay.x[res.seats][at]
    assert s.hanging_deflection_step_mm == pytest.approx(res.deflection[at] * 1e3 - middle)
    assert s.hanging_stiffness_step_kN_per_mm > 0
    met = s.hanging_deflection_step_mm <= LIMIT * 1e3
    assert s.din_en_16432_2_met_at_hanging_sleepers is met
    assert s.max_deflection_mm >= res.deflection[at] * 1e3


def test_a_deep_dip_fails_din_en_16432_2_a_shallow_one_does_not(standard_system, dipped):
    shallow, deep = (static_summary("standard", standard_system, dipped[d]) for d in (0.3e-3, 3e-3))
    assert shallow.din_en_16432_2_met_at_hanging_sleepers
    assert not deep.din_en_16432_2_met_at_hanging_sleepers
    assert deep.hanging_deflection_step_mm > shallow.hanging_deflection_step_mm
