"""A long-term or life-cycle study under a traffic mix (its ``mix``): a mix of one member,
and a 50/50 mix of two identical members, give the study case of that vehicle to the bit;
the cache key holds the mix's content; mix.* parameters vary it; bad mix input is
refused naming the field."""

import json

import pytest

from tracktransition.inputs import read_source
from tracktransition.io.study_files import gather
from tracktransition.studies.runner import run_case, run_study
from tracktransition.studies.spec import StudyError, expand

P300S = {"vehicle": "P", "speed": "300 km/h", "direction": "S"}
LONGTERM = {"name": "mix", "kind": "longterm", "designs": ["scenario-2"], "traffic": 1200}
LIFECYCLE = {
    "name": "mix-life",
    "kind": "lifecycle",
    "designs": ["scenario-2"],
    "lifecycle": {"traffic_rate": "3000 / day", "years": 0.0015, "maintenance": "0.02 MGT",
                  "costs": "example"},
}  # fmt: skip
ONE = {"member": [dict(P300S, share=0.7)]}
# two members of one vehicle under two names: two train runs, not merged
TWIN = dict(read_source("vehicles", "P")[0], name="P-twin")
HALVES = {"member": [dict(P300S, share=0.5), dict(P300S, vehicle=TWIN, share=0.5)]}


def _pure(base):
    return dict(base, vehicles=["P"], speeds=[300], directions=["S"])


def _same_run(got: dict, want: dict):
    """Two records of one train's run: histories, profiles and every figure equal."""
    assert got["error"] is None and want["error"] is None, (got["error"], want["error"])
    assert got["history"] == want["history"]
    assert got["profile"] == want["profile"]
    figures = {k: v for k, v in want["summary"].items() if k != "case"}
    assert {k: got["summary"][k] for k in figures} == figures


@pytest.fixture(scope="module", params=["longterm", "lifecycle"])
def base(request):
    """The study and the record of its case of P at 300 km/h from S, without a mix."""
    st = LONGTERM if request.param == "longterm" else LIFECYCLE
    (case,) = expand(_pure(st))
    return st, run_case(case)


def test_a_mix_of_one_member_is_the_study_case_of_that_vehicle_bitwise(base, tmp_path):
    st, want = base
    (case,) = expand(dict(st, mix=ONE))
    assert case.mix is not None and case.vehicle.name == "P" and case.speed == 300 / 3.6
    recs = run_study([case], tmp_path, serial=True)
    _same_run(recs[0], want)
    assert recs[0]["key"] != want["key"]  # the mix is a part of the key
    assert recs[0]["mix"]["members"][0]["share"] == 0.7  # the record holds the mix
    ds = gather(recs, tmp_path, dict(st, mix=ONE))
    assert list(ds["mix"].values) == ["mix"]


def test_a_50_50_mix_of_two_identical_members_is_the_study_case_of_one_bitwise(base):
    st, want = base
    (case,) = expand(dict(st, mix=HALVES))
    assert len(case.mix.merged().members) == 2  # the weighted path is what is tested
    rec = run_case(case)
    _same_run(rec, want)
    a, b = rec["summary"]["members"]  # each member's figures, in the record
    assert a["dynamic_factor_percent"] == b["dynamic_factor_percent"]


def test_the_key_holds_the_mixs_content_not_its_source():
    by_name = expand(dict(LONGTERM, mix="mixed-line"))[0]
    inline = expand(dict(LONGTERM, mix=read_source("traffic", "mixed-line")[0]))[0]
    assert by_name.key == inline.key
    assert by_name.name == "mixed-line-scenario-2"
    assert (by_name.vehicle.name, by_name.speed) == ("P", 300 / 3.6)  # the line member's
    other = read_source("traffic", "mixed-line")[0]
    other["member"][1]["share"] = 0.31
    assert expand(dict(LONGTERM, mix=other))[0].key != by_name.key


def test_a_mix_parameter_varies_its_tables():
    st = dict(LONGTERM, mix="mixed-line", parameters={"mix.member.freight.share": [0.1, 0.5]})
    cases = expand(st)
    assert [c.mix.members[1].share for c in cases] == [0.1, 0.5]
    assert [c.mix.members[0].share for c in cases] == [0.7, 0.7]
    assert len({c.key for c in cases}) == 2
    assert cases[0].name == "mixed-line-scenario-2 [mix.member.freight.share=0.1]"


@pytest.mark.parametrize(
    "change, words",
    [
        ({"mix": {"member": [dict(P300S, speed=300, share=1)]}},
         "mix: member[0].speed: 300 has no unit"),
        ({"mix": {"member": [dict(P300S, share=0)]}}, "mix: member[0].share: must be positive"),
        ({"mix": {"member": [dict(P300S, vehicle="Q", share=1)]}},
         "mix: member[0].vehicle: unknown vehicle 'Q'"),
        ({"mix": 3}, "mix: expected a catalogue mix's name, a mix file or its tables"),
        ({"mix": "no-such-mix"}, "mix: unknown traffic mix 'no-such-mix'"),
        ({"mix": "nowhere/mix.toml"}, "mix: "),
        ({"mix": "mixed-line", "kind": "pass"}, "mix: a traffic mix is for a longterm or "
         "lifecycle study, not kind 'pass'"),
        ({"mix": "mixed-line", "speeds": [200]}, "speeds: not with a mix"),
        ({"mix": "mixed-line", "parameters": {"vehicle.mass": [1]}},
         "'vehicle.mass': not with a mix"),
        ({"parameters": {"mix.member.0.share": [1]}}, "'mix.member.0.share': the study has no mix"),
        ({"mix": "mixed-line", "parameters": {"mix.member.freight.share": [-1]}},
         "mix with mix.member.freight.share=-1: member['freight'].share: must be positive"),
        ({"mix": "mixed-line", "parameters": {"mix.member.9.share": [1]}},
         "'mix.member.9.share': index 9 outside 0..1"),
    ],
)  # fmt: skip
def test_bad_mix_input_is_refused_naming_the_field(change, words):
    with pytest.raises(StudyError) as e:
        expand(dict(_pure(LONGTERM) if "mix" not in change else LONGTERM, **change))
    assert words in str(e.value)


def test_the_study_command_refuses_a_bad_mix_with_exit_2_writing_nothing(cli, tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(
        'name = "m"\nkind = "longterm"\ndesigns = ["scenario-2"]\ntraffic = 1200\n'
        '[[mix.member]]\nvehicle = "P"\nspeed = 300\ndirection = "S"\nshare = 1\n'
    )
    out = tmp_path / "out"
    r = cli("study", study, "--serial", "--out", out)
    r.assert_input_error("mix: member[0].speed: 300 has no unit")
    assert not out.exists()


def test_a_mix_file_in_a_study_is_read_by_the_designs_rule(tmp_path):
    mix = tmp_path / "line.toml"
    mix.write_text('name = "own"\n[[member]]\nvehicle = "P"\nspeed = "300 km/h"\n'
                   'direction = "S"\nshare = 1\n')  # fmt: skip
    (case,) = expand(dict(LONGTERM, mix=str(mix)))
    assert case.mix.name == "own"
    assert json.loads(json.dumps(case.mix.describe()))["members"][0]["speed"] == 300 / 3.6
