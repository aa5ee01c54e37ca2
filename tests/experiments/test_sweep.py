"""icarus sweep: grids, engines, results on disk, resume, summaries (issue 15)."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

import icarus
import sim
from icarus.cli import cli
from icarus.experiments import (TIMING_COLUMNS, EngineUnavailable, Grid, GridError, Results, parse_seeds,
                                parse_setting, sweep)
from icarus.experiments import summary as summ

DRIVING = str(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")


def _grid(cycles=100):
    # 2 settings x 3 seeds
    return Grid(DRIVING, "default", [parse_setting("pedestrians.jaywalk=0,0.3")], parse_seeds("0:3"), cycles)


def _stable(rows):
    return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows]


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return sweep(_grid(), out, jobs=1).rows


def test_rows_are_the_runs_themselves(serial_rows):
    assert [(r["pedestrians.jaywalk"], r["seed"]) for r in serial_rows] == [
        (0, 0), (0, 1), (0, 2), (0.3, 0), (0.3, 1), (0.3, 2)]
    assert [r["index"] for r in serial_rows] == list(range(6))
    # Independent check: the same run done by hand with the public API gives the row's metrics.
    world = sim.load_scenario("default", overrides={"pedestrians.jaywalk": 0.3, "seed": 1})
    agent = icarus.Agent(icarus.load(DRIVING), world)
    for _ in range(100):
        agent.step()
    row = serial_rows[4]
    m = world.metrics()
    assert row["error"] is None and row["cycles"] == 100
    for key in ("distance", "average-speed", "collisions-caused", "pedestrians-hit", "red-lights-run"):
        assert row[key] == m[key]
    assert row["cycles-per-second"] > 0 and row["wall-seconds"] > 0


def test_same_rows_with_two_workers_and_with_ray(serial_rows, tmp_path):
    two = sweep(_grid(), tmp_path / "two", jobs=2).rows
    assert _stable(two) == _stable(serial_rows)
    pytest.importorskip("ray")        # the test extra installs it; CI always has it
    on_ray = sweep(_grid(), tmp_path / "ray", engine="ray", jobs=2).rows
    assert _stable(on_ray) == _stable(serial_rows)


def test_parquet_csv_summary_and_plot(serial_rows, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    outcome = sweep(_grid(cycles=30), tmp_path, jobs=1, csv=True, plot=True)
    table = pq.read_table(tmp_path / "runs.parquet").to_pylist()
    assert _stable(table) == _stable(outcome.rows) and len(table) == 6
    csv_lines = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(csv_lines) == 7 and csv_lines[0].startswith("index,program,scenario,pedestrians.jaywalk,seed")
    md = (tmp_path / "summary.md").read_text()
    assert "| pedestrians.jaywalk | metric | n | failed | mean | ± 95% | min | max |" in md
    png = (tmp_path / "plot-pedestrians.jaywalk.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_failing_run_is_a_row_with_its_error(tmp_path):
    program = tmp_path / "honk.icr"
    program.write_text("(concepts ((quiet ?s) :percepts ((self ?s speed ?v)) :tests ((> ?v 100))))\n"
                       "(skills ((quiet ?s) :percepts ((self ?s)) :actions ((*honk)))) (goals (quiet ?s))\n")
    outcome = sweep(Grid(str(program), "default", [], (0, 1), 5), tmp_path / "out", jobs=1)
    assert outcome.failed == 2 and len(outcome.rows) == 2
    assert all(r["error"].startswith("RuntimeProblem: ") and "offers no action `*honk`" in r["error"]
               for r in outcome.rows)
    assert all(r["distance"] is None for r in outcome.rows)
    assert [s["failed"] for s in outcome.summary][:1] == [2]


def test_resume_after_a_killed_sweep_completes_it_without_duplicates(serial_rows, tmp_path):
    out = tmp_path / "killed"
    args = [sys.executable, "-m", "icarus", "sweep", DRIVING, "--seeds", "0:3", "--set", "pedestrians.jaywalk=0,0.3",
            "--cycles", "100", "--out", str(out), "--jobs", "1"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = out / "rows.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (journal.exists() and journal.read_text().count("\n") >= 2):
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    before = journal.read_text().count("\n")
    assert 2 <= before < 6, "the sweep should have been killed part-way"
    with open(journal, "a") as f:
        f.write('{"index": 5, "seed"')          # a torn last line, as a kill mid-write leaves
    result = CliRunner().invoke(cli, args[3:] + ["--resume"])
    assert result.exit_code == 0, result.output
    assert f"already in {out}" in result.output
    rows = Results(out, [], ["pedestrians.jaywalk"], resume=True).rows()
    assert _stable(rows) == _stable(serial_rows)


def test_an_existing_sweep_is_not_overwritten(tmp_path):
    runner = CliRunner()
    args = ["sweep", DRIVING, "--seeds", "0", "--cycles", "3", "--out", str(tmp_path)]
    assert runner.invoke(cli, args).exit_code == 0
    again = runner.invoke(cli, args)
    assert again.exit_code == 2 and "use --resume" in again.output


@pytest.mark.parametrize("text, seeds", [("0:3", (0, 1, 2)), ("7", (7,)), ("1,4,9", (1, 4, 9)),
                                         ("0:2,10:12", (0, 1, 10, 11))])
def test_seed_forms(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text, message", [("3:1", "needs B > A"), ("a:b", "seeds must be A:B"),
                                           ("-1", "non-negative"), ("1,1", "twice")])
def test_bad_seeds(text, message):
    with pytest.raises(GridError, match=message):
        parse_seeds(text)


def test_settings_are_read_like_scenario_values_and_checked_like_scenario_files():
    assert parse_setting("pedestrians.jaywalk=0,0.05") == ("pedestrians.jaywalk", (0, 0.05))
    assert parse_setting("agent.street=oak-street,elm-street") == ("agent.street", ("oak-street", "elm-street"))
    with pytest.raises(GridError, match="KEY=V1,V2"):
        parse_setting("pedestrians.jaywalk")
    bad = Grid(DRIVING, "default", [parse_setting("traffic.jaywalk=0,0.1")], (0,), 10)
    with pytest.raises(sim.ScenarioError, match="unknown key traffic.jaywalk"):
        bad.runs()
    with pytest.raises(sim.ScenarioError, match="pedestrians.jaywalk"):
        Grid(DRIVING, "default", [parse_setting("pedestrians.jaywalk=2")], (0,), 10).runs()


def test_cli_errors_are_messages_with_exit_codes(tmp_path, monkeypatch):
    runner = CliRunner()
    r = runner.invoke(cli, ["sweep", DRIVING, "--set", "traffic.carz=1,2", "--out", str(tmp_path / "a")])
    assert r.exit_code == 1 and "unknown key traffic.carz" in r.output and "did you mean 'cars'" in r.output
    r = runner.invoke(cli, ["sweep", DRIVING, "--seeds", "x", "--out", str(tmp_path / "b")])
    assert r.exit_code == 1 and "seeds must be A:B" in r.output
    monkeypatch.setitem(sys.modules, "ray", None)       # as if Ray were not installed
    r = runner.invoke(cli, ["sweep", DRIVING, "--seeds", "0:2", "--cycles", "2", "--engine", "ray",
                            "--out", str(tmp_path / "c")])
    assert r.exit_code == 1 and "pip install -e '.[ray]'" in r.output


def test_student_t_interval_by_hand():
    assert summ.t975(1) == 12.706 and summ.t975(10) == 2.228 and summ.t975(30) == 2.042
    assert 1.96 < summ.t975(1000) < 1.963          # tends to the normal 1.95996
    # [1, 2, 3]: sd 1, n 3 -> 4.303 / sqrt(3) = 2.4843
    assert summ.interval([1.0, 2.0, 3.0]) == pytest.approx(2.4843, abs=1e-4)
    assert summ.interval([5.0]) == 0.0


def test_summary_groups_by_the_swept_keys():
    rows = [{"k": 1, "m": 2.0, "error": None}, {"k": 1, "m": 4.0, "error": None},
            {"k": 2, "m": None, "error": "X: y"}, {"k": 2, "m": 10.0, "error": None}]
    s = summ.summarise(rows, ["k"], ("m",))
    assert s[0] == {"k": 1, "metric": "m", "n": 2, "failed": 0, "mean": 3.0,
                    "ci95": pytest.approx(12.706 * 2 ** 0.5 / 2 ** 0.5), "min": 2.0, "max": 4.0}
    assert (s[1]["n"], s[1]["failed"], s[1]["mean"]) == (1, 1, 10.0)


def test_run_accepts_set_overrides(tmp_path):
    trace = tmp_path / "t.jsonl"
    r = CliRunner().invoke(cli, ["run", DRIVING, "--cycles", "3", "--set", "pedestrians.jaywalk=0.25",
                                 "--set", "traffic.cars=4", "-q", "--trace-json", str(trace)])
    assert r.exit_code == 0, r.output
    header = json.loads(Path(trace).read_text().splitlines()[0])
    assert header["config"]["pedestrians"]["jaywalk"] == 0.25 and header["config"]["traffic"]["cars"] == 4
    r = CliRunner().invoke(cli, ["run", DRIVING, "--cycles", "3", "--set", "pedestrians.jaywalk=7"])
    assert r.exit_code == 1 and "pedestrians.jaywalk" in r.output


def test_a_sweep_in_a_classic_world_sweeps_its_args(tmp_path):
    program = str(Path(DRIVING).parent / "classic" / "tower-of-hanoi.icr")
    grid = Grid(program, "default", [parse_setting("disks=2,3,4")], (0, 1), 100, "tower-of-hanoi")
    outcome = sweep(grid, tmp_path, jobs=1)
    # the optimal Tower of Hanoi solution takes 2^n - 1 moves; the program's skills make exactly those
    assert [(r["disks"], r["goals-hold"], r["cycles-run"], r["actions"]) for r in outcome.rows if r["seed"] == 0] == [
        (2, True, 3, 3), (3, True, 7, 7), (4, True, 15, 15)]
    assert outcome.rows[0]["scenario"] == "tower-of-hanoi:disks=2"
    held = [s for s in outcome.summary if s["metric"] == "goals-hold"]
    assert [s["mean"] for s in held] == [1.0, 1.0, 1.0]


def test_a_bad_world_argument_is_named(tmp_path):
    r = CliRunner().invoke(cli, ["sweep", DRIVING, "--world", "tower-of-hanoi", "--set", "pegs=3,4",
                                 "--out", str(tmp_path / "w")])
    assert r.exit_code == 2 and "--world:" in r.output and "pegs" in r.output
