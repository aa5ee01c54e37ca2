"""`icarus view`/`render`/`plot` on traces that are valid JSON with wrong field types, and the replay
page on hostile strings (issue 13, section 3).

Each mutation below is one of the single-field changes that crashed a viewer (68 of 600 did); it
must be exit 1 with a message naming the line and the field. The replay page must embed any string,
including `<!--<script>` (which switches an HTML parser into a state where `</script>` no longer
ends the element, so the page's own script never ran).
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect.replay import replay_data, replay_html
from icarus.inspect.tracefile import TraceError, parse_trace, read_trace
from tracebuilder import trace_lines

MUTATIONS = [  # (line index, path to the field, wrong value, the message's field)
    (1, ("world", "agent", "x"), "east", "world.agent.x must be a finite number"),
    (1, ("world", "cars", 0, "y"), [1, 2], "world.cars[0].y must be a finite number"),
    (1, ("world", "pedestrians", 0, "x"), None, "world.pedestrians[0].x must be a finite number"),
    (0, ("map", "segments", 1, "from"), "x", "map.segments[1].from must be a list of 2 numbers"),
    (0, ("map", "segments", 0, "to", 1), True, "map.segments[0].to[1] must be a finite number"),
    (0, ("map", "intersections", 1, "x"), {}, "map.intersections[1].x must be a finite number"),
    (0, ("map", "lane_width"), "wide", "map.lane_width must be a finite number"),
    (0, ("map", "buildings"), 7, "map.buildings must be a list"),
    (0, ("map", "lane_lines", 0), "line", "map.lane_lines[0] must be an object"),
    (0, ("map",), [], "map must be an object"),
    (2, ("events",), 5, "events must be a list"),
    (2, ("beliefs",), "x", "beliefs must be a list"),
    (2, ("actions", 0, "args"), 30, "actions[0].args must be a list"),
]


def fresh() -> list[dict]:
    """The hand-built trace as a deep copy (tracebuilder shares its MAP between calls)."""
    return json.loads(json.dumps(trace_lines()))


def _set(record, path, value):
    for key in path[:-1]:
        record = record[key]
    record[path[-1]] = value


def _mutated(tmp_path, index, path, value):
    lines = fresh()
    _set(lines[index], path, value)
    target = tmp_path / "bad.jsonl"
    target.write_text("".join(json.dumps(line) + "\n" for line in lines), encoding="utf-8")
    return target


@pytest.mark.parametrize("index,path,value,message", MUTATIONS, ids=[m[3].split()[0] for m in MUTATIONS])
@pytest.mark.parametrize("command", ["view", "render", "plot"])
def test_a_field_of_the_wrong_type_is_exit_1_naming_line_and_field(tmp_path, command, index, path, value, message):
    trace = _mutated(tmp_path, index, path, value)
    out = tmp_path / ("page.html" if command == "view" else "frame.png")
    args = {"view": ["view", str(trace), "-o", str(out)],
            "render": ["render", "--trace", str(trace), "--cycle", "1", "-o", str(out)],
            "plot": ["plot", str(trace), "-o", str(out)]}[command]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 1, result.output
    assert f"{trace}:{index + 1}: {message}" in result.output
    assert not out.exists()


def test_a_missing_required_field_is_named():
    lines = fresh()
    del lines[0]["map"]["sidewalks"][0]["outer"]
    with pytest.raises(TraceError, match=r"<trace>:1: map.sidewalks\[0\].outer is missing"):
        parse_trace([json.dumps(line) for line in lines])


def test_random_single_field_mutations_never_crash_the_viewers():
    # A seeded sample of the mutation experiment: any field of the header or a cycle set to a
    # value of another type; the result is a replay page or a TraceError, nothing else.
    rng = random.Random(13)
    wrong = [None, 1, 2.5, "x", [], {}, True, [1, "a"], {"a": 1}, float("nan")]
    lines = fresh()[:3]

    def fields(value, path=()):
        yield path
        if isinstance(value, dict):
            for k, v in value.items():
                yield from fields(v, path + (k,))
        elif isinstance(value, list):
            for i, v in enumerate(value[:2]):
                yield from fields(v, path + (i,))
    every = [(i, p) for i, line in enumerate(lines) for p in fields(line) if p]
    outcomes = {"page": 0, "TraceError": 0}
    for _ in range(300):
        index, path = rng.choice(every)
        data = json.loads(json.dumps(lines))
        _set(data[index], path, rng.choice(wrong))
        try:
            replay_html(parse_trace([json.dumps(line) for line in data]))
            outcomes["page"] += 1
        except TraceError:
            outcomes["TraceError"] += 1
    assert outcomes["page"] > 0 and outcomes["TraceError"] > 0 and sum(outcomes.values()) == 300


@pytest.mark.parametrize("text", ["<!--<script>", "<script>alert(1)</script>", "</SCRIPT>", "<!-- -->"])
def test_the_replay_page_embeds_any_event_text_without_a_less_than_sign(trace_file, text):
    trace = read_trace(trace_file)
    trace.cycles[0]["events"] = [{"tick": 1, "kind": "scenario", "text": text}]  # as a scenario event gives it
    page = replay_html(trace)
    start = page.index('id="trace-data">') + len('id="trace-data">')
    payload = page[start:page.index("</script>", start)]
    assert "<" not in payload
    assert json.loads(payload)["frames"][0]["ev"] == [text]
    assert json.loads(payload) == json.loads(json.dumps(replay_data(trace)))


def test_a_scenario_event_text_reaches_the_page_through_a_real_run(tmp_path):
    scenario = tmp_path / "s.toml"
    scenario.write_text('name = "s"\n[[events]]\nat = 0.2\ntext = "<!--<script>"\n', encoding="utf-8")
    trace, page = tmp_path / "t.jsonl", tmp_path / "p.html"
    program = Path(__file__).resolve().parents[2] / "programs" / "driving.icr"
    run = CliRunner().invoke(cli, ["run", str(program), "--scenario", str(scenario), "--cycles", "5", "-q",
                                   "--trace-json", str(trace)])
    assert run.exit_code == 0, run.output
    assert "<!--<script>" in trace.read_text(encoding="utf-8")
    assert CliRunner().invoke(cli, ["view", str(trace), "-o", str(page)]).exit_code == 0
    html = page.read_text(encoding="utf-8")
    start = html.index('id="trace-data">')
    assert "<!--<script>" not in html[start:html.index("</script>", start)]


def test_a_trace_line_nested_100000_deep_is_a_trace_error():
    header = json.dumps(fresh()[0])
    with pytest.raises(TraceError, match=r"<trace>:2: JSON nested too deeply"):
        parse_trace([header, "[" * 100_000 + "]" * 100_000])
