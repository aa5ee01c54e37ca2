"""Printing the IR back as `.icr` text: ordinary, readable, indented program source.

Contract: pure functions from IR nodes to strings; nothing here reads or writes files.
Reading what they print (:func:`icarus.lang.loader.parse_source`) gives the same IR back, up to
source spans, and printing that again gives the same text (tests/lang/test_printer.py checks
both on every shipped program). Fields come in a fixed order (the order docs/language.md lists
them), so the text depends only on the IR, not on how the clause was first written; a clause with
at most one field (a goal: two) that fits on a line is printed on one line, otherwise each field starts a line,
and a list too long for ``WIDTH`` columns continues under its first item.

- :func:`format_concept`, :func:`format_skill` (either dialect), :func:`format_goal`,
  :func:`format_problem`, :func:`format_constraint`: one clause, starting at column 0; with
  ``comment``, ``;`` lines above it.
- :func:`format_skills`: a whole ``(create-skills ...)`` form of clauses, each with its comment
  (what ``icarus run --learn FILE.icr`` writes).
- :func:`format_program`: a whole program, options first, then concepts, skills, goals, problems
  and constraints.

A symbol constant that would not read back as the same symbol (a percept value with a space or
upper-case letters, say) is printed as a string, which the runtime treats as the same value. A
float that is not finite has no `.icr` spelling and is a ``ValueError``. A teleoreactive clause
with actions reads back with ``primitive=True`` (it has an ``:actions`` field), as lowering sets it.
"""

from __future__ import annotations

import math
import re
from typing import Iterable, Sequence

from .ir import (BINDINGS_CONSTRAINT, Action, Call, ConceptClause, Condition, Const, Constraint, Expr, GoalDef, Literal,
                 Negation, Options, PerceptPattern, Problem, Program, SkillClause, Var, format_value)
from .lower import BUDGET_FIELDS

WIDTH = 100  # columns a printed line aims to stay within
INDENT = "  "  # of clauses inside a top-level form

_ATOM = re.compile(r"[^\s()'\";`,]+\Z")
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?)\Z")


# ------------------------------------------------------------------------------------ atoms

def format_const(const: Const) -> str:
    """A constant as a program writes it."""
    value = const.value
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"the number {value} has no spelling in a program")
    if isinstance(value, str) and not const.is_string and not _reads_as_symbol(value):
        return format_value(value, True)
    return format_value(value, const.is_string)


def _reads_as_symbol(text: str) -> bool:
    """Whether ``text`` written bare reads back as the symbol ``text`` (the reader lower-cases
    atoms and reads numbers, variables, keywords, ``nil`` and ``t`` as something else)."""
    return (bool(_ATOM.match(text)) and text == text.lower() and not _NUMBER.match(text)
            and not text.startswith(("?", ":", "#|")) and text not in ("nil", "t"))


def format_expr(expr: Expr) -> str:
    """A variable, constant or function call."""
    if isinstance(expr, Var):
        return expr.name
    if isinstance(expr, Const):
        return format_const(expr)
    if isinstance(expr, Call):
        return "(" + " ".join([expr.fn, *map(format_expr, expr.args)]) + ")"
    raise TypeError(f"not an expression: {expr!r}")


def format_literal(literal: Literal) -> str:
    return "(" + " ".join([literal.pred, *map(format_expr, literal.args)]) + ")"


def format_condition(condition: Condition) -> str:
    """A literal or ``(not literal)``."""
    if isinstance(condition, Negation):
        return f"(not {format_literal(condition.literal)})"
    return format_literal(condition)


def format_pattern(pattern: PerceptPattern) -> str:
    parts = [pattern.type] + ([format_expr(pattern.name)] if pattern.name is not None else [])
    for attr, value in pattern.attrs:
        parts += [attr, format_expr(value)]
    return "(" + " ".join(parts) + ")"


def format_action(action: Action) -> str:
    return "(" + " ".join([action.name, *map(format_expr, action.args)]) + ")"


def _number(value: float | int) -> str:
    return format_const(Const(value))


# ------------------------------------------------------------------------------------ layout
#
# Layout works on lists of lines, joined only at the end: a string constant may hold a newline,
# which must not be indented as if it began a line of the program.

Lines = list[str]


def _fill(items: Sequence[str], column: int) -> Lines:
    """``(item item ...)`` opened at ``column``, continued under its first item when too long."""
    if not items:
        return ["()"]
    lines, line = [], "(" + items[0]
    for item in items[1:]:
        if column + len(line) + 1 + len(item) + 1 > WIDTH:
            lines.append(line)
            line = " " * (column + 1) + item
        else:
            line += " " + item
    return lines + [line + ")"]


def _clause(head: str, fields: list[tuple[str, Sequence[str] | str]], comment: str | None,
            one_line_fields: int = 1) -> Lines:
    """A clause ``(head :key value ...)``; a value is an atom (str) or a list of printed items.
    With at most ``one_line_fields`` fields and short enough, it is one line."""
    flat = [f"{key} {value}" if isinstance(value, str) else f"{key} ({' '.join(value)})" for key, value in fields]
    one_line = "(" + " ".join([head, *flat]) + ")"
    if len(fields) <= one_line_fields and len(INDENT) + len(one_line) <= WIDTH:
        return _commented([one_line], comment)
    lines = ["(" + head]
    for key, value in fields:
        if isinstance(value, str):
            lines.append(f" {key} {value}")
        else:
            first, *rest = _fill(value, len(key) + 2)
            lines += [f" {key} {first}", *rest]
    lines[-1] += ")"
    return _commented(lines, comment)


def _commented(lines: Lines, comment: str | None) -> Lines:
    if not comment:
        return lines
    return [f"; {line}".rstrip() for line in comment.strip("\n").splitlines()] + lines


def _form(name: str, items: Iterable[Lines]) -> Lines:
    """A top-level form ``(name item ...)`` with each item on its own lines, indented."""
    lines = [f"({name}"] + [INDENT + line for item in items for line in item]
    return [lines[0] + ")"] if len(lines) == 1 else lines[:-1] + [lines[-1] + ")"]


# ------------------------------------------------------------------------------------ clauses

def _concept(clause: ConceptClause, comment: str | None = None) -> Lines:
    fields: list = []
    if clause.percepts:
        fields.append((":percepts", [format_pattern(p) for p in clause.percepts]))
    if clause.relations:
        fields.append((":relations", _conditions(clause.relations)))
    if clause.tests:
        fields.append((":tests", [format_expr(t) for t in clause.tests]))
    if clause.pivot:
        fields.append((":pivot", [v.name for v in clause.pivot]))
    if clause.tolerance is not None:
        fields.append((":tolerance", _number(clause.tolerance)))
    if clause.threshold is not None:
        fields.append((":threshold", _number(clause.threshold)))
    return _clause(format_literal(clause.head), fields, comment)


def _skill(clause: SkillClause, comment: str | None = None) -> Lines:
    fields: list = []
    if clause.percepts:
        fields.append((":percepts", [format_pattern(p) for p in clause.percepts]))
    if clause.is_operator:
        if clause.start:
            fields.append((":conditions", _conditions(clause.start)))
        if clause.tests:
            fields.append((":tests", [format_expr(t) for t in clause.tests]))
        if clause.effects:
            fields.append((":effects", _conditions(clause.effects)))
        if clause.actions:
            fields.append((":action", format_action(clause.actions[0])))
        else:
            fields.append((":subskills", [format_literal(call) for call in clause.subskills]))
        return _clause(format_literal(clause.head), fields, comment)
    if clause.start:
        fields.append((":start", _conditions(clause.start)))
    if clause.requires:
        fields.append((":requires", _conditions(clause.requires)))
    if clause.tests:
        fields.append((":tests", [format_expr(t) for t in clause.tests]))
    if clause.is_primitive:
        fields.append((":actions", [format_action(a) for a in clause.actions]))
    else:
        fields.append((":subgoals", _conditions(clause.subgoals)))
    if clause.effects:
        fields.append((":effects", _conditions(clause.effects)))
    return _clause(format_condition(clause.head), fields, comment)


def _goal(goal: GoalDef, comment: str | None = None) -> Lines:
    if goal.classic:
        return _commented([format_condition(goal.head)], comment)
    fields: list = []
    if goal.nominate:
        fields.append((":nominate", _conditions(goal.nominate)))
    if goal.priority != 1:
        fields.append((":priority", _number(goal.priority)))
    return _clause(format_condition(goal.head), fields, comment, one_line_fields=2)


def _problem(problem: Problem, comment: str | None = None) -> Lines:
    return _commented(_fill(_conditions(problem.goals), 0), comment)


def _constraint(constraint: Constraint, comment: str | None = None) -> Lines:
    fields: list = [(":type", constraint.type), (":goal-conditions", _conditions(constraint.goal_conditions))]
    if constraint.belief_conditions:
        fields.append((":belief-conditions", _conditions(constraint.belief_conditions)))
    if constraint.type != BINDINGS_CONSTRAINT:
        if constraint.delete:
            fields.append((":delete", _conditions(constraint.delete)))
        if constraint.add:
            fields.append((":add", _conditions(constraint.add)))
    return _clause(f"({constraint.name})", fields, comment)


def _conditions(items: Iterable[Condition]) -> list[str]:
    return [format_condition(c) for c in items]


def format_concept(clause: ConceptClause, comment: str | None = None) -> str:
    """One concept clause (docs/language.md, "Concepts")."""
    return "\n".join(_concept(clause, comment))


def format_skill(clause: SkillClause, comment: str | None = None) -> str:
    """One skill clause, teleoreactive or operator (docs/language.md, "Skills" and "Operators")."""
    return "\n".join(_skill(clause, comment))


def format_goal(goal: GoalDef, comment: str | None = None) -> str:
    """One goal: a classic literal, or ``((head) :nominate (...) :priority P)``."""
    return "\n".join(_goal(goal, comment))


def format_problem(problem: Problem, comment: str | None = None) -> str:
    """One problem of ``(create-problems ...)``: its list of literals."""
    return "\n".join(_problem(problem, comment))


def format_constraint(constraint: Constraint, comment: str | None = None) -> str:
    """One clause of ``(create-constraints ...)``."""
    return "\n".join(_constraint(constraint, comment))


def format_options(options: Options) -> str | None:
    """The ``(options ...)`` form giving every setting that differs from the default, or None."""
    default = Options()
    parts = []
    if options.tolerance != default.tolerance:
        parts.append(f":tolerance {_number(options.tolerance)}")
    if options.combiner != default.combiner:
        parts.append(f":combiner {options.combiner}")
    if options.threshold != default.threshold:
        parts.append(f":threshold {_number(options.threshold)}")
    if options.environment is not None:
        parts.append(f":environment {options.environment}")
    if options.max_path_depth != default.max_path_depth:
        parts.append(f":max-path-depth {options.max_path_depth}")
    keyword = {key: option for option, (key, _) in BUDGET_FIELDS.items()}
    for key, limit in options.budgets:
        parts.append(f"{keyword[key]} {_number(limit)}")
    return "(options " + " ".join(parts) + ")" if parts else None


# ------------------------------------------------------------------------------------ forms

def format_skills(clauses: Iterable[SkillClause], comments: Sequence[str | None] = ()) -> str:
    """A ``(create-skills ...)`` form; ``comments[i]`` (when given) goes above clause ``i``."""
    clauses = list(clauses)
    notes = list(comments) + [None] * (len(clauses) - len(comments))
    return "\n".join(_form("create-skills", (_skill(c, n) for c, n in zip(clauses, notes))))


def format_program(program: Program, comment: str | None = None) -> str:
    """A whole program as `.icr` text (ending with a newline); ``comment`` heads the file."""
    forms: list[Lines] = []
    options = format_options(program.options)
    if options:
        forms.append([options])
    for name, items, one in (("create-concepts", program.concepts, _concept), ("create-skills", program.skills, _skill),
                             ("create-goals", program.goals, _goal), ("create-problems", program.problems, _problem),
                             ("create-constraints", program.constraints, _constraint)):
        if items:
            forms.append(_form(name, map(one, items)))
    text = "\n\n".join("\n".join(form) for form in forms) + "\n"
    return "\n".join(_commented(["", text], comment)) if comment else text
