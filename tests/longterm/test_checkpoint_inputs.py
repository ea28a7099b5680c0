"""A checkpoint of other inputs says which input differs."""

from dataclasses import replace
from types import SimpleNamespace

import pytest

from tracktransition.dynamics.setup import PassOptions
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm.loop import CheckpointError, LongTermOptions, _input_key, _restore
from tracktransition.settlement.contract import default_law


@pytest.fixture(scope="module")
def inputs():
    return dict(design=load_design("benchmark"), vehicle=load_vehicle("P"), speed=300 / 3.6,
                direction="S", pass_opt=PassOptions(), opt=LongTermOptions(),
                law=default_law())  # fmt: skip


def _key(inputs, **changed):
    return _input_key(**(inputs | changed))


@pytest.mark.parametrize(
    "changed, words",
    [({"vehicle": "G"}, "the vehicle (--vehicle)"),
     ({"speed": 250 / 3.6}, "the speed (--speed)"),
     ({"direction": "B"}, "the start side (--direction)"),
     ({"opt": LongTermOptions(traffic_axles=1e6)}, "the long-term options"),
     ({"design": "standard"}, "the design")],
)  # fmt: skip
def test_the_message_names_the_input_that_differs(inputs, changed, words):
    if changed.get("vehicle") == "G":
        changed = {"vehicle": load_vehicle("G")}
    if changed.get("design") == "standard":
        changed = {"design": load_design("standard")}
    store = SimpleNamespace(load=lambda: SimpleNamespace(key=_key(inputs)))
    with pytest.raises(CheckpointError) as e:
        _restore(store, _key(inputs, **changed), inputs["law"], None, None, None, None)
    msg = str(e.value)
    assert words in msg, msg
    others = {"the vehicle", "the speed", "the start side", "the design", "the version"} - {
        words.split(" (")[0]}  # fmt: skip
    assert not any(o in msg for o in others), msg


def test_equal_inputs_give_equal_keys(inputs):
    same = dict(inputs, opt=replace(inputs["opt"], max_reevaluations=10))
    assert _key(inputs) == _input_key(**same)  # the limit of train runs is not an input


def test_an_old_key_of_one_hash_gives_the_general_message(inputs):
    store = SimpleNamespace(load=lambda: SimpleNamespace(key="ab" * 32))
    with pytest.raises(CheckpointError, match="the design, vehicle, speed, options"):
        _restore(store, _key(inputs), inputs["law"], None, None, None, None)
