"""Auxiliary rail on new track (§5.5): hardly any effect on the static stiffness."""

from dataclasses import replace

import numpy as np

from tracktransition.inputs import load_design
from tracktransition.static import loaded_equilibrium, track_stiffness
from tracktransition.track.assembly import build_track
from tracktransition.track.components import AuxiliaryRail


def test_auxiliary_rail_barely_changes_the_track_stiffness(standard_system):
    d = load_design("standard")
    bare = replace(d, components=[c for c in d.components if not isinstance(c, AuxiliaryRail)])
    seats = standard_system.layout.seat_index(155)
    with_aux = track_stiffness(standard_system, seats=[seats]).deflection[0]
    without = track_stiffness(build_track(bare), seats=[seats]).deflection[0]
    assert abs(with_aux / without - 1) < 0.01


def test_stiff_clamps_engage_the_auxiliary_rail():
    # 'FS': clamps at 51.4 kN/mm from zero pull the auxiliary rail down with the
    # sleepers; with the 2 mm air gap ('SL') the clamp force stays tiny.
    # §5.5: the ballast load falls (9 % dynamically) while the rail deflection hardly
    # changes.
    clamp, ballast, rail = {}, {}, {}
    for name in ("SL", "FS"):
        system = build_track(load_design(name))
        i = system.layout.seat_index(155)
        r = track_stiffness(system, seats=[i])
        st = loaded_equilibrium(system, r.base, [(system.layout.x[i], 95.6e3)])
        clamp[name] = np.abs(st.fastening_force - r.base.fastening_force).max()
        ballast[name] = st.contact_force[i] - r.base.contact_force[i]
        rail[name] = r.deflection[0]
    assert clamp["FS"] > 2 * clamp["SL"]
    assert ballast["FS"] < 0.98 * ballast["SL"]
    assert abs(rail["FS"] / rail["SL"] - 1) < 0.01
