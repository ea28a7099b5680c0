import pytest

from tracktransition import catalog
from tracktransition.inputs import InputError, load_vehicle, vehicle_from_dict


@pytest.mark.parametrize("name, load", [("P", 95.6e3), ("G", 125.0e3), ("SIMPACK-coach", 95.0e3)])
def test_static_wheel_load(name, load):
    # SPEC-NOTES: total mass * g / 8 = 95.6 kN (P), 125 kN (G); bogie model given 95.0 kN.
    assert load_vehicle(name).wheel_load() == pytest.approx(load, abs=100.0)


def test_catalogue_has_the_three_vehicles():
    assert set(catalog.names("vehicles")) == {"P", "G", "SIMPACK-coach"}


def test_incomplete_vehicle_names_the_field():
    data = catalog.read("vehicles", "P")
    del data["car_body_mass"]
    with pytest.raises(InputError, match="car_body_mass"):
        vehicle_from_dict(data)
