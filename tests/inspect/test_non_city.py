"""`icarus view`, `plot` and `render` on a run outside the city (issue 11 item 6, issue 14).

The trace (the `blocks_trace` fixture, conftest.py) is made by `icarus run` in the Blocks World with the problem solver on the
Sussman anomaly (c on a, b on the table; problem ((on a b) (on b c))). What the run does is worked
out in docs/solving.md's walk-through and in tests/cli/test_run_solving.py: 20 cycles, 14 nodes, no
failure; the stack grows to depth 4 by cycle 3 ((on a b) > (holding a) > (clear a) >
(not (on ?_other a))).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect.goalseries import solver_series
from icarus.inspect.plot import goal_figure
from icarus.inspect.tracefile import read_trace

def page_data(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    return json.loads(re.search(r'<script type="application/json" id="trace-data">(.*?)</script>', text, re.S)[1])


def test_view_gives_the_world_the_beliefs_and_the_solver_stack_per_cycle(blocks_trace, tmp_path):
    page = tmp_path / "replay.html"
    result = CliRunner().invoke(cli, ["view", str(blocks_trace), "-o", str(page)])
    assert result.exit_code == 0
    assert "not a run in the city" in result.stderr and "problem solver, world state and beliefs" in result.stderr
    data = page_data(page)
    assert data["city"] is False and data["meta"]["world"] == "blocksworld"
    frames = data["frames"]
    assert len(frames) == 20
    first = frames[0]
    # cycle 1's world: the start given by the towers (a at x 0, c on it, b at x 2), as the header's state
    state = [data["lines"][k] for k in first["w"]]
    assert "(block c xpos 0 ypos 4 width 2 height 2)" in state and "(hand h1 status empty)" in state
    beliefs = {data["beliefs"][b]: degree for b, degree in first["b"]}
    assert beliefs["(on c a)"] == 1.0 and "(on a b)" not in beliefs
    # the solver's stack as the REPL's :stack prints it, and its depth
    assert [f["d"] for f in frames[:3]] == [2, 3, 4]
    third = [data["lines"][k] for k in frames[2]["sv"]]
    assert third[0] == "cycle 3: problem stack, depth 4 (root first)"
    assert "  [4] ((not (on ?_other a)))" in third
    assert frames[-1]["d"] == 0                                  # solved at cycle 20: the stack is empty


def test_plot_draws_the_solver_and_beliefs_of_a_run_without_goals(blocks_trace, tmp_path):
    out = tmp_path / "solver.png"
    result = CliRunner().invoke(cli, ["plot", str(blocks_trace), "-o", str(out), "--belief", "(clear a)"])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    cycles = read_trace(blocks_trace).cycles
    series = solver_series(cycles)
    assert series.depth[:3] == [2, 3, 4] and series.depth[-1] == 0
    assert series.nodes[-1] == 14 and series.failures[-1] == 0    # the run's summary: 14 nodes, 0 failures
    assert all(a <= b for a, b in zip(series.nodes, series.nodes[1:]))
    from icarus.inspect.goalseries import goal_series
    fig = goal_figure(goal_series(cycles), solver=series, goals=False, beliefs=[("(clear a)", [1.0] * len(cycles))])
    # panels: the solver (depth, and its twin axis of nodes and failures), then the belief
    labels = [[line.get_label() for line in ax.get_lines()] for ax in fig.axes]
    assert labels == [["stack depth"], ["(clear a)"], ["nodes", "failures"]]
    # --no-solver and no goal leaves nothing: said so, exit 1; --solver on a run without it too
    empty = CliRunner().invoke(cli, ["plot", str(blocks_trace), "-o", str(tmp_path / "x.png"), "--no-solver"])
    assert empty.exit_code == 1 and "nothing to plot" in empty.output and not (tmp_path / "x.png").exists()


def test_solver_totals_add_up_over_several_problems():
    # two problems: the first ends with 3 nodes and 1 failure, the second counts from 0 again
    def step(nodes, failures, depth, new=False):
        return {"stack": [{}] * depth, "events": ["new problem (p)"] if new else [], "nodes": nodes,
                "failures": failures}
    cycles = [{"cycle": 1, "solver": step(1, 0, 1, new=True)}, {"cycle": 2, "solver": step(3, 1, 0)},
              {"cycle": 3}, {"cycle": 4, "solver": step(2, 0, 1, new=True)}]
    series = solver_series(cycles)
    assert series.depth == [1, 0, None, 1]
    assert series.nodes == [1, 3, None, 5] and series.failures == [0, 1, None, 1]
    assert solver_series([{"cycle": 1}]) is None


def test_render_says_it_needs_a_city_trace(blocks_trace, tmp_path):
    result = CliRunner().invoke(cli, ["render", "--trace", str(blocks_trace), "-o", str(tmp_path / "f.png")])
    assert result.exit_code == 1 and "not a run in the city" in result.output
    assert not (tmp_path / "f.png").exists()


def test_plot_solver_on_a_run_without_the_solver_is_refused(trace_file, tmp_path):
    result = CliRunner().invoke(cli, ["plot", str(trace_file), "-o", str(tmp_path / "g.png"), "--solver"])
    assert result.exit_code == 1 and "no problem solver steps" in result.output
