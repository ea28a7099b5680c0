"""Studies: expansion, caching, failures, serial against distributed, a killed worker."""

import json
import os
import signal
import time

import numpy as np
import pytest

from tracktransition.io.study_files import gather
from tracktransition.model.limits import LIMITS
from tracktransition.studies.runner import run_case, run_study
from tracktransition.studies.spec import StudyError, expand, load_study

SMALL = {
    "name": "small",
    "kind": "pass",
    "designs": ["standard"],
    "vehicles": ["P"],
    "speeds": [300, 160],
    "directions": ["B"],
}


def test_product_of_lists_and_parameters():
    st = dict(
        SMALL,
        directions=["B", "S"],
        parameters={"design.sections.ballasted track.pad.stiffness": ["60 kN/mm", "70 kN/mm"]},
    )
    cases = expand(st)
    assert len(cases) == 2 * 2 * 2
    assert len({c.key for c in cases}) == 8
    assert cases[1].design.sections[0].pad.stiffness == 70e6


def test_minimum_length_cases_per_ramp_and_depth():
    st = {
        "name": "m",
        "kind": "minimum-length",
        "designs": ["ideal-transition"],
        "speeds": [300],
        "settlement_differences": ["5 mm", "10 mm"],
        "ramps": ["ballast", "rail"],
    }
    cases = expand(st)
    assert [c.ramp.ramp for c in cases] == ["ballast", "ballast", "rail", "rail"]
    assert cases[2].name.endswith("[dH=5 mm] [rail ramp]")
    assert len({c.key for c in cases}) == 4


def test_subsection_length_moves_the_components():
    c = expand(load_study("transition-length"))[0]  # x = 3 m
    lengths = {s.name: s.length for s in c.design.sections}
    assert lengths["subsection 1"] == lengths["subsection 3"] == 3.0
    aux = next(x for x in c.design.components if x.type == "auxiliary_rail")
    # 15 m over the three subsections before, 5 m into the ballastless track: kept
    assert (aux.start, aux.end) == (51.0, 65.0)


@pytest.mark.parametrize(
    "change, words",
    [
        ({"parameters": {"design.sections.nope.length": ["3 m"]}}, "no single entry named 'nope'"),
        ({"parameters": {"settlement.gama": [1]}}, "unknown settlement option 'gama'"),
        ({"parameters": {"wheel.x": [1]}}, "a path starts with"),
        ({"designs": ["nowhere"]}, "unknown design 'nowhere'"),
        ({"speeds": []}, "speeds: empty"),
        ({"kind": "forever"}, "kind: must be one of"),
        ({"directions": ["N"]}, r"directions\[0\]: expected one of 'B', 'S', not 'N'"),
        (
            {"kind": "minimum-length", "ramps": ["sleeper"]},
            r"ramps\[0\]: expected one of 'ballast', 'rail', 'rigid', not 'sleeper'",
        ),
        ({"kind": "minimum-length", "ramps": []}, "ramps: empty, so the study has no cases"),
    ],
)
def test_bad_studies_name_the_field(change, words):
    with pytest.raises(StudyError, match=words):
        expand(dict(SMALL, **change))


def test_finished_cases_are_reused_and_failures_recorded(tmp_path, monkeypatch):
    st = dict(SMALL, speeds=[300], parameters={"pass.time_step": ["0.4 ms", "10 ms"]})
    cases = expand(st)
    recs = run_study(cases, tmp_path, serial=True)
    assert recs[0]["error"] is None and recs[0]["summary"]["dynamic_factor_percent"] > 0
    assert recs[1]["error"].startswith("DynamicsError") and "time step" in recs[1]["error"]
    import tracktransition.studies.runner as runner

    calls = []
    monkeypatch.setattr(runner, "run_case", lambda c: calls.append(c.name) or run_case(c))
    again = run_study(cases, tmp_path, serial=True)
    assert calls == [cases[1].name]  # only the failed case is computed again
    assert again[0] == recs[0]
    ds = gather(again, tmp_path, st)
    assert ds.sizes["case"] == 2 and ds["error"].values[0] == ""
    assert (tmp_path / "summary.csv").read_text().count("\n") == 3


def test_unreachable_scheduler_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("TRACKTRANSITION_SCHEDULER_TIMEOUT", "1")  # not the default 10 s
    out = tmp_path / "o"
    t0 = time.monotonic()
    with pytest.raises(StudyError, match="--scheduler: cannot reach"):
        run_study(expand(SMALL), out, scheduler="tcp://127.0.0.1:9")
    assert time.monotonic() - t0 < LIMITS["scheduler_wait"].default  # the variable's was used
    assert not out.exists()


@pytest.mark.parametrize("value", ["soon", "0", "-1", "nan"])
def test_a_bad_scheduler_timeout_is_refused_naming_the_variable(tmp_path, monkeypatch, value):
    monkeypatch.setenv("TRACKTRANSITION_SCHEDULER_TIMEOUT", value)
    out = tmp_path / "o"
    with pytest.raises(StudyError, match=r"TRACKTRANSITION_SCHEDULER_TIMEOUT: .* give a positive"):
        run_study(expand(SMALL), out, scheduler="tcp://127.0.0.1:9")
    assert not out.exists()


@pytest.fixture(scope="module")
def cluster():
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
    ) as c:
        yield c


def test_distributed_equals_serial(tmp_path, cluster):
    cases = expand(SMALL)
    a = run_study(cases, tmp_path / "serial", serial=True)
    b = run_study(cases, tmp_path / "dask", scheduler=cluster.scheduler_address)
    for x, y in zip(a, b):
        assert x["summary"] == y["summary"]
        assert x["profile"] == y["profile"]


@pytest.mark.slow
def test_a_killed_worker_does_not_stop_the_study(tmp_path, cluster):
    from distributed import Client

    st = {
        "name": "lt",
        "kind": "longterm",
        "designs": ["scenario-2"],
        "vehicles": ["P"],
        "speeds": [300],
        "directions": ["S"],
        "traffic": 1.5e4,
        "parameters": {"settlement.delta_s": ["0.2 mm", "0.25 mm", "0.3 mm", "0.35 mm"]},
    }
    cases = expand(st)
    with Client(cluster.scheduler_address) as client:
        pids = list(client.run(os.getpid).values())

    killed = []

    def kill_on_first_result(rec):  # both workers are busy with the next cases then
        if not killed:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(rec["name"])

    recs = run_study(
        cases, tmp_path, scheduler=cluster.scheduler_address, progress=kill_on_first_result
    )
    with Client(cluster.scheduler_address) as client:
        assert pids[0] not in client.run(os.getpid).values()
    assert all(r["error"] is None for r in recs), [r["error"] for r in recs]
    assert all(r["summary"]["axle_loads"] == pytest.approx(1.5e4, abs=4) for r in recs)
    serial = run_case(cases[0])
    assert serial["summary"] == recs[0]["summary"]
    assert len(list((tmp_path / "cases").glob("*.json"))) == 4
    assert json.loads(next((tmp_path / "cases").glob("*.json")).read_text())["key"]
    assert np.isfinite([r["summary"]["max_sr_mm"] for r in recs]).all()


def test_report_of_a_study(tmp_path):
    from tracktransition.report import write_report

    st = {
        "name": "lt",
        "kind": "longterm",
        "designs": ["scenario-2"],
        "vehicles": ["P"],
        "speeds": [300],
        "directions": ["S"],
        "traffic": 3e3,
    }
    recs = run_study(expand(st), tmp_path, serial=True)
    gather(recs, tmp_path, st)
    page = write_report(tmp_path).read_text()
    assert page.count("data:image/png;base64,") == 4  # settlement, gap, SR, DF histories
    assert "P-300-S-scenario-2" in page and "<script" not in page
