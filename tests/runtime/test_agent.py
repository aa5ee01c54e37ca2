"""Goals and skills over small scripted environments: the Cruiser logic, resources, persistence."""

import json

import pytest

import icarus
from icarus.lang import Source, parse_source

from .envs import BOX_CONCEPTS, BOX_SKILLS, WANTED_BOX_PROGRAM, ScriptedEnv

CRUISER = """
(create-concepts
  ((ahead ?me ?car) :percepts ((self ?me) (car ?car forward ?f lane 0)) :tests ((> ?f 0)))
  ((clear ?me ?car) :percepts ((self ?me) (car ?car)) :relations ((not (ahead ?me ?car))))
  ((ped-ahead ?me ?p) :percepts ((self ?me) (pedestrian ?p forward ?f)) :tests ((> ?f 0) (< ?f 30)))
  ((yielded ?me ?p) :percepts ((self ?me speed 0) (pedestrian ?p)))
  ((cruising ?me) :percepts ((self ?me speed ?s)) :tests ((>= ?s 20))))
(create-skills
  ((clear ?me ?car) :percepts ((self ?me) (car ?car)) :actions ((*steer 35)))
  ((yielded ?me ?p) :percepts ((self ?me) (pedestrian ?p)) :actions ((*brake 100)))
  ((cruising ?me) :percepts ((self ?me speed ?s)) :actions ((*gas (- 20 ?s)))))
(goals
  ((yielded me ?p) :nominate ((ped-ahead me ?p)) :priority 3)
  ((clear me ?car) :nominate ((ahead me ?car)) :priority 2)
  ((cruising me) :priority 1))
"""
RESOURCES = {"*steer": ("wheel",), "*gas": ("pedals",), "*brake": ("pedals",)}


def me(speed=15):
    return ("self", "me", {"speed": speed})


def test_a_car_ahead_nominates_clear_above_cruising_and_both_act_in_one_cycle_until_retracted():
    def script(cycle):
        lane = 0 if cycle < 2 else 1  # the car changes lane before the third cycle
        return [me(), ("car", "c6120", {"forward": 12.0, "lane": lane})]
    env = ScriptedEnv(script, RESOURCES)
    agent = icarus.Agent(icarus.loads(CRUISER), env)
    first = agent.step()
    assert [(g["goal"], g["priority"], g["status"]) for g in first["goals"]] == [
        ("(clear me c6120)", 2, "nominated"), ("(cruising me)", 1, "nominated")]
    assert env.executed(0) == [("*steer", (35,)), ("*gas", (5,))]
    assert first["actions"] == [{"action": "*steer", "args": [35], "goal": "(clear me c6120)"},
                                {"action": "*gas", "args": [5], "goal": "(cruising me)"}]
    second = agent.step()
    assert [g["status"] for g in second["goals"]] == ["kept", "kept"]
    third = agent.step()
    assert [(g["goal"], g["status"]) for g in third["goals"]] == [("(cruising me)", "kept"),
                                                                  ("(clear me c6120)", "retracted")]
    assert [g.text for g in agent.goals] == ["(cruising me)"]
    assert env.executed(2) == [("*gas", (5,))]
    fourth = agent.step()
    assert [g["goal"] for g in fourth["goals"]] == ["(cruising me)"]


def test_three_pedestrians_give_three_goal_instances_and_brake_blocks_the_lower_goals_gas():
    def script(cycle):
        return [me(), ("pedestrian", "p3", {"forward": 5}), ("pedestrian", "p1", {"forward": 10}),
                ("pedestrian", "p2", {"forward": 20}), ("pedestrian", "p9", {"forward": 50})]
    env = ScriptedEnv(script, RESOURCES)
    agent = icarus.Agent(icarus.loads(CRUISER), env)
    record = agent.step()
    texts = [g["goal"] for g in record["goals"]]
    assert texts == ["(yielded me p1)", "(yielded me p2)", "(yielded me p3)", "(cruising me)"]  # ties by binding order
    # The first pedestrian's brake takes the pedals; the other brakes and the gas must wait.
    assert env.executed(0) == [("*brake", (100,))]
    assert [p["executed"] for p in record["paths"]] == [True, False, False, False]


def test_trace_lines_are_deterministic_json():
    def script(cycle):
        return [me(), ("car", "c1", {"forward": 1 / 3, "lane": 0})]
    lines = []
    for _ in range(2):
        agent = icarus.Agent(icarus.loads(CRUISER), ScriptedEnv(script, RESOURCES), record_beliefs=True)
        lines.append([agent.step().to_json() for _ in range(3)])
    assert lines[0] == lines[1]
    data = json.loads(lines[0][0])
    assert data["type"] == "cycle" and data["cycle"] == 1
    assert {"literal": "(ahead me c1)", "degree": 1.0} in data["beliefs"]


PERSIST = "(create-concepts" + BOX_CONCEPTS + ")" + BOX_SKILLS + "\n(goals ((done ?x) :nominate nil))\n"


def box(**flags):
    return [("box", "b", {"done": flags.get("done", False), "left": flags.get("left", False),
                          "right": flags.get("right", False)})]


def test_persistence_keeps_a_path_that_an_earlier_clause_would_otherwise_replace():
    frames = [box(right=True), box(right=True, left=True), box(left=True), box(left=True)]
    env = ScriptedEnv(lambda c: frames[c], {"*push-left": ("hands",), "*push-right": ("hands",)})
    program = icarus.loads(PERSIST.replace("(goals ((done ?x) :nominate nil))", "(create-goals (done b))"))
    agent = icarus.Agent(program, env)
    agent.step()
    assert env.executed(0) == [("*push-right", ("b",))]
    agent.step()  # left-open now holds too: the first clause would be chosen afresh, but the path is kept
    assert env.executed(1) == [("*push-right", ("b",))]
    agent.step()  # the kept clause has no :requires, so it stays executable though right-open is gone
    assert env.executed(2) == [("*push-right", ("b",))]


REQUIRES = """
(create-concepts
  ((done ?x) :percepts ((box ?x done t)))
  ((left-open ?x) :percepts ((box ?x left t)))
  ((right-open ?x) :percepts ((box ?x right t))))
(create-skills
  ((done ?x) :percepts ((box ?x)) :start ((left-open ?x)) :actions ((*push-left ?x)))
  ((done ?x) :percepts ((box ?x)) :requires ((right-open ?x)) :actions ((*push-right ?x))))
(create-goals (done b))
"""


def test_requires_is_checked_every_cycle_and_a_broken_path_is_replaced():
    frames = [box(right=True), box(right=True, left=True), box(left=True)]
    env = ScriptedEnv(lambda c: frames[c], {"*push-left": ("hands",), "*push-right": ("hands",)})
    agent = icarus.Agent(icarus.loads(REQUIRES), env)
    agent.run(max_cycles=3)
    assert [env.executed(i) for i in range(3)] == [[("*push-right", ("b",))], [("*push-right", ("b",))],
                                                   [("*push-left", ("b",))]]


def test_retraction_and_renomination_reuse_the_retained_record():
    program = icarus.loads(WANTED_BOX_PROGRAM)

    def frame(want, left):
        return [("box", "b", {"want": want, "done": False, "left": left, "right": True})]
    frames = [frame(True, False), frame(False, True), frame(False, True), frame(True, True)]
    env = ScriptedEnv(lambda c: frames[c], {"*push-left": ("hands",), "*push-right": ("hands",)})
    agent = icarus.Agent(program, env)
    statuses = [[(g["goal"], g["status"], g["since"]) for g in agent.step()["goals"]] for _ in range(4)]
    assert statuses == [[("(done b)", "nominated", 1)], [("(done b)", "retracted", 1)], [],
                        [("(done b)", "nominated", 4)]]
    record = agent.goal_history["(done b)"]
    assert (record.first, record.last, record.nominations, record.cycles) == (1, 4, 2, 2)
    # Re-nominated, it resumes its recorded path (push-right) although push-left's start now holds.
    assert env.executed(3) == [("*push-right", ("b",))]


def test_subgoals_skip_satisfied_ones_and_a_path_reports_every_level():
    program = icarus.loads("""
      (create-concepts
        ((a-done) :percepts ((flag ?f a t)))
        ((b-done) :percepts ((flag ?f b t)))
        ((both) :relations ((a-done) (b-done))))
      (create-skills
        ((both) :subgoals ((a-done) (b-done)))
        ((a-done) :actions ((*do a)))
        ((b-done) :actions ((*do b))))
      (create-goals (both))""")
    frames = [[("flag", "f", {"a": False, "b": False})], [("flag", "f", {"a": True, "b": False})],
              [("flag", "f", {"a": True, "b": True})]]
    env = ScriptedEnv(lambda c: frames[c], {"*do": ()})
    agent = icarus.Agent(program, env)
    first = agent.step()
    assert first["paths"][0]["skills"] == ["(both)", "(a-done)"]
    agent.step()
    third = agent.step()
    assert [env.executed(i) for i in range(3)] == [[("*do", ("a",))], [("*do", ("b",))], []]
    assert third["goals"][0]["satisfied"] is True and third["paths"] == []


def test_unbound_action_argument_is_a_clear_runtime_problem():
    program, _ = parse_source(Source("p.icr", """(create-concepts ((go ?x) :percepts ((thing ?x on t))))
(create-skills ((go ?x) :percepts ((thing ?x)) :actions ((*move ?x ?speed))))
(create-goals (go a))"""))
    env = ScriptedEnv(lambda c: [("thing", "a", {"on": False})], {"*move": ()})
    with pytest.raises(icarus.RuntimeProblem, match=r"p.icr:2:58: action `\(\*move \?x \?speed\)` of skill "
                                                    r"`\(go \?x\)` has unbound variable \?speed"):
        icarus.Agent(program, env).step()


def test_query_explain_and_why_not():
    def script(cycle):
        return [me(), ("car", "c1", {"forward": 12.0, "lane": 0})]
    agent = icarus.Agent(icarus.loads(CRUISER), ScriptedEnv(script, RESOURCES))
    agent.step()
    assert agent.query("(ahead ?m ?c)") == [({"?m": "me", "?c": "c1"}, 1.0)]
    assert agent.query("(not (clear me c1))") == [({}, 1.0)]
    why = agent.explain("(ahead me c1)")
    assert why["believed"] and why["derivations"][0]["bindings"]["?f"] == "12.0"
    assert why["goal"] is None  # a belief, not a goal
    goal = agent.explain("(clear me c1)")["goal"]
    assert (goal["base_priority"], goal["degree"], goal["priority"]) == (2, 1.0, 2.0)
    failed = agent.why_not("(cruising me)")["clauses"][0]["failed"]
    assert failed == {"kind": "test", "condition": "(>= ?s 20)"}


def test_an_environment_missing_methods_is_refused_clearly():
    with pytest.raises(TypeError, match="lacks advance"):
        icarus.Agent(icarus.loads(CRUISER), type("E", (), {"percepts": lambda s: [], "actions": lambda s: {},
                                                           "execute": lambda s, n, a: None})())


def test_negated_goals_are_satisfied_when_nothing_matches_and_negated_skill_heads_achieve_them():
    program = icarus.loads("""
      (create-concepts ((on ?x ?y) :percepts ((block ?x on ?y))))
      (create-skills ((not (on ?x ?y)) :percepts ((block ?x on ?y)) :actions ((*lift ?x))))
      (create-goals (not (on a b)))""")
    frames = [[("block", "a", {"on": "b"})], [("block", "a", {"on": "table"})]]
    env = ScriptedEnv(lambda c: frames[c], {"*lift": ("hand",)})
    agent = icarus.Agent(program, env)
    first = agent.step()
    assert first["goals"][0]["goal"] == "(not (on a b))" and first["goals"][0]["satisfied"] is False
    second = agent.step()
    assert second["goals"][0]["satisfied"] is True
    assert [env.executed(0), env.executed(1)] == [[("*lift", ("a",))], []]


def test_an_action_the_environment_does_not_offer_is_a_runtime_problem():
    env = ScriptedEnv(lambda c: [me(), ("car", "c1", {"forward": 3, "lane": 0})], {"*gas": ("pedals",)})
    with pytest.raises(icarus.RuntimeProblem, match=r"offers no action `\*steer`.*it offers \*gas") as caught:
        icarus.Agent(icarus.loads(CRUISER), env).step()
    # .where points at the action in the program: the line and column of "(*steer 35)", found in the text
    before = CRUISER[:CRUISER.index("(*steer 35)")]
    line, col = before.count("\n") + 1, len(before) - before.rfind("\n")
    assert caught.value.where == f"<string>:{line}:{col}"


def test_existential_goal_variables_stay_variables_and_skills_bind_them():
    program = icarus.loads("""
      (create-concepts ((holding ?x) :percepts ((hand ?_h status ?x) (block ?x))))
      (create-skills ((holding ?x) :percepts ((block ?x color red)) :actions ((*grab ?x))))
      (goals ((holding ?any) :nominate nil))""")
    env = ScriptedEnv(lambda c: [("block", "b2", {"color": "red"}), ("block", "b1", {"color": "blue"}),
                                 ("hand", "h", {"status": "empty"})], {"*grab": ("hand",)})
    agent = icarus.Agent(program, env)
    record = agent.step()
    assert record["goals"][0]["goal"] == "(holding ?any)"
    assert env.executed(0) == [("*grab", ("b2",))]


class EventfulEnv(ScriptedEnv):
    def events(self):
        return [{"event": "tick", "n": self.cycle}]

    def snapshot(self):
        return {"cycle": self.cycle, "x": 1 / 3}


def test_events_world_and_percepts_are_copied_into_the_record_on_request():
    env = EventfulEnv(lambda c: [me()], RESOURCES)
    plain = icarus.Agent(icarus.loads(CRUISER), env).step().as_dict()
    assert plain["events"] == [{"event": "tick", "n": 1}]  # what happened in this cycle's advance()
    assert "world" not in plain and "beliefs" not in plain and "percepts" not in plain
    env = EventfulEnv(lambda c: [me()], RESOURCES)
    full = icarus.Agent(icarus.loads(CRUISER), env, record_world=True, record_percepts=True).step()
    data = json.loads(full.to_json())
    assert data["world"] == {"cycle": 1, "x": 0.333333}
    assert data["percepts"] == [{"type": "self", "name": "me", "attrs": {"speed": 15}}]


def test_explain_reports_axes_and_relations_of_a_graded_belief():
    program = icarus.loads("""
      (create-concepts
        ((slow ?c) :percepts ((car ?c speed ?s)) :tests ((<= ?s 10)) :pivot (?s) :tolerance 3)
        ((stuck ?c) :percepts ((car ?c)) :relations ((slow ?c) (not (moving ?c))))
        ((moving ?c) :percepts ((car ?c speed ?s)) :tests ((> ?s 20))))""")
    env = ScriptedEnv(lambda c: [("car", "k", {"speed": 11.5})], {})
    agent = icarus.Agent(program, env)
    agent.step()
    d = agent.explain("(stuck k)")["derivations"][0]
    assert d["axes"] == [{"axis": "(slow ?c)", "degree": pytest.approx(0.5)}]  # 1 - 1.5/3
    assert d["relations"] == [{"condition": "(slow k)", "degree": pytest.approx(0.5)},
                              {"condition": "(not (moving k))", "matches": [], "degree": 1.0}]
    assert d["degree"] == pytest.approx(0.5) and d["kept"] is True
    slow = agent.explain("(slow k)")["derivations"][0]
    assert slow["axes"] == [{"axis": "(<= ?s 10)", "degree": pytest.approx(0.5)}]
    assert slow["percepts"] == [{"type": "car", "name": "k", "attrs": {"speed": 11.5}}]
    assert agent.why_not("(moving k)")["clauses"][0]["failed"] == {"kind": "test", "condition": "(> ?s 20)"}


def test_one_goal_per_literal_keeps_the_highest_priority_and_ties_follow_program_order():
    program = icarus.loads("""
      (create-concepts ((seen ?x) :percepts ((thing ?x))) ((got ?x) :percepts ((thing ?x got t))))
      (goals ((got ?x) :nominate ((seen ?x)) :priority 1)
             ((got b) :priority 3)
             ((got ?y) :nominate ((seen ?y)) :priority 3)
             ((seen a) :priority 1))""")
    env = ScriptedEnv(lambda c: [("thing", "b", {"got": False}), ("thing", "a", {"got": False})], {})
    agent = icarus.Agent(program, env)
    agent.step()
    # (got b) is nominated by three definitions: one goal, priority 3, from the first definition giving 3.
    assert [(g.text, g.priority, g.source) for g in agent.goals] == [
        ("(got b)", 3, 1), ("(got a)", 3, 2), ("(seen a)", 1, 3)]
    assert agent.goals[2].satisfied is True


def test_a_path_never_holds_the_same_instantiated_goal_twice():
    program = icarus.loads("""
      (create-concepts ((ready ?x) :percepts ((thing ?x ready t))) ((set ?x) :percepts ((thing ?x set t))))
      (create-skills ((ready ?x) :percepts ((thing ?x)) :subgoals ((set ?x) (ready ?x)))
                     ((set ?x) :percepts ((thing ?x)) :subgoals ((ready ?x))))
      (create-goals (ready a))""")
    env = ScriptedEnv(lambda c: [("thing", "a", {"ready": False, "set": False})], {})
    record = icarus.Agent(program, env).step()
    assert record["paths"] == [] and record["actions"] == []  # (ready a) -> (set a) -> (ready a) is refused
    assert record["impasses"] == ["(ready a)"]


def test_load_checks_a_program_against_the_environments_vocabulary(tmp_path):
    # an environment whose vocabulary() offers percept `block` with attribute `on`, and action *lift/1
    class Offered(ScriptedEnv):
        def vocabulary(self):
            return {"percepts": {"block": ["on"]}, "actions": {"*lift": 1}}

    env = Offered(lambda c: [], {"*lift": ("hand",)})
    good = "(create-concepts ((on ?x ?y) :percepts ((block ?x on ?y))))\n(create-skills ((on ?x ?y) :percepts ((block ?x)) :actions ((*lift ?x))))\n(create-goals (on a b))\n"
    bad = good.replace("*lift ?x", "*lfit ?x")
    assert icarus.loads(good, environment=env).skills
    with pytest.raises(icarus.ProgramError) as caught:
        icarus.loads(bad, environment=env)
    assert [d.code for d in caught.value.diagnostics if d.is_error] == ["E0312"]
    icarus.loads(bad)                                  # without the environment nothing knows *lfit is wrong
    path = tmp_path / "bad.icr"
    path.write_text(bad)
    with pytest.raises(icarus.ProgramError):
        icarus.load(path, environment=env)
