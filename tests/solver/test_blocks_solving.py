"""The problem solver on the blocks world, with teleoreactive primitives only (programs/blocks-tr.icr).

The program has no macro skills, so every problem longer than one action is the solver's: these
tests are about means-ends analysis, not about the program.
"""

from pathlib import Path

import icarus
from icarus.runtime.query import parse_literal
from icarus.worlds.blocks import SimpleBlocks

PROGRAM = Path(__file__).parent / "programs" / "blocks-tr.icr"


def solve(towers, goals, max_cycles=60, **options):
    world = SimpleBlocks.from_towers(towers)
    agent = icarus.Agent(icarus.load(PROGRAM), world, solve=True, problems=[[parse_literal(g) for g in goals]],
                         solver_options=options)
    records = agent.run(max_cycles=max_cycles, until=lambda a: not a.solver.active)
    return world, agent, records


def test_sussman_anomaly_is_solved_within_20_cycles():
    # c on a, a and b on the table; goal a on b on c. Worked by hand (docs/solving.md): the solver
    # first stacks a on b (unstack c, put it down, pick up a, stack), must undo it to put b on c,
    # then stacks a again: 10 actions, and 10 cycles of choosing (one solver step per cycle) -> 20.
    world, agent, records = solve([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])
    result = agent.solver.results[0]
    assert result.solved and result.reason == "solved"
    assert world.towers == [["c", "b", "a"]] and world.held is None
    assert result.cycles <= 20
    assert world.history == [("*unstack", ("c", "a")), ("*putdown", ("c",)), ("*pickup", ("a",)),
                             ("*stack", ("a", "b")), ("*unstack", ("a", "b")), ("*putdown", ("a",)),
                             ("*pickup", ("b",)), ("*stack", ("b", "c")), ("*pickup", ("a",)), ("*stack", ("a", "b"))]
    assert not world.events()


def test_nothing_on_a_from_c_on_a():
    # ((not (on ?any a))): one belief (on c a) to falsify; unstacking c does it in one action.
    world, agent, _ = solve([["a", "c"], ["b"]], ["(not (on ?any a))"])
    assert agent.solver.results[0].solved
    assert world.history == [("*unstack", ("c", "a"))]
    assert all(tower[0] == "a" and len(tower) == 1 for tower in world.towers if "a" in tower)


def test_a_problem_that_already_holds_takes_no_action():
    world, agent, records = solve([["b", "a"]], ["(on a b)"])
    assert agent.solver.results[0].solved and agent.solver.results[0].nodes == 0
    assert world.history == []


def test_the_run_is_deterministic():
    a = [r.to_json() for r in solve([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])[2]]
    b = [r.to_json() for r in solve([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])[2]]
    assert a == b and '"solver"' in a[0]


def test_each_step_is_in_the_record():
    _, _, records = solve([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])
    first = records[0].as_dict()["solver"]
    assert first["stack"][0]["goals"] == ["(on a b)", "(on b c)"]
    # the first focus is the first unsatisfied goal; its only skill is stacking a on b, bound by the goal
    assert first["choice"]["focus"] == "(on a b)" and first["choice"]["chosen"] == "skill (on a b)"
    assert records[-1].as_dict()["solver"]["outcome"] == "solved"


def test_solutions_record_how_each_subproblem_was_solved():
    _, agent, _ = solve([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])
    by_goal = {}
    for s in agent.solver.solutions:
        by_goal.setdefault(s["goal"], []).append(s)
    first = by_goal["(holding a)"][0]
    # pick-up a: hand-empty and ontable held at first, but hand-empty was undone by unstacking c,
    # so the learned clause would have to achieve (clear a) then (hand-empty), in that order
    assert first["method"] == "skill" and first["skill"] == "(holding a)" and first["clause"] == 1
    assert first["subgoals"] == ["(clear a)", "(hand-empty)"] and first["start"] == ["(ontable a)"]
    clear = by_goal["(clear a)"][0]
    assert clear["method"] == "concept" and clear["subgoals"] == ["(not (on ?_other a))"]
    assert clear["start"] == ["(not (holding a))"]
