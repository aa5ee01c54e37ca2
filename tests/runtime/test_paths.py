"""Skill paths: blocked paths and records re-enter with :start checked, deep paths without Python
recursion, and waiting (`:actions ()`) versus impasse (docs/language.md, "Waiting is not an impasse"; issue 9 points 3-5)."""

import sys

import pytest

import icarus
from icarus.runtime.errors import RuntimeProblem

from .envs import WANTED_BOX_PROGRAM, ScriptedEnv

BLOCKED = """
(create-concepts
  ((alarm ?x) :percepts ((box ?x alarm t)))
  ((quiet ?x) :percepts ((box ?x quiet t)))
  ((done ?x) :percepts ((box ?x done t)))
  ((left-open ?x) :percepts ((box ?x left t)))
  ((right-open ?x) :percepts ((box ?x right t))))
(create-skills
  ((quiet ?x) :percepts ((box ?x)) :actions ((*hush ?x)))
  ((done ?x) :percepts ((box ?x)) :start ((left-open ?x)) :actions ((*push-left ?x)))
  ((done ?x) :percepts ((box ?x)) :start ((right-open ?x)) :actions ((*push-right ?x))))
(goals
  ((quiet ?x) :nominate ((alarm ?x)) :priority 5)
  ((done b) :priority 1))
"""
HANDS = {"*hush": ("hands",), "*push-left": ("hands",), "*push-right": ("hands",)}


def box(**flags):
    return [("box", "b", {k: flags.get(k, False) for k in ("alarm", "quiet", "done", "left", "right")})]


def test_a_path_blocked_by_resources_re_enters_with_its_start_conditions_checked():
    # cycle 1: (done b) pushes left (left-open holds).
    # cycle 2: the alarm's higher goal takes the hands: push-left is blocked, so not kept.
    # cycle 3: the alarm is gone and left-open no longer holds: the push-left clause's :start
    #          is false, so it must not act; right-open holds, so the second clause pushes right.
    frames = [box(left=True), box(left=True, alarm=True), box(right=True)]
    env = ScriptedEnv(lambda c: frames[c], HANDS)
    agent = icarus.Agent(icarus.loads(BLOCKED), env)
    records = agent.run(max_cycles=3)
    assert env.executed(0) == [("*push-left", ("b",))]
    assert env.executed(1) == [("*hush", ("b",))]
    assert [p["executed"] for p in records[1]["paths"]] == [True, False]
    assert env.executed(2) == [("*push-right", ("b",))]


def test_blocked_then_no_start_holds_is_an_impasse_not_a_stale_action():
    # as above, but at cycle 3 neither start condition holds: no action at all, and an impasse
    frames = [box(left=True), box(left=True, alarm=True), box()]
    env = ScriptedEnv(lambda c: frames[c], HANDS)
    records = icarus.Agent(icarus.loads(BLOCKED), env).run(max_cycles=3)
    assert env.executed(2) == []
    assert records[2]["impasses"] == ["(done b)"]


RETURNING = WANTED_BOX_PROGRAM


def frame(want, left, right):
    return [("box", "b", {"want": want, "done": False, "left": left, "right": right})]


def test_a_returning_goal_prefers_its_recorded_path_but_checks_its_start():
    # cycle 1 pushes right (only right-open). Retracted at 2 and 3, it returns at 4:
    # (a) both open: the record's clause (push-right) is preferred over program order (push-left);
    # (b) only left open: the record's clause is entered afresh, its :start is false, so push-left.
    for later, expected in [((True, True), "*push-right"), ((True, False), "*push-left")]:
        frames = [frame(True, False, True), frame(False, *later), frame(False, *later), frame(True, *later)]
        env = ScriptedEnv(lambda c: frames[c], HANDS)
        icarus.Agent(icarus.loads(RETURNING), env).run(max_cycles=4)
        assert env.executed(0) == [("*push-right", ("b",))]
        assert env.executed(3) == [(expected, ("b",))]


def chain(levels, options=""):
    """A skill that recurses once per node: (reach n0) -> (reach n1) -> ... -> (reach nN), a
    primitive at the last node; a path of levels + 1 steps."""
    program = icarus.loads(f"""{options}
      (create-concepts ((reach ?n) :percepts ((node ?n reached t))))
      (create-skills
        ((reach ?n) :percepts ((node ?n next ?m)) :subgoals ((reach ?m)))
        ((reach ?n) :percepts ((node ?n end t)) :actions ((*stop ?n))))
      (create-goals (reach n0))""")
    nodes = [("node", f"n{i}", {"next": f"n{i + 1}", "reached": False}) for i in range(levels)]
    nodes.append(("node", f"n{levels}", {"end": True, "reached": False}))
    return program, ScriptedEnv(lambda c: nodes, {"*stop": ("hands",)})


def test_a_ten_thousand_level_path_works_without_python_recursion():
    program, env = chain(10_000)
    assert sys.getrecursionlimit() < 10_000  # the old recursive search died at about 490 levels
    agent = icarus.Agent(program, env)
    records = agent.run(max_cycles=2)  # the second cycle keeps the deep path
    # 10,000 non-primitive levels n0 .. n9999 and the primitive at n10000
    assert len(records[0]["paths"][0]["skills"]) == 10_001
    assert records[0]["paths"][0]["skills"][-1] == "(reach n10000)"
    assert env.executed(0) == [("*stop", ("n10000",))]
    assert env.executed(1) == [("*stop", ("n10000",))]


def test_past_the_configured_depth_a_located_runtime_problem_names_the_goal():
    program, env = chain(60, "(options :max-path-depth 50)")
    with pytest.raises(RuntimeProblem) as caught:
        icarus.Agent(program, env).step()
    message = str(caught.value)
    # frames n0 .. n49 are 50 levels; pushing (reach n50) would be the 51st
    assert "(reach n0)" in message and "deeper than 50 levels" in message and "(reach n50)" in message
    assert caught.value.where == "<string>:4:9"  # the recursive clause: line 4, after 8 spaces of indent
    # the Agent's own limit overrides the program's
    program, env = chain(60, "(options :max-path-depth 50)")
    icarus.Agent(program, env, max_path_depth=100).step()
    assert env.executed(0) == [("*stop", ("n60",))]


WAITING = """
(create-concepts
  ((near ?x) :percepts ((light ?x distance ?d)) :tests ((< ?d 10)))
  ((far ?x) :percepts ((light ?x distance ?d)) :tests ((>= ?d 10)))
  ((stopped-at ?x) :percepts ((light ?x stopped t))))
(create-skills
  ((stopped-at ?x) :percepts ((light ?x)) :start ((near ?x)) :actions ((*brake 50)))
  ((stopped-at ?x) :percepts ((light ?x)) :start ((far ?x)) :actions ()))
(create-goals (stopped-at l1) (stopped-at l2))
"""


def test_a_primitive_clause_with_no_actions_waits_and_is_not_an_impasse():
    # l1 is 30 m away: its goal's path ends in the :actions () clause -> waiting, no action.
    # l2 has no distance: no clause applies -> the only impasse.
    frames = [[("light", "l1", {"distance": 30, "stopped": False}), ("light", "l2", {"stopped": False})],
              [("light", "l1", {"distance": 30, "stopped": False}), ("light", "l2", {"stopped": False})]]
    env = ScriptedEnv(lambda c: frames[min(c, 1)], {"*brake": ("pedals",)})
    agent = icarus.Agent(icarus.loads(WAITING), env)
    record = agent.step()
    assert record["waiting"] == ["(stopped-at l1)"]
    assert record["impasses"] == ["(stopped-at l2)"]
    assert record["actions"] == []
    assert [(p["goal"], p["executed"], p["waiting"]) for p in record["paths"]] == [("(stopped-at l1)", True, True)]
    assert list(record.as_dict())[:8] == ["type", "cycle", "goals", "actions", "paths", "impasses", "waiting", "events"]


def test_a_waiting_clause_gives_way_when_its_requires_fail():
    # the same waiting clause written with :requires: while far it waits; at 5 m its :requires
    # fails, the kept path breaks and the search enters the braking clause.
    text = WAITING.replace(":start ((far ?x)) :actions ()", ":requires ((far ?x)) :actions ()")
    frames = [[("light", "l1", {"distance": 30, "stopped": False})], [("light", "l1", {"distance": 5, "stopped": False})]]
    env = ScriptedEnv(lambda c: frames[min(c, 1)], {"*brake": ("pedals",)})
    records = icarus.Agent(icarus.loads(text.replace("(stopped-at l2)", "")), env).run(max_cycles=2)
    assert records[0]["waiting"] == ["(stopped-at l1)"] and env.executed(0) == []
    assert records[1]["waiting"] == [] and records[1]["impasses"] == []
    assert env.executed(1) == [("*brake", (50,))]


def test_the_checker_accepts_an_empty_actions_list_as_a_waiting_primitive():
    program = icarus.loads(WAITING)
    assert program.skills[1].is_primitive and program.skills[1].actions == ()
    result = icarus.check_text(WAITING)
    assert result.errors == [] and result.warnings == []
    assert not icarus.loads(WAITING.replace(":actions ()", ":subgoals ()")).skills[1].is_primitive
