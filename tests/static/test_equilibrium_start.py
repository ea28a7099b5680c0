"""Self-weight equilibrium of a long stretch of uniformly settled track.

From rest, every settled sleeper hangs in its gap and the first Newton tangent holds a
700 m beam by its ends (the step is 1e9 times too long, the line search finds no
descent); the solver then starts from the track resting on the settled support.
"""

import dataclasses

import numpy as np
import pytest

from tracktransition.inputs import load_design
from tracktransition.static import self_weight_equilibrium
from tracktransition.static.newton import StaticConvergenceError, _newton, settled_start
from tracktransition.track.assembly import build_track


@pytest.fixture(scope="module")
def long_track():
    d = load_design("benchmark")
    first = d.sections[0]
    add = round(700.0 / first.seat_spacing) * first.seat_spacing
    d = dataclasses.replace(
        d,
        sections=[dataclasses.replace(first, length=first.length + add), *d.sections[1:]],
        components=[dataclasses.replace(c, start=c.start + add, end=c.end + add)
                    for c in d.components],
    )  # fmt: skip
    return build_track(d)


def test_a_long_settled_stretch_finds_its_equilibrium(long_track):
    lay = long_track.layout
    s = np.where(lay.has_ballast & (lay.x < lay.x[0] + 700.0), 0.27e-3, 0.0)
    gap = s  # no prescribed gaps in this design: the support offset is the settlement
    with pytest.raises(StaticConvergenceError):  # what the solver met from rest
        _newton(long_track, long_track.f_gravity, gap, np.zeros(long_track.n_dof), 1e-10,
                60, {})  # fmt: skip
    st = self_weight_equilibrium(long_track, s)
    mid = np.flatnonzero(lay.x < lay.x[0] + 600.0)[300]
    # far from both ends the settled track rests on its support as the open track does
    base = self_weight_equilibrium(long_track)
    assert st.gap[mid] < 1e-9
    assert st.contact_force[mid] == pytest.approx(base.contact_force[mid], rel=1e-6)


def test_the_settled_start_lowers_sleepers_and_rail_by_the_gap(long_track):
    gap = np.linspace(0.0, 1e-3, long_track.layout.n)
    u = settled_start(long_track, gap)
    np.testing.assert_array_equal(u[long_track.sleeper_dof], gap)
    np.testing.assert_array_equal(u[long_track.seat_rail_dof], gap)
