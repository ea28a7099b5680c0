"""The long-term loop: support classes, resume, checkpoints, bad input."""

import numpy as np
import pytest
from pydantic import ValidationError

import tracktransition.longterm.loop as lt
from tracktransition.dynamics.setup import DynamicsError
from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.longterm import CheckpointError, LongTermOptions, run_longterm
from tracktransition.settlement import VarandasLaw
from tracktransition.track.layout import resolve_layout

SHORT = LongTermOptions(traffic_axles=2000.0)
LITERAL = LongTermOptions(traffic_axles=2000.0, reevaluation="literal")


def _gamma(design):
    lay = resolve_layout(load_design(design))
    seats = lt.settling_seats(lay)
    g = VarandasLaw().gamma(lay.support_bedding[seats], lay.settlement_factor[seats])
    return dict(zip(lay.number[seats], g))


def test_gamma_follows_the_support():
    g = _gamma("standard")
    assert g[40] == 10e-3  # open track on normal subgrade
    assert 90 not in g and 150 not in g  # glued ballast does not settle (factor 0)
    assert 200 not in g  # ballastless track
    gb = _gamma("benchmark")
    assert gb[150] == 5e-3 and gb[140] == 10e-3  # on the HBL: stiff support


@pytest.fixture(scope="module")
def uninterrupted():
    return run_longterm(load_design("scenario-2"), load_vehicle("P"), 300 / 3.6, "S", SHORT)


def test_the_literal_rule_settles_in_steps_of_delta_s():
    r = run_longterm(load_design("scenario-2"), load_vehicle("P"), 300 / 3.6, "S", LITERAL)
    assert r.completed and r.traffic[-1] == pytest.approx(2000.0, abs=4)
    steps = np.diff(r.max_settlement)
    # whole passes: on fresh ballast one or a few passes already overshoot delta_s
    assert np.all(steps <= 2 * LITERAL.delta_s)
    assert np.all(steps[3:-1] <= LITERAL.delta_s * 1.05)
    assert r.max_settlement[-1] > 0 and r.reevaluations >= 3
    assert LongTermOptions(reevaluation="settlement").reevaluation == "literal"  # older name


def test_the_controlled_rule_grows_its_step_within_the_largest(uninterrupted):
    r = uninterrupted
    assert r.completed and r.traffic[-1] == pytest.approx(2000.0, abs=4)
    steps = np.diff(r.max_settlement)
    assert np.all(steps > 0) and np.all(steps <= SHORT.max_step * 1.01)
    assert steps.max() > 1.5 * SHORT.delta_s  # it does not stay at the literal step


def test_resume_gives_the_uninterrupted_result(tmp_path, uninterrupted):
    ck = NpzCheckpoint(tmp_path / "ck.npz")
    d, v = load_design("scenario-2"), load_vehicle("P")
    part = run_longterm(
        d, v, 300 / 3.6, "S", LongTermOptions(traffic_axles=2000.0, max_reevaluations=3), store=ck
    )
    assert not part.completed and ck.exists()
    full = run_longterm(d, v, 300 / 3.6, "S", SHORT, store=ck, resume=True)
    assert full.traffic == uninterrupted.traffic
    assert np.allclose(full.settlement[-1], uninterrupted.settlement[-1], rtol=0, atol=1e-15)
    assert full.summary() == uninterrupted.summary()


def test_the_checkpoint_records_the_law(tmp_path):
    ck = NpzCheckpoint(tmp_path / "ck.npz")
    d, v = load_design("scenario-2"), load_vehicle("P")
    run_longterm(
        d,
        v,
        300 / 3.6,
        "S",
        LongTermOptions(traffic_axles=500.0),
        store=ck,
        law=VarandasLaw(n0=2e5),
    )
    cp = ck.load()
    assert '"law": "varandas"' in cp.law and '"n0": 200000.0' in cp.law
    with pytest.raises(CheckpointError, match="other inputs"):
        run_longterm(
            d,
            v,
            300 / 3.6,
            "S",
            LongTermOptions(traffic_axles=500.0),
            store=ck,
            resume=True,
            law=VarandasLaw(n0=1e6),
        )


def test_foreign_or_corrupt_checkpoint(tmp_path):
    ck = tmp_path / "ck.npz"
    ck.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="cannot read"):
        run_longterm(
            load_design("scenario-2"),
            load_vehicle("P"),
            300 / 3.6,
            "S",
            SHORT,
            store=NpzCheckpoint(ck),
            resume=True,
        )


@pytest.mark.parametrize("kw", [{"traffic_axles": 0.0}, {"traffic_axles": -1.0}, {"delta_s": 0.0}])
def test_bad_options(kw):
    with pytest.raises(ValueError):
        LongTermOptions(**kw)


def test_bad_law_parameters():
    with pytest.raises(ValidationError, match="n0"):
        VarandasLaw(n0=-1.0)


def test_a_failing_run_keeps_the_last_checkpoint(tmp_path, monkeypatch, uninterrupted):
    real, calls = lt.run_pass, []

    def failing(*a, **kw):
        calls.append(1)
        if len(calls) == 4:
            raise DynamicsError("diverged at step 12")
        return real(*a, **kw)

    ck = NpzCheckpoint(tmp_path / "ck.npz")
    d, v = load_design("scenario-2"), load_vehicle("P")
    monkeypatch.setattr(lt, "run_pass", failing)
    with pytest.raises(DynamicsError, match=r"diverged at step 12.*checkpoint.*intact"):
        run_longterm(d, v, 300 / 3.6, "S", SHORT, store=ck)
    before = ck.path.read_bytes()
    monkeypatch.setattr(lt, "run_pass", real)
    full = run_longterm(d, v, 300 / 3.6, "S", SHORT, store=ck, resume=True)
    assert full.summary() == uninterrupted.summary()
    assert before != ck.path.read_bytes()


def test_controlled_rule_fewer_runs_close_to_a_fine_literal_run():
    """Against the literal rule with a step fine enough to be converged."""
    d, v = load_design("scenario-2"), load_vehicle("P")
    opt = LongTermOptions(traffic_axles=2e4, reevaluation="literal", delta_s=0.05e-3)
    fine = run_longterm(d, v, 300 / 3.6, "S", opt)
    ctl = run_longterm(d, v, 300 / 3.6, "S", LongTermOptions(traffic_axles=2e4))
    assert ctl.reevaluations + ctl.rejected < fine.reevaluations / 3
    assert ctl.max_settlement[-1] == pytest.approx(fine.max_settlement[-1], rel=0.01)
    assert ctl.max_gap[-1] == pytest.approx(fine.max_gap[-1], abs=0.02e-3)
    assert ctl.traffic[-1] == fine.traffic[-1]


@pytest.mark.parametrize(
    "kw",
    [{"reevaluation": "sometimes"}, {"tolerance": 0.0}, {"substep": -1.0}, {"max_step": 0.0}],
)
def test_bad_rule_options(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        LongTermOptions(**kw)


@pytest.mark.slow
def test_stop_at_a_threshold_ends_the_run_there():
    opt = LongTermOptions(traffic_axles=1.5e6, stop_at="SR_A")
    r = run_longterm(load_design("scenario-3"), load_vehicle("P"), 300 / 3.6, "S", opt)
    s = r.summary()
    assert r.completed and s.axle_loads < 1.5e6
    assert r.max_sr[-1] > r.thresholds["SR_A"] >= r.max_sr[-2]
    assert s.SR_A_exceeded_at_axle_loads <= s.axle_loads
    with pytest.raises(ValueError, match="stop_at"):
        LongTermOptions(stop_at="SR_B")
