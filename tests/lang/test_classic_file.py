"""The classic program quoted in the front-end issue loads unchanged, into the IR we expect.

Expected values are read off the program text by hand.
"""

from __future__ import annotations

import icarus
from icarus.lang.ir import Call, Const, Literal, Negation, Var

CLASSIC = """\
; a classic program, as users of the Lisp ICARUS wrote them
(create-concepts
 ((stacked ?top ?bottom)
  :percepts ((block ?top xpos ?x ypos ?y1) (block ?bottom xpos ?x ypos ?y2 height ?h))
  :tests ((= ?y1 (+ ?y2 ?h))))
 ((free ?b) :percepts ((block ?b)) :relations ((not (stacked ?other ?b))))
 ((idle) :percepts ((gripper ?g status ?s)) :tests ((eq ?s 'empty) (not (null ?g)))))
#| skills below |#
(create-skills
 ((free ?b) :percepts ((block ?b) (block ?top xpos ?x))
  :start ((stacked ?top ?b) (free ?top) (idle))
  :actions ((*lift ?top) (*drop ?top (+ ?x 10) 0))))
(create-goals (free a))
"""


def test_the_classic_file_loads_into_the_expected_ir() -> None:
    program = icarus.loads(CLASSIC, name="classic.icr")
    assert [c.name for c in program.concepts] == ["stacked", "free", "idle"]
    stacked, free, idle = program.concepts
    assert stacked.head == Literal("stacked", (Var("?top"), Var("?bottom")))
    assert [p.type for p in stacked.percepts] == ["block", "block"]
    assert stacked.percepts[1].attrs == (("xpos", Var("?x")), ("ypos", Var("?y2")), ("height", Var("?h")))
    assert stacked.tests == (Call("=", (Var("?y1"), Call("+", (Var("?y2"), Var("?h"))))),)
    assert free.relations == (Negation(Literal("stacked", (Var("?other"), Var("?b")))),)
    assert idle.head.arity == 0
    assert idle.tests == (Call("eq", (Var("?s"), Const("empty"))), Call("not", (Call("null", (Var("?g"),)),)))

    (skill,) = program.skills
    assert skill.is_primitive and skill.name == "free"
    assert [str(c) for c in skill.start] == ["(stacked ?top ?b)", "(free ?top)", "(idle)"]
    assert [str(a) for a in skill.actions] == ["(*lift ?top)", "(*drop ?top (+ ?x 10) 0)"]

    (goal,) = program.goals
    assert goal.classic and goal.priority == 1 and goal.nominate == ()
    assert goal.head == Literal("free", (Const("a"),))


def test_block_names_of_our_own_mean_the_same_as_the_classic_ones() -> None:
    renamed = (CLASSIC.replace("(create-concepts", "(concepts").replace("(create-skills", "(skills")
               .replace("(create-goals", "(goals"))
    assert icarus.loads(renamed) == icarus.loads(CLASSIC)
