"""The problem solver on the classic worlds (icarus.worlds), with our own operator programs.

Each program (tests/solver/programs/*-ops.icr, programs/classic/operators/) has primitive
operators only, no macros, so every problem is solved by means-ends analysis. The final state is checked by the world itself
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
CLASSIC = Path(__file__).parents[2] / "programs" / "classic" / "operators"


def solve(program, spec, goals=None, budget=200):
    world = open_world(spec)
    problem = [parse_literal(g) for g in goals] if goals else world_problem(world)
    path = PROGRAMS / program if (PROGRAMS / program).exists() else CLASSIC / program
    agent = icarus.Agent(icarus.load(path), world, solve=True, problems=[problem])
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


@pytest.mark.parametrize("spec, budget", [
    ("gripper:rooms=2,balls=2", 10),                              # measured 6 cycles
    ("gripper:rooms=3,balls=4,seed=1", 20),                       # 13
    ("gripper:rooms=4,balls=6,robots=2,grippers=4,seed=3", 30),   # 20
    ("gripper:rooms=5,balls=8,seed=2", 40),                       # 27
])
def test_generated_gripper_problems(spec, budget):
    # the generator's goals, (moved-objects room01 roomK) for every other room: a ball carried to
    # each. The ball, the gripper and the robot are left free by the goal: they range over their
    # type's values (docs/solving.md), and the clobber look-ahead keeps a ball already delivered
    # where it is. Three steps (pick, move, drop) per room, one more move per room after the first.
    world, solver = solve("gripper.icr", spec, budget=budget)
    result = solver.results[0]
    assert result.solved and world.satisfied() and result.failures == 0
