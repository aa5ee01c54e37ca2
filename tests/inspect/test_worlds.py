"""`icarus repl --world`: the classic programs in their own worlds, driven through piped input."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect.worlds import WorldError, open_world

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
    assert 3 <= ran <= 7                                   # at most one cycle per pencil stroke (7 of them)
    assert out[2] == "the world is already finished; :step [n] runs cycles anyway"
    assert out[3] == f"ran 1 cycle; now at cycle {ran + 1}"
    assert out[5].split() == ["(all-processed)", "1.0", "1.0", "yes", "1"]
    assert out[6:9] == ["(column c1 top 15 bottom 7 result 8 left c2 right nil)",
                        "(column c2 top 9 bottom 3 result 6 left c3 right c1)",
                        "(column c3 top 7 bottom 2 result 5 left nil right c2)"]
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
    (["--world", "chess"], "unknown world `chess`; the worlds are blocks, subtraction"),
    (["--world", "blocks:a,,b"], "cannot read the towers `a,,b`"),
    (["--world", "blocks:a/a"], "name a block twice"),
    (["--world", "subtraction:805"], "expected TOP-BOTTOM"),
    (["--world", "subtraction:3-5"], "top >= bottom"),
    (["--world", "blocks", "--scenario", "default"], "--world and --scenario exclude each other"),
])
def test_bad_worlds_are_usage_errors_before_the_session_opens(options, message):
    result = repl("blocks.icr", *options, script=":goals\n")
    assert result.exit_code == 2 and message in result.output
    assert "loaded" not in result.output


def test_open_world_reads_towers_bottom_to_top():
    assert open_world("blocks:b,a/c").towers == [["b", "a"], ["c"]]
    assert open_world("BLOCKS").towers == [["a"], ["b"], ["c"]]
    with pytest.raises(WorldError):
        open_world("subtraction:x-1")
