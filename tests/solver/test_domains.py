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


@pytest.mark.parametrize("spec, budget", [
    ("depots:crates=4,seed=0", 20),                # measured 13 cycles
    ("depots:crates=4,seed=7", 60),                # 42, in the second round (one alternative: the
                                                   # hoist of the crate's own depot loads it)
    ("depots:crates=6,goals=2,seed=0", 35),        # 24
    ("depots:crates=6,goals=2,seed=5", 45),        # 32
])
def test_generated_depots_problems(spec, budget):
    # the generator's (on C1 C2) goals, C1 and C2 in different depots: clear both, lift C1, truck
    # it over, unload and put it down; with two goals one is undone and redone on the way
    world, solver = solve("depots.icr", spec, budget=budget)
    assert solver.results[0].solved and world.satisfied()


@pytest.mark.parametrize("problem, answer, budget", [("301-7", 294, 20), ("1000-1", 999, 25)])
def test_subtraction_borrows_across_zeros(problem, answer, budget):
    # 301 - 7: the units borrow from the tens, whose 0 first borrows from the hundreds (measured
    # 13 cycles, 7 strokes); 1000 - 1 borrows across two zeros (18 cycles, 10 strokes). The world
    # checks (all-processed) and the written answer is the difference
    world, solver = solve("subtraction.icr", f"subtraction:{problem}", budget=budget)
    assert solver.results[0].solved and world.satisfied() and world.answer() == answer
    assert not world.refusals


@pytest.mark.parametrize("spec, budget", [
    ("logistics:cities=2,packages=1,seed=2", 50),   # measured 32 cycles
    ("logistics:cities=2,packages=1,seed=0", 100),  # 71
    ("logistics:cities=2,packages=2,seed=1", 130),  # 93
])
def test_generated_logistics_problems(spec, budget):
    # the generator's (package-at P L) goals. Each needs the second round of the search: the
    # vehicle to take is not the one the partial match offers (the airplane already at the
    # airport, where a truck of the package's city must carry it), an alternative binding
    world, solver = solve("logistics.icr", spec, budget=budget)
    result = solver.results[0]
    assert result.solved and world.satisfied() and result.rounds == 2
