"""Traffic-mix files (longterm/traffic_files.py): members or trains per day, vehicles from the
catalogue or beside the file, the line member."""

import pytest

from tracktransition.errors import InputError
from tracktransition.inputs import load_vehicle
from tracktransition.io.files import vehicle_to_toml
from tracktransition.longterm.traffic import axles_of
from tracktransition.longterm.traffic_files import mix_from_dict, read_mix


def test_the_catalogue_mixes_read_with_their_shares_and_line():
    mixed = read_mix("mixed-line")
    assert mixed.axle_shares() == pytest.approx((0.7, 0.3), rel=1e-15)
    assert mixed.line_member.name == "passenger"
    assert mixed.members[0].speed == pytest.approx(300 / 3.6)
    timetable = read_mix("timetable")
    p, coach, g = (load_vehicle(n) for n in ("P", "SIMPACK-coach", "G"))
    axles = [40 * 2 * axles_of(p), 40 * 6 * axles_of(coach), 12 * 20 * axles_of(g)]
    want = tuple(a / sum(axles) for a in axles)
    assert timetable.axle_shares() == pytest.approx(want, rel=1e-15)
    assert [m.vehicle.name for m in timetable.members] == ["P", "SIMPACK-coach", "G"]


def test_a_vehicle_file_beside_the_mix_and_a_named_line(tmp_path):
    (tmp_path / "loco.toml").write_text(vehicle_to_toml(load_vehicle("P")))
    (tmp_path / "mix.toml").write_text(
        'line = "slow"\n'
        '[[member]]\nvehicle = "loco.toml"\nspeed = "200 km/h"\ndirection = "B"\nshare = 2\n'
        '[[member]]\nname = "slow"\nvehicle = "G"\nspeed = "80 km/h"\ndirection = "S"\n'
        "share = 1\n"
    )
    mix = read_mix(tmp_path / "mix.toml")
    assert mix.members[0].vehicle.name == "P" and mix.line_member.name == "slow"
    assert mix.axle_shares() == pytest.approx((2 / 3, 1 / 3))


def test_members_and_trains_together_are_refused():
    data = {
        "member": [{"vehicle": "P", "speed": "300 km/h", "direction": "S", "share": 1}],
        "train": [{"vehicles": ["P"], "speed": "300 km/h", "direction": "S",
                   "trains_per_day": 1}],
    }  # fmt: skip
    with pytest.raises(InputError, match="either"):
        mix_from_dict(data, "mix.toml")


def test_too_many_members_are_refused():
    members = [{"vehicle": "P", "speed": f"{100 + i} km/h", "direction": "S", "share": 1}
               for i in range(17)]  # fmt: skip
    with pytest.raises(InputError, match="17 distinct members"):
        mix_from_dict({"member": members}, "mix.toml")
