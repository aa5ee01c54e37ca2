"""Property tests: inference is deterministic and independent of percept order; crisp means degree 1."""

import random

from hypothesis import given, settings
from hypothesis import strategies as st

import icarus

PROGRAM = icarus.loads("""
(create-concepts
  ((on ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))
              :tests ((= ?x1 ?x2) (= ?y1 (+ ?y2 ?h))))
  ((clear ?x) :percepts ((block ?x)) :relations ((not (on ?y ?x))))
  ((above ?x ?y) :relations ((on ?x ?y)))
  ((above ?x ?z) :relations ((on ?x ?y) (above ?y ?z)))
  ((same-column ?x ?y) :percepts ((block ?x xpos ?c) (block ?y xpos ?c)))
  ((tall ?x) :percepts ((block ?x ypos ?y)) :tests ((>= ?y 2)))
  ((lonely ?x) :percepts ((block ?x)) :relations ((not (same-column ?x ?y)))))
""")

GRADED = icarus.loads("""
(create-concepts
  ((high ?x) :percepts ((block ?x ypos ?y)) :tests ((>= ?y 3)) :pivot (?y) :tolerance 4)
  ((low ?x) :percepts ((block ?x)) :relations ((not (high ?x))))
  ((high-on ?x ?y) :relations ((high ?x) (on ?x ?y)))
  ((on ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))
              :tests ((= ?x1 ?x2) (= ?y1 (+ ?y2 ?h)))))
""")

towers = st.lists(st.integers(min_value=1, max_value=4), min_size=1, max_size=6)


def world(heights):
    percepts = []
    for column, height in enumerate(heights):
        for level in range(height):
            percepts.append(("block", f"b{column}-{level}", {"xpos": column, "ypos": level, "height": 1}))
    return percepts


@settings(max_examples=40, deadline=None)
@given(towers, st.randoms(use_true_random=False))
def test_shuffled_percepts_give_the_same_beliefs(heights, rnd):
    percepts = world(heights)
    shuffled = list(percepts)
    rnd.shuffle(shuffled)
    for program in (PROGRAM, GRADED):
        assert icarus.infer(program, percepts) == icarus.infer(program, shuffled)


@settings(max_examples=40, deadline=None)
@given(towers)
def test_a_crisp_program_gives_degree_one_everywhere_and_is_deterministic(heights):
    percepts = world(heights)
    beliefs = icarus.infer(PROGRAM, percepts)
    assert beliefs and all(b.degree == 1.0 for b in beliefs)
    assert beliefs == icarus.infer(PROGRAM, percepts)
    # An independent count: a tower of h blocks has h - 1 on-pairs and h(h - 1)/2 above-pairs.
    assert sum(b.literal[0] == "on" for b in beliefs) == sum(h - 1 for h in heights)
    assert sum(b.literal[0] == "above" for b in beliefs) == sum(h * (h - 1) // 2 for h in heights)
    assert sum(b.literal[0] == "clear" for b in beliefs) == len(heights)


def test_graded_degrees_are_in_the_unit_interval():
    beliefs = icarus.infer(GRADED, world([5, 2]))
    assert all(0.0 < b.degree <= 1.0 for b in beliefs)
    degrees = {b.literal: b.degree for b in beliefs}
    assert degrees[("high", "b0-2")] == 0.75  # 1 - (3 - 2)/4
    assert degrees[("low", "b0-2")] == 0.25


def test_order_independence_on_a_large_random_world():
    percepts = world([random.Random(7).randint(1, 6) for _ in range(30)])
    shuffled = list(reversed(percepts))
    assert icarus.infer(PROGRAM, percepts) == icarus.infer(PROGRAM, shuffled)


VALUES = st.one_of(st.none(), st.integers(-3, 3), st.floats(-3, 3) | st.just(float("nan")), st.sampled_from(["a", "b", "c"]),
                   st.just(-0.0), st.just(0.0))


@given(st.lists(st.dictionaries(st.sampled_from(["?x", "?y", "?z"]), VALUES, min_size=2), max_size=8),
       st.booleans())
@settings(max_examples=300, deadline=None)
def test_sorting_bindings_orders_as_the_full_sort_key(found, same_names):
    """values.sort_bindings (a native sort where that is the same) against the definition it
    stands for, sort_key over each dict's (name, value) pairs in name order; the dicts either all
    bind the same names (the fast path) or not (the fallback)."""
    from icarus.runtime.values import sort_bindings, sort_key

    if same_names:
        names = sorted({k for b in found for k in b})
        found = [{k: b.get(k, i) for k in names} for i, b in enumerate(found)]
    expected = sorted(found, key=lambda b: sort_key(tuple((k, b[k]) for k in sorted(b))))
    got = list(found)
    sort_bindings(got)
    assert [id(b) for b in got] == [id(b) for b in expected]
