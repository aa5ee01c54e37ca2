"""Warnings about definitions: unused concepts (W0401), unreachable skills (W0402) and operators
(W0405), priorities (W0404), joins that are unconstrained cross products (W0407).

W0401, W0402 and W0405 only apply to programs with goals or problems: a program without them is a
knowledge library (or an inference-only program), whose top concepts are its output and whose
skills await goals and problems given at run time (the classic domains pose their problems from
the environment's file).
"""

from __future__ import annotations

from .diagnostics import DiagnosticSink
from .ir import Condition, Const, Literal, Negation, PerceptPattern, Program, condition_vars, expr_vars, pattern_vars


def check(program: Program, sink: DiagnosticSink) -> None:
    """Report the definition warnings of ``program``."""
    if program.goals or program.problems:
        _unused_concepts(program, sink)
        _unreachable_skills(program, sink)
        _unreachable_operators(program, sink)
    for clause in program.concepts:
        _cross_product(clause.head, clause.percepts, clause.relations, clause.tests, sink)
    for skill in program.skills:
        _cross_product(skill.head, skill.percepts, (*skill.start, *skill.requires), skill.tests, sink)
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
        head = () if skill.is_operator else (skill.head,)
        used |= {_pred(c) for c in (*head, *skill.start, *skill.requires, *skill.subgoals, *skill.effects)}
    for goal in program.goals:
        used |= {_pred(c) for c in (goal.head, *goal.nominate)}
    for problem in program.problems:
        used |= {_pred(c) for c in problem.goals}
    for constraint in program.constraints:
        used |= {_pred(c) for c in (*constraint.goal_conditions, *constraint.belief_conditions)}
    seen: set[str] = set()
    for clause in program.concepts:
        if clause.name in used or clause.name in seen:
            continue
        seen.add(clause.name)
        sink.warning("W0401", f"concept `{clause.name}` is never used", clause.head.span,
                     "no goal, skill or other concept refers to it; remove it, or use it in a goal's :nominate or a relation")


def _unreachable_skills(program: Program, sink: DiagnosticSink) -> None:
    """Skills whose head no goal reaches, directly or through the subgoals or start conditions of reachable skills."""
    reachable = {_pred(g.head) for g in program.goals} | {_pred(c) for p in program.problems for c in p.goals}
    frontier = list(reachable)
    by_head: dict[str, list] = {}
    for skill in program.skills:
        if not skill.is_operator:
            by_head.setdefault(skill.name, []).append(skill)
    while frontier:
        name = frontier.pop()
        for skill in by_head.get(name, ()):
            for sub in (*skill.subgoals, *skill.start):  # the problem solver chains on start conditions
                if _pred(sub) not in reachable:
                    reachable.add(_pred(sub))
                    frontier.append(_pred(sub))
    for skill in program.skills:
        if not skill.is_operator and skill.name not in reachable:
            sink.warning("W0402", f"no goal can reach the skill for `{skill.name}`", skill.head.span,
                         "no goal, and no subgoal of a reachable skill, names this concept; the skill can never run",
                         f"add a goal for `{skill.name}`, use it as a subgoal, or remove the skill")


def _unreachable_operators(program: Program, sink: DiagnosticSink) -> None:
    """Operators no goal or problem can reach, as the problem solver chains (docs/solving.md, "Skill chaining").

    A concept is *wanted* when a goal or problem names it, when a reachable skill or operator has
    it in its conditions (skill chaining), or when it is a relation of a wanted concept (concept
    chaining). An operator is reachable when one of its effects names a wanted concept, or when a
    reachable operator calls it in its ``:subskills``.
    """
    operators = program.operators
    if not operators:
        return
    wanted = {_pred(g.head) for g in program.goals} | {_pred(c) for p in program.problems for c in p.goals}
    relations: dict[str, set[str]] = {}
    for clause in program.concepts:
        relations.setdefault(clause.name, set()).update(_pred(r) for r in clause.relations)
    called: set[str] = set()
    reached: set[int] = set()
    changed = True
    while changed:
        changed = False
        for name in list(wanted):
            for sub in relations.get(name, ()):
                if sub not in wanted:
                    wanted.add(sub)
                    changed = True
        for i, skill in enumerate(program.skills):
            if i in reached:
                continue
            if skill.is_operator:
                hit = skill.name in called or any(_pred(e) in wanted for e in skill.effects)
            else:
                hit = skill.name in wanted or any(_pred(e) in wanted for e in skill.effects)
            if not hit:
                continue
            reached.add(i)
            changed = True
            wanted.update(_pred(c) for c in (*skill.start, *skill.requires, *skill.subgoals))
            called.update(call.pred for call in skill.subskills)
    for i, skill in enumerate(program.skills):
        if skill.is_operator and i not in reached:
            sink.warning("W0405", f"no goal or problem can reach the operator `{skill.name}`", skill.head.span,
                         "none of its effects names a concept that a goal, a problem, or a condition of a reachable "
                         "skill needs, and no reachable operator calls it",
                         "give it an effect the problems need, call it from a macro's `:subskills`, or remove it")


def _cross_product(head, percepts, relations, tests, sink: DiagnosticSink) -> None:
    """W0407: a body whose generators fall into unconnected groups that multiply.

    Generators are the percept patterns and positive relations with a variable and no constant
    name; two are connected when they share a variable or a test or negation mentions variables of
    both. The join enumerates the product of the groups' matches: with three or more groups it
    grows as the cube (or a higher power) of the number of objects, as in ``(building ?a)
    (building ?b) (building ?c)``. Two groups (a pair such as ``(block ?x) (block ?y)``) are common
    in classic programs and stay quadratic, so they are not reported.
    """
    gens: list[tuple[str, set[str], str]] = []  # (source, variables, text)
    for p in percepts:
        names = {v.name for v in pattern_vars(p)}
        if names and not isinstance(p.name, Const):
            gens.append((f"percept {p.type}", names, str(p)))
    for r in relations:
        if isinstance(r, Literal):
            names = {v.name for v in condition_vars(r)}
            if names:
                gens.append((f"concept {r.pred}", names, str(r)))
    if len(gens) < 2:
        return
    links = [{v.name for v in expr_vars(t)} for t in tests]
    links += [{v.name for v in condition_vars(r)} for r in relations if isinstance(r, Negation)]
    group = list(range(len(gens)))

    def find(i: int) -> int:
        while group[i] != i:
            group[i] = group[group[i]]
            i = group[i]
        return i
    for i in range(len(gens)):
        for j in range(i + 1, len(gens)):
            if gens[i][1] & gens[j][1] or any(gens[i][1] & link and gens[j][1] & link for link in links):
                group[find(i)] = find(j)
    groups: dict[int, list[int]] = {}
    for i in range(len(gens)):
        groups.setdefault(find(i), []).append(i)
    if len(groups) < 3:
        return
    shown = ", ".join(f"`{gens[members[0]][2]}`" for members in groups.values())
    sink.warning("W0407", f"the conditions of `{head}` form {len(groups)} unconnected groups ({shown}): "
                 "their join is a cross product", getattr(head, "span", None),
                 "its matches grow as the product of the groups' sizes (a power of the number of objects); "
                 "share a variable between the groups or relate them with a test",
                 notes=("a cycle that goes over its budgets stops with an error (docs/reliability.md)",))
