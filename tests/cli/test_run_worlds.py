"""`icarus run --world/--state`: a program in a classic world, narrated and summed up, stopping once
the world's own goals hold; bad worlds and states are clear errors."""

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli

PROGRAMS = Path(__file__).resolve().parents[2] / "programs"


def run(*args):
    result = CliRunner().invoke(cli, ["run", *args])
    assert "Traceback" not in result.output
    return result


def test_subtraction_is_narrated_and_stops_when_the_world_says_its_problem_is_solved():
    result = run(str(PROGRAMS / "subtraction.icr"), "--world", "subtraction:2005-237")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].endswith("world subtraction (problem=2005-237), up to 1000 cycles")
    assert lines[1] == "  its problem: ((all-processed))"
    # 3 borrowing cycles of two strokes each (c4 -> c3 -> c2 -> c1), then one difference a cycle
    assert "  does (*sub-one c4) for (all-processed); (*add-ten c3) for (all-processed)" in lines
    assert "the world's goals hold after cycle 7: 2005 - 237 = 1768" in lines
    summary = lines[lines.index("summary:"):]
    assert summary[1].split() == ["cycles", "7"]
    assert summary[2].split() == ["actions", "10", "done,", "0", "refused"]
    assert summary[3].split() == ["world's", "goals", "hold"]


def test_every_action_is_narrated_even_when_the_name_repeats():
    result = run(str(PROGRAMS / "blocks.icr"), "--world", "blocks:a/b/c", "--cycles", "6")
    assert result.exit_code == 0, result.output
    does = [line.strip() for line in result.output.splitlines() if line.strip().startswith("does")]
    assert does == ["does (*pickup b) for (on b c)", "does (*stack b c) for (on b c)",
                    "does (*pickup a) for (on a b)", "does (*stack a b) for (on a b)"]


def test_the_trace_of_a_world_run_has_the_world_in_its_header_and_is_reproducible(tmp_path):
    traces = []
    for name in ("one.jsonl", "two.jsonl"):
        path = tmp_path / name
        result = run(str(PROGRAMS / "subtraction.icr"), "--world", "subtraction:45-17", "--trace-json", str(path), "-q")
        assert result.exit_code == 0, result.output
        traces.append(path.read_text())
    assert traces[0] == traces[1]
    lines = [json.loads(line) for line in traces[0].splitlines()]
    assert lines[0]["world"] == "subtraction" and lines[0]["goals"] == ["(all-processed)"]
    assert lines[0]["state"][0] == ["column", "c1", "xpos", 1, "top", 5, "bottom", 7, "below", None, "decremented", None]
    assert lines[1]["world"]["state"][0][5] == 15              # 45 - 17: c1 borrowed in cycle 1 (5 + 10)
    assert lines[-1] == {"type": "summary", "cycles": 3, "actions": 4, "refused": 0, "goals-hold": True}


def test_refused_actions_are_the_worlds_events(tmp_path):
    # a program that moves the bottom disk from the wrong peg: tohenv would warn, the world refuses
    program = tmp_path / "wrong.icr"
    program.write_text("(create-concepts ((moved ?d) :percepts ((disk ?d xpos 30))))\n"
                       "(create-skills ((moved ?d) :percepts ((disk ?d)) :actions ((*move ?d pegb pegc))))\n"
                       "(create-goals (moved disk3))\n")
    result = run(str(program), "--world", "tower-of-hanoi", "--cycles", "2")
    assert result.exit_code == 0, result.output
    assert "  ! refused (*move disk3 pegb pegc): disk3 is not the top disk of pegb (disk3 is on pega)" in result.output
    assert "0 done, 2 refused" in result.output
    assert "world's goals      do not hold" in result.output


def test_a_state_file_starts_the_world(tmp_path):
    state = tmp_path / "start.json"
    state.write_text(json.dumps([["column", "c1", "xpos", 1, "top", 9, "bottom", 4, "below", None, "decremented", None]]))
    result = run(str(PROGRAMS / "subtraction.icr"), "--world", "subtraction", "--state", str(state), "--cycles", "3")
    assert result.exit_code == 0, result.output
    assert "  does (*find-diff c1) for (all-processed)" in result.output
    assert "world's goals" not in result.output       # a world from a state has no problem of its own


@pytest.mark.parametrize("args, code, message", [
    (["--world", "chess"], 2, "icarus run: --world: unknown world `chess`; the worlds are blocksworld,"),
    (["--world", "gripper:balls=lots"], 2, "icarus run: --world: gripper: `balls` must be an integer, not `lots`"),
    (["--world", "blocks", "--scenario", "cruiser"], 2, "--world and --scenario exclude each other"),
    (["--state", "x.json"], 2, "--state needs --world NAME"),
    (["--world", "subtraction", "--state", "missing.json"], 1, "icarus run: --state: cannot read missing.json"),
])
def test_bad_worlds_and_states_are_clear_errors(args, code, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run(str(PROGRAMS / "subtraction.icr"), *args)
    assert result.exit_code == code and message in result.output


def test_a_state_that_does_not_suit_the_world_names_the_entry(tmp_path):
    state = tmp_path / "bad.json"
    state.write_text(json.dumps([["column", "c1", "xpos", 1, "top", "nine"]]))
    result = run(str(PROGRAMS / "subtraction.icr"), "--world", "subtraction", "--state", str(state))
    assert result.exit_code == 1
    assert f"--state {state}: entry 1 (`column c1`): `top` must be an integer, not `nine`" in result.output


def test_icarus_worlds_lists_every_world_with_its_arguments():
    result = CliRunner().invoke(cli, ["worlds"])
    assert result.exit_code == 0
    names = [line.split(":")[0] for line in result.output.splitlines() if not line.startswith(" ")]
    assert names == ["blocksworld", "blocksworld-step", "tower-of-hanoi", "subtraction", "gripper", "logistics",
                     "depots", "tiles", "tile-sliding", "peg-solitaire", "blocks"]
    assert "    seed (an integer, default 0): the random seed of the generator" in result.output
