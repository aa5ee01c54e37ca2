"""Warnings about definitions: unused concepts (W0401), unreachable skills (W0402), priorities (W0404).

W0401 and W0402 only apply to programs with goals: a program without goals is a concept library
(or an inference-only program), whose top concepts are its output and whose skills await goals
given at run time.
"""

from __future__ import annotations

from .diagnostics import DiagnosticSink
from .ir import Condition, Negation, Program


def check(program: Program, sink: DiagnosticSink) -> None:
    """Report the definition warnings of ``program``."""
    if program.goals:
        _unused_concepts(program, sink)
        _unreachable_skills(program, sink)
    for goal in program.goals:
        if not goal.priority > 0:
            sink.warning("W0404", f"goal priority {goal.priority} is not a positive number", goal.priority_span or goal.span,
                         "a goal's priority scales with the degree of its conditions; a goal with priority 0 or less "
                         "is ordered after every positive goal and can never outrank one",
                         "give it a positive priority, or remove the goal")


def _pred(condition: Condition) -> str:
    return condition.literal.pred if isinstance(condition, Negation) else condition.pred


def _unused_concepts(program: Program, sink: DiagnosticSink) -> None:
    used: set[str] = set()
    for clause in program.concepts:
        used |= {_pred(r) for r in clause.relations if _pred(r) != clause.name}
    for skill in program.skills:
        used |= {_pred(c) for c in (skill.head, *skill.start, *skill.requires, *skill.subgoals, *skill.effects)}
    for goal in program.goals:
        used |= {_pred(c) for c in (goal.head, *goal.nominate)}
    seen: set[str] = set()
    for clause in program.concepts:
        if clause.name in used or clause.name in seen:
            continue
        seen.add(clause.name)
        sink.warning("W0401", f"concept `{clause.name}` is never used", clause.head.span,
                     "no goal, skill or other concept refers to it; remove it, or use it in a goal's :nominate or a relation")


def _unreachable_skills(program: Program, sink: DiagnosticSink) -> None:
    """Skills whose head no goal reaches, directly or through the subgoals or start conditions of reachable skills."""
    reachable = {_pred(g.head) for g in program.goals}
    frontier = list(reachable)
    by_head: dict[str, list] = {}
    for skill in program.skills:
        by_head.setdefault(skill.name, []).append(skill)
    while frontier:
        name = frontier.pop()
        for skill in by_head.get(name, ()):
            for sub in (*skill.subgoals, *skill.start):  # the problem solver chains on start conditions
                if _pred(sub) not in reachable:
                    reachable.add(_pred(sub))
                    frontier.append(_pred(sub))
    for skill in program.skills:
        if skill.name not in reachable:
            sink.warning("W0402", f"no goal can reach the skill for `{skill.name}`", skill.head.span,
                         "no goal, and no subgoal of a reachable skill, names this concept; the skill can never run",
                         f"add a goal for `{skill.name}`, use it as a subgoal, or remove the skill")
