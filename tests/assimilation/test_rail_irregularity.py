"""The rail irregularity of an assimilation is the run's (``Problem.irregularity``), no
longer its train-run options': the assimilation's key, a calibration's digest of the
options and a life started from the calibration describe and run it as when the options
held it, and none of it takes the deprecated path (no DeprecationWarning)."""

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tracktransition import api
from tracktransition.assimilation import Prior, Problem, Settings, assimilate, run_member
from tracktransition.assimilation.calibrated import CalibratedTrackError, pass_options_sha1
from tracktransition.assimilation.reference import closed_form
from tracktransition.assimilation.run import _key
from tracktransition.assimilation.twin import twin_surveys, twin_truth
from tracktransition.digest import canonical
from tracktransition.dynamics.setup import PassOptions
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.assimilation_files import read_calibration, write_assimilation_results
from tracktransition.io.provenance import described
from tracktransition.longterm.loop import LongTermOptions

MGT = 1e6 / 19.5
DESIGN = Path(__file__).parent / "short.toml"
SURVEYS = np.array([0.0, 0.1, 0.2]) * MGT
#: coarse, so that the real runs below stay short
OPT = LongTermOptions(tolerance=0.2e-3)


@pytest.fixture(scope="module")
def profile():
    return api.rail_irregularity(load_design(DESIGN), spectrum="german-low", seed=7)


def _problem(**kw) -> Problem:
    d, v = load_design(DESIGN), load_vehicle("P")
    return Problem(d, v, 300 / 3.6, "S", OPT, free=("n0",), stops=tuple(SURVEYS), **kw)


def _old(profile) -> Problem:
    with pytest.warns(DeprecationWarning, match="irregularity"):
        options = PassOptions(irregularity=profile)
    return _problem(pass_options=options)


@pytest.fixture(scope="module")
def calibration(tmp_path_factory, profile):
    """A closed-form assimilation of a twin over the profile, written out."""
    p = _problem(irregularity=profile)
    truth = twin_truth(p, Prior(), seed=4)
    sv = twin_surveys(p, truth, SURVEYS, noise=0.3e-3, forward=closed_form)
    settings = Settings(members=8, iterations=1, horizon=0.3 * MGT)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        a = assimilate(p, sv, Prior(), settings, forward=closed_form)
        folder = tmp_path_factory.mktemp("irr") / "cal"
        write_assimilation_results(folder, a)
    return a, sv, settings, folder


def test_a_profile_in_the_options_is_taken_as_the_problems(profile):
    old, new = _old(profile), _problem(irregularity=profile)
    assert old.pass_options == PassOptions() and old.irregularity[1] is profile[1]
    assert canonical(old.pass_content) == canonical(new.pass_content)
    # the content describes the options holding the profile, as before
    assert canonical(new.pass_content)["irregularity"][1] == canonical(profile[1])
    with pytest.raises(ValueError, match="irregularity: given twice"):
        _problem(pass_options=old.pass_content, irregularity=profile)


def test_the_key_and_the_digest_are_those_of_the_options_holding_the_profile(calibration, profile):
    a, sv, settings, folder = calibration
    assert a.key == _key(_old(profile), sv, Prior(), settings)
    assert a.key != _key(_problem(), sv, Prior(), settings)  # the profile is in the key
    cal = read_calibration(folder)
    assert cal.key == a.key
    with pytest.warns(DeprecationWarning):
        held = PassOptions(irregularity=profile)
    assert cal.pass_options_sha1 == pass_options_sha1(held)
    d, v = load_design(DESIGN), load_vehicle("P")
    p = cal.problem(d, v, 300 / 3.6, "S", irregularity=profile)
    assert p.irregularity[1] is profile[1] and p.pass_options == PassOptions()
    with pytest.raises(CalibratedTrackError, match="pass_options"):
        cal.problem(d, v, 300 / 3.6, "S")  # a smooth rail is not the calibration's


@pytest.mark.filterwarnings("ignore:the time step")  # the loop's default step: not the point
def test_a_members_run_over_the_profile_is_that_of_the_options_holding_it(profile):
    z = np.zeros(_problem().n_sleepers + 1)
    short = {"stops": (0.0, 0.05 * MGT)}  # a short run: three of them
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        new = run_member(replace(_problem(irregularity=profile), **short), z, 0.05 * MGT)
    old = run_member(replace(_old(profile), **short), z, 0.05 * MGT)
    smooth = run_member(replace(_problem(), **short), z, 0.05 * MGT)
    assert new.error == old.error == smooth.error == ""
    np.testing.assert_array_equal(new.at_surveys, old.at_surveys)  # bit for bit
    assert new.max_sr.tolist() == old.max_sr.tolist()
    assert not np.array_equal(new.at_surveys, smooth.at_surveys)  # the profile was run


@pytest.mark.filterwarnings("ignore:the time step")
def test_a_life_from_the_calibration_runs_over_its_profile_without_a_warning(calibration, profile):
    _, _, _, folder = calibration
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        lc = api.lifecycle(DESIGN, traffic_rate="1 MGT/year", years=0.05, maintenance="never",
                           costs=None, calibration=folder, irregularity=profile)  # fmt: skip
    res = lc.result.longterm
    assert res.traffic[0] == pytest.approx(SURVEYS[-1], abs=4)  # the nearest train pass
    assert lc.result.years(res.traffic[-1]) == pytest.approx(0.05, abs=1e-4)
    # the provenance records the options with the profile among them, as before
    with pytest.warns(DeprecationWarning):
        held = PassOptions(irregularity=profile)
    assert lc.provenance["pass_options"] == described(held)
    assert lc.provenance["pass_options"]["irregularity"] == described(profile)
    with pytest.raises(CalibratedTrackError, match="pass_options"):
        api.lifecycle(DESIGN, traffic_rate="1 MGT/year", years=0.05, maintenance="never",
                      costs=None, calibration=folder)  # fmt: skip
