"""Cells of numeric columns: when a clause's numbers moved but none of its tests can have
changed its mind, it derives what it derived last cycle.

Contract: :func:`certified` looks at a concept clause once and returns ``{(type, attr): points}``
for its *certified* variables. A certified variable is bound by one attribute of one percept
pattern (whose type no other pattern of the clause matches), is in no other place of the clause
(not the head, another pattern, a relation or a negation), and every test that mentions it either
is ``(not (null ?v))`` or compares it, alone or as ``(abs ?v)``, with numeric constants only:
``(< ?v 6)``, ``(< 40 (abs ?h) 140)``. Its ``points`` are those constants (``c`` and ``-c`` where
it is compared as ``(abs ?v)``). A clause with a pivot has none (its degrees follow its values).

:func:`cells` gives the cell of each value of a column (the percepts of a type in order) among
the sorted points of every clause certified on that column: the interval between two points, or
the point itself; a value that is not a number is its own cell (NaN one cell of its own).

Why a clause whose other inputs did not change and whose certified columns stayed in their cells
derives exactly what it derived (``Inference.run`` then reuses its output): a comparison of a
value with a fixed number ``c`` has one outcome for every value below ``c``, one for ``c`` and one
for every value above, so each of its tests of a certified variable keeps its outcome for every
row; a value that is not a number fails every comparison whatever it is, and ``(not (null ?v))``
is true for every value but nil, so an equal non-number keeps the outcomes too. Every other test
reads only values that did not change. The certified columns are never join keys (they are in no
pattern but their own, and in no equality test), so every lookup returns the same candidates, and
the head and the degree read only values and relations that did not change. The run would derive
the same beliefs, with the same degrees, in the same order, and count the same join candidates.
"""

from __future__ import annotations

from bisect import bisect_left

from ..lang.ir import Call, ConceptClause, Const, Negation, Var, expr_vars
from .values import const_value

CELL = "cell"  # the third element of a cell key, (type, attr, CELL), beside runtime/changes.py's keys
_ORDERINGS = ("<", "<=", ">", ">=")
_NAN = object()  # the cell of NaN (it fails every comparison, as no other number does)


def certified(clause: ConceptClause) -> dict[tuple[str, str], tuple]:
    """``{(type, attr): sorted points}`` of the clause's certified variables (see the module docstring)."""
    if clause.pivot or not clause.tests:
        return {}
    types = [p.type for p in clause.percepts]
    elsewhere: dict[str, int] = {}  # variable -> occurrences outside tests
    terms = list(clause.head.args)
    for p in clause.percepts:
        terms.append(p.name)
        terms.extend(value for _, value in p.attrs)
    for r in clause.relations:
        terms.extend((r.literal if isinstance(r, Negation) else r).args)
    for term in terms:
        if isinstance(term, Var):
            elsewhere[term.name] = elsewhere.get(term.name, 0) + 1
    out: dict[tuple[str, str], tuple] = {}
    for p in clause.percepts:
        if types.count(p.type) != 1:
            continue
        for attr, value in p.attrs:
            if not isinstance(value, Var) or elsewhere.get(value.name) != 1:
                continue
            points: list = []
            tested = False
            for test in clause.tests:
                mentioned = [v.name for v in expr_vars(test)]
                if value.name in mentioned:
                    if not _points(test, value.name, mentioned, points):
                        break
                    tested = True
            else:
                if tested:
                    out[(p.type, attr)] = tuple(sorted(set(points)))
    return out


def _subject(arg, name: str) -> bool | None:
    """True for ``(abs ?name)``, False for ``?name``, None otherwise."""
    if isinstance(arg, Var):
        return False if arg.name == name else None
    if isinstance(arg, Call) and arg.fn == "abs" and len(arg.args) == 1 and isinstance(arg.args[0], Var) \
            and arg.args[0].name == name:
        return True
    return None


def _points(test, name: str, mentioned: list, points: list) -> bool:
    """Add to ``points`` where ``test`` may change its outcome as ``?name`` moves; False when it
    is not a test a certified variable may have."""
    if not isinstance(test, Call):
        return False
    if test.fn == "not" and len(test.args) == 1 and isinstance(test.args[0], Call) and test.args[0].fn == "null" \
            and len(test.args[0].args) == 1 and isinstance(test.args[0].args[0], Var):
        return mentioned == [name]  # the same for every number: no point
    if test.fn not in _ORDERINGS or len(test.args) < 2 or mentioned != [name]:
        return False
    kinds = [_subject(arg, name) for arg in test.args]
    absolute = next((kind for kind in kinds if kind is not None), None)
    if absolute is None:
        return False
    for arg, kind in zip(test.args, kinds):
        if kind is None:
            value = const_value(arg) if isinstance(arg, Const) else None
            if type(value) not in (int, float) or value != value:
                return False
            points.extend((value, -value) if absolute else (value,))
    return True


def cells(percepts, attr: str, points: tuple) -> list:
    """The cell of each percept's ``attr`` among ``points`` (sorted), in the percepts' order:
    ``2i`` for a number between ``points[i-1]`` and ``points[i]``, ``2i+1`` for ``points[i]``
    itself; ``(value,)`` for a value that is not a number (a missing one is ``(...,)``)."""
    out = []
    append = out.append
    n = len(points)
    for p in percepts:
        x = p.attrs.get(attr, ...)
        if type(x) is float or type(x) is int:
            if x != x:
                append(_NAN)
                continue
            i = bisect_left(points, x)
            append(2 * i + 1 if i < n and points[i] == x else 2 * i)
        else:
            append((x,))
    return out


__all__ = ["CELL", "cells", "certified"]
