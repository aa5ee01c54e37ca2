"""Arithmetic mixing floats with integers beyond the range of floats (issue 13, section 3).

Python raises OverflowError for ``1.5 + 10**400``; in a test that must be a failed test (like a
division by zero), never an internal error, whichever compiled path evaluates it (slot-slot,
slot-constant, nested call, generic call, graded curve). Expected degrees are worked out by hand.
"""

import pytest

import icarus
from icarus.runtime.degrees import curve

HUGE = 10 ** 400


def beliefs(text, percepts):
    return {b.literal: b.degree for b in icarus.infer(icarus.loads(text), percepts)}


@pytest.mark.parametrize("test", [
    "(> (+ ?v 1.5) 0)",        # slot + constant (the direct path)
    "(> (+ ?v ?f) 0)",         # slot + slot
    "(> (+ 1.5 ?v) 0)",        # constant + slot
    "(> (* (+ ?f 0) ?v) 0)",   # nested call: the two-argument fast path
    "(> (+ ?f ?v 1) 0)",       # three arguments: the generic call
    "(> (- ?v ?f) 0)",
])
def test_a_float_with_a_huge_integer_fails_the_test(test):
    text = f"(create-concepts ((c ?x) :percepts ((obj ?x v ?v f ?f)) :tests ({test})))"
    assert beliefs(text, [("obj", "a", {"v": HUGE, "f": 1.5})]) == {}


def test_huge_integers_alone_stay_exact():
    text = "(create-concepts ((c ?x) :percepts ((obj ?x v ?v)) :tests ((> (+ ?v 1) ?v))))"
    assert beliefs(text, [("obj", "a", {"v": HUGE})]) == {("c", "a"): 1.0}


def test_comparing_a_float_with_a_huge_integer_is_exact():
    text = "(create-concepts ((c ?x) :percepts ((obj ?x v ?v f ?f)) :tests ((< ?f ?v))))"
    assert beliefs(text, [("obj", "a", {"v": HUGE, "f": 1e308})]) == {("c", "a"): 1.0}


def test_a_graded_test_on_a_huge_integer_pivot():
    text = ("(create-concepts ((near ?x) :percepts ((obj ?x v ?v)) :tests ((= ?v 2.5)) :pivot (?v) "
            ":tolerance 2))")
    # |10**400 - 2.5| / 2 is far beyond 1: degree 0, so no belief; before: OverflowError.
    assert beliefs(text, [("obj", "a", {"v": HUGE})]) == {}


@pytest.mark.parametrize("op,x,c,w,expected", [
    ("<", 1.5, HUGE, 2.0, 1.0),           # 1.5 <= 10**400
    (">", 1.5, HUGE, 2.0, 0.0),           # 10**400 - 1.5 is beyond the ramp
    ("=", HUGE + 1, HUGE, 4.0, 0.75),     # 1 - 1/4, exact although neither is a float
    ("=", 1e308, HUGE, 2.0, 0.0),
    ("<", float("inf"), HUGE, 2.0, 0.0),  # inf > 10**400: infinitely far
    (">", float("inf"), HUGE, 2.0, 1.0),
    ("<=", HUGE, 1.5, 2.0, 0.0),
], ids=lambda v: "huge" if v == HUGE or v == HUGE + 1 else str(v))
def test_curve_with_huge_integers(op, x, c, w, expected):
    assert curve(op, x, c, w) == pytest.approx(expected)
