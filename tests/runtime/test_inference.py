"""Inference: matching rules, stratified negation, recursion, values (docs/language.md, "What a program means")."""

import pytest

import icarus
from icarus.lang import Source, parse_source


def beliefs(text, percepts, **options):
    return {b.literal: b.degree for b in icarus.infer(icarus.loads(text), percepts, **options)}


BLOCKS = """
(create-concepts
 ((on ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))
   :tests ((= ?x1 ?x2) (= ?y1 (+ ?y2 ?h))))
 ((ontable ?x) :percepts ((block ?x ypos 0)))
 ((clear ?x) :percepts ((block ?x)) :relations ((not (on ?y ?x))))
 ((above ?x ?y) :relations ((on ?x ?y)))
 ((above ?x ?z) :relations ((on ?x ?y) (above ?y ?z))))
"""


def tower(*names, x=0):
    return [("block", n, {"xpos": x, "ypos": i, "height": 1}) for i, n in enumerate(names)]


def test_blocks_hierarchy_with_negation_and_recursion():
    got = beliefs(BLOCKS, tower("a", "b", "c") + tower("d", x=5))
    assert set(got) == {("on", "b", "a"), ("on", "c", "b"), ("ontable", "a"), ("ontable", "d"), ("clear", "c"),
                        ("clear", "d"), ("above", "b", "a"), ("above", "c", "b"), ("above", "c", "a")}
    assert set(got.values()) == {1.0}


def test_recursion_on_a_long_tower_gives_every_pair():
    names = [f"b{i}" for i in range(12)]
    got = beliefs(BLOCKS, tower(*names))
    above = {k for k in got if k[0] == "above"}
    assert len(above) == 12 * 11 // 2
    assert ("above", "b11", "b0") in above and ("above", "b0", "b11") not in above


def test_disjunctive_clauses_union():
    text = """(create-concepts ((small ?x) :percepts ((thing ?x size 1)))
                               ((small ?x) :percepts ((thing ?x size 2))))"""
    got = beliefs(text, [("thing", "a", {"size": 1}), ("thing", "b", {"size": 2}), ("thing", "c", {"size": 3})])
    assert set(got) == {("small", "a"), ("small", "b")}


def test_negation_is_stratified_whatever_the_order_in_the_file():
    text = """(create-concepts
      ((lonely ?x) :percepts ((person ?x)) :relations ((not (friend ?x ?y))))
      ((friend ?x ?y) :percepts ((person ?x likes ?y))))"""
    got = beliefs(text, [("person", "bob", {"likes": "ann"}), ("person", "ann", {"likes": None})])
    assert ("lonely", "bob") not in got
    assert ("friend", "ann", None) in got  # likes nil is present, it binds nil
    assert ("lonely", "ann") not in got


def test_a_variable_only_inside_not_is_existential_and_may_equal_another():
    text = """(create-concepts ((unliked ?x ?y) :percepts ((person ?x) (person ?y)) :relations ((not (likes ?z ?x))))
                               ((likes ?a ?b) :percepts ((person ?a likes ?b))))"""
    got = beliefs(text, [("person", "bob", {"likes": "ann"}), ("person", "ann", {"likes": "nobody"})])
    assert ("unliked", "ann", "bob") not in got  # bob likes ann
    assert ("unliked", "bob", "ann") in got  # nobody likes bob


def test_two_patterns_never_match_the_same_percept():
    text = "(create-concepts ((two-pegs ?a ?b) :percepts ((peg ?a) (peg ?b))))"
    got = beliefs(text, [("peg", "p1", {}), ("peg", "p2", {})])
    assert set(got) == {("two-pegs", "p1", "p2"), ("two-pegs", "p2", "p1")}


def test_missing_attribute_fails_but_none_is_present():
    text = """(create-concepts ((empty ?c) :percepts ((column ?c bottom ?b)) :tests ((null ?b))))"""
    got = beliefs(text, [("column", "c1", {"bottom": None}), ("column", "c2", {}), ("column", "c3", {"bottom": 4})])
    assert set(got) == {("empty", "c1")}


def test_symbols_match_environment_strings_ignoring_case_and_booleans_are_t_and_nil():
    text = """(create-concepts ((red ?x) :percepts ((light ?x color red on t)))
                               ((off ?x) :percepts ((light ?x on nil)))
                               ((named ?x) :percepts ((light ?x label "Main"))))"""
    got = beliefs(text, [("light", "L1", {"color": "RED", "on": True, "label": "Main"}),
                         ("light", "l2", {"color": "red", "on": False, "label": "main"})])
    assert set(got) == {("red", "l1"), ("off", "l2"), ("named", "l1")}


def test_true_is_not_the_number_one():
    text = "(create-concepts ((one ?x) :percepts ((v ?x n 1))))"
    got = beliefs(text, [("v", "a", {"n": True}), ("v", "b", {"n": 1}), ("v", "c", {"n": 1.0})])
    assert set(got) == {("one", "b"), ("one", "c")}


def test_failing_evaluation_makes_the_test_fail_not_crash():
    text = """(create-concepts ((ratio ?x) :percepts ((v ?x a ?a b ?b)) :tests ((> (/ ?a ?b) 1)))
                               ((root ?x) :percepts ((v ?x a ?a)) :tests ((> (sqrt ?a) 1))))"""
    got = beliefs(text, [("v", "zero", {"a": 5, "b": 0}), ("v", "sym", {"a": "big", "b": 1}),
                         ("v", "neg", {"a": -4, "b": -1}), ("v", "ok", {"a": 4, "b": 1})])
    # zero: 5/0 fails, sqrt 5 > 1 holds; sym: a symbol is no number; neg: 4 > 1 but sqrt -4 fails
    assert set(got) == {("ratio", "ok"), ("ratio", "neg"), ("root", "ok"), ("root", "zero")}


def test_constants_in_heads_and_relations():
    text = """(create-concepts ((status ?x ok) :percepts ((v ?x good t)))
                               ((fine ?x) :relations ((status ?x ok))))"""
    got = beliefs(text, [("v", "a", {"good": True}), ("v", "b", {"good": False})])
    assert set(got) == {("status", "a", "ok"), ("fine", "a")}


def test_repeated_variable_in_one_pattern_and_self_percept_without_name():
    text = """(create-concepts ((square ?x) :percepts ((rect ?x w ?s h ?s)))
                               ((moving) :percepts ((self ?me speed ?v)) :tests ((> ?v 0))))"""
    got = beliefs(text, [("rect", "r1", {"w": 2, "h": 2}), ("rect", "r2", {"w": 2, "h": 3}), ("self", "me", {"speed": 3})])
    assert set(got) == {("square", "r1"), ("moving",)}


def test_unbound_head_variable_is_a_runtime_problem_not_a_key_error():
    # The analyzer rejects this program; the runtime must still fail clearly on an unchecked one.
    program, _ = parse_source(Source("bad.icr", "(create-concepts ((bad ?x ?y) :percepts ((v ?x))))"))
    with pytest.raises(icarus.RuntimeProblem, match=r"bad.icr:1:19: concept `\(bad \?x \?y\)` has a head variable"):
        icarus.infer(program, [("v", "a", {})])


def test_percept_objects_and_numpy_values_are_accepted():
    np = pytest.importorskip("numpy")
    text = "(create-concepts ((fast ?x) :percepts ((car ?x speed ?s)) :tests ((> ?s 10))))"
    got = beliefs(text, [icarus.Percept("car", "c1", {"speed": np.float64(12.5)}), ("car", "c2", {"speed": np.int64(3)})])
    assert set(got) == {("fast", "c1")}


def test_attribute_names_and_types_from_the_environment_are_case_insensitive():
    text = "(create-concepts ((red ?x) :percepts ((light ?x color red))))"
    got = beliefs(text, [("Light", "L1", {"Color": "RED"}), ("light", "l2", {"color": "Red"}), ("light", "l3", {"colour": "red"})])
    assert set(got) == {("red", "l1"), ("red", "l2")}
