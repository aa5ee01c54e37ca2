"""The JSON Schemas `icarus schema` prints describe what the code writes and what it accepts."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import jsonschema
import pytest
from click.testing import CliRunner

import sim
from icarus.cli import cli
from icarus.runtime.schema import trace_schema
from sim.schema import scenario_schema

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((REPO / "sim" / "scenarios").glob("*.toml")) + sorted(REPO.glob("tests/**/scenarios/*.toml"))


def validator(schema: dict) -> jsonschema.Draft202012Validator:
    jsonschema.Draft202012Validator.check_schema(schema)          # the schema itself is valid
    return jsonschema.Draft202012Validator(schema)


@pytest.fixture(scope="module")
def trace_lines(tmp_path_factory) -> list[dict]:
    path = tmp_path_factory.mktemp("trace") / "run.jsonl"
    result = CliRunner().invoke(cli, ["run", "driving", "--scenario", "ambulance", "--cycles", "60", "--trace-beliefs",
                                      "--trace-json", str(path), "-q"])
    assert result.exit_code == 0, result.output
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_every_line_of_a_real_trace_is_valid(trace_lines) -> None:
    check = validator(trace_schema())
    for line in trace_lines:
        check.validate(line)
    assert [line["type"] for line in (trace_lines[0], trace_lines[-1])] == ["header", "summary"]


def test_the_cycle_schema_follows_the_record(trace_lines) -> None:
    check = validator(trace_schema())
    cycle = dict(next(line for line in trace_lines if line["type"] == "cycle"))
    # a key the record does not have is refused, and so is a missing required one
    assert not check.is_valid({**cycle, "no-such-field": 1})
    assert not check.is_valid({k: v for k, v in cycle.items() if k != "goals"})
    wrong = {**cycle, "goals": [{**cycle["goals"][0], "priority": "high"}]}
    assert not check.is_valid(wrong)
    # every field of CycleRecord is a property, so a field added there is in the schema at once
    import dataclasses
    from icarus.runtime.record import CycleRecord
    cycle_schema = next(s for s in trace_schema()["oneOf"] if s["properties"]["type"] == {"const": "cycle"})
    assert {f.name for f in dataclasses.fields(CycleRecord)} | {"type"} == set(cycle_schema["properties"])


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_every_scenario_file_is_valid(path: Path) -> None:
    validator(scenario_schema()).validate(tomllib.loads(path.read_text()))
    sim.load_config(str(path))                                        # and the loader agrees


def test_the_scenario_schema_refuses_what_the_loader_refuses() -> None:
    check = validator(scenario_schema())
    base = tomllib.loads((REPO / "sim" / "scenarios" / "cruiser.toml").read_text())
    for bad in ({**base, "citty": {}}, {**base, "city": {**base["city"], "lanes": 9}},
                {**base, "city": {**base["city"], "signal": "lights"}}, {**base, "seed": -1},
                {**base, "agent": {**base["agent"], "speed": "fast"}}):
        assert not check.is_valid(bad)
        with pytest.raises(sim.ScenarioError):
            sim.load_config(bad)
    # a resolved configuration (every key at its value) is valid too
    check.validate(sim.load_config("default"))


def test_icarus_schema_prints_them(tmp_path) -> None:
    printed = CliRunner().invoke(cli, ["schema", "scenario"])
    assert printed.exit_code == 0 and json.loads(printed.output) == scenario_schema()
    out = tmp_path / "trace.schema.json"
    assert CliRunner().invoke(cli, ["schema", "trace", "-o", str(out)]).exit_code == 0
    assert json.loads(out.read_text()) == trace_schema()
