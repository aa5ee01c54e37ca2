"""Learning teleoreactive clauses from solved problems (docs/learning.md).

The expected clauses are composed by hand from the solver's ``solutions`` record of the Sussman
anomaly, whose steps docs/solving.md walks through cycle by cycle (tests/solver/
test_blocks_solving.py checks that record); the node counts are the solver's own, read from
the traces (each solver step's events), as said at each test.
"""

from pathlib import Path

import icarus
from icarus.runtime.learning import MAX_FAILURES, Learner, canonical, compose, subsumes
from icarus.runtime.query import parse_literal
from icarus.worlds import open_world
from icarus.worlds.blocks import SimpleBlocks

from .flags import FlagWorld

PROGRAMS = Path(__file__).parent / "programs"
SUSSMAN = ([["a", "c"], ["b"]], ["(on a b)", "(on b c)"])

# What the Sussman anomaly teaches (docs/learning.md explains the fourth line by line):
# (not (on c a)) was achieved by the unstacking skill, chosen by its effect, with all its
# conditions holding: the clause names the skill by its head. (clear a) by concept chaining:
# (not (holding a)) held, (not (on ?_other a)) was achieved. (holding a) by picking a up after
# achieving (clear a), then (hand-empty) (undone by the unstacking): picking up is the last step.
# (on a b) by stacking after achieving (holding a). (hand-empty) by putting c down at once teaches
# nothing (it is that skill); (on b c), and the steps below it, teach the same clauses as (on a b)
# and the steps below it: not added again.
EXPECTED = """
(create-skills
  ((not (on ?x ?y)) :percepts ((block ?x) (block ?y)) :start ((hand-empty) (clear ?x) (on ?x ?y))
   :subgoals ((holding ?x)))
  ((clear ?x) :percepts ((block ?x)) :start ((not (holding ?x))) :subgoals ((not (on ?_other ?x))))
  ((holding ?x) :percepts ((block ?x)) :start ((ontable ?x)) :subgoals ((clear ?x) (hand-empty) (holding ?x)))
  ((on ?x ?y) :percepts ((block ?x) (block ?y)) :start ((clear ?y)) :subgoals ((holding ?x) (on ?x ?y))))
"""


def blocks(towers, goals, learned=(), learn=True, max_cycles=400):
    world = SimpleBlocks.from_towers(towers)
    agent = icarus.Agent(icarus.load(PROGRAMS / "blocks-tr.icr"), world, solve=True, learn=learn, learned=learned,
                         problems=[[parse_literal(g) for g in goals]])
    records = agent.run(max_cycles=max_cycles, until=lambda a: not a.solver.active)
    return world, agent, records


def events(records, kind=None):
    return [(r.cycle, e) for r in records for e in (r.learning or []) if kind is None or e["event"] == kind]


def test_the_sussman_anomaly_teaches_four_clauses_composed_as_documented():
    _, agent, records = blocks(*SUSSMAN)
    expected = icarus.loads((PROGRAMS / "blocks-tr.icr").read_text() + EXPECTED).skills[4:]
    assert [canonical(e.clause) for e in agent.learner.learned] == [canonical(c) for c in expected]
    # learned in the cycle the focus was achieved: (not (on c a)) and (clear a) at 5, (holding a) at 8, (on a b) at 9
    assert [(c, e["goal"]) for c, e in events(records, "learned")] == [
        (5, "(not (on c a))"), (5, "(clear a)"), (8, "(holding a)"), (9, "(on a b)")]
    assert [e["goal"] for _, e in events(records, "duplicate")] == ["(not (on a b))", "(clear b)", "(holding b)",
                                                                     "(on b c)"]
    # they enter skill memory at once: index after the program's four skills, in the agent's program
    assert [e.index for e in agent.learner.learned] == [4, 5, 6, 7]
    assert agent.program.skills[7] is agent.learner.learned[3].clause
    assert agent.learner.learned[2].origin == ("learned at cycle 8 from problem ((on a b) (on b c)), achieving "
                                               "(holding a) (skill chaining, chosen at cycle 2)")


def test_learned_clauses_are_used_during_the_same_run():
    # From scratch the anomaly takes 20 cycles and 14 nodes (docs/solving.md's walk-through; a
    # node is a choice). With learning on, the run is the same up to cycle 17, where (on a b),
    # undone to put b on c, is achieved again through the clauses learned for it at cycle 9
    # (pick a up, stack it: no choice), where the solver chose twice: 19 cycles, 12 nodes.
    world, agent, records = blocks(*SUSSMAN)
    result = agent.solver.results[0]
    assert result.solved and world.towers == [["c", "b", "a"]]
    assert (result.cycles, result.nodes) == (19, 12)
    assert records[16].solver["events"] == ["executed skill (on b c) for (on b c)", "execute known skills for (on a b)"]


def test_a_problem_solved_a_second_time_needs_no_search():
    # benchmarks/solving.py's blocks_problem(8, 1): d,g / b / f,h,a / e,c (bottom first), goal the
    # tower g d e a b f c h. Solved with learning on (60 cycles, 33 nodes), then a second time
    # with what it learned: executed entirely through skill memory -- every solver step's events
    # are "execute known skills for ..." / "executed ...", no step has a choice: 0 nodes, 21 cycles.
    towers = [["d", "g"], ["b"], ["f", "h", "a"], ["e", "c"]]
    goals = ["(on d g)", "(on e d)", "(on a e)", "(on b a)", "(on f b)", "(on c f)", "(on h c)"]
    _, first, _ = blocks(towers, goals)
    assert (first.solver.results[0].cycles, first.solver.results[0].nodes) == (60, 33)
    world, agent, records = blocks(towers, goals, learned=[e.clause for e in first.learner.learned])
    result = agent.solver.results[0]
    assert result.solved and (result.nodes, result.failures, result.cycles) == (0, 0, 21)
    assert world.towers == [["g", "d", "e", "a", "b", "f", "c", "h"]]
    steps = [r.solver for r in records if r.solver]
    assert not any("choice" in s for s in steps)
    assert all(e.startswith(("new problem", "execute known skills", "executed known skills", "solved", "problem solved"))
               for s in steps for e in s["events"])


def test_the_sussman_anomaly_a_second_time_searches_only_where_it_must_undo_a_goal():
    # Skill memory first never takes a path that undoes what holds of the problem's goals: the
    # second run achieves (on a b) through the learned clauses (cycles 1-4, no node), but the only
    # known path for (on b c) unstacks a from b, so the solver chooses there, as the first time:
    # (on b c), (holding b), (clear b), unstack a, (hand-empty) re-posed, put a down -- 6 nodes;
    # (on a b) again through skill memory (cycles 13-14). 15 cycles, the first run's ten actions.
    first_world, first, _ = blocks(*SUSSMAN)
    world, agent, records = blocks(*SUSSMAN, learned=[e.clause for e in first.learner.learned])
    result = agent.solver.results[0]
    assert result.solved and (result.cycles, result.nodes, result.failures) == (15, 6, 0)
    assert world.history == first_world.history
    started = [e for r in records if r.solver for e in r.solver["events"] if e.startswith("execute known")]
    assert started == ["execute known skills for (on a b)", "execute known skills for (on a b)"]


def test_the_sussman_clauses_are_recursive():
    # holding -> clear -> (not on) -> holding: to hold a block, clear it; to clear it, take what
    # is on it off; to take a block off, hold it.
    _, agent, _ = blocks(*SUSSMAN)
    calls = {}
    for e in agent.learner.learned:
        head = e.clause.head
        key = ("not " if head.__class__.__name__ == "Negation" else "") + head.pred
        calls.setdefault(key, set()).update(("not " if s.__class__.__name__ == "Negation" else "") + s.pred
                                            for s in e.clause.subgoals)
    assert "clear" in calls["holding"] and "not on" in calls["clear"] and "holding" in calls["not on"]


def test_the_sussman_clauses_solve_eight_blocks_with_fewer_nodes():
    # benchmarks/solving.py's blocks_problem(8, 1): d,g / b / f,h,a / e,c (bottom first), goal the
    # tower g d e a b f c h. From scratch: 52 nodes, 71 cycles; with the clauses learned on the
    # Sussman anomaly: 0 nodes, 21 cycles (every solver step executes known skills, as above).
    towers = [["d", "g"], ["b"], ["f", "h", "a"], ["e", "c"]]
    goals = ["(on d g)", "(on e d)", "(on a e)", "(on b a)", "(on f b)", "(on c f)", "(on h c)"]
    scratch_world, scratch, _ = blocks(towers, goals, learn=False)
    assert scratch.solver.results[0].solved and scratch_world.towers == [["g", "d", "e", "a", "b", "f", "c", "h"]]
    assert (scratch.solver.results[0].nodes, scratch.solver.results[0].cycles) == (52, 71)
    _, sussman, _ = blocks(*SUSSMAN)
    world, agent, _ = blocks(towers, goals, learned=[e.clause for e in sussman.learner.learned])
    result = agent.solver.results[0]
    assert result.solved and (result.nodes, result.cycles) == (0, 21)
    assert world.towers == [["g", "d", "e", "a", "b", "f", "c", "h"]]


def hanoi(disks, learned=(), learn=True, program="hanoi-ops.icr", records=False):
    world = open_world(f"tower-of-hanoi:disks={disks}")
    goals = [parse_literal(f"(on-peg disk{i} pegc)") for i in range(disks, 0, -1)]
    agent = icarus.Agent(icarus.load(PROGRAMS / program), world, solve=True, learn=learn, learned=learned,
                         problems=[goals])
    run = agent.run(max_cycles=1000, until=lambda a: not a.solver.active)
    return (world, agent, run) if records else (world, agent)


def test_an_operator_program_learns_teleoreactive_clauses():
    # Hanoi's one operator, move: its teleoreactive form for the effect it was chosen for is
    # learned first (a primitive clause), then the chaining clauses that use it.
    world, agent = hanoi(3)
    assert world.satisfied() and agent.solver.results[0].solved
    learned = agent.learner.learned
    assert all(e.clause.dialect == "teleoreactive" for e in learned)
    assert [(e.method, str(e.clause.head)) for e in learned] == [
        ("operator", "(not (on-peg ?disk ?from))"), ("concept", "(not (smaller-on ?disk ?smaller ?peg))"),
        ("skill", "(not (on-peg ?disk ?from))"), ("operator", "(on-peg ?disk ?to)"), ("skill", "(on-peg ?disk ?to)")]
    move = learned[0].clause
    assert move.is_primitive and str(move.actions[0]) == "(*move ?disk ?from ?to)"
    # recursive: to take a disk off a peg, first get the smaller disks off the peg it goes to --
    # by taking each of them off that peg, the same clause (learned at cycle 18 from moving disk2
    # off pegc after clearing pegb)
    off = learned[2].clause
    assert [str(c) for c in off.subgoals] == ["(not (smaller-on ?disk ?_any ?to))", "(not (on-peg ?disk ?from))"]
    assert [str(c) for c in learned[1].clause.subgoals] == ["(not (on-peg ?smaller ?peg))"]


def test_a_clause_a_known_one_subsumes_is_not_added():
    # 3-disk Hanoi: at cycle 21 (on-peg disk3 pegc) teaches "(on-peg ?disk ?to) :start ((on-peg
    # ?disk ?from)) :subgoals ((not (smaller-on ?disk ?_any ?from)) (not (smaller-on ?disk ?_any
    # ?to)) (on-peg ?disk ?to))"; at cycle 24 (on-peg disk2 pegc), moved from pegb when nothing
    # smaller was on pegc, would teach the same clause with that second subgoal in :start
    # instead (it held): the first does all it would (a subgoal that holds is skipped), so it is
    # a duplicate (the learning events of the run's trace, read by hand).
    world = open_world("tower-of-hanoi:disks=3")
    goals = [parse_literal(f"(on-peg disk{i} pegc)") for i in range(3, 0, -1)]
    agent = icarus.Agent(icarus.load(PROGRAMS / "hanoi-ops.icr"), world, learn=True, problems=[goals])
    records = agent.run(max_cycles=1000, until=lambda a: not a.solver.active)
    assert [(c, e["event"], e["method"]) for c, e in events(records) if e["goal"] == "(on-peg disk2 pegc)"] == [
        (24, "duplicate", "operator"), (24, "duplicate", "skill")]
    head = "((on-peg ?d ?t) :percepts ((disk ?d) (peg ?t) (peg ?f))"
    a, b, c = "(not (smaller-on ?d ?_any ?f))", "(not (smaller-on ?d ?_any ?t))", "(on-peg ?d ?t)"

    def clause(start, subgoals):
        text = f"(create-skills {head} :start ({' '.join(start)}) :subgoals ({' '.join(subgoals)})))"
        return canonical(icarus.loads(program_text + text).skills[-1])
    program_text = (PROGRAMS / "hanoi-ops.icr").read_text()
    general = clause(["(on-peg ?d ?f)"], [a, b, c])
    assert subsumes(general, clause(["(on-peg ?d ?f)", b], [a, c]))
    assert subsumes(general, clause(["(on-peg ?d ?f)", a, b], [c]))
    assert not subsumes(general, clause(["(on-peg ?d ?f)"], [a, c]))  # b left out but not known to hold
    assert not subsumes(general, clause(["(on-peg ?d ?f)", a], [c, b]))  # another order
    assert not subsumes(clause(["(on-peg ?d ?f)", b], [a, c]), general)  # the other way round
    assert not subsumes(general, general)  # equal clauses are duplicates by canonical form


def test_the_hanoi_clauses_on_five_disks():
    # Measured, and not better: from scratch 133 nodes (152 cycles); with the clauses learned on
    # 3 disks, 138 (171 cycles): the clauses say which disks to take off a peg but not where to
    # put them (the peg is bound by percept order), so on 4 and 5 disks the executions through
    # skill memory go round in circles, fail (its trace: "led back to a belief state already
    # seen") and four clauses are dropped; means-ends then finds the moves. docs/learning.md.
    _, scratch = hanoi(5, learn=False)
    assert (scratch.solver.results[0].nodes, scratch.solver.results[0].cycles) == (133, 152)
    _, small = hanoi(3)
    world, agent = hanoi(5, learned=[e.clause for e in small.learner.learned])
    assert world.satisfied() and (agent.solver.results[0].nodes, agent.solver.results[0].cycles) == (138, 171)
    assert sum(1 for e in agent.learner.learned if e.dropped) == 4


def choices(records):
    """The solver's nodes counted from the trace: each step that chose (its record has a chosen
    option) and each re-posed subproblem ("conditions undone; subproblem")."""
    return sum(("chosen" in (r.solver.get("choice") or {}))
               + sum("conditions undone; subproblem" in e for e in r.solver["events"]) for r in records if r.solver)


THIRD_PEG = """
(create-skills
  ((on-peg ?disk ?to) :percepts ((disk ?disk) (peg ?from) (peg ?to) (peg ?other))
   :start ((on-peg ?disk ?from) (third ?from ?to ?other) (not (smaller-off ?disk ?other)))
   :actions ((*move ?disk ?from ?to)) :effects ((not (on-peg ?disk ?from))))
  ((not (smaller-off ?disk ?peg)) :percepts ((disk ?disk) (peg ?peg) (disk ?smaller))
   :start ((smaller-than ?smaller ?disk) (not (on-peg ?smaller ?peg))) :subgoals ((on-peg ?smaller ?peg)))
  ((on-peg ?disk ?to) :percepts ((disk ?disk) (peg ?to) (peg ?from) (peg ?other))
   :start ((on-peg ?disk ?from) (third ?from ?to ?other)) :subgoals ((not (smaller-off ?disk ?other)) (on-peg ?disk ?to))))
"""


def test_hanoi_with_the_third_peg_named_learns_to_move_a_tower():
    # hanoi-third.icr: a disk moves from ?from to ?to when every smaller disk is on the third peg
    # (the operator's conditions name it). On 3 disks the solver's records (cycles 4 and 8) teach:
    # move's form for (on-peg disk1 pegb); by concept chaining, to get every disk smaller than
    # disk3 onto pegb, put each smaller one there; by skill chaining, to put disk2 on pegb, first
    # get every smaller disk onto the third peg, then put it there. Recursive: a tower moves.
    world, agent = hanoi(3, program="hanoi-third.icr")
    assert world.satisfied() and (agent.solver.results[0].nodes, agent.solver.results[0].cycles) == (7, 14)
    expected = icarus.loads((PROGRAMS / "hanoi-third.icr").read_text() + THIRD_PEG).skills[1:]
    assert [canonical(e.clause) for e in agent.learner.learned] == [canonical(c) for c in expected]
    assert [(e.cycle, e.goal, e.method) for e in agent.learner.learned] == [
        (4, "(on-peg disk1 pegb)", "operator"), (4, "(not (smaller-off disk3 pegb))", "concept"),
        (8, "(on-peg disk2 pegb)", "skill")]


def test_the_third_peg_clauses_learned_on_three_disks_solve_four_and_five_with_fewer_nodes():
    # From scratch: 3 disks 13 nodes, 4 disks 40, 5 disks 121. With the three clauses learned on
    # 3 disks: 3 disks again 0 nodes (9 cycles: skill memory moves the tower, 8 moves);
    # 4 disks 3 nodes (27 cycles): skill memory starts with the tower (on-peg disk4 pegc) needs,
    # taking the smaller disks in name order, so it moves disk1 onto pegb and back until a belief
    # state comes back (cycle 6, one failure); the solver then chooses move disk4 pega pegc
    # (cycle 6), the concept clause for (not (smaller-off disk4 pegb)) (7) and moving disk1 to pegb
    # (8) -- 3 nodes -- and skill memory does the rest, the tower of three from pegb to pegc at
    # cycles 19-26. 5 disks: 97 nodes; its executions through skill memory go round the same
    # circles and fail at cycles 6 and 20, and the three clauses, used by both, are dropped at the
    # second. The node counts are also counted from
    # each run's trace (choices()), as the solver's own counter must agree with.
    _, small = hanoi(3, program="hanoi-third.icr")
    learned = [e.clause for e in small.learner.learned]
    found = {}
    for disks in (3, 4, 5):
        _, scratch, scratch_records = hanoi(disks, learn=False, program="hanoi-third.icr", records=True)
        world, agent, records = hanoi(disks, learned=learned, program="hanoi-third.icr", records=True)
        assert scratch.solver.results[0].solved and world.satisfied()
        assert choices(scratch_records) == scratch.solver.results[0].nodes
        assert choices(records) == agent.solver.results[0].nodes
        found[disks] = (scratch.solver.results[0].nodes, agent.solver.results[0].nodes, agent.solver.results[0].cycles,
                        sum(1 for e in agent.learner.learned if e.dropped))
    assert found == {3: (13, 0, 9, 0), 4: (40, 3, 27, 0), 5: (121, 97, 133, 3)}


def test_a_learned_clause_that_fails_is_reported_and_dropped_at_its_second_failure():
    # A hand-written "learned" clause hands (on ?f) to (on z), whose only skill does nothing. The
    # problem (on b): skill memory tries it first, the world does not change for 3 cycles, it
    # fails (1); means-ends poses (on a) for the skill that sets b; skill memory tries the clause
    # for (on a), and it fails again (2): dropped. Means-ends then sets y, a and b.
    text = """
      (create-concepts ((on ?f) :percepts ((flag ?f on t))))
      (create-skills
        ((on ?f) :percepts ((flag ?f)) :start ((on a)) :actions ((*set ?f)))
        ((on a) :start ((on y)) :actions ((*set a)))
        ((on y) :actions ((*set y)))
        ((on z) :actions ((*noop z)))"""
    program = icarus.loads(text + ")")
    bogus = icarus.loads(text + "((on ?f) :percepts ((flag ?f) (flag z)) :subgoals ((on z) (on ?f))))").skills[-1]
    world = FlagWorld({"a": False, "b": False, "y": False, "z": False})
    agent = icarus.Agent(program, world, learn=True, learned=[bogus], problems=[[parse_literal("(on b)")]])
    records = agent.run(max_cycles=60, until=lambda a: not a.solver.active)
    assert [r.solved for r in agent.solver.results] == [True]
    assert world.history[-3:] == [("*set", ("y",)), ("*set", ("a",)), ("*set", ("b",))]
    found = [(e["event"], e["failures"]) for _, e in events(records) if e["event"] in ("failed", "dropped")]
    assert found == [("failed", 1), ("dropped", MAX_FAILURES)]
    entry = agent.learner.learned[0]
    assert entry.dropped.startswith("failed 2 times") and entry.index not in agent.skills.by_head[(False, "on")]
    assert world.history.count(("*noop", ("z",))) == 6  # three cycles without change each time


def test_compose_generalises_objects_only_and_binds_them_by_percepts():
    # a record by hand: (on a b) achieved by stacking after (holding a); `empty` is not an object
    program = icarus.load(PROGRAMS / "blocks-tr.icr")
    record = {"goal": "(on a b)", "method": "skill", "skill": "(on a b)", "clause": 0,
              "bindings": {"?x": "a", "?y": "b"}, "start": ["(clear b)", "(status h1 empty)"],
              "subgoals": ["(holding a)", "(near c a)"], "kind": "all", "problem": ["(on a b)"], "cycles": [1, 9]}
    composed = compose(record, program, {"a": "block", "b": "block", "c": "block", "h1": "hand"})
    (clause, method), = composed.clauses
    assert method == "skill"
    assert [str(p) for p in clause.percepts] == ["(block ?x)", "(block ?y)", "(hand ?hand1)", "(block ?block1)"]
    assert [str(c) for c in clause.start] == ["(clear ?y)", "(status ?hand1 empty)"]
    assert [str(c) for c in clause.subgoals] == ["(holding ?x)", "(near ?block1 ?x)", "(on ?x ?y)"]


def test_a_duplicate_up_to_variable_names_is_not_added():
    program = icarus.load(PROGRAMS / "blocks-tr.icr")
    learner = Learner(program)
    added = []
    record = {"goal": "(on a b)", "method": "skill", "skill": "(on a b)", "clause": 0, "bindings": {"?x": "a", "?y": "b"},
              "start": ["(clear b)"], "subgoals": ["(holding a)"], "kind": "all", "problem": ["(on a b)"],
              "cycles": [1, 9]}
    other = dict(record, goal="(on c d)", skill="(on c d)", bindings={"?x": "c", "?y": "d"}, start=["(clear d)"],
                 subgoals=["(holding c)"])
    objects = {n: "block" for n in "abcd"}

    def add(clause):
        added.append(clause)
        return len(added)
    _, first = learner.learn([record], 9, ["(on a b)"], objects, lambda: program, add)
    _, second = learner.learn([other], 12, ["(on c d)"], objects, lambda: program, add)
    assert [e["event"] for e in first] == ["learned"] and [e["event"] for e in second] == ["duplicate"]
    assert len(added) == 1


def test_the_clause_docs_learning_md_explains_is_the_one_a_run_learns():
    from icarus.cli.learned import text
    doc = (Path(__file__).resolve().parents[2] / "docs" / "learning.md").read_text()
    marker = doc.index("<!-- learned on the Sussman anomaly")
    block = doc[doc.index("```lisp\n", marker) + len("```lisp\n"):doc.index("```", doc.index("```lisp\n", marker) + 7)]
    _, agent, _ = blocks(*SUSSMAN)
    written = text(agent.learner, "blocks-tr.icr")
    assert block in written  # the comment line and the clause, exactly as --learn writes them


def test_learning_is_deterministic():
    a = [r.to_json() for r in blocks(*SUSSMAN)[2]]
    b = [r.to_json() for r in blocks(*SUSSMAN)[2]]
    assert a == b and any('"learning"' in line for line in a)
