"""The fit-law example of docs/python.md runs as written, and its numbers are the fit's."""

import re
from pathlib import Path

PAGE = Path(__file__).resolve().parents[1] / "docs" / "python.md"


def _example() -> str:
    text = PAGE.read_text(encoding="utf-8")
    section = text.split("## Fitting the settlement law to a test", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_fit_law_example_runs(capsys):
    scope: dict = {}
    exec(compile(_example(), "docs/python.md", "exec"), scope)
    res, law = scope["res"], scope["law"]
    first = res.fit.curves[0]
    # the law of rep 1 is the fitted one, with the test file's N0 (Table 4-2)
    assert law.gamma_normal == first.get("gamma") and law.n0 == 1e5
    assert law.alpha == first.get("alpha") == res.fit.curves[-1].get("alpha")
    out = capsys.readouterr().out
    lo, hi = first.interval[0] * 1e3
    assert f"rep 1: gamma {first.get('gamma') * 1e3:.2f} mm (95 %: {lo:.2f} to {hi:.2f})" in out
    cv = res.fit.scatter["gamma"].cv_lognormal
    assert f"log-normal CV {cv:.2f}" in out
