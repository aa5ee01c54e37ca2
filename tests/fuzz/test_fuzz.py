"""A few hundred seeded mutations of the shipped programs and scenarios (benchmarks/fuzz.py runs
10,000): no uncaught exception, every diagnostic inside its file, no case over the hang limit.

The mutator and the checks live in benchmarks/fuzz.py so that the test and the benchmark run the
same cases; a failure prints the case's edits so it can be replayed.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import fuzz  # noqa: E402


def test_three_hundred_mutated_files_break_no_guarantee():
    counts, failures = fuzz.fuzz(300, seed=13)
    report = [f"case {i}: {outcome}: {case.origin} after {'; '.join(case.edits)}" for i, case, outcome in failures]
    assert not failures, "\n".join(report)
    # the mutations reach every stage: diagnostics, runs, scenario errors and valid scenarios
    stages = {outcome.split(":")[0] + ":" + outcome.split(":")[1].split("(")[0].strip() for outcome in counts}
    assert {"program:errors", "program:loaded and ran", "scenario:error", "scenario:loaded and ran"} <= stages, counts
    assert sum(counts.values()) == 300
