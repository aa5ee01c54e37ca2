"""programs/classic/: our example programs for the classic worlds load without a diagnostic, and
those whose skills solve a problem without search do it, with the world checking the final state
against its own goals (world.satisfied(), never the agent's beliefs)."""

from pathlib import Path

import pytest

import icarus
from icarus.lang.loader import check_file
from icarus.worlds import format_literal, make_world

CLASSIC = Path(__file__).resolve().parents[2] / "programs" / "classic"


def solve(program: str, world, max_cycles: int, goals: str = "", check=None, own_goals=True):
    """Run the program (with extra top-level goals appended; without its own when ``own_goals`` is
    false) until the world's goals (or ``check``) hold."""
    text = (CLASSIC / program).read_text()
    if not own_goals:
        text = text[:text.index("(create-goals")]
    text += goals
    agent = icarus.Agent(icarus.loads(text, name=program), world)
    records = agent.run(max_cycles=max_cycles, until=lambda a: world.satisfied(check))
    return agent, records


@pytest.mark.parametrize("path", sorted(CLASSIC.glob("**/*.icr")), ids=lambda p: p.relative_to(CLASSIC).as_posix())
def test_every_classic_program_checks_without_a_diagnostic(path):
    result = check_file(str(path))
    assert result.ok and not result.diagnostics, [d.message for d in result.diagnostics]


def test_every_classic_program_is_named_after_a_world_and_uses_only_its_vocabulary():
    from icarus.worlds import WORLDS
    programs = sorted(CLASSIC.glob("**/*.icr"))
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


def world_goals(world) -> str:
    return "(create-goals " + " ".join(format_literal(g) for g in world.goals) + ")"


@pytest.mark.parametrize("spec", ["cities=1,packages=2", "cities=2,packages=2", "cities=3,packages=3",
                                  "cities=4,packages=4,goals=3"])
def test_logistics_generated_problems_are_delivered(spec):
    for seed in range(5):
        world = make_world("logistics", f"{spec},seed={seed}")
        solve("logistics.icr", world, 60, goals=world_goals(world), own_goals=False)
        assert world.satisfied() and not world.refusals, (spec, seed)


def test_logistics_default_problem_with_the_programs_own_goals():
    world = make_world("logistics")
    # package02 from loc02 (city02) to loc03, the airport of city01; package01 from loc01 to loc04:
    # each needs a truck to its city's airport, the one airplane, and (for package01) no truck at the end
    _, records = solve("logistics.icr", world, 30)
    assert world.satisfied() and len(world.history) == len(records) == 13


def test_depots_single_goal_generated_problems():
    for seed in range(10):
        world = make_world("depots", f"crates=4,goals=1,seed={seed}")
        solve("depots.icr", world, 40, goals=world_goals(world), own_goals=False)
        assert world.satisfied() and not world.refusals, seed


def test_depots_default_problem_clears_the_crate_then_trucks_it_over():
    world = make_world("depots")                    # (on crate01 crate04); crate02 sits on crate01
    solve("depots.icr", world, 20)
    assert world.satisfied()
    assert [name for name, _ in world.history] == ["*grasp-and-lift", "*put-down-at-x-y", "*grasp-and-lift",
                                                    "*load-crate", "*drive", "*unload-crate", "*put-down-at-x-y"]


@pytest.mark.parametrize("layout, moves", [("bc_a", 5), ("ca_b", 3), ("_cba", 4), ("abc_", 0)])
def test_tiles_in_letter_order(layout, moves):
    world = make_world("tiles", layout)
    solve("tiles.icr", world, 12)
    assert world.satisfied() and len(world.history) == moves and not world.refusals


def test_blocksworld_step_takes_the_top_block_down_in_steps():
    world = make_world("blocksworld-step")
    done = [("ontable", "d", "t1"), ("hand-empty",), ("on", "c", "b")]
    solve("blocksworld-step.icr", world, 30, check=done)
    # 5 steps down from y 20 to d's top at 10, grasp, one step right, 3 down to the table, let go
    assert [n for n, _ in world.history] == ["*hand-step-down"] * 5 + ["*grasp", "*hand-step-right"] + \
        ["*hand-step-down"] * 3 + ["*ungrasp"]
    assert world.satisfied(done) and not world.refusals


@pytest.mark.parametrize("program, world_name, goal", [("peg-solitaire.icr", "peg-solitaire", ("peg", "c12")),
                                                       ("tile-sliding.icr", "tile-sliding", ("on", "t2", "c11"))])
def test_one_move_goals_of_the_search_domains(program, world_name, goal):
    world = make_world(world_name)
    solve(program, world, 5, check=[goal])
    assert world.satisfied([goal]) and len(world.history) == 1


# ---------------------------------------------------------------------------- the operator dialect


def solve_problems(program: str, world, max_cycles: int):
    """Run an operator program with the problem solver until its problems -- the world's goals -- hold."""
    agent = icarus.Agent(icarus.load(CLASSIC / "operators" / program), world, solve=True)
    records = agent.run(max_cycles=max_cycles, until=lambda a: world.satisfied())
    return agent, records


def test_operator_hanoi_is_solved_by_means_ends_analysis_within_its_budget():
    world = make_world("tower-of-hanoi", "3")
    _, records = solve_problems("tower-of-hanoi.icr", world, 60)
    # the program's problem is the world's; the solver needs more moves than the 7 of the recursion
    assert world.satisfied() and not world.refusals and len(records) <= 60 and len(world.history) >= 7


def test_operator_blocksworld_solves_the_sussman_anomaly():
    world = make_world("blocksworld", "task=1")        # c on a; a, b on the table; ((on a b) (on b c))
    _, records = solve_problems("blocksworld.icr", world, 40)
    assert world.satisfied() and not world.refusals and len(records) <= 40
    assert world.holds(("ontable", "c", "t1")) and world.holds(("hand-empty",))
