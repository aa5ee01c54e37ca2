"""TraceWriter: header, cycle lines and summary, deterministic and rounded."""

import io
import json

from icarus.runtime.record import CycleRecord
from icarus.runtime.trace import TraceWriter, clean


def test_trace_lines_have_types_fixed_order_and_rounded_floats():
    out = io.StringIO()
    writer = TraceWriter(out)
    writer.header(seed=3, program="p.icr", config={"b": 1, "a": 2})
    record = CycleRecord(1, goals=[{"goal": "(g)", "priority": 2 / 3, "degree": 1.0, "satisfied": False,
                                    "status": "nominated", "since": 1}])
    writer.cycle(record)
    writer.summary(cycles=1, score=float("nan"))
    lines = out.getvalue().splitlines()
    assert lines[0] == '{"config":{"a":2,"b":1},"program":"p.icr","seed":3,"type":"header","version":1}'
    cycle = json.loads(lines[1])
    assert list(cycle) == ["type", "cycle", "goals", "actions", "paths", "impasses", "waiting", "events"]
    assert cycle["goals"][0]["priority"] == 0.666667
    assert json.loads(lines[2]) == {"type": "summary", "cycles": 1, "score": None}
    assert record.to_json() == lines[1]


def test_clean_rounds_to_six_significant_digits():
    assert clean([1234567.89, 0.000123456789, (1, "a", None, True)]) == [1234570.0, 0.000123457, [1, "a", None, True]]
