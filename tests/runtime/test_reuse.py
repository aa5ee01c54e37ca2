"""Reusing what a clause derived last cycle when none of its inputs changed (runtime/changes.py,
``Inference.run``; goal nominations and skill matches likewise): the beliefs, their degrees and
order, the traces and the join candidates counted, are exactly those of running every clause
(``Inference.reuse = False``, ``Nominator.reuse``, ``SkillRunner.reuse``), including when a value
changes only in ways ``==`` does not see (``1`` and ``1.0``, ``0.0`` and ``-0.0``) or only in the
environment's raw form (``"RED"`` and ``"red"``, which a quoted string in a pattern tells apart).
Expected beliefs are written out by hand.
"""

import json
from pathlib import Path

import pytest

import icarus
from icarus.lang.ir import Var
from icarus.runtime.changes import PerceptColumns, fingerprint, plain, same_as_plain
from icarus.runtime.store import NAME, PerceptIndex
from icarus.runtime.goals import Nominator
from icarus.runtime.inference import Inference, beliefs_of
from icarus.runtime.skills import SkillRunner
from icarus.runtime.values import observe

from .envs import ScriptedEnv

ROOT = Path(__file__).resolve().parents[2]


def same_values(xs, ys):
    return fingerprint(xs) is not None and fingerprint(xs) == fingerprint(ys)


def test_fingerprints_tell_apart_what_equality_conflates():
    assert same_values([1, "a", None], [1, "a", None])
    assert not same_values([1], [1.0]) and not same_values([0.0], [-0.0]) and not same_values([True], [1])
    assert same_values([("a", 0.0)], [("a", 0.0)]) and not same_values([("a", 0.0)], [("a", -0.0)])
    assert not same_values([("a", 1)], [("a", 1.0)]) and not same_values([1, 2], [2, 1])
    assert same_values(([("a", "b")], [0.5]), ([("a", "b")], [0.5]))
    assert not same_values(([("a", "b")], [0.5]), ([("a", "b")], [0.25]))
    assert fingerprint([object()]) is None  # not writable: counts as changed


def test_plain_outputs_are_told_apart_by_equality_exactly_as_by_fingerprints():
    """A clause's output (argument tuples, degrees) of strings and None with degrees that are
    floats other than zero and NaN is plain; == with it decides sameness, provided the other's
    degrees are floats. Checked against the fingerprints on pairs written out by hand."""
    nan = float("nan")
    assert plain(([("a", "b"), ("c", None)], [1.0, 0.5])) and plain(((), ())) and plain(([()], [1.0]))
    assert not plain(([("a", 1)], [1.0])) and not plain(([("a", 1.5)], [1.0])) and not plain(([(True,)], [1.0]))
    assert not plain(([("a",)], [0.0])) and not plain(([("a",)], [-0.0])) and not plain(([("a",)], [nan]))
    assert not plain(([("a",)], [1]))  # an int degree: 1 == 1.0
    last = ([("a", "b"), ("c", None)], [1.0, 0.5])
    others = [([("a", "b"), ("c", None)], [1.0, 0.5]),  # the same values, other objects
              ([("a", "b"), ("c", None)], [1, 0.5]),  # an int degree equal to 1.0
              ([("a", "b"), ("c", None)], [True, 0.5]),
              ([("c", None), ("a", "b")], [0.5, 1.0]),  # another order
              ([("a", "b")], [1.0]), ([("a", "b"), ("c", "d")], [1.0, 0.5]),
              ([("a", "b"), ("c", None)], [1.0, 0.25]), ((), ())]
    expected = [True, False, False, False, False, False, False, False]
    assert [same_as_plain(o, last) for o in others] == expected
    assert [fingerprint(o) == fingerprint(last) for o in others] == expected
    assert same_as_plain(((), ()), ((), ())) and not same_as_plain(([("a",)], [1.0]), ((), ()))


def test_percept_columns_name_exactly_the_columns_that_changed():
    """Each key by hand: names first (all of the type's columns with them), then one column at a time."""
    columns = PerceptColumns({"car": {"x", "y"}, "self": {"v"}}, {"car": {"c"}})
    cycle = lambda *cars, v=1.0: PerceptIndex(observe([("self", "me", {"v": v}), *cars]))  # noqa: E731
    a = ("car", "a", {"x": 1, "y": 2.0, "c": "RED"})
    assert columns.changed(cycle(a)) == {("car", NAME), ("car", "x"), ("car", "y"), ("car", "c", "raw"),
                                         ("self", NAME), ("self", "v")}
    assert columns.changed(cycle(a)) == set()
    assert columns.changed(cycle(("car", "a", {"x": 1.0, "y": 2.0, "c": "RED"}))) == {("car", "x")}
    assert columns.changed(cycle(("car", "a", {"x": 1.0, "y": -0.0, "c": "red"}))) == {("car", "y"), ("car", "c", "raw")}
    assert columns.changed(cycle(("car", "a", {"x": 1.0, "c": "red"}))) == {("car", "y")}  # missing: a value
    assert columns.changed(cycle(("car", "a", {"x": 1.0, "c": "red"}), v=-0.0)) == {("self", "v")}
    assert columns.changed(cycle(("car", "b", {"x": 1.0, "c": "red"}), v=-0.0)) == {("car", NAME), ("car", "x"),
                                                                                  ("car", "y"), ("car", "c", "raw")}



def test_percept_columns_of_several_percepts_name_the_column_that_changed():
    """Two cars (a column of two values each); one percept's value changes in type only, then in
    sign only: just that column is named; a new NaN counts as changed, the same one not; names
    1 and 1.0 differ. Keys by hand."""
    columns = PerceptColumns({"car": {"x", "y"}}, {})
    cycle = lambda ya, yb: PerceptIndex(observe([("car", "a", {"x": 1, "y": ya}), ("car", "b", {"x": 2, "y": yb})]))  # noqa: E731
    assert columns.changed(cycle(0.0, 2)) == {("car", NAME), ("car", "x"), ("car", "y")}
    assert columns.changed(cycle(0.0, 2)) == set()
    assert columns.changed(cycle(0.0, 2.0)) == {("car", "y")}
    assert columns.changed(cycle(-0.0, 2.0)) == {("car", "y")}
    assert columns.changed(cycle(-0.0, 2.0)) == set()
    nan = float("nan")
    assert columns.changed(cycle(nan, 2.0)) == {("car", "y")}
    assert columns.changed(cycle(nan, 2.0)) == set()  # the very same NaN
    assert columns.changed(cycle(float("nan"), 2.0)) == {("car", "y")}  # another: counted changed
    named = lambda a, b: PerceptIndex(observe([("car", a, {"x": 1, "y": 0.5}), ("car", b, {"x": 2, "y": 0.5})]))  # noqa: E731
    everything = {("car", NAME), ("car", "x"), ("car", "y")}
    assert columns.changed(named(1, "b")) == everything
    assert columns.changed(named(1, "b")) == set()
    assert columns.changed(named(1.0, "b")) == everything  # names equal but of another type


def test_a_type_of_one_percept_compares_its_values_as_exactly():
    """A type with one percept has its values compared one by one (no columns written): the same
    keys as columns would give. Equal strings that are different objects ("Red" and "RED" both
    give "red") are the same; 1 and 1.0, 0.0 and -0.0, a name 1 and 1.0, a new NaN are not; going
    from one percept to two and back names the type's names and all its columns. Keys by hand."""
    columns = PerceptColumns({"self": {"c", "v"}}, {})
    me = lambda *values, name="me": [("self", name, dict(zip("cv", values)))]  # noqa: E731
    cycle = lambda percepts: PerceptIndex(observe(percepts))  # noqa: E731
    everything = {("self", NAME), ("self", "c"), ("self", "v")}
    nan = float("nan")
    assert columns.changed(cycle(me("Red", 1))) == everything
    assert columns.changed(cycle(me("RED", 1))) == set()
    assert columns.changed(cycle(me("red", 1.0))) == {("self", "v")}
    assert columns.changed(cycle(me("red", 0.0))) == {("self", "v")}
    assert columns.changed(cycle(me("red", -0.0))) == {("self", "v")}
    assert columns.changed(cycle(me("blue", -0.0))) == {("self", "c")}
    assert columns.changed(cycle(me("blue", nan))) == {("self", "v")}
    assert columns.changed(cycle(me("blue", nan))) == set()  # the very same NaN
    assert columns.changed(cycle(me("blue", float("nan")))) == {("self", "v")}  # another: counted changed
    assert columns.changed(cycle(me("blue"))) == {("self", "v")}  # missing: a value of its own
    assert columns.changed(cycle(me("blue"))) == set()
    assert columns.changed(cycle(me("blue", name=1))) == everything
    assert columns.changed(cycle(me("blue", name=1.0))) == everything
    assert columns.changed(cycle(me("blue", 2, name=1.0) + me("blue", 2, name=2))) == everything
    assert columns.changed(cycle(me("blue", 2, name=1.0) + me("blue", 2, name=2))) == set()
    assert columns.changed(cycle(me("blue", 2, name=1.0))) == everything
    assert columns.changed(cycle(me("blue", 2, name=1.0))) == set()

PROGRAM = """
(create-concepts
  ((value ?x ?v) :percepts ((obj ?x v ?v)))
  ((red ?x) :percepts ((obj ?x colour "RED")))
  ((big ?x) :percepts ((obj ?x v ?v)) :tests ((> ?v 0.5)))
  ((pair ?x ?y) :relations ((big ?x) (value ?y ?w)) :tests ((= ?w 1)))
  ((lonely ?x) :percepts ((obj ?x)) :relations ((not (red ?x)))))
"""


def shown(engine, percepts):
    """Beliefs -> degree, with their arguments as repr, so that 1 / 1.0 and 0.0 / -0.0 differ."""
    return dict((tuple(map(repr, b.literal)), b.degree) for b in beliefs_of(engine.run(observe(percepts))))


def test_values_that_only_change_type_sign_or_case_are_derived_again():
    engine = Inference(icarus.loads(PROGRAM))
    cycles = [
        [("obj", "a", {"v": 1, "colour": "RED"})],
        [("obj", "a", {"v": 1.0, "colour": "RED"})],    # 1 -> 1.0: (value a 1.0)
        [("obj", "a", {"v": 1.0, "colour": "red"})],    # canonical colour the same, raw not: not red
        [("obj", "a", {"v": 0.0, "colour": "red"})],
        [("obj", "a", {"v": -0.0, "colour": "red"})],   # 0.0 -> -0.0
        [("obj", "a", {"v": -0.0, "colour": "red"})],   # nothing changed: all reused
    ]
    got = [shown(engine, c) for c in cycles]
    a = "'a'"
    assert got[0] == {("'value'", a, "1"): 1.0, ("'red'", a): 1.0, ("'big'", a): 1.0, ("'pair'", a, a): 1.0}
    assert got[1] == {("'value'", a, "1.0"): 1.0, ("'red'", a): 1.0, ("'big'", a): 1.0, ("'pair'", a, a): 1.0}
    assert got[2] == {("'value'", a, "1.0"): 1.0, ("'big'", a): 1.0, ("'pair'", a, a): 1.0, ("'lonely'", a): 1.0}
    assert got[3] == {("'value'", a, "0.0"): 1.0, ("'lonely'", a): 1.0}
    assert got[4] == {("'value'", a, "-0.0"): 1.0, ("'lonely'", a): 1.0}
    assert got[5] == got[4]


def test_a_missing_attribute_is_a_change():
    engine = Inference(icarus.loads(PROGRAM))
    assert shown(engine, [("obj", "a", {"v": 2})]) == {("'value'", "'a'", "2"): 1.0, ("'big'", "'a'"): 1.0,
                                                       ("'lonely'", "'a'"): 1.0}
    assert shown(engine, [("obj", "a", {})]) == {("'lonely'", "'a'"): 1.0}


def _run(name, scenario, reuse, cycles):
    import sim
    from icarus.drive import Drive

    Inference.reuse = Nominator.reuse = SkillRunner.reuse = reuse
    try:
        drive = Drive(icarus.load(ROOT / "programs" / name), sim.load_scenario(scenario), record_beliefs=True)
        lines, candidates = [], []
        for _ in range(cycles):
            lines.append(json.dumps(drive.cycle().record, sort_keys=True))
            candidates.append(drive.agent.inference.ctx.meter.candidates)  # inference, goals and skills
        return lines, candidates
    finally:
        Inference.reuse = Nominator.reuse = SkillRunner.reuse = True


@pytest.mark.parametrize("name,scenario", [("driving.icr", "default"), ("driving-fixed-goals.icr", "cruiser")])
def test_driving_traces_and_join_candidates_are_the_same_with_reuse(name, scenario):
    with_reuse = _run(name, scenario, True, 200)
    without = _run(name, scenario, False, 200)
    assert with_reuse == without


def _count_runs(plan, runs: list) -> None:
    """Count every call of ``plan``'s entry into ``runs``, also of the entries ``prepare`` sets."""
    def wrap():
        entry = plan.entry
        if entry is not None and not getattr(entry, "counting", False):
            def counted(env, entry=entry):
                runs.append(plan)
                entry(env)
            counted.counting = True
            plan.entry = counted
    prepare = plan.prepare
    plan.prepare = lambda: (prepare(), wrap())
    wrap()


def test_reuse_happens():
    """The driving agent reuses most of its clauses (else the equalities above prove little)."""
    import sim
    from icarus.drive import Drive

    drive = Drive(icarus.load(ROOT / "programs" / "driving.icr"), sim.load_scenario("default"))
    engine = drive.agent.inference
    for _ in range(60):
        drive.cycle()
    runs: list = []
    clauses = 0
    for component in engine._steps:
        for memo in component.fulls:
            clauses += 1
            _count_runs(memo.plan, runs)
    for _ in range(20):
        drive.cycle()
    assert clauses > 100 and 0 < len(runs) < 0.6 * 20 * clauses


def test_percepts_no_clause_reads_are_checked_and_listed_in_order():
    """Percepts of types no clause matches are canonicalised only when asked for (agent.percepts):
    listed in the environment's order all the same, and a bad value still fails at once."""
    program = icarus.loads("(create-concepts ((seen ?x) :percepts ((obj ?x))))")
    seen = [("Wall", "W1", {"Colour": "RED", "h": 2}), ("obj", "A", {}), ("wall", "w2", {"on": True})]
    agent = icarus.Agent(program, ScriptedEnv(lambda cycle: seen, {}))
    agent.step()
    assert [b.literal for b in agent.beliefs] == [("seen", "a")]
    assert agent.percepts == [("wall", "w1", {"colour": "red", "h": 2}), ("obj", "a", {}), ("wall", "w2", {"on": "t"})]
    bad = icarus.Agent(program, ScriptedEnv(lambda cycle: [("obj", "a", {}), ("wall", "w", {"h": object()})], {}))
    with pytest.raises(TypeError, match="a percept value must be a number"):
        bad.step()


def test_goal_nominations_are_reused_when_their_relations_did_not_change():
    """In the default city most long-term goals' conditions are unchanged from one cycle to the
    next, so their plans mostly do not run (else the trace equality above proves little)."""
    import sim
    from icarus.drive import Drive

    drive = Drive(icarus.load(ROOT / "programs" / "driving.icr"), sim.load_scenario("default"))
    runs = []
    for _label, plan, _memo in drive.agent.nominator._labelled:
        plan.run = lambda *args, run=plan.run: runs.append(1) or run(*args)
    for _ in range(80):
        drive.cycle()
    goals = len(drive.agent.nominator._labelled)
    assert goals >= 3 and len(runs) < 0.6 * 80 * goals


def test_skill_matches_are_reused_when_what_they_read_did_not_change():
    """In the default city about half the skill clauses the path search matches read only what
    did not change since last cycle (the car's own lane lines and the relations of their
    conditions), so their plans run for fewer than 80 percent of the matches (else the trace
    equality above proves little for skills)."""
    import sim
    from icarus.drive import Drive

    drive = Drive(icarus.load(ROOT / "programs" / "driving.icr"), sim.load_scenario("default"))
    skills = drive.agent.skills
    matches, runs = [], []
    match = skills._match_shaped  # every match of the path search comes through here
    skills._match_shaped = lambda *args, **kw: matches.append(1) or match(*args, **kw)
    plan_of = skills._plan

    def counted(*args):
        plan = plan_of(*args)
        if not getattr(plan, "counted", False):
            plan.run = lambda *a, run=plan.run: runs.append(1) or run(*a)
            plan.counted = True
        return plan
    skills._plan = counted
    for _ in range(400):
        drive.cycle()
    assert len(matches) > 400 and len(runs) < 0.8 * len(matches)


class _Sensors:
    """A world of one dial whose value the program reads through a skill's percept, and one light
    whose colour only a skill reads (no concept clause does: its changes are not in ``dirty``)."""

    def __init__(self, dials, lights):
        self.dials, self.lights, self.cycle, self.done = dials, lights, 0, []

    def percepts(self):
        return [("dial", "d", {"v": self.dials[self.cycle]}), ("light", "l", {"colour": self.lights[self.cycle]})]

    def actions(self):
        return {"*show": "display"}

    def execute(self, name, args):
        self.done.append(args)

    def advance(self):
        self.cycle += 1


SENSORS = """
(create-concepts
  ((reading ?d) :percepts ((dial ?d v ?v)) :tests ((> ?v 0)))
  ((shown ?d) :percepts ((dial ?d v ?v)) :tests ((< ?v -100))))
(create-skills
  ((shown ?d) :percepts ((dial ?d v ?v)) :requires ((reading ?d)) :actions ((*show ?v)))
  ((shown ?d) :percepts ((dial ?d v ?v) (light ?l colour ?c)) :actions ((*show ?c ?v))))
(create-goals ((shown d) :nominate nil :priority 1))
"""


def test_a_reused_skill_match_sees_every_change_of_what_it_reads():
    """By hand: the first clause reads the dial (a column a concept reads) and (reading d), and
    holds while the dial is above 0; then the second, which also reads the light's colour (no
    concept reads it: never reused), is kept. The shown values follow every change, 1 -> 1.0
    and 0 -> 0.0 -> -0.0 too (``==`` does not tell those apart)."""
    dials = [1, 1, 1.0, 0, 0.0, 0.0, -0.0]
    lights = ["red", "red", "red", "red", "red", "green", "green"]  # cycle 6: only the light changes
    env = _Sensors(dials, lights)
    agent = icarus.Agent(icarus.loads(SENSORS), env)
    for _ in range(len(dials)):
        agent.step()
    assert [repr(a) for a in env.done] == ["(1,)", "(1,)", "(1.0,)", "('red', 0)", "('red', 0.0)", "('green', 0.0)",
                                           "('green', -0.0)"]


def test_carried_columns_are_the_attributes_only_a_clauses_solutions_carry_on():
    """By hand, clause by clause: ?v (actions only) and ?a (tested only by (not (null ...)), and in
    a subgoal) are carried; ?f (compared with a number), ?w (in a required condition), ?l (the
    head), ?x (twice in one pattern) and the lane lines' ?a (two patterns of one type) are not."""
    from icarus.runtime.skills import carried

    program = icarus.loads("""
    (create-concepts ((near ?c ?w) :percepts ((car ?c w ?w))) ((ok ?s) :percepts ((self ?s)))
                     ((go ?s) :percepts ((self ?s done t))) ((turn ?l) :percepts ((lane-line ?l))))
    (create-skills
      ((go ?s) :percepts ((self ?s speed ?v angle ?a) (car ?c forward ?f w ?w))
       :requires ((near ?c ?w)) :tests ((not (null ?a)) (> ?f 2)) :subgoals ((ok ?a)))
      ((go ?s) :percepts ((self ?s speed ?v)) :actions ((*gas ?v))))
    (create-skills
      ((turn ?l) :percepts ((lane-line ?l lateral ?a) (lane-line ?m lateral ?b) (self ?s speed ?x heading ?x))
       :actions ((*steer ?a ?b ?x))))
    (create-goals ((go me) :nominate nil :priority 1))""")
    assert carried(program.skills[0]) == {("self", "speed"): ("self", Var("?s"), "?v", False),
                                          ("self", "angle"): ("self", Var("?s"), "?a", True)}
    assert carried(program.skills[1]) == {("self", "speed"): ("self", Var("?s"), "?v", False)}
    assert carried(program.skills[2]) == {}


_GAUGE = """
(create-concepts ((seen ?d) :percepts ((dial ?d v ?v))) ((shown ?d) :percepts ((dial ?d v ?v)) :tests ((< ?v -100))))
(create-skills
  ((shown ?d) :percepts ((dial ?d v ?v)) :tests ((not (null ?v))) :actions ((*show ?v)))
  ((shown ?d) :percepts ((dial ?d v ?v)) :tests ((null ?v)) :actions ((*show 0))))
(create-goals ((shown d) :nominate nil :priority 1))
"""


@pytest.mark.parametrize("reuse", [True, False])
def test_a_kept_match_whose_carried_values_moved_gives_them_afresh(reuse):
    """The first clause's ?v is carried (its actions read it; its one test is (not (null ?v))):
    while only the dial's value moves, its match gives its one solution with the new value and
    does not run. By hand, cycle by cycle (the value shown, then whether the first clause's plan
    runs): 1 (first match: runs), 2 and 2.0 (carried over), nil (its test: runs, fails; the second
    clause shows 0), 3 (the kept second clause runs and fails; the first had no solution: runs),
    4 (carried over), 5 beside a second dial d of nil (two percepts named d: runs), 6 (the same:
    runs), 7 alone again (runs). Without reuse every match runs; the values shown are the same."""
    dials = [[1], [2], [2.0], [None], [3], [4], [5, None], [6, None], [7]]
    env = ScriptedEnv(lambda cycle: [("dial", "d", {"v": v}) for v in dials[cycle]], {"*show": "display"})
    agent = icarus.Agent(icarus.loads(_GAUGE), env)
    agent.skills.reuse = reuse
    runs = []
    plan_of = agent.skills._plan

    def counted(index, *args):
        plan = plan_of(index, *args)
        if index == 0 and not getattr(plan, "counted", False):
            plan.run = lambda *a, run=plan.run: runs.append(agent.cycle) or run(*a)
            plan.counted = True
        return plan
    agent.skills._plan = counted
    shown = [repr(agent.step().actions[0]["args"]) for _ in dials]
    assert shown == ["[1]", "[2]", "[2.0]", "[0]", "[3]", "[4]", "[5]", "[6]", "[7]"]
    assert sorted(set(runs)) == ([1, 4, 5, 7, 8, 9] if reuse else list(range(1, 10)))


_STEPS = """
(create-concepts
  ((lit ?l) :percepts ((lamp ?l on ?on)) :tests ((> ?on 0)))
  ((warm ?r) :percepts ((room ?r heat ?h)) :tests ((> ?h 20)))
  ((cosy ?r) :percepts ((room ?r heat ?h)) :tests ((< ?h -100))))
(create-skills
  ((cosy ?r) :percepts ((room ?r) (lamp ?l)) :subgoals ((lit ?l) (warm ?r)))
  ((lit ?l) :percepts ((lamp ?l)) :actions ((*switch ?l)))
  ((warm ?r) :percepts ((room ?r heat ?h)) :actions ((*heat ?h))))
(create-goals ((cosy den) :nominate nil :priority 1))
"""


def test_a_kept_step_whose_match_was_reused_gives_its_subgoal_again_until_a_subgoal_relation_changes():
    """The top clause reads only the room's and the lamp's names: kept, its match under its object
    bindings (?r and ?l) is reused, the same solution each cycle, and its first unsatisfied
    subgoal is looked for again only when (lit ?l) or (warm ?r) changed. By hand, per cycle (lamp,
    heat -> actions; looked for?): 0, 10 -> switch (yes: first); 0, 11 -> switch (yes: the kept
    match is a match of its own, under ?l too, so a new solution); 0, 12 -> switch (no); 1, 13 ->
    heat 13 (yes: (lit l1)); 1, 14 and 1, 15 -> heat (no); 1, 30 -> no path (yes: (warm den); all
    subgoals hold, so the search starts again from the top, whose match under the goal's ?r last
    ran in cycle 1: a new solution, looked for again); 0, 30 -> switch (yes: the record's path,
    matched as kept in cycle 7: that solution, last looked for under the other)."""
    lamps, heats = [0, 0, 0, 1, 1, 1, 1, 0], [10, 11, 12, 13, 14, 15, 30, 30]
    env = ScriptedEnv(lambda cycle: [("room", "den", {"heat": heats[cycle]}), ("lamp", "l1", {"on": lamps[cycle]})],
                      {"*switch": "hand", "*heat": "stove"})
    agent = icarus.Agent(icarus.loads(_STEPS), env)
    looked = []
    first = agent.skills.first_unsatisfied
    agent.skills.first_unsatisfied = lambda clause, *a: (looked.append(agent.cycle) if clause is top else None) \
        or first(clause, *a)
    top = agent.program.skills[0]
    done = [[(a["action"], *a["args"]) for a in agent.step().actions] for _ in lamps]
    assert done == [[("*switch", "l1")]] * 3 + [[("*heat", 13)], [("*heat", 14)], [("*heat", 15)], [], [("*switch", "l1")]]
    assert looked == [1, 2, 4, 7, 7, 8]


def test_a_run_that_raised_part_way_leaves_nothing_stale_for_the_next():
    """Found by skill10: a run compares the percept columns with (and replaces them by) its own
    before its clauses run, but keeps its relations only when it returns. After a run that raised
    (here a clause the analyzer would reject: a head variable no pattern binds, in a program loaded
    unchecked, as a REPL session can go on after an error), the next run must not add back last
    cycle's p(a) and q(a): v and w are 0 (by hand: no belief holds)."""
    from icarus.lang import Source, parse_source

    program, _ = parse_source(Source("r.icr", """(create-concepts
      ((p ?x) :percepts ((obj ?x v ?v)) :tests ((> ?v 0)))
      ((boom ?x ?y) :percepts ((trigger ?x)))
      ((q ?x) :percepts ((obj ?x w ?w)) :tests ((> ?w 0))))"""))
    engine = Inference(program)
    assert [c.preds for c in engine._steps] == [("p",), ("boom",), ("q",)]  # p runs before the raise, q after
    run = lambda percepts: [tuple(b) for b in beliefs_of(engine.run(observe(percepts)))]  # noqa: E731
    assert run([("obj", "a", {"v": 1, "w": 1})]) == [(("p", "a"), 1.0), (("q", "a"), 1.0)]
    with pytest.raises(icarus.RuntimeProblem, match="head variable"):
        run([("obj", "a", {"v": 0, "w": 0}), ("trigger", "t", {})])
    assert run([("obj", "a", {"v": 0, "w": 0})]) == []
    assert run([("obj", "a", {"v": 0, "w": 2})]) == [(("q", "a"), 1.0)]  # and reuse goes on from there
    assert run([("obj", "a", {"v": 0, "w": 2})]) == [(("q", "a"), 1.0)]


def test_a_bad_value_in_a_percept_no_clause_reads_fails_as_at_its_turn():
    """The values of percepts no clause reads are checked after the others, in one pass: a bad
    one still raises its own error when an earlier percept's value is the first bad one, the
    error of a later percept that is read otherwise; numpy's numbers pass as canonical() takes them."""
    import numpy as np

    program = icarus.loads("(create-concepts ((seen ?x) :percepts ((obj ?x v ?v))))")

    def run(percepts):
        return icarus.Agent(program, ScriptedEnv(lambda cycle: percepts, {})).step()

    with pytest.raises(TypeError, match="not list"):  # the unread wall comes first
        run([("wall", "w", {"h": [1]}), ("obj", "a", {"v": {1: 2}})])
    with pytest.raises(TypeError, match="not dict"):  # the read obj comes first
        run([("obj", "a", {"v": {1: 2}}), ("wall", "w", {"h": [1]})])
    with pytest.raises(TypeError, match="not list"):  # no read percept fails: the wall's value does
        run([("wall", "v", {"h": 1.5}), ("obj", "a", {"v": 1}), ("wall", "w", {"h": [1]})])
    agent = icarus.Agent(program, ScriptedEnv(lambda cycle: [("wall", "w", {"h": np.float64(2.5), "n": np.int64(3)}),
                                                            ("obj", "a", {"v": 1})], {}))
    agent.step()
    assert agent.percepts == [("wall", "w", {"h": 2.5, "n": 3}), ("obj", "a", {"v": 1})]
    assert type(agent.percepts[0][2]["n"]) is int


def test_a_plan_is_rebuilt_when_a_percept_type_changes_size_class_between_cycles():
    """Inference.run tells plans which sources changed size class since last cycle (a shortcut
    when the types and their classes are last cycle's): the build each cycle is the one a fresh
    engine chooses for the same percepts. 1 a and 60 b's, then 60 a's and 1 b: the join starts
    from the other side (two different orders); the same sizes listed in another order, and the
    same classes with other counts, keep the order."""
    program = icarus.loads("(create-concepts ((pair ?x ?y) :percepts ((a ?x k ?k) (b ?y k ?j)) :tests ((= ?k ?j))))")
    clause = program.concepts[0]

    def cycle(n_a, n_b, b_first=False):
        a = [("a", f"a{i}", {"k": i}) for i in range(n_a)]
        b = [("b", f"b{i}", {"k": i}) for i in range(n_b)]
        return observe(b + a if b_first else a + b)

    cycles = [cycle(1, 60), cycle(1, 60), cycle(60, 1), cycle(60, 1, b_first=True), cycle(70, 1), cycle(1, 60)]
    engine = Inference(program)
    used = []
    for percepts in cycles:
        engine.run(percepts)
        used.append(list(engine.plan_of(clause).sequence_used))
    fresh = []
    for percepts in cycles:
        alone = Inference(program)
        alone.run(percepts)
        fresh.append(list(alone.plan_of(clause).sequence_used))
    assert used == fresh
    assert used[0] == used[1] == used[5] != used[2] == used[3] == used[4]
