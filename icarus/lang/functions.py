"""The fixed set of functions a program's tests and action arguments may call.

This is the whole vocabulary: nothing else is callable, so no program can reach Python. Each
entry gives the arity range and the kind of result; the runtime supplies the implementations
(:mod:`icarus.runtime.functions`). Trigonometry works in degrees.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class FunctionSpec:
    """Arity bounds (``max_args`` None = any number) and result kind of a test function."""

    name: str
    min_args: int
    max_args: int | None
    kind: str  # "compare" (numeric comparison, gradable), "boolean" or "number"
    doc: str


def _specs(*rows: tuple) -> dict[str, FunctionSpec]:
    return {row[0]: FunctionSpec(*row) for row in rows}


FUNCTIONS: dict[str, FunctionSpec] = _specs(
    ("=", 2, None, "compare", "numbers are equal (graded by the bell curve on a pivot)"),
    ("/=", 2, 2, "boolean", "numbers differ"),
    ("<", 2, None, "compare", "strictly increasing"),
    ("<=", 2, None, "compare", "non-decreasing"),
    (">", 2, None, "compare", "strictly decreasing"),
    (">=", 2, None, "compare", "non-increasing"),
    ("+", 0, None, "number", "sum"),
    ("-", 1, None, "number", "difference, or negation with one argument"),
    ("*", 0, None, "number", "product"),
    ("/", 1, None, "number", "quotient (division by zero makes the test fail)"),
    ("abs", 1, 1, "number", "absolute value"),
    ("min", 1, None, "number", "smallest argument"),
    ("max", 1, None, "number", "largest argument"),
    ("sqrt", 1, 1, "number", "square root (of a negative number: the test fails)"),
    ("1+", 1, 1, "number", "add one"),
    ("1-", 1, 1, "number", "subtract one"),
    ("mod", 2, 2, "number", "remainder, with the sign of the divisor"),
    ("floor", 1, 1, "number", "largest integer not above"),
    ("round", 1, 1, "number", "nearest integer"),
    ("sin", 1, 1, "number", "sine of an angle in degrees"),
    ("cos", 1, 1, "number", "cosine of an angle in degrees"),
    ("tan", 1, 1, "number", "tangent of an angle in degrees"),
    ("atan", 1, 2, "number", "arc tangent in degrees; (atan y x) takes the quadrant from both"),
    ("eq", 2, 2, "boolean", "same symbol, number or nil"),
    ("equal", 2, 2, "boolean", "same value (symbols ignoring case, strings exactly)"),
    ("neq", 2, 2, "boolean", "not eq"),
    ("null", 1, 1, "boolean", "the value is nil"),
    ("not", 1, 1, "boolean", "logical negation"),
    ("and", 0, None, "boolean", "all arguments true"),
    ("or", 0, None, "boolean", "some argument true"),
)

COMPARISONS = frozenset(name for name, spec in FUNCTIONS.items() if spec.kind == "compare")
