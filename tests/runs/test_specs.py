"""Run specs: one rule for every value, and a JSON form that reads back to the same spec."""

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.dynamics.setup import PassOptions
from tracktransition.errors import InputError
from tracktransition.io.provenance import described
from tracktransition.runkind import RUN_KINDS, run_kind
from tracktransition.runs import (
    LifecycleSpec,
    LongTermSpec,
    MinimumLengthSpec,
    ReceptanceSpec,
    StaticSpec,
    TrainRunSpec,
)
from tracktransition.runs.fields import RunProfile
from tracktransition.settlement.contract import make_law
from tracktransition.studies.minimum_length import dynamic_factor_for_length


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
    [
        (TrainRunSpec, "options"),
        (LongTermSpec, "pass_options"),
        (LifecycleSpec, "pass_options"),
        (MinimumLengthSpec, "options"),
    ],
)
def test_an_irregularity_in_the_options_reads_back_as_the_runs(cls, field):
    x = np.linspace(-60.0, 260.0, 401)
    eta = 1e-3 * np.cos(x / 3.0)
    new = cls.build(irregularity=(x, eta))
    with pytest.warns(DeprecationWarning, match="irregularity"):
        held = PassOptions(irregularity=(x, eta))
    old = cls.build(**{field: held})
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
        cls.build(irregularity=(x, eta), **{field: held})


#: The JSON of the specs with a rail irregularity and without, as they wrote it when each
#: spec read and wrote its profile itself (tests/data; a minimum-length search took one
#: among its options only): the shared reader and writer (RunProfile) keep it.
RECORDED_PROFILES = json.loads(
    (Path(__file__).parents[1] / "data" / "recorded-profile-specs.json").read_text()
)
PROFILE_SPECS = {
    "pass": TrainRunSpec,
    "longterm": LongTermSpec,
    "lifecycle": LifecycleSpec,
    "minimum-length": MinimumLengthSpec,
}


@pytest.mark.parametrize("kind", sorted(PROFILE_SPECS))
@pytest.mark.parametrize("with_profile", [False, True])
def test_a_specs_json_with_and_without_a_profile_is_as_recorded(kind, with_profile):
    cls = PROFILE_SPECS[kind]
    assert issubclass(cls, RunProfile) and "_read_irregularity" not in vars(cls)  # one reader
    x = np.arange(-100.0, 401.0, 20.0)  # the recorded profile (exact binary values)
    eta = 1e-4 * (np.arange(x.size) % 7 - 3.0)
    name = f"{kind}+profile" if with_profile else kind
    recorded = RECORDED_PROFILES[name]
    spec = cls.build(irregularity=(x, eta)) if with_profile else cls.build()
    assert spec.model_dump_json() == recorded  # byte for byte, in the recorded order
    back = cls.from_json(json.loads(recorded))
    assert back.model_dump_json() == recorded
    assert (back.irregularity is None) is not with_profile
    if with_profile:
        assert [a.tolist() for a in back.irregularity] == [x.tolist(), eta.tolist()]


@pytest.mark.filterwarnings("ignore:the time step 1 ms resolves")  # coarse on purpose: fast
def test_a_minimum_length_search_runs_over_its_profile_without_a_warning():
    x = np.arange(-150.0, 400.0, 0.05)
    eta = 2e-4 * np.sin(x / 5.0)
    opts = {"time_step": 1e-3}
    # a limit below any dynamic factor: one run, at the longest ramp (90 m)
    spec = MinimumLengthSpec.build(settlement_difference="10 mm", limit_percent=0.01,
                                   options=opts, irregularity=(x, eta))  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        run = run_kind("minimum-length").run(spec)
    ((length, df),) = run.result.evaluations
    assert length == 90.0 and run.result.length is None
    with pytest.warns(DeprecationWarning):
        held = PassOptions(irregularity=(x, eta), **opts)
    args = (spec.design, spec.vehicle, spec.speed, 10e-3, 90.0)
    assert df == dynamic_factor_for_length(*args, options=held)  # the old way, bit for bit
    assert df != dynamic_factor_for_length(*args, options=PassOptions(**opts))  # a smooth rail
    # the provenance describes the options holding the profile, as it did
    assert run.provenance["pass_options"] == described(held)
    with pytest.raises(InputError, match="ramp: 'rail'"):
        dynamic_factor_for_length(*args, options=PassOptions(**opts), ramp="rail",
                                  irregularity=(x, eta))  # fmt: skip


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
