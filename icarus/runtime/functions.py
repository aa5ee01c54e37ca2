"""Implementations of the fixed test functions (:mod:`icarus.lang.functions`) and expression compiling.

Contract: :func:`compile_expr` turns an IR expression into a closure ``f(env) -> value`` over a
list of slot values (``slots`` maps variable names to positions). Values are canonical
(:mod:`icarus.runtime.values`); boolean functions return ``"t"`` or ``None``. Any failing
evaluation (division by zero, a non-number, an unbound variable, a math domain error) raises
:class:`EvalFailure`, which callers turn into a failed test; it never escapes to the user.
Trigonometry works in degrees. Nothing here can call anything outside this table. The fast
paths fail the same way as the generic call: a float meeting an integer beyond the range of floats
(``(+ 1.5 ?huge)``) is an :class:`EvalFailure`, never an ``OverflowError``.
"""

from __future__ import annotations

import math
import operator
from typing import Any, Callable

from ..lang.ir import Call, Const, Expr, Var
from .values import T, const_value

UNBOUND = object()  # the value of a slot no step has bound yet


class EvalFailure(Exception):
    """An expression could not be evaluated; the test that holds it fails."""


def _num(x: Any) -> float:
    if type(x) is int or type(x) is float:
        return x
    raise EvalFailure(f"{x!r} is not a number")


def _truth(flag: bool) -> Any:
    return T if flag else None


def _chain(op: Callable[[Any, Any], bool]) -> Callable:
    def compare(*args):
        nums = [_num(a) for a in args]
        return _truth(all(op(a, b) for a, b in zip(nums, nums[1:])))
    return compare


def _minus(*args):
    nums = [_num(a) for a in args]
    return -nums[0] if len(nums) == 1 else nums[0] - sum(nums[1:])


def _divide(*args):
    nums = [_num(a) for a in args]
    try:
        if len(nums) == 1:
            return 1 / nums[0]
        result = nums[0]
        for n in nums[1:]:
            result = result / n
        return result
    except ZeroDivisionError:
        raise EvalFailure("division by zero") from None


def _product(*args):
    result = 1
    for a in args:
        result = result * _num(a)
    return result


def _sqrt(x):
    x = _num(x)
    if x < 0:
        raise EvalFailure("square root of a negative number")
    return math.sqrt(x)


def _mod(a, b):
    a, b = _num(a), _num(b)
    if b == 0:
        raise EvalFailure("mod by zero")
    return a % b


def _atan(y, x=None):
    if x is None:
        return math.degrees(math.atan(_num(y)))
    return math.degrees(math.atan2(_num(y), _num(x)))


def _tan(x):
    return math.tan(math.radians(_num(x)))


def _eq(a, b):
    if (type(a) is str) != (type(b) is str):
        return None
    return _truth(a == b)


IMPLEMENTATIONS: dict[str, Callable] = {
    "=": _chain(lambda a, b: a == b),
    "/=": lambda a, b: _truth(_num(a) != _num(b)),
    "<": _chain(lambda a, b: a < b),
    "<=": _chain(lambda a, b: a <= b),
    ">": _chain(lambda a, b: a > b),
    ">=": _chain(lambda a, b: a >= b),
    "+": lambda *a: sum(_num(x) for x in a),
    "-": _minus,
    "*": _product,
    "/": _divide,
    "abs": lambda x: abs(_num(x)),
    "min": lambda *a: min(_num(x) for x in a),
    "max": lambda *a: max(_num(x) for x in a),
    "sqrt": _sqrt,
    "1+": lambda x: _num(x) + 1,
    "1-": lambda x: _num(x) - 1,
    "mod": _mod,
    "floor": lambda x: math.floor(_num(x)),
    "round": lambda x: round(_num(x)),
    "sin": lambda x: math.sin(math.radians(_num(x))),
    "cos": lambda x: math.cos(math.radians(_num(x))),
    "tan": _tan,
    "atan": _atan,
    "eq": _eq,
    "equal": _eq,
    "neq": lambda a, b: _truth(_eq(a, b) is None),
    "null": lambda x: _truth(x is None),
    "not": lambda x: _truth(x is None),
    "and": lambda *a: _truth(all(x is not None for x in a)),
    "or": lambda *a: _truth(any(x is not None for x in a)),
}


_NUMBER_TYPES = (int, float)


def _operand(expr: Expr, slots: dict[str, int], cache=None):
    """("slot", i) for a bound-slot variable, ("const", v) for a constant, else ("fn", None).

    Nothing is compiled here: compiling a nested call once for this look and again for the
    generic path doubled the work per level (2**depth for a deeply nested test).
    """
    if isinstance(expr, Var) and expr.name in slots:
        return "slot", slots[expr.name]
    if cache and isinstance(expr, Call) and str(expr) in cache:
        return "slot", cache[str(expr)]  # a shared subexpression: FAILED fails the number check
    if isinstance(expr, Const):
        return "const", const_value(expr)
    return "fn", None


def _direct(op: str, a: Expr, b: Expr, slots: dict[str, int], cache=None):
    """A two-operand numeric function reading slots directly (no closure call per operand), or None."""
    (ka, xa), (kb, xb) = _operand(a, slots, cache), _operand(b, slots, cache)
    if ka == "fn" or kb == "fn" or (ka == "const" and kb == "const"):
        return None
    f = _OPERATORS[op]  # C functions: no Python frame per evaluation
    if op in ("+", "-", "*"):
        if ka == "slot" and kb == "slot":
            def both(env):
                x = env[xa]
                y = env[xb]
                if type(x) not in _NUMBER_TYPES or type(y) not in _NUMBER_TYPES:
                    raise EvalFailure("a non-number (or unbound variable) in arithmetic")
                try:
                    return f(x, y)
                except ArithmeticError as error:
                    raise EvalFailure(str(error)) from None
            return both
        if ka == "slot":
            if type(xb) not in _NUMBER_TYPES:
                return None

            def left(env):
                x = env[xa]
                if type(x) not in _NUMBER_TYPES:
                    raise EvalFailure("a non-number (or unbound variable) in arithmetic")
                try:
                    return f(x, xb)
                except ArithmeticError as error:
                    raise EvalFailure(str(error)) from None
            return left
        if type(xa) not in _NUMBER_TYPES:
            return None

        def right(env):
            y = env[xb]
            if type(y) not in _NUMBER_TYPES:
                raise EvalFailure("a non-number (or unbound variable) in arithmetic")
            try:
                return f(xa, y)
            except ArithmeticError as error:
                raise EvalFailure(str(error)) from None
        return right
    # comparisons never raise on numbers
    if ka == "slot" and kb == "slot":
        def both_cmp(env):
            x = env[xa]
            y = env[xb]
            if type(x) not in _NUMBER_TYPES or type(y) not in _NUMBER_TYPES:
                raise EvalFailure("a non-number (or unbound variable) in a comparison")
            return T if f(x, y) else None
        return both_cmp
    if ka == "slot":
        if type(xb) not in _NUMBER_TYPES:
            return None

        def left_cmp(env):
            x = env[xa]
            if type(x) not in _NUMBER_TYPES:
                raise EvalFailure("a non-number (or unbound variable) in a comparison")
            return T if f(x, xb) else None
        return left_cmp
    if type(xa) not in _NUMBER_TYPES:
        return None

    def right_cmp(env):
        y = env[xb]
        if type(y) not in _NUMBER_TYPES:
            raise EvalFailure("a non-number (or unbound variable) in a comparison")
        return T if f(xa, y) else None
    return right_cmp


_OPERATORS = {"=": operator.eq, "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
              "/=": operator.ne, "+": operator.add, "-": operator.sub, "*": operator.mul}


_COMPARE = {"=": lambda a, b: a == b, "<": lambda a, b: a < b, "<=": lambda a, b: a <= b,
            ">": lambda a, b: a > b, ">=": lambda a, b: a >= b, "/=": lambda a, b: a != b}


def _fast_compare(op: str, fa, fb):
    """A two-argument comparison without the generic call's list building (the hot path); the
    common operators are written out so that no further call is made per evaluation."""
    def check(a, b):
        if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
            raise EvalFailure("comparison of a non-number")

    if op == "<":
        def less(env):
            a = fa(env)
            b = fb(env)
            if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
                raise EvalFailure("comparison of a non-number")
            return T if a < b else None
        return less
    if op == ">":
        def greater(env):
            a = fa(env)
            b = fb(env)
            if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
                raise EvalFailure("comparison of a non-number")
            return T if a > b else None
        return greater
    compare = _COMPARE[op]

    def fast(env):
        a = fa(env)
        b = fb(env)
        check(a, b)
        return T if compare(a, b) else None
    return fast


def _fast_arith(op: str, fa, fb):
    """Two-argument ``+ - *`` without the generic call's list building, one closure per operator."""
    def fail(error):
        raise EvalFailure(str(error)) from None

    if op == "+":
        def plus(env):
            a = fa(env)
            b = fb(env)
            if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
                raise EvalFailure("arithmetic on a non-number")
            try:
                return a + b
            except ArithmeticError as error:
                fail(error)
        return plus
    if op == "-":
        def minus(env):
            a = fa(env)
            b = fb(env)
            if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
                raise EvalFailure("arithmetic on a non-number")
            try:
                return a - b
            except ArithmeticError as error:
                fail(error)
        return minus

    def times(env):
        a = fa(env)
        b = fb(env)
        if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES:
            raise EvalFailure("arithmetic on a non-number")
        try:
            return a * b
        except ArithmeticError as error:
            fail(error)
    return times


FAILED = object()  # what a shared subexpression's slot holds when its evaluation failed

# One-number functions with a direct path: the argument is checked once, then computed.
_UNARY: dict[str, Callable[[Any], Any]] = {
    "abs": abs,
    "sin": lambda x: math.sin(math.radians(x)),
    "cos": lambda x: math.cos(math.radians(x)),
    "1+": lambda x: x + 1,
    "1-": lambda x: x - 1,
    "floor": math.floor,
    "round": round,
}
_CHAINS: dict[str, Callable[[Any, Any, Any], bool]] = {
    "<": lambda a, b, c: a < b < c, "<=": lambda a, b, c: a <= b <= c, ">": lambda a, b, c: a > b > c,
    ">=": lambda a, b, c: a >= b >= c, "=": lambda a, b, c: a == b == c,
}


def _reader(expr: Expr, slots: dict[str, int], cache, numeric: bool = True):
    """``f(env)`` for an operand: a slot read for a variable (UNBOUND fails any number check)
    and, where a number is required, for a shared subexpression (so does FAILED)."""
    if isinstance(expr, Var) and expr.name in slots:
        i = slots[expr.name]
        return lambda env: env[i]
    if numeric and cache and isinstance(expr, Call) and str(expr) in cache:
        i = cache[str(expr)]
        return lambda env: env[i]
    return compile_expr(expr, slots, cache)


def _direct_call(expr: Call, slots: dict[str, int], cache):
    """A direct closure for the common functions (one-number math, equal/eq, three-way
    comparisons, two-argument atan), or None for the generic path."""
    fn, args = expr.fn, expr.args
    if fn in ("sin", "cos") and len(args) == 1:
        trig = math.sin if fn == "sin" else math.cos
        radians = math.radians
        a0 = _reader(args[0], slots, cache)

        def degrees_trig(env):
            x = a0(env)
            if type(x) is not int and type(x) is not float:
                raise EvalFailure(f"{fn} of a non-number")
            try:
                return trig(radians(x))
            except (ArithmeticError, ValueError) as error:
                raise EvalFailure(str(error)) from None
        return degrees_trig
    if fn in _UNARY and len(args) == 1:
        f = _UNARY[fn]
        a0 = _reader(args[0], slots, cache)

        def unary(env):
            x = a0(env)
            if type(x) is not int and type(x) is not float:
                raise EvalFailure(f"{fn} of a non-number")
            try:
                return f(x)
            except (ArithmeticError, ValueError) as error:
                raise EvalFailure(str(error)) from None
        return unary
    if fn in ("equal", "eq") and len(args) == 2:
        fa, fb = _reader(args[0], slots, cache, False), _reader(args[1], slots, cache, False)

        def same(env):
            a = fa(env)
            b = fb(env)
            if a is UNBOUND or b is UNBOUND:
                raise EvalFailure("an unbound variable in equal")
            if (type(a) is str) != (type(b) is str):
                return None
            return T if a == b else None
        return same
    if fn in ("null", "not") and len(args) == 1:
        fa = _reader(args[0], slots, cache, False)

        def null(env):
            a = fa(env)
            if a is UNBOUND:
                raise EvalFailure("an unbound variable in null")
            return T if a is None else None
        return null
    if fn in _CHAINS and len(args) == 3:
        chain = _CHAINS[fn]
        fa, fb, fc = (_reader(a, slots, cache) for a in args)

        def three(env):
            a = fa(env)
            b = fb(env)
            c = fc(env)
            if type(a) not in _NUMBER_TYPES or type(b) not in _NUMBER_TYPES or type(c) not in _NUMBER_TYPES:
                raise EvalFailure("comparison of a non-number")
            return T if chain(a, b, c) else None
        return three
    if fn == "atan" and len(args) == 2:
        fy, fx = _reader(args[0], slots, cache), _reader(args[1], slots, cache)

        def atan2(env):
            y = fy(env)
            x = fx(env)
            if type(y) not in _NUMBER_TYPES or type(x) not in _NUMBER_TYPES:
                raise EvalFailure("atan of a non-number")
            try:
                return math.degrees(math.atan2(y, x))
            except (ArithmeticError, ValueError) as error:
                raise EvalFailure(str(error)) from None
        return atan2
    return None


def compile_expr(expr: Expr, slots: dict[str, int], cache: dict | None = None) -> Callable[[list], Any]:
    """A closure evaluating ``expr`` against a slot list; raises :class:`EvalFailure` on failure.

    ``cache`` maps subexpressions computed once per binding (by a plan's ``let`` step), by
    printed form (so ``1`` and ``1.0`` stay apart), to the slot holding their value
    (:data:`FAILED` when that evaluation failed)."""
    if cache and isinstance(expr, Call) and str(expr) in cache:
        s = cache[str(expr)]

        def shared(env):
            value = env[s]
            if value is FAILED:
                raise EvalFailure("a shared subexpression failed")
            return value
        return shared
    if isinstance(expr, Const):
        value = const_value(expr)
        return lambda env: value
    if isinstance(expr, Var):
        index = slots.get(expr.name)
        if index is None:
            def unbound(env, name=expr.name):
                raise EvalFailure(f"{name} is unbound")
            return unbound

        def variable(env):
            value = env[index]
            if value is UNBOUND:
                raise EvalFailure(f"{expr.name} is unbound")
            return value
        return variable
    if isinstance(expr, Call):
        fn = IMPLEMENTATIONS.get(expr.fn)
        if fn is None:
            def unknown(env, name=expr.fn):
                raise EvalFailure(f"unknown function {name}")
            return unknown
        if len(expr.args) == 2 and expr.fn in ("=", "<", "<=", ">", ">=", "/=", "+", "-", "*"):
            direct = _direct(expr.fn, expr.args[0], expr.args[1], slots, cache)
            if direct is not None:
                return direct
        direct = _direct_call(expr, slots, cache)
        if direct is not None:
            return direct
        if len(expr.args) == 2 and expr.fn in ("=", "<", "<=", ">", ">=", "/=", "+", "-", "*"):
            # slot operands are read directly (an unbound slot fails the number check)
            fa, fb = _reader(expr.args[0], slots, cache), _reader(expr.args[1], slots, cache)
            return (_fast_compare if expr.fn not in ("+", "-", "*") else _fast_arith)(expr.fn, fa, fb)
        args = [compile_expr(a, slots, cache) for a in expr.args]

        def call(env):
            try:
                return fn(*[a(env) for a in args])
            except EvalFailure:
                raise
            except (ArithmeticError, ValueError, TypeError) as error:
                raise EvalFailure(str(error)) from None
        if len(args) == 2:
            a0, a1 = args

            def call2(env):
                try:
                    return fn(a0(env), a1(env))
                except EvalFailure:
                    raise
                except (ArithmeticError, ValueError, TypeError) as error:
                    raise EvalFailure(str(error)) from None
            return call2
        return call
    raise TypeError(f"not an expression: {expr!r}")


def evaluate(expr: Expr, bindings: dict[str, Any]) -> Any:
    """Evaluate ``expr`` with variables from a dict (off the hot path: actions, explanations)."""
    names = list(bindings)
    slots = {n: i for i, n in enumerate(names)}
    return compile_expr(expr, slots)([bindings[n] for n in names])
