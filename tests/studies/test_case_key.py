"""The study cache key sees the whole input: a case with another long irregularity
profile does not reuse the first one's record."""

import json
from dataclasses import replace

import numpy as np
import pytest

from tracktransition.studies.runner import cached
from tracktransition.studies.spec import expand


@pytest.mark.filterwarnings("ignore:PassOptions\\(irregularity=:DeprecationWarning")  # as before
def test_a_case_with_another_long_profile_is_computed_again(tmp_path):
    (case,) = expand({"kind": "pass", "designs": ["benchmark"]})
    x = np.linspace(-80.0, 240.0, 4001)
    a = 1e-4 * np.sin(x)
    b = a.copy()
    b[1995:2005] -= 5e-3  # a 5 mm dip
    ca = replace(case, pass_options=replace(case.pass_options, irregularity=(x, a)))
    cb = replace(case, pass_options=replace(case.pass_options, irregularity=(x, b)))
    assert repr(ca.pass_options) == repr(cb.pass_options)
    (tmp_path / "cases").mkdir()
    record = {"key": ca.key, "error": None, "summary": {}}
    (tmp_path / "cases" / f"{ca.key}.json").write_text(json.dumps(record))
    assert cached(tmp_path, ca) == record
    assert ca.key != cb.key and cached(tmp_path, cb) is None
    same = replace(case, pass_options=replace(case.pass_options, irregularity=(x.copy(), a.copy())))
    assert same.key == ca.key
