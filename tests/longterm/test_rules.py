"""The re-evaluation rules' contract (longterm/rules.py): a toy third rule (a train run
every k passes) runs through the loop as the built-in rules do, is told of each
tamping, carries its state through a checkpoint; in one step it is the literal rule
with a step it never reaches, bit for bit; the built-in rules are registered peers
that get their triggers and origin in their constructor."""

import inspect
import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from test_maintenance_d1_sd import SHORT, SPEED  # the short transition of that test

from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.controlled import ControlledRule, law_add, law_block
from tracktransition.longterm.loop import HISTORY, RULES
from tracktransition.longterm.maintenance import MaintenancePolicy, Triggers
from tracktransition.longterm.rules import REEVALUATION_RULES, LiteralRule, ReevaluationRule
from tracktransition.registry import scoped_registrations

K = 700  #: passes between the toy rule's train runs [-]
TRAFFIC = 6e3  #: [axle loads]: 1500 passes of the 4-axle vehicle P


@dataclass
class EveryKth:
    """A toy rule: hold the loads of the last train run for K passes, run again."""

    law: object
    k: int
    rejected: int = 0
    steps: int = 0  #: train runs after the first (the learnt state, for the checkpoint)
    restarts: list = field(default_factory=list)
    built: dict = field(default_factory=dict)  #: what for_run was given

    @classmethod
    def for_run(cls, run, law, opt, triggers):
        rule = cls(law, K, built={"triggers": triggers, "origin": run.loop.cycle_start})
        MADE.append(rule)
        return rule

    def advance(self, run, r, remaining):
        loop = run.loop
        loads, weights = run.loads(r), run.column_weights
        k = min(self.k, remaining)
        block = law_block(self.law, loop.law_state, loads, weights)
        loop.settlement = run.spread(loop.settlement[run.settles] + block.increments(k))
        law_add(self.law, loop.law_state, loads, k, weights)
        loop.passes_done += k
        self.steps += 1
        return run.evaluate(run.res.traffic[-1] + k * r.axles)

    def restart(self, traffic):
        self.restarts.append(traffic)

    def state(self):
        return {"steps": np.array(self.steps)}

    def restore(self, arrays):
        self.steps = int(arrays["steps"])


MADE: list = []  #: the toy rules built, in order


@pytest.fixture
def toy():
    MADE.clear()
    with scoped_registrations(REEVALUATION_RULES):
        REEVALUATION_RULES.register(EveryKth, name="every-k")
        yield "every-k"
    assert "every-k" not in REEVALUATION_RULES


@pytest.fixture(scope="module")
def design():
    return load_design(SHORT)


def _run(design, rule, policy=MaintenancePolicy(), **kw):
    opt = {"traffic_axles": TRAFFIC, "reevaluation": rule} | kw.pop("opt", {})
    return run_longterm(design, load_vehicle("P"), SPEED, "S", LongTermOptions(**opt),
                        maintenance=policy, **kw)  # fmt: skip


def _same(a, b):
    for k in HISTORY:
        np.testing.assert_array_equal(np.asarray(getattr(a, k)), np.asarray(getattr(b, k)), k)
    assert [e.to_dict() for e in a.events] == [e.to_dict() for e in b.events]


def test_the_toy_rule_runs_a_train_every_k_passes(design, toy):
    res = _run(design, toy)
    axles = 4  # vehicle P
    passes = round(TRAFFIC / axles)
    expected = [min(i * K, passes) * axles for i in range(math.ceil(passes / K) + 1)]
    assert res.traffic == expected
    assert res.completed and res.rejected == 0
    assert MADE[-1].steps == res.reevaluations == math.ceil(passes / K)
    assert np.all(np.diff(res.max_settlement) > 0)  # the loads of each run settle the track


def test_one_step_of_the_toy_rule_is_the_literal_rule_with_a_step_it_never_reaches(design, toy):
    one = _run(design, toy, opt={"traffic_axles": 0.5 * K * 4})  # within one toy step
    literal = _run(design, "literal", opt={"traffic_axles": 0.5 * K * 4, "delta_s": 1.0})
    assert one.reevaluations == literal.reevaluations == 1
    _same(one, literal)


def test_the_toy_rule_is_told_of_each_tamping(design, toy):
    policy = MaintenancePolicy(interval=2e3, d1_trigger=0.05)
    res = _run(design, toy, policy)
    assert [e.reason for e in res.events] == ["interval", "interval"]
    rule = MADE[-1]
    assert rule.restarts == [e.axle_loads for e in res.events]
    assert rule.built == {"triggers": Triggers(d1=0.05), "origin": 0.0}
    # the loop ends each step at the next scheduled tamping
    assert {e.axle_loads for e in res.events} <= set(res.traffic)


def test_the_toy_rules_state_goes_through_a_checkpoint(design, toy, tmp_path):
    whole = _run(design, toy)
    steps = MADE[-1].steps
    store = NpzCheckpoint(tmp_path / "checkpoint.npz")
    part = _run(design, toy, opt={"max_reevaluations": 1}, store=store)
    assert not part.completed
    done = _run(design, toy, store=store, resume=True)
    assert done.completed and MADE[-1].steps == steps  # counted on from the checkpoint
    _same(done, whole)


def test_the_built_in_rules_are_registered_peers():
    members = {n for n, _ in inspect.getmembers(ReevaluationRule) if not n.startswith("_")}
    assert {"for_run", "advance", "restart", "state", "restore"} <= members
    assert tuple(REEVALUATION_RULES) == RULES == ("controlled", "literal")
    assert REEVALUATION_RULES.get("controlled") is ControlledRule
    assert REEVALUATION_RULES.get("literal") is LiteralRule
    for name in RULES:
        cls = REEVALUATION_RULES.get(name)
        for m in members - {"rejected"}:
            mine = inspect.signature(getattr(cls, m)).parameters
            theirs = inspect.signature(getattr(ReevaluationRule, m)).parameters
            assert list(mine) == list(theirs), (name, m)


def test_an_unknown_rule_is_refused_naming_the_registered_ones(toy):
    with pytest.raises(ValueError, match="reevaluation: must be 'controlled', 'literal' or "
                                         "'every-k'"):  # fmt: skip
        LongTermOptions(reevaluation="every-2")
    assert LongTermOptions(reevaluation=toy).reevaluation == toy


def test_the_literal_rule_learns_nothing():
    rule = LiteralRule(law=None, delta_s=0.2e-3)
    assert rule.state() == {} and rule.rejected == 0
    rule.restore({})
    with pytest.raises(ValueError, match="keeps no state"):
        rule.restore({"jac": np.eye(2)})


class _Spy(ControlledRule):
    """The controlled rule, as built for a run, kept to look at."""

    @classmethod
    def for_run(cls, run, law, opt, triggers):
        rule = super().for_run(run, law, opt, triggers)
        MADE.append(rule)
        return rule


@pytest.mark.slow  # two controlled runs with tamping (about 15 s)
def test_the_controlled_rule_gets_its_triggers_in_its_constructor(design):
    MADE.clear()
    policy = MaintenancePolicy(trigger=5e-3, interval=2e3, d1_trigger=0.05)
    opt = {"traffic_axles": 5e3, "tolerance": 0.2e-3, "delta_s": 0.5e-3}
    with scoped_registrations(REEVALUATION_RULES):
        REEVALUATION_RULES.register(_Spy, name="spy")
        spied = _run(design, "spy", policy, opt=opt)
    plain = _run(design, "controlled", policy, opt=opt)
    _same(spied, plain)  # the loop sees the protocol only
    rule = MADE[-1]
    assert (rule.thresholds, rule.d1_trigger, rule.d1_sd_trigger) == ({"trigger": 5e-3}, 0.05,
                                                                      math.inf)  # fmt: skip
    assert spied.events and rule.origin == spied.events[-1].axle_loads  # restart after tamping
