"""`icarus repl --learn`: `:learned` lists what was learned with its origin; `:why` adds the learned
clauses for a literal. The clauses and cycles are those of the Sussman anomaly worked out in
tests/solver/test_learning.py (the first two are learned at cycle 5)."""

from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli

BLOCKS = str(Path(__file__).parent / "programs" / "blocks-tr.icr")


def repl(*options: str, script: str):
    result = CliRunner().invoke(cli, ["repl", BLOCKS, "--world", "blocks:towers=a,c/b",
                                      "--problem", "((on a b) (on b c))", *options], input=script)
    assert "Traceback" not in result.output
    return result


def test_learned_lists_the_clauses_with_their_origin():
    out = repl("--learn", script=":learned\n:step 5\n:learned\n").output
    assert "nothing learned yet" in out
    assert ("[4] learned at cycle 5 from problem ((on a b) (on b c)), achieving (not (on c a)) (skill chaining, "
            "chosen at cycle 4)\n    ((not (on ?x ?y))\n") in out
    assert "[5] learned at cycle 5 from problem ((on a b) (on b c)), achieving (clear a) (concept chaining" in out
    assert "[6]" not in out  # (holding a) is learned at cycle 8


def test_why_names_the_learned_clauses_for_a_literal():
    out = repl("--learn", script=":step 9\n:why (on a b)\n").output
    assert "learned skill clauses for it:\n[7] learned at cycle 9 from problem ((on a b) (on b c)), achieving (on a b)" in out


def test_learned_without_learning_says_how_to_turn_it_on():
    assert "learning is off in this session: open it with --learn" in repl(script=":learned\n").output
    result = repl("--learn", "--no-solve", script="")
    assert result.exit_code == 2 and "excludes --no-solve" in result.output


def test_stack_shows_the_path_of_a_focus_worked_through_skill_memory():
    # cycle 17: (on a b), undone to put b on c, is worked through the clause learned for it at
    # cycle 9 (index 7), whose first subgoal (holding a) the pick-up primitive achieves now
    out = repl("--learn", script=":step 17\n:stack\n").output
    assert "      focus (on a b): known skills for (on a b)  (executing)\n" in out
    assert "      path (on a b) [learned clause 7] > (holding a)\n" in out
