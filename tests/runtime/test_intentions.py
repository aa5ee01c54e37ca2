"""Executing operators (the v3.1 dialect): durative primitives, macros, failure, retrieval.

A small symbolic blocks world of our own stands in for an environment. Every expected action
sequence and cycle count below was worked out by hand from the program text and the world's
rules (comments give the reasoning).
"""

from __future__ import annotations

import icarus
from icarus.runtime.agent import Agent
from icarus.runtime.intentions import Operators
from icarus.runtime.values import observe

PROGRAM = """\
(create-concepts
 ((on ?x ?y) :percepts ((block ?x on ?y) (block ?y)))
 ((ontable ?x) :percepts ((block ?x on table)))
 ((clear ?x) :percepts ((block ?x)) :relations ((not (on ?_y ?x))))
 ((holding ?x) :percepts ((hand ?_h holding ?x) (block ?x)))
 ((hand-empty) :percepts ((hand ?_h holding nil)))
 ((hand-low) :percepts ((hand ?_h height 0))))
(create-skills
 ((unstack ?x ?y) :conditions ((on ?x ?y) (clear ?x) (hand-empty)) :effects ((holding ?x) (clear ?y))
  :action (*unstack ?x ?y))
 ((pick-up ?x) :conditions ((ontable ?x) (clear ?x) (hand-empty)) :effects ((holding ?x)) :action (*pick-up ?x))
 ((put-down ?x ?t) :percepts ((table ?t)) :conditions ((holding ?x)) :effects ((ontable ?x) (hand-empty))
  :action (*put-down ?x ?t))
 ((stack ?x ?y) :conditions ((holding ?x) (clear ?y)) :effects ((on ?x ?y) (hand-empty)) :action (*stack ?x ?y))
 ; durative: one step down a cycle until the hand is low
 ((lower) :percepts ((hand ?h height ?z)) :conditions ((hand-empty)) :effects ((hand-low))
  :action (*step-down ?h (- ?z 1)))
 ; no effects: runs exactly once
 ((wave) :conditions ((hand-empty)) :action (*wave))
 ((clear-off ?b) :conditions ((clear ?b)) :effects ((clear ?b)) :subskills ())
 ((clear-off ?b) :conditions ((on ?top ?b) (clear ?top) (hand-empty)) :effects ((clear ?b))
  :subskills ((unstack ?top ?b) (put-down ?top ?where)))
 ((clear-off ?b) :conditions ((on ?top ?b) (not (clear ?top))) :effects ((clear ?b))
  :subskills ((clear-off ?top) (clear-off ?b)))
 ((move ?x ?y) :conditions ((clear ?x) (clear ?y) (hand-empty)) :effects ((on ?x ?y))
  :subskills ((pick-up ?x) (stack ?x ?y)))
 ((tidy ?b) :conditions ((holding ?b)) :subskills ((put-down ?b ?where)))
 ((grab-under ?x) :conditions ((clear ?x)) :effects ((holding ?x)) :subskills ((unstack ?x ?below)))
 ((pretend ?x) :conditions ((clear ?x)) :effects ((holding ?x)) :subskills ())
 ((spin) :conditions () :effects ((hand-low)) :subskills ((spin)))
 ((double-spin) :conditions () :subskills ((spin) (spin))))
"""


class Blocks:
    """Blocks on a table and one hand; actions apply at once (``advance`` does nothing)."""

    def __init__(self, on: dict[str, str], holding: str | None = None, height: int = 0) -> None:
        self.on = dict(on)
        self.holding = holding
        self.height = height
        self.log: list[tuple] = []

    def percepts(self):
        out = [("block", b, {"on": below}) for b, below in sorted(self.on.items())]
        if self.holding:
            out.append(("block", self.holding, {"on": None}))
        return out + [("table", "table", {}), ("hand", "h", {"holding": self.holding, "height": self.height})]

    def actions(self):
        return {name: ("hand",) for name in ("*unstack", "*pick-up", "*put-down", "*stack", "*step-down", "*wave")}

    def execute(self, name, args):
        self.log.append((name, *args))
        if name in ("*unstack", "*pick-up"):
            self.holding = args[0]
            del self.on[args[0]]
        elif name in ("*put-down", "*stack"):
            self.on[self.holding] = "table" if name == "*put-down" else args[1]
            self.holding = None
        elif name == "*step-down":
            self.height = args[1]

    def advance(self):
        pass


def fixture(world: Blocks):
    program = icarus.loads(PROGRAM)
    agent = Agent(program, world)
    return program, agent, agent.operators


def perceive(agent: Agent) -> None:
    agent.relations = agent.inference.run(observe(agent.environment.percepts()))


def drive(agent: Agent, intention, cycles: int = 50) -> list:
    """Step ``intention`` once a cycle, executing its actions; the statuses seen, in order."""
    seen = []
    for _ in range(cycles):
        perceive(agent)
        step = agent.operators.step(intention)
        seen.append((step.status, step.actions))
        for name, args in step.actions:
            agent.environment.execute(name, args)
        if step.status != "running":
            break
    return seen


def index_of(program, name: str, nth: int = 0) -> int:
    return [i for i, s in enumerate(program.skills) if s.name == name][nth]


def test_a_durative_primitive_repeats_its_action_until_its_effects_hold() -> None:
    # the hand starts 3 high: three steps down (to 2, 1, 0), and the fourth cycle sees hand-low
    world = Blocks({"a": "table"}, height=3)
    program, agent, ops = fixture(world)
    perceive(agent)
    seen = drive(agent, ops.start(index_of(program, "lower")))
    assert seen == [("running", [("*step-down", ("h", 2))]), ("running", [("*step-down", ("h", 1))]),
                    ("running", [("*step-down", ("h", 0))]), ("done", [])]


def test_a_primitive_whose_effects_already_hold_is_done_without_acting() -> None:
    world = Blocks({"a": "table"}, height=0)
    program, agent, ops = fixture(world)
    perceive(agent)
    assert drive(agent, ops.start(index_of(program, "lower"))) == [("done", [])]


def test_a_primitive_without_effects_runs_exactly_once() -> None:
    world = Blocks({"a": "table"})
    program, agent, ops = fixture(world)
    perceive(agent)
    assert drive(agent, ops.start(index_of(program, "wave"))) == [("running", [("*wave", ())]), ("done", [])]


def test_a_recursive_macro_runs_its_subskills_in_order_each_to_completion() -> None:
    # c on b on a: clear-off a -> (third clause: b is not clear) clear-off b -> (second clause)
    # unstack c b, put-down c table; then clear-off a again -> (second clause) unstack b a,
    # put-down b table; the fifth cycle pops every frame: done.
    world = Blocks({"a": "table", "b": "a", "c": "b"})
    program, agent, ops = fixture(world)
    perceive(agent)
    intention = ops.call(("clear-off", "a"))
    assert ops.describe(intention)["skills"] == ["(clear-off a)"]
    seen = drive(agent, intention)
    assert seen == [("running", [("*unstack", ("c", "b"))]), ("running", [("*put-down", ("c", "table"))]),
                    ("running", [("*unstack", ("b", "a"))]), ("running", [("*put-down", ("b", "table"))]),
                    ("done", [])]
    assert world.on == {"a": "table", "b": "table", "c": "table"} and world.holding is None


def test_the_stack_shows_every_call_from_the_root_down() -> None:
    world = Blocks({"a": "table", "b": "a", "c": "b"})
    program, agent, ops = fixture(world)
    perceive(agent)
    intention = ops.call(("clear-off", "a"))
    ops.step(intention)
    assert ops.describe(intention)["skills"] == ["(clear-off a)", "(clear-off b)", "(unstack c b)"]


def test_a_callee_passes_the_variables_it_bound_back_to_its_caller() -> None:
    # tidy calls (put-down a ?where); put-down binds ?t to the table through its percepts
    world = Blocks({}, holding="a")
    program, agent, ops = fixture(world)
    perceive(agent)
    intention = ops.call(("tidy", "a"))
    assert drive(agent, intention) == [("running", [("*put-down", ("a", "table"))]), ("done", [])]
    assert intention.bindings == {"?b": "a", "?where": "table"}


def test_a_primitive_whose_conditions_fail_while_running_aborts_the_intention() -> None:
    world = Blocks({"a": "table"}, height=3)
    program, agent, ops = fixture(world)
    perceive(agent)
    intention = ops.start(index_of(program, "lower"))
    assert drive(agent, intention, cycles=1) == [("running", [("*step-down", ("h", 2))])]
    world.holding, world.on = "a", {}  # something else grabs a: the hand is no longer empty
    perceive(agent)
    step = ops.step(intention)
    assert step.status == "failed" and step.actions == []
    assert step.reason == "(lower) stopped: its condition (hand-empty) does not hold"
    assert ops.step(intention).status == "failed" and intention.frames == []


def test_a_subskill_that_cannot_start_aborts_the_intention() -> None:
    # a is on the table: (unstack a ?below) has no clause whose conditions hold (the reason names
    # the condition as the clause writes it, with the clause's own variable)
    world = Blocks({"a": "table"})
    program, agent, ops = fixture(world)
    perceive(agent)
    step = ops.step(ops.call(("grab-under", "a")))
    assert step.status == "failed"
    assert step.reason.startswith("subskill (unstack a ?below) of (grab-under a) cannot start: no clause of `unstack` "
                                  "can start for (unstack a ?below) (line 9: its condition (on a ?y) does not hold)")


def test_a_macro_whose_script_ends_with_its_effects_false_fails() -> None:
    world = Blocks({"a": "table"})
    program, agent, ops = fixture(world)
    perceive(agent)
    step = ops.step(ops.call(("pretend", "a")))
    assert (step.status, step.reason) == ("failed", "(pretend a) ran all its subskills, but its effect (holding a) "
                                                   "does not hold")


def test_an_operator_that_cannot_start_fails_at_once_with_its_reason() -> None:
    world = Blocks({"a": "table", "b": "a"})  # a is on the table, under b: its first unmet condition is (clear a)
    program, agent, ops = fixture(world)
    perceive(agent)
    intention = ops.start(index_of(program, "pick-up"), {"?x": "a"})
    assert intention.status == "failed" and intention.reason == "(pick-up a) cannot start: its condition (clear a) " \
                                                                "does not hold"
    assert ops.call(("fly", "a")).reason == "no operator `fly` for the call (fly a)"


def test_endless_self_calls_fail_at_the_depth_limit_without_python_recursion() -> None:
    world = Blocks({"a": "table"}, height=5)
    program = icarus.loads(PROGRAM)
    agent = Agent(program, world)
    ops = Operators(program, agent.skills, max_depth=20_000)  # deeper than Python's default recursion limit
    perceive(agent)
    step = ops.step(ops.call(("spin",)))
    assert step.status == "failed" and step.reason == "operator calls nest deeper than 20000 (at (spin))"


def test_achievers_are_bound_to_the_goal() -> None:
    world = Blocks({"a": "table", "b": "table"})
    program, agent, ops = fixture(world)
    # (on a b): stack by its effect (on ?x ?y), move by its effect (on ?x ?y), in program order
    assert [(program.skills[i].name, b) for i, b in ops.achievers((False, ("on", "a", "b")))] == [
        ("stack", {"?x": "a", "?y": "b"}), ("move", {"?x": "a", "?y": "b"})]
    # a goal variable binds nothing
    assert [b for _, b in ops.achievers((False, ("holding", "?z")))] == [{}, {}, {}, {}]


def test_the_agent_retrieves_an_operator_for_a_goal_and_keeps_its_intention() -> None:
    # (on a b): stack cannot start (nothing held); move can: pick-up a, then stack a b; the third
    # cycle sees the goal satisfied and does nothing.
    world = Blocks({"a": "table", "b": "table"})
    program = icarus.loads(PROGRAM + "(create-goals (on a b))")
    agent = Agent(program, world)
    first, second, third = (agent.step() for _ in range(3))
    assert first.actions == [{"action": "*pick-up", "args": ["a"], "goal": "(on a b)"}]
    assert first.paths[0]["skills"] == ["(move a b)", "(pick-up a)"] and first.paths[0]["dialect"] == "operator"
    assert [(e["status"], e["skills"]) for e in first.intentions] == [("started", ["(move a b)"])]
    assert second.actions == [{"action": "*stack", "args": ["a", "b"], "goal": "(on a b)"}]
    assert second.paths[0]["skills"] == ["(move a b)", "(stack a b)"]
    assert third.actions == [] and third.impasses == [] and world.on == {"a": "b", "b": "table"}
    assert "intentions" not in second.as_dict()


def test_a_goal_no_operator_can_start_is_an_impasse() -> None:
    world = Blocks({"a": "table", "b": "a"})  # b on a: a is not clear, so move cannot start; nothing held
    program = icarus.loads(PROGRAM + "(create-goals (on a b))")
    record = Agent(program, world).step()
    assert record.impasses == ["(on a b)"] and record.actions == []


def test_the_agent_executes_a_problem_by_retrieval_without_the_solver() -> None:
    # ((ontable c) (clear a)): (clear a) holds; put-down achieves (ontable c) from here (c is held).
    world = Blocks({"a": "table"}, holding="c")
    program = icarus.loads(PROGRAM + "(create-problems ((ontable c) (clear a)))")
    agent = Agent(program, world)
    first = agent.step()
    assert first.actions == [{"action": "*put-down", "args": ["c", "table"], "goal": "(ontable c)"}]
    assert first.paths[0]["problem"] == "((ontable c) (clear a))"
    second = agent.step()
    assert second.actions == [] and agent.problem_satisfied(0)


def test_an_action_the_world_refuses_names_the_operator_and_its_line() -> None:
    class Refusing(Blocks):
        def execute(self, name, args):
            raise ValueError("no waving here")

    program = icarus.loads(PROGRAM + "(create-goals (on a b))")
    agent = Agent(program, Refusing({"a": "table", "b": "table"}))
    try:
        agent.step()
    except icarus.RuntimeProblem as problem:
        text = str(problem)
    # move's first subskill, (pick-up a), is the clause on line 11 of PROGRAM; its `(*pick-up ?x)` starts at column 99
    assert "the environment rejected the action (*pick-up a) of skill `(pick-up ?x)`" in text
    assert text.startswith("<string>:11:99: ")
