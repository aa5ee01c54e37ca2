"""The v3.1 operator dialect, create-problems and create-constraints lower into the expected IR.

Our own small program (cups stacked on a shelf); expected values are read off its text by hand.
"""

from __future__ import annotations

import icarus
from icarus.lang.ir import Action, Call, Const, Literal, Negation, Var
from icarus.lang.loader import check_text

CUPS = """\
(create-concepts
 ((cup ?c) :percepts ((cup ?c)))
 ((in ?a ?b) :percepts ((cup ?a inside ?b) (cup ?b)))
 ((open ?c) :relations ((cup ?c) (not (in ?_x ?c))))
 ((held ?c) :percepts ((hand ?_h grip ?c) (cup ?c)))
 ((free-hand) :percepts ((hand ?_h grip nil)))
 ; a concept and an operator may share a name: `nest` is both
 ((nest ?a ?b) :relations ((in ?a ?b))))
(create-skills
 ((grab ?c)
  :percepts ((cup ?c level ?y))
  :conditions ((open ?c) (free-hand))
  :effects ((held ?c) (not (free-hand)))
  :action (*grab ?c (+ ?y 1)))
 ((drop-into ?c ?into)
  :conditions ((held ?c) (open ?into))
  :effects ((in ?c ?into) (free-hand))
  :action (*drop ?c ?into))
 ((nest ?a ?b)
  :conditions ((open ?a) (open ?b) (free-hand))
  :effects ((nest ?a ?b))
  :subskills ((grab ?a) (drop-into ?a ?b) (done)))
 ((done) :conditions () :effects () :subskills ()))
(create-problems ((in a b)) ((not (in ?any b)) (cup ?any)) ((nest c d)))
(create-constraints
 ((no-self) :type bindings-constraint :goal-conditions ((in ?x ?y)) :belief-conditions ((in ?y ?x))))
"""


def test_operators_lower_into_the_shared_ir() -> None:
    program = icarus.loads(CUPS)
    grab, drop, nest, done = program.skills
    assert [s.dialect for s in program.skills] == ["operator"] * 4
    assert grab.is_operator and grab.is_primitive and not grab.is_macro
    assert grab.head == Literal("grab", (Var("?c"),))
    assert [str(c) for c in grab.start] == ["(open ?c)", "(free-hand)"]
    assert grab.conditions == grab.start
    assert [str(e) for e in grab.effects] == ["(held ?c)", "(not (free-hand))"]
    assert grab.actions == (Action("*grab", (Var("?c"), Call("+", (Var("?y"), Const(1))))),)
    assert [str(p) for p in grab.percepts] == ["(cup ?c level ?y)"]
    assert grab.subskills == () and grab.requires == () and grab.subgoals == ()
    assert nest.is_macro and not nest.is_primitive
    assert nest.subskills == (Literal("grab", (Var("?a"),)), Literal("drop-into", (Var("?a"), Var("?b"))), Literal("done", ()))
    assert done.is_macro and done.subskills == () and done.effects == ()
    assert program.operator_names() == ["grab", "drop-into", "nest", "done"]
    assert program.operators == program.skills


def test_an_operator_may_share_its_name_with_a_concept() -> None:
    result = check_text(CUPS)
    assert result.ok and not result.warnings, result.diagnostics
    assert "nest" in result.program.concept_names() and "nest" in result.program.operator_names()


def test_problems_and_constraints() -> None:
    program = icarus.loads(CUPS)
    first, second, _third = program.problems
    assert first.goals == (Literal("in", (Const("a"), Const("b"))),)
    assert second.goals == (Negation(Literal("in", (Var("?any"), Const("b")))), Literal("cup", (Var("?any"),)))
    (constraint,) = program.constraints
    assert constraint.name == "no-self" and constraint.type == "bindings-constraint"
    assert [str(c) for c in constraint.goal_conditions] == ["(in ?x ?y)"]
    assert [str(c) for c in constraint.belief_conditions] == ["(in ?y ?x)"]


def test_teleoreactive_clauses_keep_their_dialect() -> None:
    program = icarus.loads("""
(create-concepts ((held ?c) :percepts ((hand ?_h grip ?c))))
(create-skills ((held ?c) :percepts ((cup ?c)) :actions ((*grab ?c))))
(create-goals (held a))
""")
    (skill,) = program.skills
    assert skill.dialect == "teleoreactive" and not skill.is_operator and skill.subskills == ()
    assert program.operators == () and program.problems == () and program.constraints == ()


def test_a_malformed_operator_still_defines_its_name() -> None:
    # the misplaced parenthesis in `slide`'s effects is the only error: `shuffle`'s call to `slide` resolves
    result = check_text("""\
(create-concepts ((at ?t ?c) :percepts ((tile ?t cell ?c))) ((empty ?c) :percepts ((cell ?c)) :relations ((not (at ?_t ?c)))))
(create-skills
 ((slide ?t ?to) :conditions ((empty ?to)) :effects ((at ?t ?to) (not (empty ?to) (at ?t ?to))) :action (*slide ?t ?to))
 ((shuffle ?t ?to) :conditions ((empty ?to)) :effects ((at ?t ?to)) :subskills ((slide ?t ?to))))
""")
    assert [(d.code, d.span.line, d.span.col) for d in result.errors] == [("E0204", 3, 83)]
