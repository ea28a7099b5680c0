"""A calibration under a traffic mix (issue 22 §0): the forward model's runs carry the
mix, so that a mix of one member, and a 50/50 mix of two identical members, calibrate to
the bit as the one train does; the calibration records the mix, and a decision on it
runs under the same mix and is refused under another (the difference named) or none."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tracktransition.assimilation import Prior, Problem, Settings, assimilate, run_member
from tracktransition.assimilation.calibrated import CalibratedTrackError, survey_state
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import read_calibration, write_assimilation_results
from tracktransition.longterm.loop import LongTermOptions
from tracktransition.longterm.traffic import Member, TrafficMix

DESIGN = Path(__file__).parent / "short.toml"
P = load_vehicle("P")
SPEED = 300 / 3.6
ONE = TrafficMix((Member(P, SPEED, "S", 0.7),), "one")
# two members of one vehicle under two names: two train runs, not merged
HALVES = TrafficMix(
    (Member(P, SPEED, "S", 0.5), Member(replace(P, name="P-twin"), SPEED, "S", 0.5)), "halves"
)
MIXES = {"one member": ONE, "two identical halves": HALVES}
#: surveys in axle loads: a few train runs each (the loop's re-evaluations stop there)
SURVEYS = np.array([0.0, 1000.0, 2000.0])


def _problem(mix=None):
    opt = LongTermOptions(tolerance=0.05e-3)
    return Problem(load_design(DESIGN), P, SPEED, "S", opt, mix=mix)


@pytest.fixture(scope="module")
def surveys():
    """Surveys of a hidden gamma field (the closed form: the data only, the same for all)."""
    p = _problem()
    return twin_surveys(p, twin_truth(p, Prior(), seed=4), SURVEYS, noise=0.05e-3,
                        forward=closed_form)  # fmt: skip


def _runs_equal(got, want):
    for k in ("at_surveys", "traffic", "max_sr", "max_settlement", "level_at_surveys"):
        np.testing.assert_array_equal(getattr(got, k), getattr(want, k), err_msg=k, strict=True)
    assert got.exceeded == want.exceeded and not got.error and not want.error


@pytest.mark.parametrize("name", list(MIXES))
def test_a_members_run_under_the_mix_is_the_one_trains_bitwise(name):
    p = replace(_problem(), stops=tuple(SURVEYS))
    params = twin_truth(p, Prior(), seed=9)
    want = run_member(p, params, SURVEYS[-1])
    under = replace(p, mix=MIXES[name])
    _runs_equal(run_member(under, params, SURVEYS[-1]), want)
    # the state at the last survey, which a decision starts from, too
    (_, _, s0), (_, _, s1) = survey_state(p, params), survey_state(under, params)
    assert s1.traffic == s0.traffic and s1.passes_done == s0.passes_done
    np.testing.assert_array_equal(s1.settlement, s0.settlement)
    assert s1.law_state.keys() == s0.law_state.keys()
    for k in s0.law_state:
        np.testing.assert_array_equal(s1.law_state[k], s0.law_state[k], err_msg=k)


def _calibrate(surveys, mix=None, forward=run_member):
    settings = Settings(members=4, iterations=1, horizon=2500.0)
    return assimilate(_problem(mix), surveys, Prior(), settings, forward=forward)


@pytest.fixture(scope="module")
def pure(surveys):
    return _calibrate(surveys)


def _same_calibration(got, want):
    np.testing.assert_array_equal(got.params, want.params, strict=True)
    np.testing.assert_array_equal(got.predicted, want.predicted, strict=True)
    for a, b in zip(got.posterior, want.posterior, strict=True):
        _runs_equal(a, b)
    assert got.key != want.key  # the mix is a part of the key of the stored runs


@pytest.mark.slow  # 8 member runs of the loop twice: some 30 s on 2 cores
def test_a_tiny_calibration_under_a_mix_of_one_member_is_the_one_trains_bitwise(pure, surveys):
    _same_calibration(_calibrate(surveys, ONE), pure)


@pytest.mark.slow
def test_a_tiny_calibration_under_two_identical_halves_is_the_one_trains_bitwise(pure, surveys):
    _same_calibration(_calibrate(surveys, HALVES), pure)


@pytest.fixture(scope="module")
def under_mix(tmp_path_factory, surveys):
    """A calibration folder written under the mix ``one`` (the closed form: fast)."""
    out = tmp_path_factory.mktemp("mix") / "cal"
    write_assimilation_results(out, _calibrate(surveys, ONE, closed_form))
    return out


def test_the_calibration_records_its_mix(under_mix):
    cal = read_calibration(under_mix)
    assert cal.mix == ONE.describe()
    assert (cal.vehicle, cal.speed, cal.direction) == ("P", SPEED, "S")  # the line member's


def test_a_decision_runs_under_the_same_mix_only(under_mix):
    cal = read_calibration(under_mix)
    d = load_design(DESIGN)
    cal.problem(d, P, SPEED, "S", mix=ONE)  # the same mix: taken
    renamed = TrafficMix((Member(P, SPEED, "S", 0.7, "passenger"),), "renamed")
    assert cal.problem(d, P, SPEED, "S", mix=renamed).mix is renamed  # names aside
    refusals = {
        TrafficMix((Member(P, SPEED, "S", 0.5),), "one"): "member[0].share is 0.5, the "
        "calibration's 0.7",
        TrafficMix((Member(P, 200 / 3.6, "S", 0.7),), "one"): "member[0].speed is 200 km/h, "
        "the calibration's 300 km/h",
        HALVES: "2 members, the calibration's 1",
    }
    for mix, words in refusals.items():
        with pytest.raises(CalibratedTrackError) as e:
            cal.check_train(P, SPEED, "S", mix)
        assert words in str(e.value), str(e.value)
    with pytest.raises(CalibratedTrackError) as e:
        cal.check_train(P, SPEED, "S")  # no mix
    assert "made under the traffic mix 'one' (1 members): give the same mix" in str(e.value)


def test_a_mix_on_a_calibration_of_one_train_is_refused(surveys, tmp_path):
    out = tmp_path / "cal"
    write_assimilation_results(out, _calibrate(surveys, None, closed_form))
    cal = read_calibration(out)
    assert cal.mix is None
    with pytest.raises(CalibratedTrackError, match=r"made with one train .* not a traffic mix"):
        cal.check_train(P, SPEED, "S", ONE)
    cal.check_train(P, SPEED, "S")  # its train: taken


def test_a_search_on_the_calibration_takes_a_base_under_its_mix(under_mix, tmp_path):
    """uncertainty and optimise check their base case (a study table) by check_base: a
    base naming the calibration's mix is taken, one without a mix refused."""
    from tracktransition.studies.posterior import check_base
    from tracktransition.studies.spec import StudyError, single_case

    mix = tmp_path / "one.toml"
    mix.write_text('name = "one"\n[[member]]\nvehicle = "P"\nspeed = "300 km/h"\n'
                   'direction = "S"\nshare = 0.7\n')  # fmt: skip
    cal = read_calibration(under_mix)
    base = {"kind": "longterm", "designs": [str(DESIGN)], "traffic": 3000}
    check_base(cal, single_case(dict(base, mix=str(mix)), {}))
    with pytest.raises(StudyError, match="give the same mix"):
        check_base(cal, single_case(base, {}))
