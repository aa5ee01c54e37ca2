"""The Cruiser and Ambulance scenarios (paper §5.1, §5.2), checked on the JSON trace of `icarus run`.

Each test runs the real CLI once (a few hundred cycles), reads the trace it wrote and asserts the
story the issue asks for: which goals are nominated and retracted, at which priorities, which
actions ran together, and what the world counted. The expected priorities are the paper's
numbers (docs/language.md, "Continuous matching"): 10 for pedestrians, 5 for cars, 1 for cruising, 2 x 0.2 = 0.4 at
emergency level 8 and 2 x 0.7 = 1.4 at level 3.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = str(ROOT / "programs" / "driving.icr")


def run_trace(tmp_path_factory, scenario: str, cycles: int) -> list[dict]:
    path = tmp_path_factory.mktemp(scenario) / "trace.jsonl"
    result = CliRunner().invoke(cli, ["run", PROGRAM, "--scenario", scenario, "--cycles", str(cycles), "-q",
                                      "--trace-json", str(path)])
    assert result.exit_code == 0, result.output
    return [json.loads(line) for line in path.read_text().splitlines()]


def goals_of(record: dict) -> dict[str, float]:
    return {g["goal"]: g["priority"] for g in record["goals"]}


def first_cycle(cycles, predicate):
    return next((r["cycle"] for r in cycles if predicate(r)), None)


CRUISE = "(cruising-in-lane me ?line1 ?line2)"


@pytest.fixture(scope="module")
def cruiser(tmp_path_factory):
    return run_trace(tmp_path_factory, "cruiser", 500)


@pytest.fixture(scope="module")
def ambulance(tmp_path_factory):
    return run_trace(tmp_path_factory, "ambulance", 650)


def test_trace_has_header_cycles_and_summary(cruiser):
    header, *cycles, summary = cruiser
    assert header["type"] == "header" and header["scenario"] == "cruiser"
    assert "map" in header and "config" in header
    assert [r["cycle"] for r in cycles] == list(range(1, 501))
    assert all("world" in r for r in cycles)
    assert summary["type"] == "summary" and summary["cycles"] == 500


def test_cruiser_only_cruising_at_first(cruiser):
    cycles = cruiser[1:-1]
    assert goals_of(cycles[0]) == {CRUISE: 1}


def test_cruiser_passes_the_slower_car(cruiser):
    cycles = cruiser[1:-1]
    clear = re.compile(r"\(clear me (car\d+)\)")
    nominated = first_cycle(cycles, lambda r: any(clear.fullmatch(g) for g in goals_of(r)))
    assert nominated is not None and nominated > 1, "the slower car should become a goal only when close"
    record = cycles[nominated - 1]
    name = next(g for g in goals_of(record) if clear.fullmatch(g))
    assert goals_of(record)[name] == 5 and goals_of(record)[CRUISE] == 1
    ordered = [g["goal"] for g in record["goals"]]
    assert ordered.index(name) < ordered.index(CRUISE)
    # a steer for clear and a gas for cruising in one cycle
    together = [r for r in cycles
                if {("*steer", name), ("*gas", CRUISE)} <= {(a["action"], a["goal"]) for a in r["actions"]}]
    assert together, "no cycle ran a steer for clear together with a gas for cruising"
    steers = [a["args"][0] for r in cycles for a in r["actions"] if a["goal"] == name and a["action"] == "*steer"]
    assert steers and steers[0] < 0, "from the leftmost lane the agent must steer right"
    retracted = first_cycle(cycles[nominated:], lambda r: name not in goals_of(r))
    assert retracted is not None, "the clear goal must be retracted once past"


def test_cruiser_stops_for_three_pedestrians_and_resumes(cruiser):
    cycles = cruiser[1:-1]
    ped = re.compile(r"\(stopped-and-clear me (ped\d+)\)")
    peds = {m.group(1) for r in cycles for g in goals_of(r) if (m := ped.fullmatch(g))}
    assert len(peds) >= 3
    three = first_cycle(cycles, lambda r: sum(1 for g in goals_of(r) if ped.fullmatch(g)) >= 3)
    assert three is not None, "three pedestrian goals should be nominated together"
    assert all(p == 10 for g, p in goals_of(cycles[three - 1]).items() if ped.fullmatch(g))
    during = [r for r in cycles if any(ped.fullmatch(g) for g in goals_of(r))]
    assert min(r["world"]["agent"]["speed"] for r in during) < 0.3, "the agent must come to a stop"
    last = during[-1]["cycle"]
    after = cycles[last:]
    assert after and max(r["world"]["agent"]["speed"] for r in after) > 5, "it must resume cruising"
    assert cruiser[-1]["pedestrians-hit"] == 0 and cruiser[-1]["collisions"] == 0


def test_ambulance_waits_then_runs_the_red_then_stops_again(ambulance):
    cycles = ambulance[1:-1]
    go = re.compile(r"\(okay-to-go me (sig-[\w-]+)\)")

    def signal_goals(r):
        return {g: p for g, p in goals_of(r).items() if go.fullmatch(g)}

    emergency = first_cycle(cycles, lambda r: r["world"]["agent"]["level"] == 8)
    assert emergency is not None
    waiting = cycles[emergency - 2]
    assert waiting["world"]["agent"]["speed"] < 0.3, "before the emergency the agent waits at the red light"
    assert list(signal_goals(waiting).values()) == [2]
    lowered = first_cycle(cycles, lambda r: 0.4 in signal_goals(r).values())
    assert lowered is not None and lowered >= emergency
    assert pytest.approx(list(signal_goals(cycles[lowered - 1]).values())[0]) == 0.4
    ran = [r["cycle"] for r in cycles for e in r["events"] if e.get("kind") == "agent-ran-red-light"]
    assert len(ran) == 1 and ran[0] > emergency, "it drives through the first red light, and only that one"
    raised = first_cycle(cycles, lambda r: 1.4 in [round(p, 6) for p in signal_goals(r).values()])
    assert raised is not None and raised > ran[0], "at level 3 the signal goal has priority 1.4"
    second = cycles[raised - 1:]
    assert min(r["world"]["agent"]["speed"] for r in second) < 0.3, "it stops at the next red light"
    clear = [g for r in cycles for g in goals_of(r) if g.startswith("(clear me car")]
    assert clear, "it meets the slower car on the way"
    assert ambulance[-1]["collisions"] == 0 and ambulance[-1]["pedestrians-hit"] == 0


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    return run_trace(tmp_path_factory, "default", 1000)


@pytest.mark.parametrize("trace", ["cruiser", "ambulance", "city"])
def test_waiting_is_not_an_impasse_in_the_shipped_scenarios(trace, request):
    # issue 9 point 5: okay-to-go has nothing to do until it is time to brake; driving.icr says so
    # with `:actions ()` clauses, so its goal is listed under `waiting` and no cycle has an impasse
    cycles = request.getfixturevalue(trace)[1:-1]
    assert [r["cycle"] for r in cycles if r["impasses"]] == []
    waiting = [r for r in cycles if any(g.startswith("(okay-to-go me") for g in r["waiting"])]
    assert waiting, "the signal goal should wait at some point before it brakes"
    for r in waiting:  # a waiting goal has an executed path with no actions, and produced none
        for goal in r["waiting"]:
            assert [p["waiting"] for p in r["paths"] if p["goal"] == goal] == [True]
            assert not [a for a in r["actions"] if a["goal"] == goal]
