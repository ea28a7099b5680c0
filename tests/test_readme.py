"""The README's first screen: what the tool answers, one figure, the two set-up commands
that .ci/run runs, links into the documentation.

The README's Python example moved to docs/python.md (tests/test_docs_python_example.py);
the files it cites are checked by tests/test_docs_links.py.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
SET_UP = ["pip install . && tracktransition run", 'pip install ".[test]" && python -m pytest']


def _section(heading: str) -> str:
    start = README.index(f"\n## {heading}\n")
    end = README.find("\n## ", start + 1)
    return README[start : end if end >= 0 else None]


def test_the_set_up_commands_are_two_bash_blocks():
    blocks = re.findall(r"```bash\n(.*?)\n```", _section("Set-up"), re.S)
    assert blocks == SET_UP


def test_ci_runs_the_set_up_commands():
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").replace(" --quiet", "")
    lines = [line.strip() for line in ci.splitlines()]
    for command in SET_UP:
        assert command in lines, command


def test_the_first_screen():
    lines = README.splitlines()
    assert lines[0] == "# tracktransition"
    # one figure, before the set-up, which ends within the first screen
    figures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README)
    assert len(figures) == 1
    head = "\n".join(lines[:30])
    assert figures[0] in head and "## Set-up" in head
    assert head.index(figures[0]) < head.index("## Set-up")
    assert SET_UP[1] in head


def test_the_figure_is_a_small_png_that_a_script_makes():
    (figure,) = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README)
    path = ROOT / figure
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size < 150_000
    script = (ROOT / "scripts" / "make_readme_figure.py").read_text(encoding="utf-8")
    assert path.name in script


def test_the_readme_links_into_the_documentation():
    pages = re.findall(r"\]\((docs/[^)#]+\.md)\)", _section("Documentation"))
    assert len(pages) >= 5
    assert all((ROOT / p).is_file() for p in pages)


def _times_script():
    from scripts_loader import load_script

    return load_script("measure_times")


def test_the_stated_times_are_the_measured_ones():
    """The README and the home page state the times scripts/measure_times.py measured
    (docs/data/times.json), word for word: none is typed by hand."""
    import json

    mod = _times_script()
    data = json.loads((ROOT / "docs" / "data" / "times.json").read_text())
    sentence = mod.render(data)
    for name, marker in mod.TARGETS.items():
        text = (ROOT / name).read_text(encoding="utf-8")
        assert mod.marked(text, marker, sentence) == text, name
        assert sentence in text
    page = (ROOT / mod.STUDY_PAGE).read_text(encoding="utf-8")
    assert mod.marked(page, mod.STUDY_MARKER, mod.render_study(data)) == page
    for key in ("run_cold", "run_warm", "tests"):
        assert data[key]["wall_s"] > 0 and data[key]["cpu_s"] > 0
