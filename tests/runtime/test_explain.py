"""Explanations: goals found up to variable renaming, percept patterns, the values a failed test saw."""

import pytest

import icarus

from .envs import ScriptedEnv

PROGRAM = """
  (create-concepts
    ((slow ?c) :percepts ((car ?c speed ?s colour ?k)) :tests ((<= ?s 10)) :pivot (?s) :tolerance 4 :threshold 0.5)
    ((red ?c) :percepts ((car ?c colour ?k)) :tests ((equal ?k red)))
    ((pair ?a ?b) :percepts ((car ?a) (car ?b))))
  (create-goals ((red ?x) :priority 1) ((pair ?p ?p) :priority 2) ((pair ?p ?q) :priority 3))"""
CARS = [("car", "k", {"speed": 13, "colour": "blue"}), ("car", "j", {"speed": 14, "colour": "green"})]


@pytest.fixture
def agent():
    agent = icarus.Agent(icarus.loads(PROGRAM), ScriptedEnv(lambda c: CARS, {}))
    agent.step()
    return agent


def test_a_goal_is_found_whatever_its_variables_are_called(agent):
    assert agent.explain("(red ?x)")["goal"]["goal"] == "(red ?x)"
    assert agent.explain("(red ?anything)")["goal"]["goal"] == "(red ?x)"
    assert agent.explain("(red k)")["goal"] is None                  # a constant is not a variable
    # the repetition pattern must match too: (pair ?p ?p) and (pair ?p ?q) are different goals
    assert agent.explain("(pair ?u ?u)")["goal"]["base_priority"] == 2
    assert agent.explain("(pair ?u ?v)")["goal"]["base_priority"] == 3


def test_derivations_name_the_percept_patterns_and_their_attributes(agent):
    d = agent.explain("(slow k)")["derivations"][0]
    assert d["patterns"] == [{"pattern": "(car ?c speed ?s colour ?k)", "attrs": ["speed", "colour"]}]
    same = agent.explain("(pair k j)")["derivations"][0]
    assert [p["attrs"] for p in same["patterns"]] == [[], []] and len(same["percepts"]) == 2


def test_why_not_shows_the_values_a_failed_test_saw(agent):
    clause = agent.why_not("(red ?c)")["clauses"][0]
    # (equal ?k red) is the lookup key of the only pattern, so the lookup is what failed
    assert clause["failed"] == {"kind": "percept", "condition": "(car ?c colour ?k)", "keys": ["colour=red"],
                                "tests": ["(equal ?k red)"]}
    assert clause["plan"] == ["lookup (car ?c colour ?k) by colour=red"]
    assert sorted(clause["saw"], key=str) == [{"?k": "blue"}, {"?k": "green"}]
    only_k = agent.why_not("(red k)")["clauses"][0]                  # the head's constant narrows them
    assert only_k["saw"] == [{"?k": "blue"}]


def test_why_not_of_a_graded_belief_gives_degree_value_bound_and_distance(agent):
    clause = agent.why_not("(slow k)")["clauses"][0]
    # speed 13 against (<= ?s 10) with tolerance 4: 1 - (13 - 10) / 4 = 0.25, not above 0.5
    assert clause["degree"] == pytest.approx(0.25)
    assert clause["axes"] == [{"axis": "(<= ?s 10)", "degree": pytest.approx(0.25), "value": 13, "bound": 10,
                               "op": "<=", "off_by": 3, "tolerance": 4}]


def test_explain_and_why_not_show_a_range_as_one_axis_of_its_pivot():
    text = """(create-concepts
      ((at-turning-speed ?s) :percepts ((self ?s speed ?v)) :tests ((>= ?v 3) (<= ?v 5)) :pivot (?v) :tolerance 2))"""
    fast = icarus.Agent(icarus.loads(text), ScriptedEnv(lambda c: [("self", "me", {"speed": 6})], {}))
    fast.step()
    d = fast.explain("(at-turning-speed me)")["derivations"][0]
    # speed 6: (>= ?v 3) 1, (<= ?v 5) 1 - 1/2 = 0.5; one axis, min = 0.5, and l2 of it 0.5
    assert len(d["axes"]) == 1
    axis = d["axes"][0]
    assert axis["pivot"] == "?v" and axis["degree"] == pytest.approx(0.5) and axis["combined"] == "min"
    assert [(p["axis"], p["degree"]) for p in axis["parts"]] == [("(>= ?v 3)", 1.0), ("(<= ?v 5)", 0.5)]
    assert d["degree"] == pytest.approx(0.5)
    cruising = icarus.Agent(icarus.loads(text), ScriptedEnv(lambda c: [("self", "me", {"speed": 11.5})], {}))
    cruising.step()
    clause = cruising.why_not("(at-turning-speed me)")["clauses"][0]
    # speed 11.5: (<= ?v 5) 1 - 6.5/2 -> 0, so the axis and the degree are 0, not above 0
    assert clause["degree"] == 0.0 and len(clause["axes"]) == 1
    parts = clause["axes"][0]["parts"]
    assert parts[1]["value"] == 11.5 and parts[1]["bound"] == 5 and parts[1]["off_by"] == pytest.approx(6.5)
    from icarus.inspect.present import why_not_text
    assert "off by 6.5" in why_not_text(cruising.why_not("(at-turning-speed me)"))


# A goal at an impasse (issue 14): which skill clauses were tried for it and what failed for each.
IMPASSE = """
(create-concepts
  ((on ?f) :percepts ((flag ?f on t)))
  ((lit ?f) :percepts ((flag ?f lamp t)))
  ((thing ?t) :percepts ((thing ?t))))
(create-skills
  ((on ?f) :percepts ((flag ?f)) :start ((thing ?f)) :actions ((*set ?f)))
  ((on c) :subgoals ((on a) (on b)))
  ((on a) :requires ((on d)) :actions ((*set a)))
  ((on a) :subgoals ((lit a)))
  ((on a) :subgoals ((on c)))
  ((on d) :percepts ((flag d lamp ?l)) :tests ((equal ?l t)) :actions ((*set d))))
(create-goals ((on c) :priority 2) ((on d) :priority 1))"""
FLAGS = [("flag", f, {"on": None, "lamp": None}) for f in "abcd"] + [("thing", "x", {})]


def test_a_goal_at_an_impasse_lists_each_clause_tried_and_what_failed():
    from icarus.inspect.present import explanation_text
    agent = icarus.Agent(icarus.loads(IMPASSE, "impasse.icr"), ScriptedEnv(lambda c: FLAGS, {"*set": ("hand",)}))
    agent.step()
    assert agent.last_record.impasses == ["(on c)", "(on d)"]
    lines = explanation_text(agent.explain("(on c)")).splitlines()
    # worked by hand: clause 1 (line 7) needs c to be a thing; clause 2 (line 8) works on its first
    # unsatisfied subgoal (on a), for which clause 1 needs a thing, clause 3 needs (on d) every
    # cycle, clause 4's subgoal (lit a) has no skill, and clause 5's subgoal (on c) is the goal itself
    assert lines[4:] == [
        "  at an impasse (cycle 1): no skill clause or operator gives it an executable path",
        "    skill clause at impasse.icr:7:3: (on ?f)",
        "      bindings ?f = c",
        "      first failed start condition (thing c)",
        "    skill clause at impasse.icr:8:3: (on c)",
        "      first unsatisfied subgoal (on a)",
        "        skill clause at impasse.icr:7:3: (on ?f)",
        "          bindings ?f = a",
        "          first failed start condition (thing a)",
        "        skill clause at impasse.icr:8:3: (on c): its head does not match (on a)",
        "        skill clause at impasse.icr:9:3: (on a)",
        "          first failed requires condition (on d)",
        "        skill clause at impasse.icr:10:3: (on a)",
        "          first unsatisfied subgoal (lit a)",
        "            no skill clause has the head (lit a)",
        "        skill clause at impasse.icr:11:3: (on a)",
        "          first unsatisfied subgoal (on c): this subgoal is already on the path (a path never holds a goal twice)",
        "        skill clause at impasse.icr:12:3: (on d): its head does not match (on a)",
        "    skill clause at impasse.icr:9:3: (on a): its head does not match (on c)",
        "    skill clause at impasse.icr:10:3: (on a): its head does not match (on c)",
        "    skill clause at impasse.icr:11:3: (on a): its head does not match (on c)",
        "    skill clause at impasse.icr:12:3: (on d): its head does not match (on c)",
        "  the problem solver is off (--solve would pose it as a problem)",
    ]
    # (on d): clause 1 needs a thing; clause 6 matches its percept but its lamp is nil: the test fails
    tried = agent.explain("(on d)")["goal"]["impasse"]["clauses"]
    assert [c.get("failed") for c in tried if "failed" in c and c["failed"]["kind"] != "head"] == [
        {"kind": "start", "condition": "(thing d)"}, {"kind": "test", "condition": "(equal ?l t)"}]


def test_a_goal_with_a_path_or_the_solver_on_it_says_so():
    lit = [("flag", f, {"on": None, "lamp": "t" if f == "d" else None}) for f in "abcd"] + [("thing", "x", {})]
    agent = icarus.Agent(icarus.loads(IMPASSE, "impasse.icr"), ScriptedEnv(lambda c: lit, {"*set": ("hand",)}),
                         solve=True)
    agent.step()
    assert agent.last_record.impasses == ["(on c)"]                       # (on d) has its path now
    assert "impasse" not in agent.explain("(on d)")["goal"]
    # the solver took the first impasse as its problem
    assert agent.explain("(on c)")["goal"]["impasse"]["solver"] == "the problem solver is working on it (:stack shows how)"


def test_an_operator_that_could_achieve_a_goal_at_an_impasse_says_which_condition_fails():
    from icarus.inspect.present import explanation_text
    program = icarus.loads("""
      (create-concepts ((on ?f) :percepts ((flag ?f on t))) ((thing ?t) :percepts ((thing ?t))))
      (create-skills ((turn-on ?f) :percepts ((flag ?f)) :conditions ((thing ?f)) :effects ((on ?f))
                      :action (*set ?f)))
      (create-goals ((on a) :priority 1))""", "ops.icr")
    world = ScriptedEnv(lambda c: [("flag", "a", {"on": None}), ("thing", "x", {})], {"*set": ("hand",)})
    agent = icarus.Agent(program, world)
    agent.step()
    # turn-on achieves (on a) by its effect, but a is no thing (only x is)
    assert explanation_text(agent.explain("(on a)")).splitlines()[5:8] == [
        "    operator at ops.icr:3:22: (turn-on ?f)",             # 6 spaces, "(create-skills ", then the clause
        "      bindings ?f = a",
        "      first failed condition (thing a)",
    ]
