"""A damaged checkpoint is refused before a run continues from it, naming the field:
a field not as written (its digest differs), and, in a file without digests, every
array checked for its shape, finiteness and agreement with the others."""

import numpy as np
import pytest

from tracktransition.inputs import load_design, load_vehicle
from tracktransition.io.checkpoint import NpzCheckpoint
from tracktransition.longterm import LongTermOptions, run_longterm
from tracktransition.longterm.loop import CheckpointError

OPT = LongTermOptions(traffic_axles=3e4, max_reevaluations=2)


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """The arrays of a sound checkpoint of a run stopped after two re-evaluations."""
    path = tmp_path_factory.mktemp("good") / "checkpoint.npz"
    run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S", OPT,
                 store=NpzCheckpoint(path))  # fmt: skip
    with np.load(path) as z:
        return {k: z[k].copy() for k in z.files}


def _damaged(tmp_path, arrays, digests=False, **changes):
    """The checkpoint with fields changed; without its digests unless asked (as a file
    written before digests, or by another program), so that the field checks act."""
    data = dict(arrays) | changes
    if not digests:
        data.pop("digests")
    path = tmp_path / "checkpoint.npz"
    np.savez(path, **data)
    return NpzCheckpoint(path)


def _resume(store):
    return run_longterm(load_design("benchmark"), load_vehicle("P"), 300 / 3.6, "S", OPT,
                        store=store, resume=True)  # fmt: skip


def test_a_sound_checkpoint_reads_back(tmp_path, good):
    for digests in (True, False):
        cp = _damaged(tmp_path, good, digests=digests).load()
        assert cp.step > 0 and len(cp.history["traffic"]) == 3 and not cp.completed


@pytest.mark.parametrize(
    "field, change",
    [
        ("step", lambda a: a * 2),  # plausible values: only the digest can tell
        ("law_counts", lambda a: a[::-1]),
        ("history_max_sr", lambda a: a * 1.001),
        ("rule_jac", lambda a: -a),
        ("key", lambda a: np.array(str(a).upper())),
    ],
)
def test_a_field_not_as_written_is_named_however_plausible(tmp_path, good, field, change):
    with pytest.raises(CheckpointError) as e:
        _damaged(tmp_path, good, digests=True, **{field: change(good[field])}).load()
    assert f"the checkpoint is damaged: '{field}' is not as written" in str(e.value)
    with pytest.raises(CheckpointError, match="'settlement', 'step' are not as written"):
        _damaged(tmp_path, good, digests=True, step=good["step"] * 2,
                 settlement=good["settlement"] * 2).load()  # fmt: skip


def _with_nan(a, index=0):
    a = np.array(a, float)
    a.flat[index] = np.nan
    return a


@pytest.mark.parametrize(
    "field, value, words",
    [
        ("step", np.array(np.nan), "'step' is nan"),
        ("step", np.array(0.0), "'step' is 0.0"),
        ("step", np.array(-2e-4), "'step' is -0.0002"),
        ("passes_done", np.array(-3), "'passes_done' is -3"),
        ("passes_done", np.array(np.nan), "'passes_done' is nan"),
        ("next_stop", np.array(np.nan), "'next_stop' is nan"),
        ("cycle_start", np.array(np.inf), "'cycle_start' is inf"),
        ("settlement", "nan", "'settlement' holds nan at [0]"),
        ("settlement", "2d", "'settlement' has shape"),
        ("history_traffic", "short", "history' entries have different lengths (traffic 2,"),
        ("history_max_sr", "nan", "'history_max_sr' holds nan"),
        ("history_gap", "short", "different lengths"),
        ("history_dynamic_factor", "inf", "'history_dynamic_factor' holds inf"),
        ("history_traffic", "decreasing", "'history_traffic' does not grow"),
        ("history_max_gap", "scaled", "'history_max_gap' does not agree with the profiles"),
        ("history_unsupported", "scaled", "'history_unsupported' does not agree"),
        ("law_levels", "nan", "'law_levels' holds nan"),
        ("rule_jac", "inf", "'rule_jac' holds inf"),
    ],
)
def test_a_damaged_field_is_named(tmp_path, good, field, value, words):
    a = good[field]
    if isinstance(value, str):
        value = {
            "nan": lambda: _with_nan(a),
            "inf": lambda: np.where(np.arange(a.size).reshape(a.shape) == 0, np.inf, a),
            "2d": lambda: a.reshape(1, -1),
            "short": lambda: a[:-1],
            "decreasing": lambda: a[::-1],
            "scaled": lambda: a * 2 + 1,
        }[value]()
    with pytest.raises(CheckpointError) as e:
        _damaged(tmp_path, good, **{field: value}).load()
    assert "the checkpoint is damaged" in str(e.value) and words in str(e.value)
    assert str(tmp_path / "checkpoint.npz") in str(e.value)


@pytest.mark.parametrize(
    "field, change, words",
    [
        ("settlement", lambda a: a[:-1], "'settlement' has 306 seats; this track has 307"),
        ("settlement", lambda a: a * 1.01, "'settlement' differs from the last"),
        ("history_settlement", lambda a: a[:, :-1], "has 240 seats; this track has 241"),
        ("history_versine", lambda a: a[:, :-1], "'history_versine' has 240 seats"),
    ],
)
def test_a_checkpoint_that_does_not_fit_the_track_is_refused_on_resume(tmp_path, good, field,
                                                                        change, words):  # fmt: skip
    store = _damaged(tmp_path, good, **{field: change(good[field])})
    before = store.path.read_bytes()
    with pytest.raises(CheckpointError, match="the checkpoint is damaged") as e:
        _resume(store)
    assert words in str(e.value)
    assert store.path.read_bytes() == before


def test_a_file_that_is_no_checkpoint(tmp_path):
    path = tmp_path / "checkpoint.npz"
    path.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(CheckpointError, match="cannot read the checkpoint"):
        NpzCheckpoint(path).load()
