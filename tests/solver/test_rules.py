"""One test per rule of the solver (docs/solving.md) on FlagWorld (tests/solver/flags.py).

Each program is a few lines; the expected choices follow from the rule under test and the
documented candidate order (docs/solving.md), worked by hand.
"""

import icarus
from icarus.runtime.query import parse_literal
from icarus.runtime.solver.knowledge import Knowledge

from .flags import FlagWorld

CONCEPTS = """
(create-concepts
  ((on ?f) :percepts ((flag ?f on t)))
  ((thing ?t) :percepts ((thing ?t))))
"""


def agent_for(skills, flags, goals, things=(), extra="", **options):
    program = icarus.loads(CONCEPTS + extra + "(create-skills " + skills + ")")
    world = FlagWorld(flags, things)
    agent = icarus.Agent(program, world, solve=True, problems=[[parse_literal(g) for g in goals]],
                         solver_options=options)
    return agent, world


def run(agent, cycles=40):
    return agent.run(max_cycles=cycles, until=lambda a: not a.solver.active)


def steps(records):
    return [r.solver for r in records if r.solver is not None]


def test_skill_chaining_binds_the_candidate_to_its_goal():
    # (on ?f) can be achieved for any flag; the focus (on b) must bind ?f to b (v3.1 did not)
    agent, world = agent_for("((on ?f) :percepts ((flag ?f)) :actions ((*set ?f)))", {"a": False, "b": False}, ["(on b)"])
    run(agent)
    assert world.history == [("*set", ("b",))] and agent.solver.results[0].solved


def test_unmet_conditions_become_a_subproblem_and_are_solved_first():
    skills = """((on b) :start ((on a)) :actions ((*set b)))
                ((on a) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on b)"])
    records = run(agent)
    assert world.history == [("*set", ("a",)), ("*set", ("b",))]
    assert steps(records)[0]["stack"][-1]["goals"] == ["(on a)"]


def test_candidates_order_fewest_unmet_conditions_first():
    # two ways to (on c): one needs (on a), one holds already; the second is chosen although later
    skills = """((on c) :start ((on a)) :actions ((*set c)))
                ((on c) :start ((on b)) :actions ((*set c) (*set a)))
                ((on a) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": True, "c": False}, ["(on c)"])
    records = run(agent)
    choice = steps(records)[0]["choice"]
    assert [c["unmet"] for c in choice["candidates"]] == [[], ["(on a)"]]
    assert world.history == [("*set", ("c",)), ("*set", ("a",))]


def test_a_variable_the_goal_leaves_free_takes_each_value_of_its_type_partial_match_first():
    # (on c) needs some flag ?g on (its type: the flag of (on ?g)'s percept); the thing x is never tried
    skills = """((on c) :percepts ((flag ?g)) :start ((on ?g)) :actions ((*set c)))
                ((on a) :actions ((*set a)))"""
    # b is on: the partial match's value first, then the other flags in order (c only as a loop)
    agent, world = agent_for(skills, {"a": False, "b": True, "c": False}, ["(on c)"], things=["x"])
    records = run(agent)
    assert [c["unmet"] for c in steps(records)[0]["choice"]["candidates"]] == [[], ["(on a)"], ["(on c)"]]
    assert world.history == [("*set", ("c",))]
    # no flag is on: ?g ranges over the flags; (on a) is posed and achieved first, (on c) would loop
    agent, world = agent_for(skills, {"a": False, "b": False, "c": False}, ["(on c)"], things=["x"])
    records = run(agent)
    assert agent.solver.results[0].solved and world.history == [("*set", ("a",)), ("*set", ("c",))]
    assert steps(records)[0]["stack"][-1]["goals"] == ["(on a)"]


def test_alternative_bindings_wait_for_a_later_round():
    # (on c) needs a flag ?g that is on and ready (on and a thing). The partial match offers b (it
    # is on), but b is no thing, so its subproblem (ready b) fails. Giving ?g another value (a)
    # would undo the condition b met: an alternative, left out of the first round (no
    # alternative on a path); the second round allows one and solves it through a
    extra = "(create-concepts ((ready ?g) :relations ((on ?g) (thing ?g))))"
    skills = """((on c) :percepts ((flag ?g)) :start ((on ?g) (ready ?g)) :actions ((*set c)))
                ((on a) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": True, "c": False}, ["(on c)"], things=["a"], extra=extra)
    records = run(agent)
    result = agent.solver.results[0]
    assert result.solved and result.rounds == 2 and world.history == [("*set", ("a",)), ("*set", ("c",))]
    first = steps(records)[0]
    assert first["stack"][-1]["goals"] == ["(ready b)"]
    pruned = [r for s in steps(records) if "choice" in s for r in s["choice"]["rejected"]
              if r["reason"].startswith("an alternative binding")]
    assert pruned and pruned[0]["reason"] == "an alternative binding: at most 0 on a path in this round"
    events = [e for s in steps(records) for e in s["events"]]
    assert "no way with at most 0 alternatives: round 2 allows 1" in events


def test_a_condition_naming_an_object_of_the_wrong_type_is_dropped():
    # (on ?f)'s argument is a flag; readying the thing x would need (on x), which no skill can
    # make hold: the candidate is dropped at once instead of being posed as a subproblem
    extra = "(create-concepts ((ready ?x) :percepts ((thing ?x ready t))))"
    skills = """((ready ?x) :start ((on ?x)) :actions ((*set ?x)))
                ((on ?f) :percepts ((flag ?f)) :actions ((*set ?f)))"""
    agent, world = agent_for(skills, {"a": False}, ["(ready x)"], things=["x"], extra=extra)
    records = run(agent)
    assert not agent.solver.results[0].solved and world.history == []
    assert steps(records)[0]["choice"]["rejected"] == [
        {"skill": "skill (ready x)", "focus": "(ready x)", "reason": "condition (on x) names an object of the wrong type"}]


def test_concept_chaining_works_on_the_relations_of_a_defined_concept():
    extra = "(create-concepts ((both ?x ?y) :relations ((on ?x) (on ?y))))"
    agent, world = agent_for("((on ?f) :percepts ((flag ?f)) :actions ((*set ?f)))", {"a": False, "b": True},
                             ["(both a b)"], extra=extra)
    records = run(agent)
    assert agent.solver.results[0].solved and world.history == [("*set", ("a",))]
    first = steps(records)[0]
    assert first["choice"]["chosen"] == "concept (both a b) (clause 1)"
    assert first["stack"][-1]["goals"] == ["(on a)"]  # (on b) already holds


def test_a_negated_defined_concept_is_a_disjunctive_subproblem():
    # (not (both a b)): undo either relation; the first one that can be undone is chosen
    extra = "(create-concepts ((both ?x ?y) :relations ((on ?x) (on ?y))))"
    agent, world = agent_for("((not (on ?f)) :percepts ((flag ?f)) :actions ((*clear ?f)))", {"a": True, "b": True},
                             ["(not (both a b))"], extra=extra)
    records = run(agent)
    assert agent.solver.results[0].solved and world.history == [("*clear", ("a",))]
    sub = steps(records)[0]["stack"][-1]
    assert sub["kind"] == "any" and sub["goals"] == ["(not (on a))", "(not (on b))"]


def test_unchainable_conditions_are_computed_once_and_must_already_hold():
    # (thing ?t) is a percept-only concept no skill mentions: it can only be found true
    skills = """((on ?f) :percepts ((flag ?f)) :start ((thing ?f)) :actions ((*set ?f)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on a)"], things=["b"])
    knowledge = Knowledge(agent.program)
    assert knowledge.unchainable(False, "thing") and not knowledge.unchainable(False, "on")
    assert knowledge.unchainable(True, "on")  # nothing clears a flag here
    records = run(agent)
    assert not agent.solver.results[0].solved and world.history == []
    rejected = steps(records)[0]["choice"]["rejected"]
    assert rejected[0]["reason"] == "an unchainable condition does not hold"


def test_failure_memory_skips_a_skill_that_failed_in_this_state():
    # the first skill does nothing (the world never changes): it fails after the stall limit and
    # is not chosen again in that state; the second one works
    skills = """((on a) :actions ((*noop a)))
                ((on a) :start ((on b)) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": True}, ["(on a)"], stall=2)
    records = run(agent)
    result = agent.solver.results[0]
    assert result.solved and result.failures == 1
    assert world.history == [("*noop", ("a",)), ("*noop", ("a",)), ("*set", ("a",))]
    rejected = [r for s in steps(records) if "choice" in s for r in s["choice"]["rejected"]]
    # the first candidate (position 0 among those listed) is the one that failed
    assert rejected == [{"skill": "skill (on a)", "focus": "(on a)", "reason": "failed before in this problem",
                         "candidate": 0}]


def test_a_subproblem_repeating_an_ancestors_goals_is_a_loop():
    # (on a) needs (on b), and (on b) needs (on a): the second subproblem would repeat the root
    skills = """((on a) :start ((on b)) :actions ((*set a)))
                ((on b) :start ((on a)) :actions ((*set b)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on a)"])
    records = run(agent)
    assert not agent.solver.results[0].solved and world.history == []
    reasons = [r["reason"] for s in steps(records) if "choice" in s for r in s["choice"]["rejected"]]
    assert "loop: its subproblem repeats an ancestor's goals" in reasons


def test_returning_to_a_belief_state_already_seen_is_a_loop():
    # (on a) and (on b) each undo the other: after a, then b, then a again, the root problem sees
    # its belief state (a on, b off) a second time and fails that choice; nothing else achieves both
    skills = """((on a) :actions ((*set a) (*clear b)))
                ((on b) :actions ((*set b) (*clear a)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on a)", "(on b)"])
    records = run(agent)
    assert not agent.solver.results[0].solved
    events = [e for s in steps(records) for e in s["events"]]
    assert any(e.startswith("loop: ((on a) (on b)) has seen this belief state") for e in events)
    assert len(world.history) == 6  # three executions of two actions each, then it gives up


def test_node_budget_is_reported():
    skills = """((on b) :start ((on a)) :actions ((*set b)))
                ((on a) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on b)"], max_nodes=1)
    run(agent)
    result = agent.solver.results[0]
    assert not result.solved and result.reason == "node budget exceeded (1 nodes)"


def test_cycle_budget_is_reported():
    skills = """((on b) :start ((on a)) :actions ((*set b)))
                ((on a) :actions ((*set a)))"""
    agent, world = agent_for(skills, {"a": False, "b": False}, ["(on b)"], max_cycles=2)
    run(agent)
    result = agent.solver.results[0]
    assert not result.solved and result.reason == "cycle budget exceeded (2 cycles)"
    assert world.history == [("*set", ("a",))]


def test_a_seed_only_breaks_ties():
    # three equally good skills for (on ?f) with ?f free: without a seed the first in order
    # (flag a); with seeds, any of them, each run repeatable
    skills = "((on ?f) :percepts ((flag ?f)) :actions ((*set ?f)))"
    firsts = []
    for seed in (None, 1, 2, 3, 4, 5, 1):
        agent, world = agent_for(skills, {"a": False, "b": False, "c": False}, ["(on ?x)"], seed=seed)
        run(agent)
        firsts.append(world.history[0][1][0])
    assert firsts[0] == "a" and firsts[1] == firsts[-1]
    assert len(set(firsts[1:])) > 1


def test_iterative_sampling_restarts_from_the_root():
    # (on c) needs (on a) (which cannot be achieved: its skill needs an unchainable thing) or
    # (on b); the failed subproblem sends the solver back to the root, which then takes the other way
    skills = """((on c) :start ((on a)) :actions ((*set c)))
                ((on c) :start ((on b) (on d)) :actions ((*set c)))
                ((on a) :start ((thing a)) :actions ((*set a)))
                ((on b) :actions ((*set b)))"""
    agent, world = agent_for(skills, {"a": False, "b": False, "c": False, "d": True}, ["(on c)"], sampling=True)
    run(agent)
    result = agent.solver.results[0]
    assert result.solved and result.restarts == 1
    assert world.history == [("*set", ("b",)), ("*set", ("c",))]


def test_a_bindings_constraint_rejects_a_subproblem():
    # both ways to (on c) need one unmet flag; the first needs (on a), but a is a `thing`, and the
    # constraint forbids goals (on ?f) for things: the second way, through (on b), is taken
    skills = """((on c) :start ((on a)) :actions ((*set c)))
                ((on c) :start ((on b)) :actions ((*set c)))
                ((on a) :actions ((*set a)))
                ((on b) :actions ((*set b)))"""
    extra = """(create-constraints
                 ((not-things) :type bindings-constraint :goal-conditions ((on ?f)) :belief-conditions ((thing ?f))))"""
    agent, world = agent_for(skills, {"a": False, "b": False, "c": False}, ["(on c)"], things=["a"], extra=extra)
    records = run(agent)
    assert agent.solver.results[0].solved
    assert world.history == [("*set", ("b",)), ("*set", ("c",))]
    rejected = steps(records)[0]["choice"]["rejected"]
    assert rejected == [{"skill": "skill (on c)", "focus": "(on c)", "reason": "constraint not-things rejects its subproblem",
                         "candidate": 0}]
    assert steps(records)[0]["choice"]["candidate"] == 1  # the second listed candidate is chosen


def test_program_problems_are_posed_in_order():
    program = icarus.loads(CONCEPTS + "(create-skills ((on ?f) :percepts ((flag ?f)) :actions ((*set ?f))))"
                           "(create-problems ((on b)) ((on a)))")
    world = FlagWorld({"a": False, "b": False})
    agent = icarus.Agent(program, world, solve=True)
    run(agent)
    assert [r.goals for r in agent.solver.results] == [["(on b)"], ["(on a)"]]
    assert all(r.solved for r in agent.solver.results) and world.history == [("*set", ("b",)), ("*set", ("a",))]


def test_a_candidate_that_would_undo_a_goal_that_holds_is_ranked_later():
    # ((on a) (on b)) with a on: the first way to (on b) is immediate but clears a (a clobber:
    # its effects undo a goal that holds); the second needs (on c) first and undoes nothing
    skills = """((on b) :actions ((*set b) (*clear a)) :effects ((not (on a))))
                ((on b) :start ((on c)) :actions ((*set b)))
                ((on c) :actions ((*set c)))"""
    agent, world = agent_for(skills, {"a": True, "b": False, "c": False}, ["(on a)", "(on b)"])
    records = run(agent)
    assert agent.solver.results[0].solved and world.history == [("*set", ("c",)), ("*set", ("b",))]
    candidates = steps(records)[0]["choice"]["candidates"]
    assert [(c["clobbers"], c["unmet"]) for c in candidates] == [(0, ["(on c)"]), (1, [])]


def test_a_goal_at_an_impasse_is_posed_as_a_problem_and_a_waiting_goal_is_not():
    # the goal (on b) has one skill, which needs (on a) to start: no executable path, an impasse;
    # the solver poses ((on b)) and achieves (on a); then the goal has a path of its own, which
    # acts (a goal keeps priority over the solver), and once it holds its problem is dropped.
    # With a skill that waits instead (`:actions ()`: an executable path with nothing to do yet,
    # docs/solving.md), nothing is posed.
    program = icarus.loads(CONCEPTS + """(create-skills ((on b) :start ((on a)) :actions ((*set b)))
                                                        ((on a) :actions ((*set a))))
                                         (create-goals (on b))""")
    world = FlagWorld({"a": False, "b": False})
    agent = icarus.Agent(program, world, solve=True)
    records = agent.run(max_cycles=10, until=lambda a: world.flags["b"] and not a.solver.active)
    assert steps(records)[0]["events"] == ["new problem ((on b))", "(on b): skill (on b); subproblem ((on a))"]
    assert [a["goal"] for r in records for a in r.as_dict().get("actions", [])] == ["solver: (on a)", "(on b)"]
    assert world.history == [("*set", ("a",)), ("*set", ("b",))]
    assert [(r.source, r.reason) for r in agent.solver.results] == [
        ("goal (on b)", "abandoned: the goal is no longer nominated")]
    waiting = icarus.loads(CONCEPTS + """(create-skills ((on b) :actions ()))
                                         (create-goals (on b))""")
    world = FlagWorld({"b": False})
    agent = icarus.Agent(waiting, world, solve=True)
    agent.run(max_cycles=5)
    assert agent.solver.results == [] and not agent.solver.active and world.history == []
