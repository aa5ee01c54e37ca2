"""`--env module:factory[:ARGS]`: a user's own environment under run, repl and check (issue 16)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli
from icarus.userenv import EnvSpecError, load_env, parse_spec

HERE = Path(__file__).parent / "userenv"
WORLD = str(HERE / "counter_world.py")
PROGRAM = str(HERE / "count.icr")


def test_run_drives_a_user_environment_to_its_end(tmp_path):
    trace = tmp_path / "t.jsonl"
    r = CliRunner().invoke(cli, ["run", PROGRAM, "--env", f"{WORLD}:make:limit=4", "--cycles", "10",
                                 "--trace-json", str(trace)])
    assert r.exit_code == 0, r.output
    # limit 4 from 0, one *inc per cycle: the counter reads 4 after cycle 4, and the run stops there
    assert "the world's goals hold after cycle 4" in r.output
    assert "4 done, 0 refused" in r.output
    lines = [json.loads(x) for x in trace.read_text().splitlines()]
    assert lines[0]["type"] == "header" and lines[0]["args"] == {"limit": 4}
    cycles = [x for x in lines if x["type"] == "cycle"]
    assert [c["actions"][0]["action"] for c in cycles] == ["*inc"] * 4


def test_a_dotted_module_from_the_current_directory(tmp_path, monkeypatch):
    (tmp_path / "mylab_env.py").write_text((HERE / "counter_world.py").read_text())
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    env = load_env("mylab_env:make:limit=2,start=1")
    assert env.percepts() == [("counter", "c", {"value": 1, "limit": 2})]


def test_check_uses_the_environments_vocabulary(tmp_path):
    program = tmp_path / "lamp.icr"
    program.write_text("(concepts ((done ?c) :percepts ((counter ?c value ?v limit ?l)) :tests ((>= ?v ?l)))\n"
                       "          ((lit ?l) :percepts ((lamp ?l))))\n"
                       "(skills ((done ?c) :percepts ((counter ?c)) :actions ((*inc))))\n"
                       "(goals (done ?c) (lit ?l))\n")
    r = CliRunner().invoke(cli, ["check", "--env", f"{WORLD}:make", str(program)])
    assert r.exit_code == 1
    # line 2: 10 spaces, "((lit ?l)" (cols 11-19), " :percepts " (20-30), "(" 31, then "(lamp" at col 32
    assert "lamp.icr:2:32: error[E0310]: unknown percept type `lamp`" in r.output
    assert CliRunner().invoke(cli, ["check", "--env", f"{WORLD}:make", PROGRAM]).exit_code == 0
    assert CliRunner().invoke(cli, ["check", "--env", "city", PROGRAM]).exit_code == 1   # no `counter` in the city


@pytest.mark.parametrize("factory, message", [
    ("nope", "has no 'nope'; it defines Counter, broken, lacking, make, seeded"),
    ("broken", "broken() raised RuntimeError: no counter today (limit 3)"),
    ("lacking", "lacks advance(); an environment needs percepts(), actions(), execute(name, args) and advance()"),
    ("make:limit", "argument 'limit' must be key=value"),
])
def test_a_bad_spec_is_a_message_and_exit_2(factory, message):
    for command in (["run", PROGRAM], ["check", PROGRAM], ["repl", PROGRAM]):
        r = CliRunner().invoke(cli, [*command, "--env", f"{WORLD}:{factory}"], input="")
        assert r.exit_code == 2, (command, r.output)
        assert message in r.output
        assert "Traceback" not in r.output


def test_missing_module_and_malformed_specs():
    with pytest.raises(EnvSpecError, match="no module named 'no_such_env_module'"):
        load_env("no_such_env_module:make")
    with pytest.raises(EnvSpecError, match="expected module:factory"):
        parse_spec("justamodule:")
    with pytest.raises(EnvSpecError, match="no such file"):
        load_env("missing/file.py:make")
    r = CliRunner().invoke(cli, ["check", "--env", "mars", PROGRAM])
    assert r.exit_code == 2 and "not one of city" in r.output


def test_run_refuses_env_with_the_city_or_a_world():
    r = CliRunner().invoke(cli, ["run", PROGRAM, "--env", f"{WORLD}:make", "--world", "tower-of-hanoi"])
    assert r.exit_code == 2 and "--env replaces the city and the worlds" in r.output


def test_repl_on_a_user_environment():
    script = "(done ?c)\n:step 3\n(done ?c)\n"
    out = subprocess.run([sys.executable, "-m", "icarus", "repl", PROGRAM, "--env", f"{WORLD}:make:limit=2,start=1"],
                         input=script, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    # start 1, limit 2: cycle 1 perceives 1 (not done) and increments; the environment is then
    # finished, so :step stops after that cycle; (done c) is not believed in cycle 1's beliefs
    assert "nothing matches (done ?c)" in out.stdout


def test_sweep_over_a_user_environment(tmp_path):
    from icarus.experiments import Grid, GridError, parse_setting, sweep

    # counting from 0 to the limit takes `limit` cycles, one *inc each
    grid = Grid(PROGRAM, "default", [parse_setting("limit=2,5")], (0,), 20, env=f"{WORLD}:make")
    rows = sweep(grid, tmp_path / "a", jobs=1).rows
    assert [(r["limit"], r["finished"], r["cycles-run"], r["actions"]) for r in rows] == [(2, True, 2, 2), (5, True, 5, 5)]
    # a factory that takes `seed` gets each seed: starting at seed % 2, limit 3 takes 3 or 2 cycles
    grid = Grid(PROGRAM, "default", [], (0, 1), 20, env=f"{WORLD}:seeded:limit=3")
    assert [r["cycles-run"] for r in sweep(grid, tmp_path / "b", jobs=2).rows] == [3, 2]
    with pytest.raises(GridError, match="takes no `seed` argument"):
        Grid(PROGRAM, "default", [], (0, 1), 20, env=f"{WORLD}:make").runs()
    r = CliRunner().invoke(cli, ["sweep", PROGRAM, "--env", f"{WORLD}:broken", "--out", str(tmp_path / "c")])
    assert r.exit_code == 2 and "raised RuntimeError" in r.output


def test_sweep_over_a_user_environment_takes_the_solver_options_of_run(tmp_path):
    """`icarus sweep --env` applies --problem and --solve/--no-solve as `icarus run --env` does,
    and each row says what that run's `--format json` says (the expected figures are that run's)."""
    program = str(HERE / "count-problem.icr")   # the counter's skill and no goal: only a problem makes it count
    env = f"{WORLD}:make"
    r = CliRunner().invoke(cli, ["sweep", program, "--env", env, "--set", "limit=2,3", "--seeds", "0",
                                 "--cycles", "20", "--problem", "((done c))", "--out", str(tmp_path / "p")])
    assert r.exit_code == 0, r.output
    rows = [json.loads(x) for x in (tmp_path / "p" / "rows.jsonl").read_text().splitlines()]
    rows.sort(key=lambda row: row["index"])
    for row, limit in zip(rows, (2, 3)):
        ran = CliRunner().invoke(cli, ["run", program, "--env", f"{env}:limit={limit}", "--cycles", "20",
                                       "--seed", "0", "--problem", "((done c))", "--format", "json"])
        assert ran.exit_code == 0, ran.output
        outcome = json.loads(ran.output)
        assert outcome["solved"] and len(outcome["actions"]) == limit   # the run it must agree with counts to the limit
        assert (row["error"], row["finished"], row["solved"], row["cycles-run"], row["actions"], row["nodes"]) == \
            (None, True, True, outcome["cycles"], limit, outcome["nodes"])
    # --no-solve: the problem is not taken up, nothing counts, and the run goes on to --cycles
    r = CliRunner().invoke(cli, ["sweep", program, "--env", f"{env}:limit=2", "--seeds", "0", "--cycles", "20",
                                 "--problem", "((done c))", "--no-solve", "--out", str(tmp_path / "n")])
    assert r.exit_code == 0, r.output
    (row,) = [json.loads(x) for x in (tmp_path / "n" / "rows.jsonl").read_text().splitlines()]
    assert (row["finished"], row["solved"], row["cycles-run"], row["actions"]) == (False, False, 20, 0)
    # the task is part of the run: the two sweeps' runs have different scenario hashes (--resume keeps them apart)
    assert row["scenario-hash"] != rows[0]["scenario-hash"]
    # a malformed problem is a usage error, as for `icarus run`
    r = CliRunner().invoke(cli, ["sweep", program, "--env", env, "--problem", "((done c)", "--out", str(tmp_path / "m")])
    assert r.exit_code == 2 and "--problem '((done c)'" in r.output


def test_run_seed_reaches_a_factory_that_takes_one_unless_the_spec_gives_it(tmp_path):
    """`icarus run --env ... --seed N` is the run a sweep makes for seed N: the factory gets
    ``seed=N`` when it takes one and the spec gives none (as --seed does for a generated world).
    The `seeded` counter starts at seed % 2, so limit 3 takes 3 cycles from seed 0 and 2 from
    seed 1 (worked out by hand from counter_world.py)."""
    def cycles(spec, *more):
        trace = tmp_path / f"t{len(list(tmp_path.iterdir()))}.jsonl"
        r = CliRunner().invoke(cli, ["run", PROGRAM, "--env", spec, "--cycles", "10", "--trace-json", str(trace), *more])
        assert r.exit_code == 0, r.output
        lines = [json.loads(x) for x in trace.read_text().splitlines()]
        return sum(x["type"] == "cycle" for x in lines), lines[0]["args"]

    spec = f"{WORLD}:seeded:limit=3"
    assert cycles(spec) == (3, {"limit": 3})                          # no --seed: the factory's default, 0
    assert cycles(spec, "--seed", "1") == (2, {"limit": 3, "seed": 1})
    assert cycles(spec, "--seed", "2") == (3, {"limit": 3, "seed": 2})
    assert cycles(f"{spec},seed=1", "--seed", "0") == (2, {"limit": 3, "seed": 1})   # the spec's own seed wins
    assert cycles(f"{WORLD}:make:limit=3", "--seed", "1") == (3, {"limit": 3})       # no seed argument: nothing passed
    # and a sweep's row for seed 1 is that run
    from icarus.experiments import Grid, sweep
    grid = Grid(PROGRAM, "default", [], (1,), 10, env=spec)
    assert [r["cycles-run"] for r in sweep(grid, tmp_path / "sw", jobs=1).rows] == [2]
