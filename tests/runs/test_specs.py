"""Run specs: one rule for every value, and a JSON form that reads back to the same spec."""

import json

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.setup import PassOptions
from tracktransition.errors import InputError
from tracktransition.runkind import RUN_KINDS, run_kind
from tracktransition.runs import (
    LifecycleSpec,
    LongTermSpec,
    ReceptanceSpec,
    StaticSpec,
    TrainRunSpec,
)
from tracktransition.settlement.contract import make_law


def test_a_speed_number_from_python_is_m_per_s_and_bare_text_is_km_per_h():
    assert TrainRunSpec.build(speed=83.3).speed == 83.3
    assert TrainRunSpec.from_text({"speed": 300}, "file").speed == 300 / 3.6
    assert TrainRunSpec.from_text({"speed": "83.3"}, "file").speed == 83.3 / 3.6
    with_unit = [
        TrainRunSpec.build(speed="300 km/h"),
        TrainRunSpec.from_text({"speed": "300 km/h"}, "f"),
    ]
    assert with_unit[0].speed == with_unit[1].speed == 300 / 3.6


def test_a_speed_string_without_unit_from_python_is_refused_not_guessed():
    with pytest.raises(InputError, match=r"speed: '83\.3' has no unit") as exc:
        tt.train_run("standard", speed="83.3")
    assert "'300 km/h'" in str(exc.value) and "'83.3 m/s'" in str(exc.value)


def test_a_bare_dimensional_value_in_text_is_refused_but_si_from_python():
    assert StaticSpec.build(load=95.6e3).load == 95.6e3
    with pytest.raises(InputError, match="load: 95600 has no unit"):
        StaticSpec.from_text({"load": 95600}, "file")
    with pytest.raises(InputError, match="load: must be positive"):
        StaticSpec.build(load=-1.0)


def test_an_unknown_field_is_named():
    with pytest.raises(InputError, match="lod"):
        StaticSpec.from_text({"lod": "95 kN"}, "study case")


def _roundtrip(spec):
    back = type(spec).from_json(json.loads(json.dumps(spec.to_json())))
    assert back.to_json() == spec.to_json()
    return back


def test_every_built_in_spec_reads_back_from_its_json():
    x = np.linspace(-60.0, 260.0, 4001)
    eta = 1e-3 * np.sin(x / 7.0)
    opts = PassOptions(time_step=2e-4, monitor_seats=(25, 26))
    law = make_law("varandas", None, gamma_normal=4.1e-3)
    specs = [
        StaticSpec.build(design="benchmark", load="100 kN", settlement=np.full(100, 1e-3)),
        TrainRunSpec.build(design="standard", speed=250 / 3.6, options=opts, irregularity=(x, eta)),
        LongTermSpec.build(traffic="10 MGT", law=law, traffic_rate="25 MGT/year"),
        LifecycleSpec.build(years=5, maintenance="every 2 years"),
        ReceptanceSpec.build(seat=40, at="midspan"),
    ]
    backs = [_roundtrip(s) for s in specs]
    run = backs[1].options
    assert run.time_step == 2e-4 and run.monitor_seats == (25, 26)
    assert np.array_equal(backs[1].irregularity[1], eta)  # every value, bit for bit
    assert backs[2].law == law and backs[2].speed == specs[2].speed
    assert backs[0].design == specs[0].design


@pytest.mark.parametrize(
    "cls, field",
    [(TrainRunSpec, "options"), (LongTermSpec, "pass_options"), (LifecycleSpec, "pass_options")],
)
def test_an_irregularity_in_the_options_reads_back_as_the_runs(cls, field):
    x = np.linspace(-60.0, 260.0, 401)
    eta = 1e-3 * np.cos(x / 3.0)
    new = cls.build(irregularity=(x, eta))
    old = cls.build(**{field: PassOptions(irregularity=(x, eta))})
    assert getattr(old, field) == PassOptions() and old.irregularity[0] is x
    # the JSON holds the profile in the options table, as the JSON recorded before did
    recorded = new.to_json()
    assert "irregularity" not in recorded and recorded[field]["irregularity"][1] == eta.tolist()
    assert old.to_json() == recorded
    back = cls.from_json(recorded)
    assert getattr(back, field) == PassOptions()
    assert all(np.array_equal(a, b) for a, b in zip(back.irregularity, (x, eta)))
    assert back.to_json() == recorded
    with pytest.raises(InputError, match="irregularity: given twice"):
        cls.build(irregularity=(x, eta), **{field: PassOptions(irregularity=(x, eta))})


def test_the_api_runs_the_registered_kind(standard_design):
    for name in ("static", "pass", "longterm", "lifecycle", "receptance"):
        assert name in RUN_KINDS
    r = tt.static_analysis(standard_design, "95.6 kN")
    direct = run_kind("static").run(StaticSpec.build(design=standard_design))
    assert r.summary == direct.summary
    assert r.provenance["kind"] == "static"
    assert StaticSpec.from_json(r.provenance["spec"]).load == 95.6e3


def test_every_built_in_result_has_the_result_protocol():
    for name, kind in RUN_KINDS.items():
        for what in ("summary", "to_xarray", "save"):
            assert hasattr(kind.result, what), f"{name}: {kind.result.__name__} has no {what}"


def test_a_minimum_length_spec_names_a_bad_field():
    from tracktransition.runs import MinimumLengthSpec

    with pytest.raises(InputError, match="settlement_difference: 10 has no unit"):
        MinimumLengthSpec.from_text({"settlement_difference": 10}, "file")
    with pytest.raises(InputError, match="shape: must be 'linear' or 'cosine'"):
        MinimumLengthSpec.build(shape="cubic")
    assert (
        MinimumLengthSpec.from_text({"settlement_difference": "5 mm"}, "f").settlement_difference
        == 5e-3
    )


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:the time step 1 ms resolves")  # coarse on purpose: fast
def test_the_minimum_length_kind_finds_what_the_study_finds(tmp_path):
    from tracktransition.runs import MinimumLengthSpec
    from tracktransition.studies.runner import run_case
    from tracktransition.studies.spec import expand

    study = {"kind": "minimum-length", "designs": ["ideal-transition"], "speeds": [300],
             "settlement_differences": ["10 mm"], "pass": {"time_step": "1 ms"}}  # fmt: skip
    record = run_case(expand(study)[0])
    spec = MinimumLengthSpec.build(settlement_difference="10 mm", options={"time_step": 1e-3})
    run = run_kind("minimum-length").run(spec)
    assert run.summary.to_dict() == record["summary"]
    files = run.save(tmp_path)
    assert [f.name for f in files] == ["summary.json", "minimum_length_runs.csv", "design.toml"]
