"""programs/classic/: our example programs for the classic worlds load without a diagnostic, and
those whose skills solve a problem without search do it, with the world checking the final state
against its own goals (world.satisfied(), never the agent's beliefs)."""

from pathlib import Path

import pytest

import icarus
from icarus.lang.loader import check_file
from icarus.worlds import make_world

CLASSIC = Path(__file__).resolve().parents[2] / "programs" / "classic"


def solve(program: str, world, max_cycles: int, goals: str = "", check=None):
    """Run the program (with extra top-level goals appended) until the world's goals (or ``check``) hold."""
    text = (CLASSIC / program).read_text() + goals
    agent = icarus.Agent(icarus.loads(text, name=program), world)
    records = agent.run(max_cycles=max_cycles, until=lambda a: world.satisfied(check))
    return agent, records


@pytest.mark.parametrize("path", sorted(CLASSIC.glob("*.icr")), ids=lambda p: p.name)
def test_every_classic_program_checks_without_a_diagnostic(path):
    result = check_file(str(path))
    assert result.ok and not result.diagnostics, [d.message for d in result.diagnostics]


def test_every_classic_program_is_named_after_a_world_and_uses_only_its_vocabulary():
    from icarus.worlds import WORLDS
    programs = sorted(CLASSIC.glob("*.icr"))
    assert {p.stem for p in programs} <= set(WORLDS)
    for path in programs:       # percept types, attributes, action names and arities (E0310-E0313)
        icarus.load(path, environment=make_world(path.stem))


def test_an_action_with_optional_arguments_is_checked_against_its_range():
    text = ("(create-concepts ((up ?b) :percepts ((block ?b ypos 100))))\n"
            "(create-skills ((up ?b) :percepts ((block ?b)) :actions ((*grasp-and-lift ?b 1 2))))\n")
    assert make_world("blocksworld").vocabulary()["actions"]["*grasp-and-lift"] == [1, 2]
    with pytest.raises(icarus.ProgramError) as error:
        icarus.loads(text, environment=make_world("blocksworld"))
    assert [d.message for d in error.value.diagnostics] == [
        "action `*grasp-and-lift` takes 1 to 2 arguments, but is given 3"]


@pytest.mark.parametrize("disks", [1, 3, 4, 5])
def test_tower_of_hanoi_in_the_minimum_number_of_moves(disks):
    world = make_world("tower-of-hanoi", {"disks": disks})
    _, records = solve("tower-of-hanoi.icr", world, 2 ** disks + 5)
    assert world.satisfied() and not world.refusals
    assert len(world.history) == len(records) == 2 ** disks - 1     # one move a cycle, the classic count


def test_blocksworld_turns_the_default_tower_upside_down():
    world = make_world("blocksworld")                                 # a, b, c, d bottom to top
    reversed_tower = [("on", "c", "d"), ("on", "b", "c"), ("on", "a", "b"), ("ontable", "d", "t1")]
    solve("blocksworld.icr", world, 20, check=reversed_tower)
    assert world.satisfied(reversed_tower)
    # d to the table, then c, b, a each grasped and put down: 8 actions, nothing refused
    assert len(world.history) == 8 and not world.refusals


def test_blocksworld_clears_a_block_for_blockenvs_task2():
    world = make_world("blocksworld", "task=2")                       # (not (on ?any a)) from a, b, c
    solve("blocksworld.icr", world, 20, goals="(create-goals (clear a))")
    assert world.satisfied() and not world.refusals


@pytest.mark.parametrize("spec, most", [("rooms=2", 4), ("rooms=3,balls=4", 8), ("rooms=4,balls=6,grippers=2", 12),
                                        ("rooms=3,balls=5,grippers=3", 8)])
def test_gripper_generated_problems(spec, most):
    world = make_world("gripper", spec)
    _, records = solve("gripper.icr", world, 40)
    assert world.satisfied() and not world.refusals and len(records) <= most
