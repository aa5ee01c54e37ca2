"""The problem solver on the classic worlds (icarus.worlds), with our own operator programs.

Each program (tests/solver/programs/*-ops.icr) has primitive operators only, no macros, so every
problem is solved by means-ends analysis. The final state is checked by the world itself
(``world.satisfied``, its own goal test); the cycle budgets are the measured cycles (docs/solving.md,
benchmarks/solving.py) with some slack, so that a heuristic change that makes search much worse fails.
"""

from pathlib import Path

import pytest

import icarus
from icarus.cli.solving import world_problem
from icarus.runtime.query import parse_literal
from icarus.worlds import open_world

PROGRAMS = Path(__file__).parent / "programs"


def solve(program, spec, goals=None, budget=200):
    world = open_world(spec)
    problem = [parse_literal(g) for g in goals] if goals else world_problem(world)
    agent = icarus.Agent(icarus.load(PROGRAMS / program), world, solve=True, problems=[problem])
    agent.run(max_cycles=budget, until=lambda a: not a.solver.active)
    return world, agent.solver


def test_the_sussman_anomaly_in_blocksworld():
    # BlockEnv's task 1: c on a, a and b on the table; goal (on a b) (on b c). 20 cycles (docs/solving.md)
    world, solver = solve("blocksworld-ops.icr", "blocksworld:task=1", budget=25)
    assert solver.results[0].solved and world.satisfied()
    assert solver.results[0].cycles == 20


def test_nothing_on_a():
    # BlockEnv's task 2 goal ((not (on ?any a))) from c on a: one unstack, then the hand is full
    world, solver = solve("blocksworld-ops.icr", "blocksworld:towers=a,c/b", ["(not (on ?any a))"], budget=5)
    assert solver.results[0].solved
    assert world.holds(("not", ("on", "?any", "a")))


@pytest.mark.parametrize("disks, budget", [(3, 40), (4, 80), (5, 200)])
def test_tower_of_hanoi(disks, budget):
    # the goals largest disk first; measured 27, 55 and 152 cycles
    goals = [f"(on-peg disk{i} pegc)" for i in range(disks, 0, -1)]
    world, solver = solve("hanoi-ops.icr", f"tower-of-hanoi:disks={disks}", goals, budget=budget)
    assert solver.results[0].solved and world.satisfied()


def test_a_generated_gripper_problem():
    # the generator's goal: a ball moved to the other room; measured 6 cycles. Larger Gripper and
    # Logistics problems need variables that range over their type's objects (not landed yet).
    world, solver = solve("gripper-ops.icr", "gripper:rooms=2,balls=2", budget=10)
    assert solver.results[0].solved and world.satisfied()
