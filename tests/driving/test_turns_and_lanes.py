"""Left turns and the recursive lane change, checked on the trace of `icarus run`.

`scenarios/left_turns.toml` is a one-block city: eastbound on the south street every corner has
only a left arm, so the agent must turn left at each (heading east 90 -> north 0 -> west 270).
`scenarios/three_lanes.toml` has three lanes each way; the agent starts in the leftmost and must
turn right at the corner, so it changes lanes: the in-lane goal for the rightmost lane
recurses through the in-lane goal of the middle lane.
"""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli

HERE = Path(__file__).resolve().parent
PROGRAM = str(HERE.parents[1] / "programs" / "driving.icr")


def trace(tmp_path, scenario: str, cycles: int) -> list[dict]:
    path = tmp_path / "trace.jsonl"
    result = CliRunner().invoke(cli, ["run", PROGRAM, "--scenario", str(HERE / "scenarios" / scenario),
                                      "--cycles", str(cycles), "-q", "--trace-json", str(path)])
    assert result.exit_code == 0, result.output
    return [json.loads(line) for line in path.read_text().splitlines()]


def heading_near(record: dict, target: float, within: float = 10) -> bool:
    h = record["world"]["agent"]["heading"]
    return abs((h - target + 180) % 360 - 180) < within


def test_two_left_turns_onto_the_right_side(tmp_path):
    lines = trace(tmp_path, "left_turns.toml", 650)
    cycles, summary = lines[1:-1], lines[-1]
    north = next(r["cycle"] for r in cycles if heading_near(r, 0, 5))
    west = next(r["cycle"] for r in cycles[north:] if heading_near(r, 270, 5))
    assert north < west
    # during each turn the program steered left (positive) on the turn path
    turn_steers = [a["args"][0] for r in cycles[:north] for a in r["actions"] if a["action"] == "*steer"
                   and any("(turned-onto" in s for p in r["paths"] for s in p["skills"])]
    assert turn_steers and max(turn_steers) > 40
    # northbound on the avenue at x = 160: right-hand traffic keeps it east of the centre line
    going_north = [r["world"]["agent"]["x"] for r in cycles[north + 30:west - 60] if heading_near(r, 0, 5)]
    assert going_north and min(going_north) > 160
    assert summary["collisions"] == 0


def test_lane_change_recurses_through_the_middle_lane(tmp_path):
    lines = trace(tmp_path, "three_lanes.toml", 320)
    cycles, summary = lines[1:-1], lines[-1]
    deep = [p for r in cycles for p in r["paths"] if sum(s.startswith("(in-lane ") for s in p["skills"]) == 2]
    assert deep, "the rightmost lane is reached through the middle lane's in-lane goal"
    first, second = [s for s in deep[0]["skills"] if s.startswith("(in-lane ")]
    assert first != second
    # it leaves the leftmost lane (centre y = 198.25; lane 2 is 194.75, lane 1 191.25) before turning
    # right (east 90 -> south 180).  Known gap: with 20 m kept clear before the stop line the second
    # lane change does not finish in this block, and the turn is made from the middle lane.
    south = next(r["cycle"] for r in cycles if heading_near(r, 180, 5))
    before_turn = [r["world"]["agent"]["y"] for r in cycles[south - 80:south - 40]]
    assert before_turn and all(y < 196.5 for y in before_turn)
    assert summary["collisions"] == 0
