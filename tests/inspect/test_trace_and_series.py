"""Reading traces and computing goal series, checked against the hand-built Ambulance-like trace."""

import json

import pytest

from icarus.inspect.goalseries import belief_series, goal_series
from icarus.inspect.tracefile import TraceError, parse_trace, read_trace
from tracebuilder import CRUISE, CYCLES, GO, STOP


def test_reads_header_cycles_and_summary(trace_file):
    trace = read_trace(trace_file)
    assert trace.header["scenario"] == "ambulance"
    assert [c["cycle"] for c in trace.cycles] == list(range(CYCLES))
    assert trace.summary == {"type": "summary", "cycles": CYCLES}
    assert trace.map["half_width"] == 7.0


@pytest.mark.parametrize("lines, message", [
    ([], "empty trace"),
    (['{"type": "cycle", "cycle": 0}'], "first line must be the header"),
    (['{"type": "header"}', "{not json"], ":2: not valid JSON"),
    (['{"type": "header"}', '{"type": "cycle", "cycle": "zero"}'], ":2: cycle line without an integer"),
    (['{"type": "header"}', '{"type": "cycle", "cycle": 1, "goals": [{"priority": 1}]}'], "needs a \"goal\""),
    (['[1, 2]'], "expected an object"),
])
def test_bad_traces_name_the_line(lines, message):
    with pytest.raises(TraceError, match=message.replace("(", r"\(")):
        parse_trace(lines, "t.jsonl")


def test_unknown_line_types_are_ignored():
    trace = parse_trace([json.dumps({"type": "header"}), json.dumps({"type": "future-thing"}),
                         json.dumps({"type": "cycle", "cycle": 0})])
    assert len(trace.cycles) == 1


def test_missing_file_is_a_trace_error(tmp_path):
    with pytest.raises(TraceError, match="cannot read"):
        read_trace(tmp_path / "nope.jsonl")


def test_goal_series_gaps_nominations_and_retractions(trace_file):
    series = goal_series(read_trace(trace_file).cycles)
    assert list(series.priorities) == [CRUISE, STOP, GO]        # order of first nomination
    assert series.priorities[CRUISE] == [1.0] * CYCLES
    # okay-to-go: 2 x (1 - 8/10) = 0.4 for cycles 3..5, 2 x (1 - 3/10) = 1.4 for 6..8, gone at 9
    assert series.priorities[GO] == [None, None, None, 0.4, 0.4, 0.4, 1.4, 1.4, 1.4, None]
    assert series.nominations(GO) == [3] and series.retractions(GO) == [9]
    assert series.nominations(STOP) == [0, 9] and series.retractions(STOP) == [2]
    assert series.nominations(CRUISE) == [0] and series.retractions(CRUISE) == []


def test_belief_series_matches_literal_text_loosely(trace_file):
    cycles = read_trace(trace_file).cycles
    assert belief_series(cycles, "( EMERGENCY  me )") == [0.8] * 6 + [0.3] * 4
    assert belief_series(cycles, "(emergency you)") == [None] * CYCLES
