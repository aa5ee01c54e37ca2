"""icarus sweep in problem worlds: --problem, --solve/--no-solve, --with; rows as `icarus run --format json` says."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli
from icarus.experiments import TIMING_COLUMNS, Grid, parse_seeds, parse_setting, sweep
from icarus.lang.ir import Program
from icarus.lang.loader import check_file
from icarus.lang.printer import format_program

ROOT = Path(__file__).resolve().parents[2]
GRIPPER = str(ROOT / "programs" / "classic" / "operators" / "gripper.icr")
BLOCKS = str(ROOT / "tests" / "solver" / "programs" / "blocksworld-ops.icr")


def _stable(rows):
    return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows]


def _grid(**more):
    return Grid(GRIPPER, "default", [parse_setting("balls=2,4")], parse_seeds("0:3"), 200, "gripper:rooms=2", **more)


def run_json(*args) -> dict:
    result = CliRunner().invoke(cli, ["run", *map(str, args), "--format", "json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_rows_of_a_generated_world_are_the_same_with_one_and_two_workers(tmp_path) -> None:
    one = sweep(_grid(), tmp_path / "one", jobs=1).rows
    two = sweep(_grid(), tmp_path / "two", jobs=2).rows
    assert _stable(one) == _stable(two) and len(one) == 6
    assert all(r["error"] is None for r in one)


def test_a_row_says_what_icarus_run_says(tmp_path) -> None:
    rows = sweep(_grid(), tmp_path, jobs=1).rows
    for row in rows:
        # the same run made by hand: icarus run PROGRAM --world SPEC --seed SEED --format json
        out = run_json(GRIPPER, "--world", row["scenario"], "--seed", row["seed"], "--cycles", 200)
        assert (row["solved"], row["cycles-run"], row["nodes"], row["failures"], row["backtracks"]) == \
               (out["solved"], out["cycles"], out["nodes"], out["failures"], out["backtracks"])
        assert row["goals-hold"] == out["world-goals-hold"] and row["actions"] == len(out["actions"])
    assert [r["scenario"] for r in rows[::3]] == ["gripper:rooms=2,balls=2", "gripper:rooms=2,balls=4"]
    assert all(r["solved"] and r["nodes"] > 0 for r in rows)     # the solver works every problem


def test_problems_and_no_solve_are_part_of_the_run(tmp_path) -> None:
    spec = "blocksworld:towers=a,c/b"
    posed = Grid(BLOCKS, "default", [], (0,), 50, spec, problems=("((not (on ?any a)))",))
    [row] = sweep(posed, tmp_path / "posed", jobs=1).rows
    out = run_json(BLOCKS, "--world", spec, "--seed", 0, "--cycles", 50, "--problem", "((not (on ?any a)))")
    assert (row["solved"], row["cycles-run"], row["nodes"]) == (out["solved"], out["cycles"], out["nodes"])
    assert row["actions"] == 1                       # (*grasp-and-lift c), as tests/cli/test_run_solving.py
    off = Grid(BLOCKS, "default", [], (0,), 5, spec, solve=False)
    [idle] = sweep(off, tmp_path / "off", jobs=1).rows
    assert (idle["solved"], idle["nodes"], idle["actions"], idle["cycles-run"]) == (False, 0, 0, 5)
    # the task is in the scenario hash, so --resume never mixes the rows of different problems
    plain = Grid(BLOCKS, "default", [], (0,), 50, spec).runs()[0]
    assert len({plain.scenario_hash, posed.runs()[0].scenario_hash, off.runs()[0].scenario_hash}) == 3


def _split(tmp_path: Path) -> tuple[Path, Path]:
    whole = check_file(GRIPPER).program
    concepts, skills = tmp_path / "concepts.icr", tmp_path / "skills.icr"
    concepts.write_text(format_program(Program(concepts=whole.concepts)))
    skills.write_text(format_program(Program(skills=whole.skills)))
    return concepts, skills


def test_with_files_run_beside_the_program_and_are_hashed(tmp_path) -> None:
    concepts, skills = _split(tmp_path)
    whole = sweep(_grid(), tmp_path / "whole", jobs=1).rows
    split = Grid(str(concepts), "default", [parse_setting("balls=2,4")], parse_seeds("0:3"), 200, "gripper:rooms=2",
                 with_files=(str(skills),))
    rows = sweep(split, tmp_path / "split", jobs=1).rows
    figures = lambda rs: [{k: r[k] for k in ("balls", "seed", "solved", "cycles-run", "nodes", "failures")}
                          for r in rs]
    assert figures(rows) == figures(whole)
    # another --with file is another program: --resume runs everything again
    before = split.runs()[0].program_hash
    skills.write_text(skills.read_text() + "\n; edited\n")
    assert split.runs()[0].program_hash != before
    again = sweep(split, tmp_path / "split", jobs=1, resume=True)
    assert (again.skipped, again.ran) == (0, 6)


def test_the_command_line_sweeps_a_problem_world(tmp_path) -> None:
    concepts, skills = _split(tmp_path)
    out = tmp_path / "cli"
    r = CliRunner().invoke(cli, ["sweep", str(concepts), "--with", str(skills), "--world", "gripper:rooms=2",
                                 "--set", "balls=2,4", "--seeds", "0:2", "--cycles", "200", "--out", str(out),
                                 "--jobs", "1", "--plot"])
    assert r.exit_code == 0, r.output
    assert "| 2 | solved | 2 | 0 | 1 |" in r.stdout and "| 4 | nodes | 2 | 0 |" in r.stdout
    assert (out / "plot-balls.png").stat().st_size > 0
    bad = CliRunner().invoke(cli, ["sweep", GRIPPER, "--world", "gripper", "--problem", "(on a", "--out",
                                   str(tmp_path / "bad")])
    assert bad.exit_code == 2 and "--problem '(on a'" in bad.output
    city = CliRunner().invoke(cli, ["sweep", GRIPPER, "--problem", "((on a b))", "--out", str(tmp_path / "c")])
    assert city.exit_code == 2 and "for sweeps in a classic --world" in city.output
