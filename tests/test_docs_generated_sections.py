"""The measured sections of hand-written pages say what their benchmark's JSON holds:
each page's section between its ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->`` lines
is its benchmark's rendering of the JSON it wrote (docs/speed.md is written whole by
benchmarks/bench_speed.py, the README's times by scripts/measure_times.py:
tests/test_readme.py)."""

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks"

#: (benchmark module, its JSON, the page, the section's name, what render needs beside it)
SECTIONS = [
    ("bench_search_reliability", "search-reliability.json", "search.md", "search-reliability",
     {}),
    ("bench_search_reliability", "search-reliability-one-search.json", "search.md",
     "search-reliability-one-search",
     {"source": "docs/data/search-reliability-one-search.json"}),
    ("bench_assimilate", "assimilate-speed.json", "assimilate.md", "assimilate-speed", {}),
]  # fmt: skip


def _module(name: str):
    sys.path.insert(0, str(BENCH))  # the benchmarks import their shared _doc_section
    try:
        spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(BENCH))
    return module


@pytest.mark.parametrize(("bench", "data", "page", "name", "more"), SECTIONS)
def test_a_pages_measured_section_is_its_benchmarks_rendering(bench, data, page, name, more):
    module = _module(bench)
    sections = _module("_doc_section")
    begin, end = sections.markers(name)
    text = (ROOT / "docs" / page).read_text()
    assert text.count(begin) == 1 and text.count(end) == 1
    shown = text.split(begin + "\n", 1)[1].split(end, 1)[0]
    want = module.render(json.loads((ROOT / "docs" / "data" / data).read_text()), **more)
    assert shown == want
    assert shown.strip(), "an empty section: run the benchmark"


def test_the_speed_page_is_its_benchmarks_rendering():
    """docs/speed.md whole: bench_speed's rendering of docs/data/speed.json and the JSON
    files beside it (scatter accuracy, trace, diagnosis, the ensemble, the pass's
    profile)."""
    module = _module("bench_speed")
    want = module.render(json.loads((ROOT / "docs/data/speed.json").read_text()))
    assert (ROOT / "docs/speed.md").read_text() == want
    assert "### Where a warm pass's time goes" in want
