"""Learning curves: points from run results and sweep rows, `learning_curve`, and `icarus plot --curve`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli
from icarus.experiments import Grid, parse_seeds, parse_setting, sweep
from icarus.experiments.curves import CurveError, read_points
from icarus.experiments.plots import learning_curve

ROOT = Path(__file__).resolve().parents[2]
GRIPPER = str(ROOT / "programs" / "classic" / "operators" / "gripper.icr")


def result(nodes: int, cycles: int) -> dict:
    # the keys of `icarus run --format json` the curves read (docs/cli.md)
    return {"solved": True, "cycles": cycles, "nodes": nodes, "failures": 0, "backtracks": 0, "actions": [],
            "problems": []}


def test_points_from_result_files_and_json_lines(tmp_path) -> None:
    one = tmp_path / "one.json"
    one.write_text(json.dumps(result(12, 30), indent=2))
    lines = tmp_path / "on.jsonl"
    lines.write_text("".join(json.dumps(result(n, c)) + "\n" for n, c in ((9, 20), (0, 7), (3, 11))))
    assert read_points(one, "nodes") == {None: [12.0]}
    assert read_points(lines, "nodes") == {None: [9.0, 0.0, 3.0]}
    assert read_points(lines, "cycles") == {None: [20.0, 7.0, 11.0]}
    with pytest.raises(CurveError, match="no run has `nodez`"):
        read_points(lines, "nodez")
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps(result(1, 1)) + "\nnot json\n")
    with pytest.raises(CurveError, match="bad.jsonl:2: not a JSON object"):
        read_points(bad, "nodes")


def test_points_from_a_sweep_follow_the_run_index_or_a_column(tmp_path) -> None:
    grid = Grid(GRIPPER, "default", [parse_setting("balls=4,2")], parse_seeds("0:2"), 200, "gripper:rooms=2")
    rows = sweep(grid, tmp_path, jobs=1).rows
    # cycles in a sweep row is the cycles the run took (cycles-run), not its budget (cycles = 200)
    assert read_points(tmp_path, "cycles") == {None: [float(r["cycles-run"]) for r in rows]}
    by = read_points(tmp_path / "runs.parquet", "nodes", by="balls")
    assert list(by) == ["balls=4", "balls=2"] and all(len(v) == 2 for v in by.values())
    ordered = read_points(tmp_path, "nodes", order="balls")     # balls=2 first, then 4; seeds within
    assert ordered == {None: [float(r["nodes"]) for r in sorted(rows, key=lambda r: (r["balls"], r["index"]))]}
    with pytest.raises(CurveError, match="no row has the column `rooms`"):
        read_points(tmp_path, "nodes", by="rooms")


def test_learning_curve_draws_a_file(tmp_path) -> None:
    target = learning_curve({"learning on": [9, 0, 0], "learning off": [9, 12, None]}, "nodes", tmp_path / "c.png")
    assert target == tmp_path / "c.png" and target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError):
        learning_curve({}, "nodes", tmp_path / "empty.png")


def test_plot_curve_on_the_command_line(tmp_path) -> None:
    files = []
    for i, (n, c) in enumerate(((9, 20), (0, 7))):
        files.append(tmp_path / f"r{i}.json")
        files[-1].write_text(json.dumps(result(n, c)))
    off = tmp_path / "off.jsonl"
    off.write_text("".join(json.dumps(result(n, 20)) + "\n" for n in (9, 11)))
    out = tmp_path / "curve.svg"
    r = CliRunner().invoke(cli, ["plot", "--curve", "nodes", "--series", f"learning on={files[0]},{files[1]}",
                                 "--series", f"learning off={off}", "-o", str(out)])
    assert r.exit_code == 0, r.output
    svg = out.read_text()
    # each series is a line in the legend with its total (9 + 0, 9 + 11)
    assert "learning on (total 9)" in svg and "learning off (total 20)" in svg
    missing = CliRunner().invoke(cli, ["plot", "--curve", "nodes", str(tmp_path / "nope.json"), "-o",
                                       str(tmp_path / "x.png")])
    assert missing.exit_code == 2 and "no such file" in missing.output
    mixed = CliRunner().invoke(cli, ["plot", str(off), "--series", "a=b", "-o", str(tmp_path / "y.png")])
    assert mixed.exit_code == 2 and "belong to --curve" in mixed.output
    none = CliRunner().invoke(cli, ["plot", "--curve", "nodes", "-o", str(tmp_path / "z.png")])
    assert none.exit_code == 2 and "--curve needs results" in none.output
