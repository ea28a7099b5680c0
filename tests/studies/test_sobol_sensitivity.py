"""Sobol indices: the Ishigami function's known indices through the same functions the
command uses; a cheap run of the model; bad input."""

import math

import numpy as np
import pytest

import tracktransition as tt
from tracktransition.studies.search import Variable
from tracktransition.studies.sensitivity import read_sensitivity, sobol_indices, sobol_points
from tracktransition.studies.spec import StudyError

PI = math.pi
A, B = 7.0, 0.1
#: Ishigami and Homma (1990): the closed-form variance decomposition.
_V = A**2 / 8 + B * PI**4 / 5 + B**2 * PI**8 / 18 + 0.5
_V1 = 0.5 * (1 + B * PI**4 / 5) ** 2
_V2 = A**2 / 8
_V13 = B**2 * PI**8 * (1 / 18 - 1 / 50)
S1 = np.array([_V1, _V2, 0.0]) / _V
ST = np.array([_V1 + _V13, _V2, _V13]) / _V


def ishigami(x):
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_ishigami_indices_within_their_confidence_intervals():
    inputs = [Variable(f"x{i}", (f"design.x{i}",), -PI, PI) for i in range(3)]
    x = sobol_points(inputs, 1024, seed=7)
    assert x.shape == (1024 * 5, 3)
    assert x.min() >= -PI and x.max() <= PI
    ix = sobol_indices(inputs, ishigami(x), "y", 0.95, seed=7)
    assert np.all(np.abs(ix.S1 - S1) <= ix.S1_conf), (ix.S1, ix.S1_conf, S1)
    assert np.all(np.abs(ix.ST - ST) <= ix.ST_conf), (ix.ST, ix.ST_conf, ST)
    assert np.all(ix.S1_conf < 0.1)


def test_log_inputs_are_sampled_in_log_space():
    v = Variable("k", ("design.k",), 10.0, 1000.0, "kN/mm", log=True)
    x = sobol_points([v, Variable("z", ("design.z",), 0.0, 1.0)], 256, seed=1)[:, 0]
    assert 10.0 <= x.min() and x.max() <= 1000.0
    assert np.mean(x < 100.0) == pytest.approx(0.5, abs=0.05)  # the geometric middle


def test_failed_points_give_no_indices():
    inputs = [Variable(f"x{i}", (f"design.x{i}",), -PI, PI) for i in range(2)]
    y = np.ones(8 * 4)
    y[3] = np.nan
    ix = sobol_indices(inputs, y)
    assert ix.n_failed == 1 and np.isnan(ix.S1).all()


TABLE = {
    "search": "sensitivity",
    "samples": 4,
    "outputs": ["max_adjacent_deflection_difference_mm"],
    "base": {"kind": "static", "design": "ideal-transition"},
    "inputs": {
        "pad": {
            "paths": ["design.sections.ballasted track.pad.stiffness"],
            "low": "30 kN/mm",
            "high": "90 kN/mm",
        },
        "subgrade": {
            "paths": ["design.sections.ballasted track.subgrade.bedding_modulus"],
            "low": "0.05 N/mm^3",
            "high": "0.2 N/mm^3",
        },
    },
}


def test_a_model_run_writes_indices(tmp_path):
    r = tt.sensitivity(TABLE, tmp_path / "s", serial=True)
    assert r.points.shape == (4 * 4, 2)
    y = r.values["max_adjacent_deflection_difference_mm"]
    assert np.isfinite(y).all() and np.ptp(y) > 0
    assert np.isfinite(r.indices[0].ST).all()
    for f in ("indices.csv", "sensitivity.nc", "summary.json", "sobol_indices.png"):
        assert (tmp_path / "s" / f).exists()
    assert len(list((tmp_path / "s" / "cases").glob("*.json"))) == 16


@pytest.mark.parametrize(
    "change, words",
    [
        ({"samples": 0}, "samples: expected a whole number from 2"),
        ({"samples": 6}, "a power of 2"),
        ({"outputs": ["comfort"]}, "unknown output 'comfort'"),
        ({"confidence": 1.5}, "confidence"),
        (
            {
                "inputs": {
                    "pad": {
                        "paths": ["design.sections.ballasted track.pad.stiffness"],
                        "low": "90 kN/mm",
                        "high": "30 kN/mm",
                    }
                }
            },
            "must be below high",
        ),
        ({"inputs": {"vehicle.speed": {"choices": [1, 2]}}}, "needs a range"),
        ({"inputs": {}}, "inputs: expected a table"),
    ],
)
def test_bad_input_names_the_field(change, words):
    with pytest.raises(StudyError) as e:
        read_sensitivity(TABLE | change)
    assert words in str(e.value)


def test_the_shipped_sensitivity_file_reads():
    from tracktransition.studies.search import load_search

    spec = read_sensitivity(load_search("sensitivity-benchmark", "sensitivity"))
    assert len(spec.inputs) == 6 and spec.samples == 16
    assert spec.inputs[0].paths[0].endswith("subgrade.bedding_modulus")
    assert "speed" in [v.label for v in spec.inputs]
