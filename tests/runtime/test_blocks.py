"""programs/blocks.icr against the `blocks` world: reactive stacking, undoing a wrong start."""

from pathlib import Path

import pytest

import icarus
from icarus.worlds.blocks import SimpleBlocks

PROGRAM = Path(__file__).resolve().parents[2] / "programs" / "blocks.icr"


def run(towers, max_cycles=30):
    world = SimpleBlocks.from_towers(towers)
    agent = icarus.Agent(icarus.load(PROGRAM), world)
    agent.run(max_cycles=max_cycles, until=lambda a: all(g.satisfied for g in a.goals) and a.goals)
    return world, agent


def test_all_on_the_table_takes_four_actions():
    world, _ = run([["a"], ["b"], ["c"]])
    assert world.towers == [["c", "b", "a"]]
    assert world.history == [("*pickup", ("b",)), ("*stack", ("b", "c")), ("*pickup", ("a",)), ("*stack", ("a", "b"))]


def test_a_block_in_the_way_is_unstacked_and_put_down_first():
    world, agent = run([["b", "a"], ["c"]])
    assert world.towers[-1] == ["c", "b", "a"] and sum(len(t) for t in world.towers) == 3
    assert world.history[:2] == [("*unstack", ("a", "b")), ("*putdown", ("a",))]
    assert len(world.history) == 6 and not world.events()


@pytest.mark.parametrize("towers", [[["c", "a", "b"]], [["a", "b", "c"]], [["b"], ["c", "a"]]])
def test_other_starts_reach_the_tower(towers):
    world, _ = run(towers)
    assert ["c", "b", "a"] in world.towers
