"""A few hundred fuzzed inputs (tests/cli/fuzz.py): every one either runs to finite,
physical results or is refused cleanly; benchmarks/bench_fuzz.py runs ten thousand."""

from collections import Counter

from fuzz import CASES, DEFECTS, run_case
from fuzz_files import FILE_CASES
from hypothesis import HealthCheck, given, settings

SEEN: Counter = Counter()


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(CASES)
def test_fuzzed_inputs_run_or_are_refused_cleanly(case):
    outcome, detail = run_case(case)
    SEEN[outcome] += 1
    assert outcome not in DEFECTS, f"{outcome}: {detail}\ncase: {case!r}"[:3000]


@settings(max_examples=15, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(FILE_CASES)
def test_fuzzed_results_folders_are_handled_cleanly(case):
    """A second writer, a damaged checkpoint, a file system that refuses (fuzz_files.py)."""
    outcome, detail = run_case(case)
    SEEN[outcome] += 1
    assert outcome not in DEFECTS, f"{outcome}: {detail}\ncase: {case!r}"[:3000]
