"""Variable checks of each clause: unbound variables (E0306), pivots (E0307), singletons (W0403).

The binding rules (docs/language.md, "Variables"):

- concept clause: ``:percepts`` patterns and positive ``:relations`` bind; the head and the tests
  use. A head variable bound by nothing is an error too: the head could never be instantiated.
- skill clause: the head, ``:percepts`` and positive ``:start``/``:requires`` literals bind; tests
  and actions use. Subgoals and effects may keep unbound variables (existential subgoals).
- operator: the head, ``:percepts`` and positive ``:conditions`` bind; tests and the action use.
  Effects and ``:subskills`` calls may keep unbound variables (a called operator binds them,
  and they are passed back to the caller when it finishes).
- goal: nothing is an error. Head variables the nominations leave unbound stay variables (an
  existential goal, docs/language.md "Goals").
- a variable occurring only inside ``(not ...)`` is existential, never unbound.
- a pivot variable must occur in a top-level numeric comparison test (``= < <= > >=``).
- a variable occurring once in a clause is probably a misspelling (W0403), unless its name starts
  with ``?_``, it occurs only inside negations, or it is in the head of a goal with no conditions.
"""

from __future__ import annotations

from collections import Counter
from typing import Iterable, Iterator

from .diagnostics import DiagnosticSink, did_you_mean
from .functions import COMPARISONS
from .ir import (Call, Condition, ConceptClause, Expr, GoalDef, Literal, Negation, SkillClause, Var, condition_vars,
                 expr_vars, pattern_vars)


def check(program, sink: DiagnosticSink) -> None:
    """Report the variable problems of every clause of ``program``."""
    for clause in program.concepts:
        _concept(clause, sink)
    for skill in program.skills:
        if skill.is_operator:
            _operator(skill, sink)
        else:
            _skill(skill, sink)
    for goal in program.goals:
        _goal(goal, sink)


def _concept(clause: ConceptClause, sink: DiagnosticSink) -> None:
    bound = _names(v for p in clause.percepts for v in pattern_vars(p)) | _positive_vars(clause.relations)
    where = "bind it in :percepts or in a positive :relations literal"
    unbound = _report_unbound(_head_vars(clause.head), bound, sink, "head variable", where)
    unbound |= _report_unbound((v for t in clause.tests for v in expr_vars(t)), bound, sink, "variable", where, "test")
    unbound |= _check_pivots(clause, sink)
    occurrences = [*_head_vars(clause.head), *(v for p in clause.percepts for v in pattern_vars(p)),
                   *_positive_occurrences(clause.relations), *(v for t in clause.tests for v in expr_vars(t)),
                   *clause.pivot]
    _report_singletons(occurrences, _negated_names(clause.relations), unbound, sink)


def _skill(skill: SkillClause, sink: DiagnosticSink) -> None:
    bound = (_names(_head_vars(skill.head)) | _names(v for p in skill.percepts for v in pattern_vars(p))
             | _positive_vars(skill.start) | _positive_vars(skill.requires))
    where = "bind it in the head, in :percepts, or in a positive :start or :requires literal"
    unbound = _report_unbound((v for t in skill.tests for v in expr_vars(t)), bound, sink, "variable", where, "test")
    unbound |= _report_unbound((v for a in skill.actions for arg in a.args for v in expr_vars(arg)), bound, sink,
                               "variable", where, "action")
    conditions = (*skill.start, *skill.requires, *skill.subgoals, *skill.effects)
    occurrences = [*_head_vars(skill.head), *(v for p in skill.percepts for v in pattern_vars(p)),
                   *_positive_occurrences(conditions), *(v for t in skill.tests for v in expr_vars(t)),
                   *(v for a in skill.actions for arg in a.args for v in expr_vars(arg))]
    _report_singletons(occurrences, _negated_names(conditions), unbound, sink)


def _operator(skill: SkillClause, sink: DiagnosticSink) -> None:
    bound = (_names(_head_vars(skill.head)) | _names(v for p in skill.percepts for v in pattern_vars(p))
             | _positive_vars(skill.start))
    where = "bind it in the head, in :percepts, or in a positive :conditions literal"
    unbound = _report_unbound((v for t in skill.tests for v in expr_vars(t)), bound, sink, "variable", where, "test")
    unbound |= _report_unbound((v for a in skill.actions for arg in a.args for v in expr_vars(arg)), bound, sink,
                               "variable", where, "action")
    conditions = (*skill.start, *skill.effects)
    occurrences = [*_head_vars(skill.head), *(v for p in skill.percepts for v in pattern_vars(p)),
                   *_positive_occurrences(conditions), *(v for t in skill.tests for v in expr_vars(t)),
                   *(v for a in skill.actions for arg in a.args for v in expr_vars(arg)),
                   *_positive_occurrences(skill.subskills)]
    _report_singletons(occurrences, _negated_names(conditions), unbound, sink)


def _goal(goal: GoalDef, sink: DiagnosticSink) -> None:
    if not goal.nominate:
        return  # an unconditional goal's head variables are existential by design
    occurrences = [*_head_vars(goal.head), *_positive_occurrences(goal.nominate)]
    _report_singletons(occurrences, _negated_names(goal.nominate), set(), sink)


# -------------------------------------------------------------------- pivots


def _check_pivots(clause: ConceptClause, sink: DiagnosticSink) -> set[str]:
    """E0307 for each pivot no numeric test mentions; returns the names reported."""
    reported: set[str] = set()
    numeric = [t for t in clause.tests if isinstance(t, Call) and t.fn in COMPARISONS]
    mentioned = _names(v for t in numeric for v in expr_vars(t))
    for var in clause.pivot:
        if var.name in mentioned:
            continue
        reported.add(var.name)
        if mentioned:
            names = ", ".join(f"`{n}`" for n in sorted(mentioned))
            help_ = f"the numeric tests of this clause mention {names}"
        else:
            help_ = "this clause has no numeric comparison test (`= < <= > >=`) for a pivot to grade"
        sink.error("E0307", f"pivot variable `{var.name}` appears in no numeric test", var.span,
                   did_you_mean(var.name, mentioned, "a numeric test variable"), help_,
                   "a pivot grades the comparisons that mention it; list a variable that one of `:tests` compares")
    return reported


# -------------------------------------------------------------------- helpers


def _head_vars(head: Condition) -> list[Var]:
    return list(condition_vars(head))


def _names(vars_: Iterable[Var]) -> set[str]:
    return {v.name for v in vars_}


def _positive_occurrences(conditions: Iterable[Condition]) -> Iterator[Var]:
    for condition in conditions:
        if isinstance(condition, Literal):
            yield from condition_vars(condition)


def _positive_vars(conditions: Iterable[Condition]) -> set[str]:
    return _names(_positive_occurrences(conditions))


def _negated_names(conditions: Iterable[Condition]) -> set[str]:
    return {v.name for c in conditions if isinstance(c, Negation) for v in condition_vars(c)}


def _report_unbound(uses: Iterable[Var], bound: set[str], sink: DiagnosticSink, what: str, where: str,
                    place: str = "") -> set[str]:
    """E0306 once per variable, at its first unbound use; returns the names reported."""
    reported: set[str] = set()
    for var in uses:
        if var.name in bound or var.name in reported:
            continue
        reported.add(var.name)
        in_place = f" in this {place}" if place else ""
        sink.error("E0306", f"{what} `{var.name}`{in_place} is bound by nothing", var.span,
                   did_you_mean(var.name, bound, "a bound variable"), where)
    return reported


def _report_singletons(occurrences: list[Var], negated: set[str], skip: set[str], sink: DiagnosticSink) -> None:
    counts = Counter(v.name for v in occurrences)
    others = set(counts) | negated
    for var in occurrences:
        name = var.name
        if counts[name] != 1 or name in negated or name in skip or name.startswith("?_"):
            continue
        sink.warning("W0403", f"variable `{name}` appears only once in this clause", var.span,
                     did_you_mean(name, others - {name}, "a variable"),
                     f"if that is intended, name it `?_{name[1:]}`")
