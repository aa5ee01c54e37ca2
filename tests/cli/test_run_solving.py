"""`icarus run` with the problem solver: --problem, --solve/--no-solve, --format json, the narrated stack."""

import json
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli

PROGRAMS = Path(__file__).resolve().parents[1] / "solver" / "programs"
BLOCKS = str(PROGRAMS / "blocksworld-ops.icr")


def run(*args):
    return CliRunner().invoke(cli, ["run", *args], catch_exceptions=False)


def test_json_reports_the_sussman_anomaly_solved():
    # blocksworld task 1 is the Sussman anomaly; its goals are posed as the problem (20 cycles, 10 actions)
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--format", "json")
    assert result.exit_code == 0
    out = json.loads(result.stdout)
    assert out["solved"] is True and out["world-goals-hold"] is True
    assert out["cycles"] == 20 and out["nodes"] == 14 and out["failures"] == 0
    assert out["actions"][0] == ["*grasp-and-lift", "c"] and len(out["actions"]) == 10


def test_a_problem_from_the_command_line():
    result = run(BLOCKS, "--world", "blocksworld:towers=a,c/b", "--problem", "((not (on ?any a)))", "--format", "json")
    out = json.loads(result.stdout)
    assert out["solved"] and out["actions"] == [["*grasp-and-lift", "c"]]
    assert out["problems"][0]["problem"] == ["(not (on ?any a))"]


def test_no_solve_leaves_the_problem_alone():
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--no-solve", "--cycles", "5", "--format", "json")
    out = json.loads(result.stdout)
    assert out["solved"] is False and out["actions"] == [] and out["problems"] == []


def test_the_account_shows_the_stack_as_it_changes():
    result = run(BLOCKS, "--world", "blocksworld:task=1")
    assert result.exit_code == 0
    assert "  ? stack: ((on a b) (on b c)) > ((holding a))\n" in result.stdout
    assert "  problem (on a b) (on b c): solved in 20 cycles, 14 nodes, 0 failures, 0 backtracks" in result.stdout


def test_a_malformed_problem_is_a_usage_error():
    result = CliRunner().invoke(cli, ["run", BLOCKS, "--world", "blocksworld", "--problem", "((on a b) 3)"])
    assert result.exit_code == 2
    assert "--problem '((on a b) 3)': expected a literal" in result.stderr
