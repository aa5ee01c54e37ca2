"""A classic teleoreactive program runs to completion: multi-column subtraction with borrowing."""

from pathlib import Path

import pytest

import icarus

from icarus.worlds import make_world

PROGRAM = Path(__file__).resolve().parents[2] / "programs" / "subtraction.icr"


def solve(top, bottom, max_cycles=60):
    env = make_world("subtraction", {"problem": f"{top}-{bottom}"})
    agent = icarus.Agent(icarus.load(PROGRAM), env)
    records = agent.run(max_cycles=max_cycles, until=lambda a: env.answer() is not None)
    return env, agent, records


@pytest.mark.parametrize("top,bottom", [(805, 237), (2005, 237), (654, 321), (1000, 1), (90210, 4321)])
def test_subtraction_solves_problems_that_need_borrowing_across_zeros(top, bottom):
    env, _agent, _records = solve(top, bottom)
    assert env.answer() == top - bottom


def test_borrowing_across_two_zeros_goes_through_the_recursive_path():
    env, agent, records = solve(2005, 237)
    # c1 needs 5 - 7: borrowing from c2 (0) needs c3 (0), which borrows from c4 (2).
    first = records[0]["paths"][0]
    assert first["skills"] == ["(all-processed)", "(processed c1)", "(top-greater c1)",
                               "(can-borrow-from c2)", "(can-borrow-from c3)"]
    assert env.history[:2] == [("*sub-one", ("c4",)), ("*add-ten", ("c3",))]
    assert env.history[2:6] == [("*sub-one", ("c3",)), ("*add-ten", ("c2",)), ("*sub-one", ("c2",)),
                                ("*add-ten", ("c1",))]
    assert env.history[6] == ("*find-diff", ("c1",))
    assert [a["top"] for _, _, a in env.percepts()] == [15, 9, 9, 1]
    assert [a["below"] for _, _, a in env.percepts()][0] == 8  # 15 - 7
    assert not env.refusals and env.satisfied()
    assert agent.goals[0].text == "(all-processed)"


def test_borrowing_across_many_zeros_has_no_small_depth_cap():
    env, _agent, records = solve(10 ** 15, 1, max_cycles=200)
    assert env.answer() == 10 ** 15 - 1
    deepest = max(len(p["skills"]) for r in records for p in r["paths"])
    assert deepest == 3 + 14  # all-processed, processed c1, top-greater c1, then c2..c15 borrow in turn
