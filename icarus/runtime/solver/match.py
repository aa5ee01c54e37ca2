"""Matching goal and condition patterns against beliefs, for the problem solver.

Contract: a *pattern* is ``(negated, pred, args)`` where each arg is an IR :class:`Var` (a
variable) or a canonical value. :func:`pattern_of` turns an IR condition into one.
:func:`holds` says whether a pattern holds under bindings (a positive one when a belief of
degree 1 matches it; a negated one when no belief matches, unbound variables matching anything);
:func:`instances` lists the bindings of a positive pattern's variables, sorted;
:func:`partial_match` finds the first binding (in a deterministic order) that satisfies as many
patterns of a conjunction as possible, with the *required* ones (unchainable conditions) all
satisfied -- the maximal partial match of docs/solving.md, "The problem stack". :func:`state_key` is a hashable
snapshot of the belief state for loop checks.
"""

from __future__ import annotations

from typing import Any, Iterable

from ...lang.ir import Condition, Const, Negation, Var
from ..goals import SATISFIED_DEGREE
from ..store import Relation
from ..values import const_value, format_term, sort_key

Pattern = tuple  # (negated: bool, pred: str, args: tuple)

MAX_MATCH_STEPS = 20000
"""How many partial bindings one partial match may visit before it settles for the best so far."""


def pattern_of(condition: Condition) -> Pattern:
    """An IR literal or negation as a pattern (constants canonical, variables kept as :class:`Var`)."""
    negated = isinstance(condition, Negation)
    literal = condition.literal if negated else condition
    return (negated, literal.pred, tuple(t if isinstance(t, Var) else const_value(t) for t in literal.args))


def substitute(pattern: Pattern, bindings: dict[str, Any]) -> Pattern:
    """The pattern with every bound variable replaced by its value."""
    negated, pred, args = pattern
    return (negated, pred, tuple(bindings.get(a.name, a) if isinstance(a, Var) else a for a in args))


def pattern_vars(pattern: Pattern) -> list[str]:
    return [a.name for a in pattern[2] if isinstance(a, Var)]


def is_ground(pattern: Pattern) -> bool:
    return not any(isinstance(a, Var) for a in pattern[2])


def text(pattern: Pattern) -> str:
    """``(on a ?x)`` or ``(not (on a b))``, as a program would write it."""
    negated, pred, args = pattern
    inner = "(" + " ".join([pred, *(a.name if isinstance(a, Var) else format_term(a) for a in args)]) + ")"
    return f"(not {inner})" if negated else inner


def goal_key(pattern: Pattern) -> tuple:
    """The pattern as the runtime's goal key ``(negated, (pred, *args))``, variables as ``"?x"``."""
    negated, pred, args = pattern
    return (negated, (pred, *(a.name if isinstance(a, Var) else a for a in args)))


def _candidates(relation: Relation | None, args: tuple, bindings: dict[str, Any]) -> Iterable[tuple]:
    if relation is None or not relation.facts:
        return ()
    bound = []
    for i, a in enumerate(args):
        if isinstance(a, Var):
            if a.name in bindings:
                bound.append((i, bindings[a.name]))
        else:
            bound.append((i, a))
    if not bound:
        return relation.facts.keys()
    if len(bound) == len(args):
        key = tuple(v for _, v in bound)
        return (key,) if key in relation.facts else ()
    i, v = bound[0]
    return relation.lookup((i,), v)


def _extend(args: tuple, fact: tuple, bindings: dict[str, Any]) -> dict[str, Any] | None:
    out = None
    for a, v in zip(args, fact):
        if isinstance(a, Var):
            have = bindings.get(a.name, _NONE) if out is None else out.get(a.name, _NONE)
            if have is _NONE:
                if out is None:
                    out = dict(bindings)
                out[a.name] = v
            elif have != v:
                return None
        elif a != v:
            return None
    return bindings if out is None else out


_NONE = object()


def matching(relations: dict[str, Relation], pattern: Pattern, bindings: dict[str, Any],
             positive_only: bool = True) -> list[dict[str, Any]]:
    """Extensions of ``bindings`` under which the (positive part of the) pattern matches a belief, sorted."""
    _, pred, args = pattern
    relation = relations.get(pred)
    found = []
    for fact in _candidates(relation, args, bindings):
        if positive_only and relation.facts[fact] < SATISFIED_DEGREE:
            continue
        extended = _extend(args, fact, bindings)
        if extended is not None:
            found.append((fact, extended))
    found.sort(key=lambda item: sort_key(item[0]))
    return [b for _, b in found]


def holds(relations: dict[str, Relation], pattern: Pattern, bindings: dict[str, Any] | None = None) -> bool:
    """Whether the pattern holds (see the module docstring)."""
    bindings = bindings or {}
    negated, pred, args = pattern
    if negated:
        relation = relations.get(pred)
        return not any(_extend(args, f, bindings) is not None for f in _candidates(relation, args, bindings))
    return bool(matching(relations, pattern, bindings))


def instances(relations: dict[str, Relation], pattern: Pattern, bindings: dict[str, Any] | None = None
              ) -> list[dict[str, Any]]:
    """Bindings under which the literal of ``pattern`` (its polarity ignored) matches a belief, sorted."""
    return matching(relations, pattern, bindings or {}, positive_only=not pattern[0])


def partial_match(relations: dict[str, Relation], patterns: list[Pattern], bindings: dict[str, Any] | None = None,
                  required: Iterable[int] = ()) -> tuple[dict[str, Any], list[int]] | None:
    """The first binding satisfying the most patterns, and the indexes of those it leaves unsatisfied.

    Positive patterns are tried in order, each either matched against a belief (bindings in sorted
    order) or left unsatisfied; negated ones are checked once every positive one has been placed.
    Patterns in ``required`` must hold; None when no binding satisfies all of them.
    """
    bindings = dict(bindings or {})
    required = set(required)
    positives = [i for i, p in enumerate(patterns) if not p[0]]
    negatives = [i for i, p in enumerate(patterns) if p[0]]
    best: list = [None, None]  # (bindings, unsatisfied)
    steps = [0]

    def finish(b: dict, unsat: list[int]) -> None:
        missed = list(unsat)
        for i in negatives:
            if not holds(relations, patterns[i], b):
                if i in required:
                    return
                missed.append(i)
        if best[1] is None or len(missed) < len(best[1]):
            best[0], best[1] = b, sorted(missed)

    def walk(k: int, b: dict, unsat: list[int]) -> None:
        steps[0] += 1
        if best[1] is not None and (len(unsat) >= len(best[1]) or steps[0] > MAX_MATCH_STEPS):
            return
        if k == len(positives):
            finish(b, unsat)
            return
        i = positives[k]
        for extended in matching(relations, patterns[i], b):
            walk(k + 1, extended, unsat)
            if best[1] is not None and not best[1]:
                return
        if i not in required:
            walk(k + 1, b, unsat + [i])

    walk(0, bindings, [])
    if best[1] is None:
        return None
    return best[0], best[1]


def state_key(relations: dict[str, Relation]) -> frozenset:
    """The belief state as a hashable set of ``(pred, args)`` believed with degree 1."""
    return frozenset((pred, args) for pred, rel in relations.items() for args, d in rel.facts.items()
                     if d >= SATISFIED_DEGREE)


__all__ = ["Pattern", "pattern_of", "substitute", "pattern_vars", "is_ground", "text", "goal_key", "holds",
           "instances", "partial_match", "state_key", "Const"]
