"""scripts/ensemble_accuracy.py: a rule's error in an ensemble's statistics, beside the
ensemble's own Monte Carlo error."""

import math

import numpy as np
import pytest

from scripts_loader import load_script


@pytest.fixture(scope="module")
def script():
    return load_script("ensemble_accuracy")


def test_a_shift_of_every_sample_shifts_every_statistic_by_it(script):
    ref = np.random.default_rng(1).normal(10.0, 2.0, 12)
    out = script.compare(ref, ref + 0.25)
    for stat in ("mean", "P50", "P90"):
        assert out[stat]["difference"] == pytest.approx(0.25, abs=1e-12)
    assert out["paired"]["mean"] == pytest.approx(0.25, abs=1e-12)
    assert out["paired"]["se"] == pytest.approx(0.0, abs=1e-12)
    same = script.compare(ref, ref)
    assert all(same[s]["difference"] == 0.0 and same[s]["ratio"] == 0.0
               for s in ("mean", "P50", "P90"))  # fmt: skip


def test_the_standard_error_of_the_mean_is_sigma_over_root_n_at_the_target_size(script):
    """The bootstrap over many samples, scaled to 32: sigma / sqrt(32)."""
    ref = np.random.default_rng(2).normal(0.0, 1.0, 400)
    out = script.compare(ref, ref + 0.1, n_target=32)
    want = ref.std() / math.sqrt(32)
    assert out["mean"]["se"] == pytest.approx(want, rel=0.15)
    assert out["mean"]["ratio"] == pytest.approx(0.1 / out["mean"]["se"])


def test_stats_pairs_the_samples_both_rules_ran_in_their_order(script):
    def record(value, runs):
        return {"summary": dict.fromkeys(script.QUANTITIES, value), "train_runs": runs,
                "cpu_s": 1.0}  # fmt: skip

    runs = {f"benchmark-sample-{i}-S": {"reference": record(float(i), 100)} for i in range(12)}
    for i in (2, 9, 10, 11):  # sample 10 sorts after 9, not after 1
        runs[f"benchmark-sample-{i}-S"]["controlled"] = record(float(i) + 1.0, 10 + i)
    out = script.stats({"runs": runs})
    row = out["rules"]["controlled"]
    assert list(out["rules"]) == ["controlled"]
    assert row["samples"] == [2, 9, 10, 11]
    assert row["train_runs"]["controlled"] == [12, 19, 20, 21]
    assert row["quantities"]["max_sr_mm"]["paired"]["mean"] == pytest.approx(1.0)
