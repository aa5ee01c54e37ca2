"""`icarus repl --world/--state`: the classic programs in their own worlds, driven through piped input."""

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli

PROGRAMS = Path(__file__).resolve().parents[2] / "programs"


def repl(program: str, *options: str, script: str = ""):
    result = CliRunner().invoke(cli, ["repl", str(PROGRAMS / program), *options], input=script)
    assert "Traceback" not in result.output
    return result


def test_subtraction_steps_to_its_answer():
    result = repl("subtraction.icr", "--world", "subtraction:805-237",
                  script=":run\n:run\n:step\n:goals\n:percepts column\n(processed ?c)\n")
    assert result.exit_code == 0, result.output
    out = result.output.splitlines()[1:]
    # 805 - 237 = 568: c1 (units) 15 - 7 = 8 after borrowing through the zero, c2 9 - 3 = 6, c3 7 - 2 = 5
    assert out[0] == "the world is finished: 805 - 237 = 568 (:step once more to perceive it)"
    ran = int(out[1].split()[1])                           # "ran N cycles; now at cycle N"
    assert ran == 5                                        # 2 borrowing cycles (c3 -> c2, c2 -> c1), 3 differences
    assert out[2] == "the world is already finished; :step [n] runs cycles anyway"
    assert out[3] == f"ran 1 cycle; now at cycle {ran + 1}"
    assert out[5].split() == ["(all-processed)", "1.0", "1.0", "yes", "1"]
    assert out[6:9] == ["(column c1 xpos 1 top 15 bottom 7 below 8 decremented nil)",
                        "(column c2 xpos 2 top 9 bottom 3 below 6 decremented t)",
                        "(column c3 xpos 3 top 7 bottom 2 below 5 decremented t)"]
    assert out[9:] == ["?c = c1  degree 1.0", "?c = c2  degree 1.0", "?c = c3  degree 1.0"]


def test_blocks_builds_the_tower_from_a_given_start():
    result = repl("blocks.icr", "--world", "blocks:b,a/c", script=":step\n(on ?x ?y)\n:step 10\n:goals\n(on ?x ?y)\n")
    assert result.exit_code == 0, result.output
    out = result.output.splitlines()[1:]
    assert out[1] == "?x = a, ?y = b  degree 1.0"          # the start: a on b, c alone
    assert [line.split()[-2] for line in out[4:6]] == ["yes", "yes"]      # (on b c) and (on a b) satisfied
    assert out[6:] == ["?x = a, ?y = b  degree 1.0", "?x = b, ?y = c  degree 1.0"]


def test_a_default_world_and_a_reload_start_afresh():
    result = repl("subtraction.icr", "--world", "subtraction", script=":step\n:reload\n:percepts column\n")
    assert "no cycle run yet" in result.output.splitlines()[2]
    assert "no percepts yet" in result.output.splitlines()[3]


@pytest.mark.parametrize("options, message", [
    (["--world", "chess"], "unknown world `chess`; the worlds are blocksworld, blocksworld-step, tower-of-hanoi"),
    (["--world", "blocks:a,,b"], "cannot read the towers `a,,b`"),
    (["--world", "blocks:a/a"], "the towers `a/a` name a twice"),
    (["--world", "subtraction:805"], "expected TOP-BOTTOM"),
    (["--world", "subtraction:3-5"], "top >= bottom"),
    (["--world", "blocks", "--scenario", "default"], "--world and --scenario exclude each other"),
    (["--state", "s.json"], "--state needs --world NAME"),
])
def test_bad_worlds_are_usage_errors_before_the_session_opens(options, message):
    result = repl("blocks.icr", *options, script=":goals\n")
    assert result.exit_code == 2 and message in result.output
    assert "loaded" not in result.output


def test_a_session_starts_from_a_state_file_and_a_bad_one_is_reported(tmp_path):
    # a on c, b alone: the program's goals (on b c), (on a b) need a unstacked first
    state = [["block", "c", "xpos", 0, "ypos", 0, "height", 1], ["block", "a", "xpos", 0, "ypos", 1, "height", 1],
             ["block", "b", "xpos", 1, "ypos", 0, "height", 1], ["hand", "h1", "status", "empty"]]
    path = tmp_path / "start.json"
    path.write_text(json.dumps(state))
    result = repl("blocks.icr", "--world", "blocks", "--state", str(path), script=":step\n(on ?x ?y)\n")
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[2:] == ["?x = a, ?y = c  degree 1.0"]
    path.write_text(json.dumps(state[:3] + [["hand", "h1"], ["hand", "h2", "status", "empty"]]))
    result = repl("blocks.icr", "--world", "blocks", "--state", str(path), script=":goals\n")
    assert result.exit_code == 1
    assert f"--state {path}: entry 4 (`hand h1`): the attribute `status` is missing" in result.output
