"""Budgets against programs that load but never finish a cycle (issue 13, section 2).

The three reproducers of the issue, with their sizes: 8 unconstrained percept patterns over 40
buildings (about 3.5e12 matches: no cycle finished in 40 s), a branching subgoal search over 10
objects (factorial: over 60 s), 4 patterns with a 4-variable head over 60 objects (13 million
beliefs: MemoryError at 2.4 GB). Each must stop within its cycle with a BudgetExceeded that names
the clause, the figure reached and the option that raises the budget; the default budgets do it
(the first test of each), and programs can lower or raise them. No timing is asserted.
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

import icarus
from icarus.cli import cli
from icarus.runtime.budget import BudgetExceeded, Budgets

CROSS = """(create-concepts
  ((crowd ?a) :percepts ((building ?a) (building ?b) (building ?c) (building ?d)
                         (building ?e) (building ?f) (building ?g) (building ?h))))
(create-goals ((crowd ?x)))
"""
BRANCH = """(create-concepts ((at ?x) :percepts ((obj ?x flag 1))))
(create-skills ((at ?x) :percepts ((obj ?x) (obj ?y)) :subgoals ((at ?y))))
(create-goals ((at o0)))
"""
HEAD4 = """(create-concepts
  ((quad ?a ?b ?c ?d) :percepts ((obj ?a) (obj ?b) (obj ?c) (obj ?d))))
(create-goals ((quad ?w ?x ?y ?z)))
"""


class World:
    """Percepts that never change, actions that do nothing."""

    def __init__(self, kind: str, n: int) -> None:
        self.seen = [(kind, f"o{i}", {"flag": 0}) for i in range(n)]

    def percepts(self):
        return self.seen

    def actions(self):
        return {}

    def execute(self, name, args):
        pass

    def advance(self):
        pass


def one_cycle(text: str, world: World, **options):
    agent = icarus.Agent(icarus.loads(text, "hostile.icr"), world, **options)
    with pytest.raises(BudgetExceeded) as caught:
        agent.step()
    return str(caught.value)


def test_eight_unconstrained_patterns_trip_the_join_candidates_budget():
    message = one_cycle(CROSS, World("building", 40))
    assert message.startswith("hostile.icr:2:4: this cycle went over a budget while matching `(crowd ?a)`: ")
    assert "join candidates (the budget is 5,000,000)" in message
    assert "(options :max-join-candidates N)" in message


def test_a_branching_subgoal_search_trips_the_search_nodes_budget():
    message = one_cycle(BRANCH, World("obj", 10))
    assert message.startswith("hostile.icr:2:16: this cycle went over a budget while matching `(at ?x)`: "
                              "100,001 skill search nodes (the budget is 100,000)")


def test_a_four_variable_head_trips_the_beliefs_budget_before_memory_runs_out():
    message = one_cycle(HEAD4, World("obj", 60))
    assert "while matching `(quad ?a ?b ?c ?d)`" in message and "beliefs (the budget is 1,000,000)" in message


def test_a_program_sets_its_budgets_in_its_options():
    text = "(options :max-join-candidates 1000 :max-beliefs 50 :max-search-nodes 7)\n" + CROSS
    message = one_cycle(text, World("building", 12))
    assert "join candidates (the budget is 1,000)" in message
    branch = "(options :max-search-nodes 7)\n" + BRANCH
    assert "8 skill search nodes (the budget is 7)" in one_cycle(branch, World("obj", 10))
    head = "(options :max-beliefs 50)\n" + HEAD4
    # 8 * 7 * 6 * 5 = 1,680 beliefs (a percept matches one pattern of its type at a time)
    assert "1,680 beliefs (the budget is 50)" in one_cycle(head, World("obj", 8))


def test_the_time_budget_names_the_clause():
    text = "(options :max-cycle-seconds 0.05 :max-join-candidates 1000000000)\n" + CROSS
    message = one_cycle(text, World("building", 40))
    assert "while matching `(crowd ?a)`" in message and "CPU seconds (the budget is 0.05)" in message


def test_agent_budgets_override_the_program():
    message = one_cycle(CROSS, World("building", 12), budgets=Budgets(join_candidates=100))
    assert "join candidates (the budget is 100)" in message


def test_within_budget_the_cycle_finishes():
    # 12 * 11 * 10 * 9 = 11,880 beliefs (distinct objects per pattern), under a budget of 20,000
    agent = icarus.Agent(icarus.loads("(options :max-beliefs 20000)\n" + HEAD4), World("obj", 12))
    agent.step()
    assert len(agent.beliefs) == 11_880


@pytest.mark.parametrize("option,value", [(":max-join-candidates", "1.5"), (":max-beliefs", "0"),
                                          (":max-search-nodes", "-3"), (":max-cycle-seconds", "x")])
def test_bad_budget_options_are_e0209_or_e0210(option, value):
    result = icarus.lang.check_text(f"(options {option} {value})\n" + CROSS)
    assert {d.code for d in result.errors} <= {"E0209", "E0210"} and result.errors


def test_icarus_run_reports_a_tripped_budget_with_exit_1(tmp_path):
    program = tmp_path / "crowd.icr"
    program.write_text("(options :environment city :max-join-candidates 20)\n(create-concepts\n"
                       "  ((crowd ?a) :percepts ((lane-line ?a) (lane-line ?b) (lane-line ?c) (lane-line ?d))))\n"
                       "(create-goals ((crowd ?x)))\n")
    result = CliRunner().invoke(cli, ["run", str(program), "--cycles", "2", "-q"])
    assert result.exit_code == 1
    assert f"icarus run: {program}:3:4: this cycle went over a budget while matching `(crowd ?a)`" in result.output


def test_check_warns_w0407_on_the_reproducers_and_on_no_shipped_program():
    from pathlib import Path
    from icarus.lang.loader import check_file, check_text
    assert [d.code for d in check_text(CROSS).diagnostics if d.code == "W0407"] == ["W0407"]
    assert [d.code for d in check_text(HEAD4).diagnostics if d.code == "W0407"] == ["W0407"]
    root = Path(__file__).resolve().parents[2]
    shipped = sorted((root / "programs").rglob("*.icr")) + sorted((root / "benchmarks").rglob("*.icr"))
    assert shipped
    assert [str(p) for p in shipped if any(d.code == "W0407" for d in check_file(p).diagnostics)] == []


# A clause over the lamps (1 + 40 k of them in cycle k: as many candidates), then eleven over
# 6 objects that never change (6 candidates each, every cycle): from the second cycle on these are
# reused, but never across a budget check.
STEADY = "(create-concepts\n  ((lit ?x) :percepts ((lamp ?x w ?w)) :tests ((> ?w 0)))\n" + \
    "".join(f"  ((p{i} ?x) :percepts ((obj ?x v ?v)) :tests ((> ?v {i})))\n" for i in range(11)) + ")\n"


class Lamps:
    """Six objects whose values never change, and more lamps every cycle."""

    def __init__(self) -> None:
        self.cycle = 0

    def percepts(self):
        return [("obj", f"o{i}", {"v": i}) for i in range(6)] + \
            [("lamp", f"l{i}", {"w": 1}) for i in range(1 + 40 * self.cycle)]

    def actions(self):
        return {}

    def execute(self, name, args):
        pass

    def advance(self):
        self.cycle += 1


def _tripped(budget: int, reuse: bool, cycles: int = 5):
    """The cycle and message of the budget a run of STEADY trips (None and the last cycle's
    candidates if none), checks every 10 candidates."""
    agent = icarus.Agent(icarus.loads(STEADY, "steady.icr"), Lamps(), budgets=Budgets(join_candidates=budget))
    agent.inference.reuse = reuse
    assert [c.preds for c in agent.inference._steps][:2] == [("lit",), ("p0",)]
    for cycle in range(cycles):
        try:
            agent.step()
        except BudgetExceeded as e:
            return cycle, str(e)
    return None, agent.inference.ctx.meter.candidates


def test_reused_clauses_never_move_a_budget_check(monkeypatch):
    """With reuse, a clause whose candidates would cross the next check runs instead, so the checks
    fall where they fall without reuse: every budget trips in the same cycle at the same clause with
    the same figure (a reused clause skipping a check would move the trip to a later clause)."""
    import icarus.runtime.budget as budget
    monkeypatch.setattr(budget, "CHECK_EVERY", 10)
    # 1 + 40 * 4 + 11 * 6 candidates in the last cycle
    assert _tripped(10 ** 6, True) == _tripped(10 ** 6, False) == (None, 227)
    for b in range(60, 230):
        assert _tripped(b, True) == _tripped(b, False), b
    # By hand, cycle 1 (41 lamps): checks when the count passes 10 (at 41, in lit), 51 (53, in p1),
    # 63 (65, p3), 75 (77, p5): the budget of 70 trips there; cycle 0 (67 candidates) stays under it.
    cycle, message = _tripped(70, True)
    assert cycle == 1 and "while matching `(p5 ?x)`: 77 join candidates (the budget is 70)" in message
