"""The Python example of the documentation (docs/python.md) runs as written, and its
numbers are the model's."""

import re
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[1] / "docs" / "python.md"


def _example() -> str:
    text = PAGE.read_text(encoding="utf-8")
    return re.search(r"```python\n(.*?)```", text, re.S).group(1)


def test_the_python_example_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(_example(), "docs/python.md", "exec"), scope)
    run, lt, history = scope["run"], scope["lt"], scope["history"]
    # the run is the chapter 5 case P-300-B-S: 2.6 % in §5.4, within the tolerance of
    # tests/test_validation.py
    assert run.summary.case == "P-300-B-S"
    assert abs(run.summary.dynamic_factor_percent - 2.6) <= 0.6
    assert lt.summary.mgt == pytest.approx(0.5, rel=0.01)
    assert float(history["max_settlement"][-1]) * 1e3 == pytest.approx(lt.summary.max_settlement_mm)
    out = capsys.readouterr().out
    assert "dynamic factor" in out and "subsection 1" in out
