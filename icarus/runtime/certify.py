"""Cells of numeric columns: when a clause's numbers moved but none of its tests can have
changed its mind, it derives what it derived last cycle.

Contract: :func:`certified` looks at a concept clause once and returns ``{(type, attr): Cuts}``
for its *certified* variables. A certified variable is bound by one attribute of one percept
pattern (whose type no other pattern of the clause matches) and is in no other place of the
clause (not the head, another pattern, a relation or a negation). Every test that mentions it
must be one of:

- ``(not (null ?v))``;
- a comparison (``<``, ``<=``, ``>``, ``>=``, chains too) of ``?v`` or ``(abs ?v)`` with numbers
  and with sums, differences, products and ``abs`` of numbers and of the *row's own*
  variables: those bound by another attribute of the same pattern and by nothing else but the
  head, ``(>= ?speed (- ?limit 1.5))``;
- when ``?v`` is a pivot, a graded comparison (or ``=``) of ``?v`` with numbers.

A test of another variable that mentions a pivot is graded by it: such a variable is not
certified. Of two variables of one row compared with each other, only the one bound first in the
pattern is certified (the other is read as it is: its cells would have to be worked out again at
every move of the first). Its :class:`Cuts` are the *points* (the numbers it is compared with; ``c`` and ``-c``
for ``(abs ?v)``), the *ramps* of its graded tests, and the *same-row points* (expressions of the
row's attributes).

:class:`Column` joins the cuts of every clause certified on a column (the percepts of a type in
order), and :func:`cells` gives each value's cell: the interval between two points, or the point
itself; inside a ramp, the value itself; with same-row points, also its side (below, at, above)
of each, evaluated from its own row. A value that is not a number is its own cell (NaN one of its
own). A clause reads a column's cells by :func:`cell_key`: a pivot's ramps have cells of their
own. ``Inference`` works a column's cells out again when the column changed or one of the
columns its same-row points read did.

Why a clause whose other inputs did not change and whose certified columns stayed in their cells
derives exactly what it derived (``Inference.run`` then reuses its output):

- A comparison of a value with a number ``c`` has one outcome for every value below ``c``, one
  for ``c`` and one for every value above; with a same-row point, the outcome is given by the
  value's side of it (a point that fails to evaluate, or is not a number, fails the test for
  every value). So each test of a certified variable keeps its outcome for every row.
- A graded test's degree (``degrees.curve``) is 1 on one side of ``c`` (``c`` included), falls
  away from it, and is 0.0 from its ramp's end on (the first float that gives 0.0: the curve never
  rises again away from ``c``, each float operation in it being monotonic). Outside a ramp the
  degree is the same for every value of a cell; inside one the cell is the value (its type
  included), so an equal cell is an equal degree.
- A value that is not a number fails every comparison whatever it is, and ``(not (null ?v))`` is
  true for every value but nil, so an equal non-number keeps the outcomes too.
- Every other test reads only values that did not change (a same-row variable is read as it is,
  or is certified itself). The certified columns are never join keys (they are in no pattern but
  their own, and in no equality a plan uses as a key: graded tests stay filters), so every lookup
  returns the same candidates, and the head and the degree read only values and relations that
  did not change. The run would derive the same beliefs, with the same degrees, in the same
  order, and count the same join candidates.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from typing import NamedTuple

from ..lang.ir import Call, ConceptClause, Const, Negation, Var, expr_vars
from .degrees import MIRROR, curve
from .functions import EvalFailure, compile_expr
from .plan import UNBOUND
from .values import const_value

CELL = "cell"  # the third element of a cell key, (type, attr, CELL), beside runtime/changes.py's keys
_ORDERINGS = ("<", "<=", ">", ">=")
_GRADED = ("<", "<=", ">", ">=", "=")
_NAN = object()  # the cell of NaN (it fails every comparison, as no other number does)
_RAMP = object()  # the tag of a value inside a ramp: its own cell
_FAIL = object()  # the side of a same-row point that failed (or is not a number): the test fails
_ROW_FUNCTIONS = frozenset({"+", "-", "*", "abs"})  # of a same-row point (cheap to work out for each row)


class Cuts(NamedTuple):
    """Where one clause's tests of a certified variable may change their outcome (or degree)."""

    points: tuple = ()  # numbers, sorted: a comparison's outcome is the same on each side of each
    ramps: tuple = ()  # (lo, hi): between them a graded test's degree follows the value
    dynamic: tuple = ()  # (expression of the row's attributes, absolute): points of the row itself


def certified(clause: ConceptClause, tolerance: float | None = None) -> dict[tuple[str, str], Cuts]:
    """``{(type, attr): Cuts}`` of the clause's certified variables (see the module docstring);
    ``tolerance`` is the program's, for a clause without its own (a pivot variable is certified
    only when one of them is known)."""
    if not clause.tests:
        return {}
    pivot = frozenset(v.name for v in clause.pivot)
    if clause.tolerance is not None:
        tolerance = clause.tolerance
    types = [p.type for p in clause.percepts]
    elsewhere: dict[str, int] = {}  # variable -> occurrences outside tests
    in_patterns: dict[str, int] = {}  # variable -> occurrences as a pattern's name or attribute
    terms = list(clause.head.args)
    for p in clause.percepts:
        for term in (p.name, *(value for _, value in p.attrs)):
            terms.append(term)
            if isinstance(term, Var):
                in_patterns[term.name] = in_patterns.get(term.name, 0) + 1
    for r in clause.relations:
        terms.extend((r.literal if isinstance(r, Negation) else r).args)
    for term in terms:
        if isinstance(term, Var):
            elsewhere[term.name] = elsewhere.get(term.name, 0) + 1
    head = {t.name for t in clause.head.args if isinstance(t, Var)}
    out: dict[tuple[str, str], Cuts] = {}
    for p in clause.percepts:
        if types.count(p.type) != 1:
            continue
        # the row's own variables: bound by one of its attributes and by nothing else (a test
        # may compare a certified variable with an expression of them, evaluated from the row)
        row = {value.name: attr for attr, value in p.attrs
               if isinstance(value, Var) and in_patterns.get(value.name) == 1
               and elsewhere.get(value.name) == 1 + (value.name in head)}
        kept: set[str] = set()  # the attributes certified so far (of two compared, the first is)
        for attr, value in p.attrs:
            if not isinstance(value, Var) or elsewhere.get(value.name) != 1:
                continue
            name = value.name
            cuts = _Collected()
            tested = False
            for test in clause.tests:
                mentioned = [v.name for v in expr_vars(test)]
                if name in mentioned:
                    graded = name in pivot
                    if not graded and pivot.intersection(mentioned):
                        break  # a graded test of another variable: its degree follows both
                    ok = _ramps(test, name, mentioned, tolerance, cuts) if graded \
                        else _points(test, name, mentioned, row, cuts)
                    if not ok:
                        break
                    tested = True
            else:
                if tested:
                    found = cuts.cuts()
                    if not any(v.name in kept for expr, _ in found.dynamic for v in expr_vars(expr)):
                        out[(p.type, attr)] = found
                        kept.add(attr)
    return out


def cell_key(key: tuple, cuts: Cuts) -> tuple:
    """The key a clause reads a certified column ``key`` by: ``(type, attr, CELL)``, its cells
    among the cuts of every clause on it; for a pivot's ramps, a key of their own (inside a ramp
    every move is a new cell: the other clauses on the column need not see those)."""
    return key + (CELL,) if not cuts.ramps else key + (CELL, cuts.points, cuts.ramps)


class _Collected:
    """The cuts of one variable as its tests are read."""

    def __init__(self) -> None:
        self.points: list = []
        self.ramps: list = []
        self.dynamic: dict[str, tuple] = {}

    def cuts(self) -> Cuts:
        return Cuts(tuple(sorted(set(self.points))), tuple(sorted(set(self.ramps))),
                    tuple(self.dynamic[k] for k in sorted(self.dynamic)))


def not_null_of(test) -> str | None:
    """The variable ``?v`` of a test ``(not (null ?v))``, else None (runtime/skills.py asks too)."""
    if isinstance(test, Call) and test.fn == "not" and len(test.args) == 1:
        inner = test.args[0]
        if isinstance(inner, Call) and inner.fn == "null" and len(inner.args) == 1 and isinstance(inner.args[0], Var):
            return inner.args[0].name
    return None


def _subject(arg, name: str) -> bool | None:
    """True for ``(abs ?name)``, False for ``?name``, None otherwise."""
    if isinstance(arg, Var):
        return False if arg.name == name else None
    if isinstance(arg, Call) and arg.fn == "abs" and len(arg.args) == 1 and isinstance(arg.args[0], Var) \
            and arg.args[0].name == name:
        return True
    return None


def _number(arg):
    """The number a constant argument is (not NaN), else None."""
    value = const_value(arg) if isinstance(arg, Const) else None
    return value if type(value) in (int, float) and value == value else None


def _points(test, name: str, mentioned: list, row: dict, cuts: _Collected) -> bool:
    """Add to ``cuts`` where ``test`` may change its outcome as ``?name`` moves; False when it
    is not a test a certified variable may have."""
    if not isinstance(test, Call):
        return False
    if not_null_of(test) is not None:
        return mentioned == [name]  # the same for every number: no point
    if test.fn not in _ORDERINGS or len(test.args) < 2 or mentioned.count(name) != 1:
        return False
    kinds = [_subject(arg, name) for arg in test.args]
    absolute = next((kind for kind in kinds if kind is not None), None)
    if absolute is None:
        return False
    for arg, kind in zip(test.args, kinds):
        if kind is not None:
            continue
        value = _number(arg)
        if value is not None:
            cuts.points.extend((value, -value) if absolute else (value,))
            continue
        expr = _of_row(arg, row)
        if expr is None:
            return False
        cuts.dynamic[f"{absolute} {expr}"] = (expr, absolute)
    return True


def _of_row(expr, row: dict):
    """``expr`` with each variable replaced by the row attribute that binds it (a ``Var`` named
    by the attribute), when it is arithmetic of numbers and of the row's own variables only."""
    if isinstance(expr, Var):
        return Var(row[expr.name]) if expr.name in row else None
    if isinstance(expr, Const):
        return expr if _number(expr) is not None else None
    if isinstance(expr, Call) and expr.fn in _ROW_FUNCTIONS and expr.args:
        args = [_of_row(arg, row) for arg in expr.args]
        return None if None in args else Call(expr.fn, tuple(args))
    return None


def _ramps(test, name: str, mentioned: list, tolerance, cuts: _Collected) -> bool:
    """Add to ``cuts`` the points and ramps of a graded test of the pivot variable ``?name``
    against numbers: its degree is 1 on one side of each constant, 0 beyond the ramp on the
    other (``degrees.curve``), and follows the value in between. False for any other test."""
    if tolerance is None or not isinstance(test, Call) or test.fn not in _GRADED or len(test.args) < 2 \
            or mentioned != [name]:
        return False
    for a, b in zip(test.args, test.args[1:]):
        if isinstance(a, Var) and a.name == name:
            op, c = test.fn, _number(b)
        elif isinstance(b, Var) and b.name == name:
            op, c = MIRROR[test.fn], _number(a)
        elif _number(a) is not None and _number(b) is not None:
            continue  # a pair of numbers: one degree whatever the value
        else:
            return False
        if c is None:
            return False
        sides = {"<": (1,), "<=": (1,), ">": (-1,), ">=": (-1,), "=": (-1, 1)}[op]
        cuts.points.append(c)
        for direction in sides:
            edge = _edge(op, c, tolerance, direction)
            if edge is None:
                return False
            cuts.points.append(edge)
            cuts.ramps.append((min(c, edge), max(c, edge)))
    return True


def _edge(op: str, c, w, direction: int):
    """The float nearest ``c`` on the side ``direction`` from which on ``curve(op, x, c, w)`` is
    0.0 (the curve only falls away from ``c``, so it is 0.0 for every value beyond it); None when
    no such float is found close to ``c + direction * w``."""
    try:
        edge = float(c + direction * w)
    except OverflowError:
        return None
    toward = math.inf if direction > 0 else -math.inf
    for _ in range(64):
        try:
            if curve(op, edge, c, w) == 0.0:
                return edge
        except (OverflowError, ValueError, ZeroDivisionError):
            return None
        if math.isinf(edge):
            return None
        edge = math.nextafter(edge, toward)
    return None


class Column:
    """The cuts of every clause certified on one column, as :func:`cells` reads them: the sorted
    ``points``, the cells between two points that lie inside a ramp (a value there is its own
    cell), and the same-row points, each ``(f(env), absolute)`` with the attributes ``env`` holds."""

    __slots__ = ("points", "ramp_cells", "dynamic", "attrs")

    def __init__(self, all_cuts) -> None:
        all_cuts = list(all_cuts)
        self.points = points = tuple(sorted({p for cuts in all_cuts for p in cuts.points}))
        ramps = {r for cuts in all_cuts for r in cuts.ramps}
        # the open interval between points[i-1] and points[i] is cell 2i (see cells)
        self.ramp_cells = frozenset(2 * i for i in range(1, len(points))
                                    if any(lo <= points[i - 1] and points[i] <= hi for lo, hi in ramps))
        exprs = {f"{absolute} {expr}": (expr, absolute) for cuts in all_cuts for expr, absolute in cuts.dynamic}
        names = sorted({v.name for expr, _ in exprs.values() for v in expr_vars(expr)})
        slots = {name: i for i, name in enumerate(names)}
        self.attrs = tuple(names)
        self.dynamic = tuple((compile_expr(expr, slots), absolute) for expr, absolute in
                             (exprs[k] for k in sorted(exprs)))


def cells(percepts, attr: str, column: Column) -> list:
    """The cell of each percept's ``attr`` in ``column``, in the percepts' order: ``2i`` for a
    number between ``points[i-1]`` and ``points[i]``, ``2i+1`` for ``points[i]`` itself (or the
    value, tagged, inside a ramp); with same-row points, that and the side of each (-1, 0, 1);
    ``(value,)`` for a value that is not a number (a missing one is ``(...,)``)."""
    out = []
    append = out.append
    points = column.points
    n = len(points)
    ramp_cells, dynamic = column.ramp_cells, column.dynamic
    for p in percepts:
        x = p.attrs.get(attr, ...)
        if type(x) is float or type(x) is int:
            if x != x:
                append(_NAN)
                continue
            i = bisect_left(points, x)
            cell = 2 * i + 1 if i < n and points[i] == x else 2 * i
            if ramp_cells and cell in ramp_cells:
                cell = (_RAMP, type(x), x)
            if dynamic:
                cell = (cell, *_sides(x, p.attrs, column))
            append(cell)
        else:
            append((x,))
    return out


def _sides(x, attrs: dict, column: Column) -> list:
    """The side of ``x`` (or of ``abs(x)``) of each same-row point of ``column`` for this row."""
    env = [attrs.get(a, UNBOUND) for a in column.attrs]
    sides = []
    for point, absolute in column.dynamic:
        try:
            e = point(env)
        except EvalFailure:  # (compiled expressions raise nothing else: what a plan's test takes as failing)
            sides.append(_FAIL)
            continue
        if (type(e) is not float and type(e) is not int) or e != e:
            sides.append(_FAIL)  # every comparison with it fails
            continue
        s = abs(x) if absolute else x
        sides.append((s > e) - (s < e))
    return sides


__all__ = ["CELL", "Column", "Cuts", "cell_key", "cells", "certified", "not_null_of"]
