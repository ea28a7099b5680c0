"""The long-term and life-cycle specs carry a traffic mix, EN 13848 limits and wheel
flats, and their JSON reads back to the same inputs."""

import json

import pytest

from tracktransition.errors import InputError
from tracktransition.evaluation.en13848 import geometry_limits
from tracktransition.geometry.defects import WheelFlat
from tracktransition.runs import LifecycleSpec, LongTermSpec, TrainRunSpec

LIMITS = {
    "source": "a test's own limits",
    "speed_class": [
        {"max_speed": "160 km/h", "alert": "8 mm", "intervention": "12 mm",
         "immediate_action": "20 mm"},
        {"max_speed": "300 km/h", "alert": "5 mm", "intervention": "8 mm",
         "immediate_action": "14 mm"},
    ],
}  # fmt: skip


def test_a_mix_reads_back_from_the_spec_json():
    spec = LongTermSpec.build(mix="mixed-line")
    back = LongTermSpec.from_json(json.loads(json.dumps(spec.to_json())))
    assert back.mix.describe() == spec.mix.describe()
    assert back.mix.line_index == spec.mix.line_index
    assert len(back.mix.members) == 2


@pytest.mark.parametrize("line", [None, 0, 1])
def test_a_mixs_line_member_reads_back_as_given(line):
    """A mix that names no line member reads back naming none (not the fastest's
    index: its line stays "the fastest", whatever the members become)."""
    from tracktransition.longterm.traffic import TrafficMix
    from tracktransition.longterm.traffic_files import read_mix

    given = read_mix("mixed-line")
    mix = TrafficMix(given.members, given.name, line)
    back = LongTermSpec.from_json(json.loads(json.dumps(LongTermSpec.build(mix=mix).to_json())))
    assert back.mix.line == line
    assert back.mix.line_index == mix.line_index


def test_a_lifecycle_spec_takes_a_mix():
    spec = LifecycleSpec.build(mix="mixed-line")
    back = LifecycleSpec.from_json(json.loads(json.dumps(spec.to_json())))
    assert back.mix.describe() == spec.mix.describe()


def test_limits_read_back_from_the_spec_json():
    spec = LongTermSpec.build(geometry_limits=geometry_limits(LIMITS))
    back = LongTermSpec.from_json(json.loads(json.dumps(spec.to_json())))
    assert back.geometry_limits == spec.geometry_limits
    assert back.geometry_limits.for_speed(250 / 3.6).alert == pytest.approx(5e-3)


def test_wheel_flats_read_back_from_the_spec_json():
    from dataclasses import replace

    from tracktransition.dynamics.setup import PassOptions

    flat = WheelFlat(0.05, 1e-4, 1)
    spec = TrainRunSpec.build(options=replace(PassOptions(), wheel_flats=(flat,)))
    back = TrainRunSpec.from_json(json.loads(json.dumps(spec.to_json())))
    assert back.options.wheel_flats == (flat,)
    assert back.options == spec.options


def test_a_bad_mix_names_the_field():
    with pytest.raises(InputError, match="mix"):
        LongTermSpec.build(mix=3)
