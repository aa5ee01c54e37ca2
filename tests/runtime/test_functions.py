"""The test functions: values computed by hand; failures fail the test instead of raising."""

import math

import pytest

from icarus.lang.functions import FUNCTIONS
from icarus.lang.ir import Call, Const, Var
from icarus.runtime.functions import IMPLEMENTATIONS, EvalFailure, evaluate


def call(fn, *args):
    return evaluate(Call(fn, tuple(Const(a) if not isinstance(a, (Var, Call)) else a for a in args)), {})


def test_every_declared_function_has_an_implementation():
    assert set(FUNCTIONS) == set(IMPLEMENTATIONS)


@pytest.mark.parametrize("fn,args,expected", [
    ("+", (1, 2, 3.5), 6.5), ("+", (), 0), ("-", (10, 3, 2), 5), ("-", (4,), -4), ("*", (2, 3, 4), 24),
    ("/", (7, 2), 3.5), ("/", (4,), 0.25), ("abs", (-3,), 3), ("min", (4, 2, 9), 2), ("max", (4, 2, 9), 9),
    ("sqrt", (16,), 4.0), ("1+", (4,), 5), ("1-", (4,), 3), ("mod", (-7, 3), 2), ("mod", (7, -3), -2),
    ("floor", (2.7,), 2), ("floor", (-2.5,), -3), ("round", (2.4,), 2),
])
def test_arithmetic(fn, args, expected):
    assert call(fn, *args) == pytest.approx(expected)


def test_trigonometry_in_degrees():
    assert call("sin", 30) == pytest.approx(0.5)
    assert call("cos", 60) == pytest.approx(0.5)
    assert call("tan", 45) == pytest.approx(1.0)
    assert call("atan", 1) == pytest.approx(45.0)
    assert call("atan", 1, -1) == pytest.approx(135.0)  # the quadrant comes from both arguments


def test_comparisons_and_logic_return_t_or_nil():
    assert call("<", 1, 2, 3) == "t" and call("<", 1, 3, 2) is None
    assert call("=", 2, 2.0) == "t" and call("/=", 2, 3) == "t"
    assert call(">=", 3, 3, 1) == "t"
    assert call("eq", "red", "red") == "t" and call("eq", "red", 1) is None and call("neq", "a", "b") == "t"
    assert call("null", None) == "t" and call("not", "t") is None
    assert call("and", "t", 1) == "t" and call("and", "t", None) is None and call("or", None, 0) == "t"


@pytest.mark.parametrize("fn,args", [("/", (1, 0)), ("sqrt", (-1,)), ("+", ("red", 1)), ("<", ("a", 2)),
                                     ("mod", (3, 0)), ("abs", (None,))])
def test_failing_evaluations_raise_eval_failure_only(fn, args):
    with pytest.raises(EvalFailure):
        call(fn, *args)


def test_unbound_variable_is_an_eval_failure():
    with pytest.raises(EvalFailure):
        evaluate(Call("+", (Var("?x"), Const(1))), {})
    assert evaluate(Call("+", (Var("?x"), Const(1))), {"?x": 2}) == 3
    assert math.isclose(evaluate(Call("*", (Var("?x"), Var("?x"))), {"?x": 1.5}), 2.25)
