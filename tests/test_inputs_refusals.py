"""Every reader refuses a bad table the same way (inputs.validate_or_refuse): a header
naming where the input came from, then one line per problem starting with the field's
path as the user wrote it, an unknown key with its closest field."""

import copy

import pytest

from tracktransition import catalog
from tracktransition.errors import InputError
from tracktransition.inputs import design_from_dict, vehicle_from_dict
from tracktransition.lcc.costs import load_costs
from tracktransition.longterm.traffic_files import mix_from_dict


def _changed(kind: str, name: str, path: tuple, value) -> dict:
    """The catalogue entry with one field set (None: removed)."""
    data = copy.deepcopy(catalog.read(kind, name))
    table = data
    for part in path[:-1]:
        table = table[part]
    if value is None:
        del table[path[-1]]
    else:
        table[path[-1]] = value
    return data


VEHICLE = [
    (("car_body_mas",), "1 kg", "car_body_mas", "is not a field of the vehicle"),
    (("car_body_mass",), 5.0, "car_body_mass", "has no unit"),
    (("car_body_mass",), "-5 kg", "car_body_mass", "must be positive"),
    (("bogie_mass",), None, "bogie_mass", "missing; expected a mass"),
    (("kind",), "tram", "kind", "expected one of 'passenger'"),
]
COSTS = [
    (("currency",), None, "currency", "missing"),
    (("construction", "glued_balast"), "1 EUR/m", "construction.glued_balast", "not a field"),
    (("discount_rate",), "-200 %", "discount_rate", "above -100 %"),
    (("tamping", "fixed"), "5 USD", "tamping.fixed", "the file's currency is EUR"),
]
MIX = [
    (("member", 0, "sped"), "3 km/h", "member['passenger'].sped", "is not a field of the member"),
    (("member", 1, "speed"), 120, "member['freight'].speed", "has no unit"),
    (("member", 0, "share"), -1, "member['passenger'].share", "must be positive"),
    (("member", 1, "vehicle"), None, "member['freight'].vehicle", "missing"),
    (("member", 0, "direction"), "X", "member['passenger'].direction", "expected one of 'B'"),
]
READERS = {
    "vehicle": (vehicle_from_dict, "vehicles", "P", "vehicle", VEHICLE),
    "cost file": (load_costs, "costs", "example", "cost file", COSTS),
    "traffic mix": (mix_from_dict, "traffic", "mixed-line", "traffic mix", MIX),
}
CASES = [
    pytest.param(reader, *case, id=f"{reader}:{case[2]}:{case[3][:12]}")
    for reader, (*_, cases) in READERS.items()
    for case in cases
]


@pytest.mark.parametrize(("reader", "path", "value", "field", "problem"), CASES)
def test_a_bad_field_is_refused_naming_it(reader, path, value, field, problem):
    read, kind, name, origin, _ = READERS[reader]
    with pytest.raises(InputError) as info:
        read(_changed(kind, name, path, value))
    header, *lines = str(info.value).split("\n")
    assert header == f"invalid input in {origin}:"
    assert len(lines) == 1
    assert lines[0].startswith(f"  {field}: ")
    assert problem in lines[0]


@pytest.mark.parametrize(
    ("read", "data", "hint"),
    [
        (vehicle_from_dict, _changed("vehicles", "P", ("car_body_mas",), "1 kg"), "car_body_mass"),
        (load_costs, _changed("costs", "example", ("tamping", "per_metr"), "1 EUR/m"), "per_metre"),
        (mix_from_dict, _changed("traffic", "mixed-line", ("lin",), "x"), "line"),
        (design_from_dict, _changed("designs", "standard", ("railz",), "60E1"), "rail"),
    ],
)
def test_an_unknown_key_is_shown_its_closest_field(read, data, hint):
    with pytest.raises(InputError) as info:
        read(data)
    assert str(info.value).endswith(f" (did you mean '{hint}'?)")
