"""Continuous matching: the curves of graded tests and the degree combiners (docs/language.md).

Contract: ``curve(op, x, c, w)`` is the degree of the graded test ``(op x c)`` with the pivot value
``x``, the other side ``c`` and tolerance ``w``; ``COMBINERS[name](axes)`` combines a list of axis
degrees (1.0 for no axes). ``axis_merger(groups)`` turns the degrees a plan pushes (one per graded
test, continuous relation or negation) into the clause's axes: the graded tests on one pivot
variable are one axis, their ``min`` (the trapezoid of the paper's Fig. 5 for a range).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Callable, Sequence

# Mirror of a comparison when the pivot stands on its right-hand side: (op c x) == (MIRROR[op] x c).
MIRROR = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "="}


def curve(op: str, x: float, c: float, w: float) -> float:
    """Degree of ``(op x c)``: a ramp of width ``w`` beyond the bound, a bell for ``=``.

    Exact for integers beyond the range of floats: ``(x - c) / w`` is then computed as a fraction.
    """
    try:
        if op in ("<", "<="):
            return 1.0 if x <= c else max(0.0, 1.0 - (x - c) / w)
        if op in (">", ">="):
            return 1.0 if x >= c else max(0.0, 1.0 - (c - x) / w)
        if op == "=":
            return max(0.0, 1.0 - abs(x - c) / w)
    except OverflowError:  # a float met an integer too large for one
        return _exact_curve(op, x, c, w)
    raise ValueError(f"{op} is not a gradable comparison")


def _exact_curve(op: str, x, c, w) -> float:
    """``curve`` in exact arithmetic (comparisons of ints with floats are exact in Python already)."""
    if op in (">", ">="):
        x, c = c, x
    if (x == c) if op == "=" else (x <= c):
        return 1.0
    if not all(isinstance(v, int) or math.isfinite(v) for v in (x, c)):
        return 0.0  # an infinite distance
    if isinstance(w, float) and math.isinf(w):
        return 1.0
    gap = abs(Fraction(x) - Fraction(c))
    return float(max(Fraction(0), 1 - gap / Fraction(w)))


def l2(axes: Sequence[float]) -> float:
    """The paper's normalised vector sum sqrt(sum d^2 / n)."""
    if not axes:
        return 1.0
    return math.sqrt(sum(d * d for d in axes) / len(axes))


def mean(axes: Sequence[float]) -> float:
    """Arithmetic mean (the Lisp code's combination)."""
    return sum(axes) / len(axes) if axes else 1.0


def minimum(axes: Sequence[float]) -> float:
    """The Goedel t-norm."""
    return min(axes) if axes else 1.0


def product(axes: Sequence[float]) -> float:
    """The product t-norm."""
    result = 1.0
    for d in axes:
        result *= d
    return result


def axis_merger(groups: Sequence[Sequence[int]]) -> Callable[[Sequence[float]], list[float]] | None:
    """A function from a plan's pushed degrees to its axes, each axis the ``min`` of the degrees at
    the indices of its group; None when every group is a single degree (the axes are the degrees)."""
    if all(len(g) == 1 for g in groups):
        return None
    shape = [tuple(g) for g in groups]

    def merge(pushed: Sequence[float]) -> list[float]:
        return [pushed[g[0]] if len(g) == 1 else min([pushed[i] for i in g]) for g in shape]
    return merge


COMBINERS: dict[str, Callable[[Sequence[float]], float]] = {"l2": l2, "mean": mean, "min": minimum, "product": product}
