"""The checkpoint key sees the whole input: two long irregularity profiles that numpy
prints alike do not share a checkpoint."""

import numpy as np
import pytest

import tracktransition.longterm.loop as lt
from tracktransition.dynamics.setup import PassOptions
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.longterm import CheckpointError, LongTermOptions, run_longterm
from tracktransition.settlement.contract import default_law

OPT = LongTermOptions(traffic_axles=100.0)
SPEED = 300 / 3.6


class _Held:
    """A checkpoint store in memory."""

    def __init__(self, checkpoint):
        self.checkpoint = checkpoint

    def load(self):
        return self.checkpoint

    def save(self, checkpoint):
        self.checkpoint = checkpoint


def _profiles(n=4001):
    x = np.linspace(-80.0, 240.0, n)
    a = 1e-4 * np.sin(x)
    b = a.copy()
    b[n // 2 - 5 : n // 2 + 5] -= 5e-3  # a 5 mm dip
    return x, a, b


def _resume(held, x, eta):
    po = PassOptions(irregularity=(x, eta))
    d, v = load_design("scenario-2"), load_vehicle("P")
    run_longterm(d, v, SPEED, "S", OPT, pass_options=po, store=held, resume=True)


@pytest.mark.filterwarnings("ignore:PassOptions\\(irregularity=:DeprecationWarning")  # as before
def test_a_checkpoint_of_another_long_profile_is_refused():
    x, a, b = _profiles()
    assert repr(PassOptions(irregularity=(x, a))) == repr(PassOptions(irregularity=(x, b)))
    d, v = load_design("scenario-2"), load_vehicle("P")
    key = lt._input_key(d, v, SPEED, "S", PassOptions(irregularity=(x, a)), OPT, default_law())
    # a checkpoint of profile a, without a law state: resuming it with a's inputs
    # passes the key and then fails on the state (damaged), before any train run
    held = _Held(lt.Checkpoint(key, "", np.zeros(0), {}, 1, 1e-4, {}))
    with pytest.raises(CheckpointError, match=r"is damaged|does not match this track"):
        _resume(held, x.copy(), a.copy())
    with pytest.raises(CheckpointError, match="other inputs"):
        _resume(held, x, b)


@pytest.mark.filterwarnings("ignore:PassOptions\\(irregularity=:DeprecationWarning")  # as before
def test_a_profile_given_to_the_run_keys_as_one_in_the_options_did():
    # the key of a checkpoint written when the options held the profile
    x, a, b = _profiles()
    d, v = load_design("scenario-2"), load_vehicle("P")
    key = lt._input_key(d, v, SPEED, "S", PassOptions(irregularity=(x, a)), OPT, default_law())
    held = _Held(lt.Checkpoint(key, "", np.zeros(0), {}, 1, 1e-4, {}))
    with pytest.raises(CheckpointError, match=r"is damaged|does not match this track"):
        run_longterm(d, v, SPEED, "S", OPT, store=held, resume=True, irregularity=(x, a))
    with pytest.raises(CheckpointError, match="other inputs"):
        run_longterm(d, v, SPEED, "S", OPT, store=held, resume=True, irregularity=(x, b))
