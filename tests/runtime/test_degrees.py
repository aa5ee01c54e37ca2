"""Continuous matching: curves, tolerance, combiners, thresholds, propagation (docs/language.md, "Continuous matching").

Every expected value is computed by hand in the comment beside it.
"""

import math

import pytest

import icarus
from icarus.runtime.degrees import COMBINERS, curve


def degree_of(text, percepts, literal, **options):
    got = {b.literal: b.degree for b in icarus.infer(icarus.loads(text), percepts, **options)}
    return got.get(literal)


def one(op, x, c, tolerance=None, pivot_right=False):
    test = f"({op} {c} ?x)" if pivot_right else f"({op} ?x {c})"
    tol = f":tolerance {tolerance}" if tolerance is not None else ""
    text = f"(create-concepts ((g ?o) :percepts ((v ?o x ?x)) :tests ({test}) :pivot (?x) {tol}))"
    return degree_of(text, [("v", "o", {"x": x})], ("g", "o"))


@pytest.mark.parametrize("op,x,c,w,expected", [
    ("<=", 3, 5, 2, 1.0),       # x <= c
    ("<=", 6, 5, 2, 0.5),       # 1 - (6-5)/2
    ("<", 6.5, 5, 2, 0.25),     # strict grades alike: 1 - 1.5/2
    ("<=", 9, 5, 2, None),      # 1 - 4/2 < 0 -> 0: the only axis is 0, not above the threshold 0
    (">=", 7, 5, 2, 1.0),
    (">=", 4, 5, 2, 0.5),       # 1 - (5-4)/2
    (">", 4.5, 5, 4, 0.875),    # 1 - 0.5/4
    ("=", 5, 5, 2, 1.0),
    ("=", 6, 5, 4, 0.75),       # bell: 1 - |6-5|/4
    ("=", 3, 5, 4, 0.5),        # 1 - |3-5|/4
])
def test_curves_through_programs(op, x, c, w, expected):
    got = one(op, x, c, w)
    assert got == (pytest.approx(expected) if expected is not None else None)


def test_pivot_on_the_right_hand_side_mirrors_the_comparison():
    # (<= 5 ?x) is (>= ?x 5): x = 4 with w = 2 gives 1 - 1/2
    assert one("<=", 4, 5, 2, pivot_right=True) == pytest.approx(0.5)
    assert one("<=", 6, 5, 2, pivot_right=True) == pytest.approx(1.0)


def test_curve_function_directly():
    assert curve("<", 11, 10, 4) == pytest.approx(0.75)
    assert curve(">", 9, 10, 4) == pytest.approx(0.75)
    assert curve("=", 12, 10, 4) == pytest.approx(0.5)
    assert curve("=", 20, 10, 4) == 0.0


def test_program_wide_tolerance_and_per_concept_override_and_agent_override():
    text = """(options :tolerance 4)
      (create-concepts ((wide ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 10)) :pivot (?x))
                       ((narrow ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 10)) :pivot (?x) :tolerance 2))"""
    ps = [("v", "o", {"x": 11})]
    assert degree_of(text, ps, ("wide", "o")) == pytest.approx(0.75)    # 1 - 1/4
    assert degree_of(text, ps, ("narrow", "o")) == pytest.approx(0.5)   # 1 - 1/2
    assert degree_of(text, ps, ("wide", "o"), tolerance=10) == pytest.approx(0.9)  # 1 - 1/10
    assert degree_of(text, ps, ("narrow", "o"), tolerance=10) == pytest.approx(0.5)  # the concept's own wins


TWO_AXES = """{options}
(create-concepts ((g ?o) :percepts ((v ?o x ?x y ?y)) :tests ((<= ?x 10) (= ?y 0)) :pivot (?x ?y) :tolerance 10))"""
# x = 14 -> 1 - 4/10 = 0.6 ; y = 2 -> 1 - 2/10 = 0.8
AXES_PERCEPTS = [("v", "o", {"x": 14, "y": 2})]


@pytest.mark.parametrize("name,expected", [
    ("l2", math.sqrt((0.6 ** 2 + 0.8 ** 2) / 2)),  # sqrt(0.5) = 0.70711
    ("mean", 0.7),
    ("min", 0.6),
    ("product", 0.48),
])
def test_combiners_as_program_option_and_agent_option(name, expected):
    as_option = TWO_AXES.format(options=f"(options :combiner {name})")
    assert degree_of(as_option, AXES_PERCEPTS, ("g", "o")) == pytest.approx(expected)
    plain = TWO_AXES.format(options="")
    assert degree_of(plain, AXES_PERCEPTS, ("g", "o"), combiner=name) == pytest.approx(expected)


def test_combiner_functions_with_no_axes_give_one():
    for fn in COMBINERS.values():
        assert fn([]) == 1.0
    assert COMBINERS["l2"]([0.3, 0.4]) == pytest.approx(math.sqrt(0.125))


def test_crisp_components_are_gates_not_axes():
    # (near) has one graded axis 0.5; the crisp test and crisp relation add no dimension.
    text = """(create-concepts
      ((car-ok ?c) :percepts ((car ?c ok t)))
      ((near ?c) :percepts ((car ?c d ?d lane ?l)) :relations ((car-ok ?c)) :tests ((= ?l 0) (<= ?d 5)) :pivot (?d) :tolerance 10))"""
    ps = [("car", "c1", {"d": 10, "lane": 0, "ok": True}), ("car", "c2", {"d": 1, "lane": 1, "ok": True}),
          ("car", "c3", {"d": 1, "lane": 0, "ok": False})]
    got = {b.literal: b.degree for b in icarus.infer(icarus.loads(text), ps)}
    assert got[("near", "c1")] == pytest.approx(0.5)  # 1 - 5/10
    assert ("near", "c2") not in got and ("near", "c3") not in got


def test_degrees_propagate_up_and_negations_of_continuous_concepts_are_axes():
    text = """(create-concepts
      ((hot ?r) :percepts ((room ?r t ?t)) :tests ((>= ?t 30)) :pivot (?t) :tolerance 10)
      ((uncomfortable ?r) :relations ((hot ?r)))
      ((pleasant ?r) :percepts ((room ?r)) :relations ((not (hot ?r))))
      ((both ?r) :percepts ((room ?r t ?t)) :relations ((hot ?r)) :tests ((>= ?t 30)) :pivot (?t) :tolerance 20))"""
    got = {b.literal: b.degree for b in icarus.infer(icarus.loads(text), [("room", "r", {"t": 26})])}
    assert got[("hot", "r")] == pytest.approx(0.6)            # 1 - 4/10
    assert got[("uncomfortable", "r")] == pytest.approx(0.6)  # one axis, the belief's degree
    assert got[("pleasant", "r")] == pytest.approx(0.4)       # 1 - 0.6
    assert got[("both", "r")] == pytest.approx(math.sqrt((0.6 ** 2 + 0.8 ** 2) / 2))  # axes 0.6 and 1 - 4/20


def test_threshold_per_concept_and_program_wide():
    text = """{options}(create-concepts
      ((g ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 0)) :pivot (?x) :tolerance 10)
      ((h ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 0)) :pivot (?x) :tolerance 10 :threshold 0.5))"""
    ps = [("v", "o", {"x": 6})]  # degree 1 - 6/10 = 0.4
    assert degree_of(text.format(options=""), ps, ("g", "o")) == pytest.approx(0.4)
    assert degree_of(text.format(options=""), ps, ("h", "o")) is None
    assert degree_of(text.format(options="(options :threshold 0.4)"), ps, ("g", "o")) is None  # kept only when > threshold


def test_an_instance_derived_several_ways_keeps_its_highest_degree():
    text = """(create-concepts
      ((g ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 0)) :pivot (?x) :tolerance 10)
      ((g ?o) :percepts ((v ?o x ?x)) :tests ((= ?x 5)) :pivot (?x) :tolerance 10))"""
    assert degree_of(text, [("v", "o", {"x": 4})], ("g", "o")) == pytest.approx(0.9)  # max(0.6, 0.9)


AMBULANCE = """
(options :tolerance 10)
(create-concepts
  ((emergency ?self) :percepts ((self ?self status ?status level ?level))
    :tests ((equal ?status 'emergency) (= ?level 10)) :pivot (?level))
  ((not-emergency ?self) :percepts ((self ?self)) :relations ((not (emergency ?self))))
  ((signal-ahead ?self ?signal) :percepts ((self ?self) (signal ?signal color red)))
  ((cruising ?self) :percepts ((self ?self speed ?s)) :tests ((>= ?s 100)))
  ((okay-to-go ?self ?signal) :percepts ((self ?self) (signal ?signal color green))))
(goals
  ((okay-to-go me ?signal) :nominate ((signal-ahead me ?signal) (not-emergency me)) :priority 2)
  ((cruising me) :priority 1))
"""


class StillEnv:
    def __init__(self, percepts):
        self._percepts = percepts

    def percepts(self):
        return self._percepts

    def actions(self):
        return {}

    def execute(self, name, args):
        raise AssertionError("no skills, no actions")

    def advance(self):
        pass


@pytest.mark.parametrize("level,emergency,calm,priority,order", [
    (8, 0.8, 0.2, 0.4, ["(cruising me)", "(okay-to-go me s1)"]),   # runs the red light
    (3, 0.3, 0.7, 1.4, ["(okay-to-go me s1)", "(cruising me)"]),   # stops again
])
def test_ambulance_numbers_from_the_paper(level, emergency, calm, priority, order):
    percepts = [("self", "me", {"status": "emergency", "level": level, "speed": 10}),
                ("signal", "s1", {"color": "red"})]
    agent = icarus.Agent(icarus.loads(AMBULANCE), StillEnv(percepts))
    agent.step()
    got = {b.literal: b.degree for b in agent.beliefs}
    assert got[("emergency", "me")] == pytest.approx(emergency)
    assert got[("not-emergency", "me")] == pytest.approx(calm)
    goals = {g.text: g for g in agent.goals}
    assert goals["(okay-to-go me s1)"].priority == pytest.approx(priority)
    assert goals["(okay-to-go me s1)"].degree == pytest.approx(calm)
    assert [g.text for g in agent.goals] == order


TURNING = """(create-concepts
  ((at-turning-speed ?s) :percepts ((self ?s speed ?v)) :tests ((>= ?v 3) (<= ?v 5)) :pivot (?v) :tolerance 2))"""


@pytest.mark.parametrize("speed,expected", [
    (4, 1.0),      # inside [3, 5]: both tests 1, one axis min(1, 1) = 1
    (6, 0.5),      # (<= ?v 5): 1 - (6 - 5)/2 = 0.5; (>= ?v 3): 1; one axis min = 0.5, l2 of one axis = 0.5
    (2.5, 0.75),   # (>= ?v 3): 1 - 0.5/2 = 0.75; (<= ?v 5): 1; min = 0.75
    (11.5, None),  # (<= ?v 5): 1 - 6.5/2 < 0 -> 0; min = 0: not believed (two axes would give sqrt(1/2) = 0.707)
])
def test_a_range_on_one_pivot_variable_is_one_axis(speed, expected):
    got = degree_of(TURNING, [("self", "me", {"speed": speed})], ("at-turning-speed", "me"))
    assert got == (pytest.approx(expected) if expected is not None else None)


@pytest.mark.parametrize("name", ["l2", "mean", "min", "product"])
def test_one_pivot_variable_is_one_axis_under_every_combiner(name):
    # speed 6: the one axis is min(1, 0.5) = 0.5, and every combiner of the single axis 0.5 is 0.5
    got = degree_of(TURNING, [("self", "me", {"speed": 6})], ("at-turning-speed", "me"), combiner=name)
    assert got == pytest.approx(0.5)


def test_two_pivot_variables_stay_two_axes():
    # (= ?x 0) at x = 5, w = 10: 0.5; (= ?y 0) at y = 0: 1; l2 = sqrt((0.25 + 1)/2) = sqrt(0.625) = 0.7906
    text = """(create-concepts ((origin ?o) :percepts ((p ?o x ?x y ?y)) :tests ((= ?x 0) (= ?y 0))
                                :pivot (?x ?y) :tolerance 10))"""
    got = degree_of(text, [("p", "o", {"x": 5, "y": 0})], ("origin", "o"))
    assert got == pytest.approx(math.sqrt(0.625))
    assert got == pytest.approx(0.790569, abs=1e-6)


def test_a_range_and_a_second_pivot_variable_make_two_axes():
    # ?x in [0, 10] at x = 12, w = 4: min(1, 1 - 2/4) = 0.5 (one axis); (= ?y 0) at y = 1: 1 - 1/4 = 0.75;
    # l2 = sqrt((0.25 + 0.5625)/2) = sqrt(0.40625) = 0.6374; with per-test axes it would be
    # sqrt((1 + 0.25 + 0.5625)/3) = 0.777
    text = """(create-concepts ((box ?o) :percepts ((p ?o x ?x y ?y)) :tests ((>= ?x 0) (= ?y 0) (<= ?x 10))
                                :pivot (?x ?y) :tolerance 4))"""
    got = degree_of(text, [("p", "o", {"x": 12, "y": 1})], ("box", "o"))
    assert got == pytest.approx(math.sqrt(0.40625))


def test_a_test_on_two_pivot_variables_is_its_own_axis():
    # (<= (+ ?x ?y) 10) mentions both pivots: its own axis, 1 - (12 - 10)/4 = 0.5; (>= ?x 0) at x = 5: 1;
    # (<= ?x 4) at x = 5: 1 - 1/4 = 0.75; the ?x axis is min(1, 0.75) = 0.75;
    # l2(0.75, 0.5) = sqrt((0.5625 + 0.25)/2) = sqrt(0.40625)
    text = """(create-concepts ((g ?o) :percepts ((p ?o x ?x y ?y)) :tests ((>= ?x 0) (<= (+ ?x ?y) 10) (<= ?x 4))
                                :pivot (?x ?y) :tolerance 4))"""
    got = degree_of(text, [("p", "o", {"x": 5, "y": 7})], ("g", "o"))
    assert got == pytest.approx(math.sqrt(0.40625))
