import pytest

from tracktransition.inputs import load_design
from tracktransition.track.assembly import build_track


@pytest.fixture(scope="session")
def standard_design():
    return load_design("standard")


@pytest.fixture(scope="session")
def standard_system(standard_design):
    return build_track(standard_design)
