"""Explanations for people: why a belief holds (or does not), and where a goal's priority came from.

Contract: ``explain(agent, text)`` and ``why_not(agent, text)`` return plain dicts (JSON-able)
computed on demand, off the hot path, by re-running one clause's plan for the given binding
against the agent's last cycle. ``explain`` of a belief lists each deriving clause with its
bindings, matched percepts, sub-beliefs, axes (label and degree; the graded tests on one pivot
variable are one axis, their ``min``, with the tests as ``parts``), the combiner, the combined
degree and the threshold; of a goal, the long-term goal that nominated it and its priority as
``priority x degree``; a goal is found up to renaming its variables; a goal at an impasse last
cycle also gets ``impasse``: each skill clause tried for it and what failed (:func:`skills_tried`). ``why_not`` names, per
clause, the first condition that no candidate passed, with the values its variables had in the
candidates that reached it (``saw``), or, when the best degree stayed at or below the threshold,
each axis with its degree and, for a graded test, the value, the bound and how far apart they are.
"""

from __future__ import annotations

from typing import Any

from ..lang.ir import ConceptClause, Literal, Negation, Var, expr_vars
from .degrees import MIRROR
from .errors import location
from .functions import UNBOUND, EvalFailure, compile_expr
from .inference import body_of
from .plan import Body, compile_plan
from .query import parse_literal
from .values import ANY, bind_terms, const_value, format_literal, format_term


def _head_inputs(clause: ConceptClause, literal: Literal) -> dict[str, Any] | None:
    """The bindings a literal's constants give a clause head (its variables bind nothing)."""
    return bind_terms(clause.head.args, tuple(ANY if isinstance(a, Var) else const_value(a) for a in literal.args))


def _derivations(agent, clause: ConceptClause, inputs: dict[str, Any], probe: bool = False):
    inference = agent.inference
    found: list[dict] = []
    names = tuple(sorted(inputs))

    def finish(plan):
        def emit(env):
            found.append({"env": list(env), "axes": list(plan.axes)})
        return emit
    head_vars = tuple(t.name for t in clause.head.args if isinstance(t, Var))
    ran = inference.plan_of(clause)
    if ran.entry is None:  # never ran (no cycle yet): plan it for the current sizes
        ran.prepare()
    plan = compile_plan(body_of(clause, inference.tolerance), names, inference.ctx, finish, inference.is_continuous,
                        probe=probe, extra_vars=head_vars, sequence=ran.sequence_used)
    plan.run([inputs[n] for n in names])
    return plan, found, ran.describe()


def _value(env, slots, name):
    value = env[slots[name]] if name in slots else UNBOUND
    return None if value is UNBOUND else value


def _instantiate(literal: Literal, env, slots) -> str:
    return format_literal((literal.pred, *_values(literal, env, slots)))


def explain(agent, text: str) -> dict:
    """How a belief was derived, or how a goal was nominated."""
    literal = parse_literal(text)
    goal = _goal_explanation(agent, literal)
    if isinstance(literal, Negation):
        return {"literal": str(literal), "goal": goal, "holds": not agent.query(literal.literal)}
    program = agent.program
    inference = agent.inference
    derivations = []
    for index, clause in enumerate(program.concepts):
        if clause.name != literal.pred or len(clause.head.args) != len(literal.args):
            continue
        inputs = _head_inputs(clause, literal)
        if inputs is None:
            continue
        plan, found, steps = _derivations(agent, clause, inputs)
        threshold = clause.threshold if clause.threshold is not None else program.options.threshold
        graded = inference.is_continuous(clause.name)
        for d in found:
            env = d["env"]
            slots = plan.slots
            degree = inference.combine(plan.axis_values(d["axes"])) if graded else 1.0
            derivations.append({
                "clause": index,
                "where": location(program.path, clause.span),
                "head": _instantiate(clause.head, env, slots),
                "bindings": {n: format_term(env[s]) for n, s in slots.items() if not n.startswith("#") and env[s] is not UNBOUND},
                "percepts": [_percept(env[s]) for s in plan.percept_slots],
                "patterns": _patterns(plan),
                "relations": [_relation(agent, r, env, slots) for r in clause.relations],
                "axes": _axes(plan, d["axes"], clause),
                "combiner": inference.combiner_name,
                "degree": degree,
                "threshold": threshold,
                "kept": degree > threshold,
                "plan": steps,
            })
    return {"literal": str(literal), "believed": bool(agent.query(literal)), "derivations": derivations, "goal": goal}


def _axes(plan, pushed, clause: ConceptClause, detail=None) -> list[dict]:
    """The clause's axes under one derivation: one per group of ``plan.axis_groups``. The graded
    tests on one pivot variable are one axis, the ``min`` of its ``parts`` (each test's degree);
    ``detail(label, degree)`` gives the dict shown for one test or relation."""
    detail = detail or (lambda label, degree: {"axis": label, "degree": degree})
    pivots = [v.name for v in clause.pivot]
    # The plan keeps axes in a canonical order; people read them in the order the clause writes them.
    written = {str(c): k for k, c in reversed(list(enumerate((*clause.tests, *clause.relations))))}
    at = [written.get(label, len(written)) for label in plan.axis_labels]
    out = []
    for group in sorted(plan.axis_groups, key=lambda g: min(at[i] for i in g)):
        if len(group) == 1:
            out.append(detail(plan.axis_labels[group[0]], pushed[group[0]]))
            continue
        parts = [detail(plan.axis_labels[i], pushed[i]) for i in sorted(group, key=lambda i: at[i])]
        first = plan.axis_labels[group[0]]
        pivot = next((p for p in pivots if p in first.replace("(", " ").replace(")", " ").split()), "?")
        out.append({"axis": f"{pivot}: " + " ".join(p["axis"] for p in parts), "pivot": pivot,
                    "degree": min(p["degree"] for p in parts), "parts": parts, "combined": "min"})
    return out


def _patterns(plan) -> list[dict]:
    """The clause's percept patterns in the order of ``percepts`` (the plan's join order), each
    with the attributes it mentions, so a viewer can show just the part of a percept that mattered."""
    return [{"pattern": str(op.node), "attrs": [name for name, _ in op.node.attrs]}
            for op in plan.ops if op.kind == "percept"]


def _percept(p) -> dict:
    return {"type": p.type, "name": format_term(p.name), "attrs": {k: v for k, v in p.attrs.items()}}


def _values(literal: Literal, env, slots) -> tuple:
    """The literal's arguments under a solution (an unbound variable stays its name)."""
    out = []
    for t in literal.args:
        if isinstance(t, Var):
            v = env[slots[t.name]] if t.name in slots else UNBOUND
            out.append(t.name if v is UNBOUND else v)
        else:
            out.append(const_value(t))
    return tuple(out)


def _relation(agent, cond, env, slots) -> dict:
    """A relation of a derivation, instantiated, with the degree it contributed."""
    from .goals import matches_literal
    literal = cond.literal if isinstance(cond, Negation) else cond
    args = _values(literal, env, slots)
    relation = agent.relations.get(literal.pred)
    found = matches_literal(relation, args)
    text = format_literal((literal.pred, *args))
    if isinstance(cond, Negation):
        return {"condition": f"(not {text})", "matches": [format_literal((literal.pred, *f)) for f in found[:5]],
                "degree": 1.0 - max((relation.facts[f] for f in found), default=0.0)}
    return {"condition": text, "degree": max((relation.facts[f] for f in found), default=None)}


def _renamed(args) -> tuple:
    """Arguments with each variable replaced by the position of its first occurrence, so that
    two literals that differ only in their variables' names compare equal."""
    first: dict[str, int] = {}
    return tuple(("?", first.setdefault(a, len(first))) if isinstance(a, str) and a.startswith("?") else a
                 for a in args)


def _goal_explanation(agent, literal) -> dict | None:
    """The current goal the literal names, up to renaming its variables (a goal's unbound
    arguments print as the nominating definition's variable names, e.g. ``?line1``)."""
    negated = isinstance(literal, Negation)
    inner = literal.literal if negated else literal
    typed = [a.name if isinstance(a, Var) else const_value(a) for a in inner.args]
    key = (negated, inner.pred, _renamed(typed))
    for goal in agent.goals:
        if (goal.negated, goal.literal[0], _renamed(goal.literal[1:])) == key:
            definition = agent.program.goals[goal.source]
            impasse = _impasse(agent, goal)
            return {"goal": goal.text, "nominated_by": location(agent.program.path, definition.span),
                    **({"impasse": impasse} if impasse is not None else {}),
                    "conditions": [str(c) for c in definition.nominate], "base_priority": definition.priority,
                    "degree": goal.degree, "priority": goal.priority, "satisfied": goal.satisfied,
                    "computation": f"{definition.priority} x {goal.degree:.6g} = {goal.priority:.6g}"}
    return None


# ---------------------------------------------------------------------------- a goal at an impasse

IMPASSE_DEPTH = 4  # levels of subgoals an impasse explanation follows
IMPASSE_BINDINGS = 3  # bindings of one clause it follows (the rest are counted)


def _bound_text(cond, bindings: dict[str, Any]) -> str:
    """A condition printed with the variables ``bindings`` gives replaced (the others stay names)."""
    negated = isinstance(cond, Negation)
    literal = cond.literal if negated else cond
    if not isinstance(literal, Literal):
        return str(cond)
    args = tuple(bindings.get(a.name, a.name) if isinstance(a, Var) else const_value(a) for a in literal.args)
    return format_literal((literal.pred, *args), negated)


def _first_failed(agent, clause, bindings: dict[str, Any]) -> dict:
    """Which of a skill clause's percepts, ``:start`` or ``:requires`` conditions or tests no
    candidate passed under ``bindings`` (a probed run of its entering plan, as ``why_not``)."""
    body = Body(clause.percepts, (*clause.start, *clause.requires), clause.tests,
                tolerance=agent.program.options.tolerance)
    names = tuple(sorted(bindings))
    plan = compile_plan(body, names, agent.inference.ctx, lambda _plan: (lambda env: None),
                        agent.inference.is_continuous, probe=True)
    plan.run([bindings[n] for n in names])
    op = None
    for k, candidate in enumerate(plan.ops):
        if plan.counts[k] > 0 and plan.counts[k + 1] == 0:
            op = candidate
            break
    if op is None:
        return {"kind": "conditions", "condition": "no one binding satisfies all its conditions together"}
    if op.joined_tests:  # a lookup keyed by equality tests found nothing: those tests failed
        return {"kind": "test", "condition": " ".join(str(test) for test in op.joined_tests)}
    node = op.node
    kind = ("start" if node in clause.start else "requires" if node in clause.requires else
            "percept" if op.kind == "percept" else "test")
    return {"kind": kind, "condition": _bound_text(node, bindings) if kind in ("start", "requires") else str(node)}


def skills_tried(agent, goal: tuple, depth: int = 0, on_path: frozenset = frozenset()) -> list[dict]:
    """For a goal ``(negated, literal)`` with no executable path: each skill clause the path search
    tries for it (program order) and what stopped it -- its head does not match, a percept, test,
    ``:start`` or ``:requires`` condition nothing passed (``failed``), every subgoal already holds,
    its first unsatisfied subgoal is already on the path, or that subgoal's own clauses (``below``,
    followed :data:`IMPASSE_DEPTH` levels deep; ``[]``: no clause has its head). Operators (v3.1
    dialect) whose effects achieve the goal are listed with the condition that keeps them from
    starting."""
    skills, program = agent.skills, agent.program
    relations = agent.relations
    on_path = on_path | {goal}
    negated, literal = goal
    tried: list[dict] = []
    for index in skills.by_head.get((negated, literal[0]), ()):
        clause = program.skills[index]
        entry: dict[str, Any] = {"clause": index, "where": location(program.path, clause.span), "head": str(clause.head)}
        tried.append(entry)
        head = skills._unify_head(clause, goal)
        if head is None:
            entry["failed"] = {"kind": "head", "condition": f"its head does not match {format_literal(literal, negated)}"}
            continue
        solutions = skills.match(index, head, entering=True)
        if not solutions:
            entry["bindings"] = {k: format_term(v) for k, v in sorted(head.items())}
            entry["failed"] = _first_failed(agent, clause, head)
            continue
        if clause.is_primitive:
            entry["executable"] = True
            continue
        entry["tries"] = []
        for bindings in solutions[:IMPASSE_BINDINGS]:
            attempt: dict[str, Any] = {"bindings": {k: format_term(v) for k, v in sorted(bindings.items())}}
            entry["tries"].append(attempt)
            subgoal = skills.first_unsatisfied(clause, bindings, relations)
            if subgoal is None:
                attempt["outcome"] = "every subgoal holds: nothing to do, so no path through it"
                continue
            attempt["subgoal"] = format_literal(subgoal[1], subgoal[0])
            if subgoal in on_path:
                attempt["outcome"] = "this subgoal is already on the path (a path never holds a goal twice)"
            elif depth + 1 >= IMPASSE_DEPTH:
                attempt["outcome"] = f"not followed further (deeper than {IMPASSE_DEPTH} levels)"
            else:
                attempt["below"] = skills_tried(agent, subgoal, depth + 1, on_path)
        entry["more"] = max(0, len(solutions) - IMPASSE_BINDINGS)
    operators = getattr(agent, "operators", None)
    for index, bindings in (operators.achievers(goal) if operators is not None and operators.by_effect else ()):
        clause = program.skills[index]
        entry = {"clause": index, "where": location(program.path, clause.span), "head": str(clause.head),
                 "operator": True, "bindings": {k: format_term(v) for k, v in sorted(bindings.items())}}
        tried.append(entry)
        if operators.applicable(index, bindings):
            entry["executable"] = True
        else:
            entry["failed"] = _first_failed(agent, clause, bindings)
    return tried


def _impasse(agent, goal) -> dict | None:
    """For a goal at an impasse last cycle: the skill clauses tried and what failed, and whether
    the problem solver is working on it."""
    record = getattr(agent, "last_record", None)
    if goal.satisfied or record is None or goal.text not in record.impasses:
        return None
    out: dict[str, Any] = {"cycle": record.cycle, "clauses": skills_tried(agent, goal.key)}
    solver = getattr(agent, "solver", None)
    if solver is not None and solver.current is not None and solver.current.source == f"goal {goal.text}":
        out["solver"] = "the problem solver is working on it (:stack shows how)"
    elif solver is None:
        out["solver"] = "the problem solver is off (--solve would pose it as a problem)"
    return out


def why_not(agent, text: str) -> dict:
    """For each clause of the literal's concept: the first condition that nothing passed."""
    literal = parse_literal(text)
    if isinstance(literal, Negation):
        matches = agent.query(literal.literal)
        return {"literal": str(literal), "holds": not matches,
                "because": [format_literal((literal.pred, *b.values())) for b, _ in matches]}
    program = agent.program
    clauses = []
    for index, clause in enumerate(program.concepts):
        if clause.name != literal.pred or len(clause.head.args) != len(literal.args):
            continue
        inputs = _head_inputs(clause, literal)
        where = location(program.path, clause.span)
        if inputs is None:
            clauses.append({"clause": index, "where": where, "failed": f"head {clause.head} does not unify with {literal}"})
            continue
        plan, found, steps = _derivations(agent, clause, inputs, probe=True)
        if found:
            threshold = clause.threshold if clause.threshold is not None else program.options.threshold
            graded = agent.inference.is_continuous(clause.name)
            degrees = [agent.inference.combine(plan.axis_values(d["axes"])) if graded else 1.0 for d in found]
            best = max(degrees)
            entry = {"clause": index, "where": where, "failed": None if best > threshold else
                     f"degree {best:.6g} is not above the threshold {threshold}", "degree": best, "plan": steps}
            if best <= threshold and graded:
                entry["axes"] = _graded_axes(plan, found[degrees.index(best)], clause, agent.inference.tolerance)
            clauses.append(entry)
            continue
        failed, at = None, None
        for k, op in enumerate(plan.ops):
            if plan.counts[k] > 0 and plan.counts[k + 1] == 0:
                failed, at = _failed(op), k
                break
        if failed is None and plan.ops and plan.counts[0] == 0:
            failed = _failed(plan.ops[0])
        entry = {"clause": index, "where": where, "failed": failed, "plan": steps}
        if at is not None and (plan.ops[at].kind == "test" or plan.ops[at].joined_tests):
            entry["saw"] = _values_seen(agent, clause, plan, at, inputs)
        clauses.append(entry)
    believed = bool(agent.query(literal))
    return {"literal": str(literal), "believed": believed, "clauses": clauses,
            "defined": any(c.name == literal.pred for c in program.concepts)}


SEEN_LIMIT = 5  # at most this many distinct bindings of a failed test's variables are reported


def _failed(op) -> dict:
    """A failed step for people: its kind and condition, and for a lookup its keys and the
    equality tests that became keys (the lookup found nothing, so those tests failed)."""
    out = {"kind": op.kind, "condition": str(op.node)}
    if op.keys:
        out["keys"] = [str(k) for k in op.keys]
    if op.joined_tests:
        out["tests"] = [str(t) for t in op.joined_tests]
    return out


def _values_seen(agent, clause: ConceptClause, plan, at: int, inputs: dict[str, Any]) -> list[dict[str, str]]:
    """The values of the failed test's variables in the candidates that reached it: the
    solutions of the conditions joined before it (the first ``at`` steps of the plan). When the
    failed step is a lookup keyed by equality tests, the values its candidates had without
    those tests (the step itself joined, its tests left out)."""
    failed = plan.ops[at]
    earlier = plan.ops[:at + 1] if failed.joined_tests else plan.ops[:at]
    joined = [t for op in plan.ops[:at] for t in op.joined_tests]
    prefix = Body(tuple(op.node for op in earlier if op.kind == "percept"),
                  tuple(op.node for op in earlier if op.kind in ("relation", "delta", "negation")),
                  tuple(op.node for op in earlier if op.kind in ("test", "graded")) + tuple(joined),
                  frozenset(v.name for v in clause.pivot),
                  clause.tolerance if clause.tolerance is not None else agent.inference.tolerance)
    shown = failed.joined_tests if failed.joined_tests else (failed.node,)
    names = list(dict.fromkeys(v.name for t in shown for v in expr_vars(t)))
    seen: list[dict[str, str]] = []

    def finish(sub):
        def emit(env):
            shown = {n: format_term(_value(env, sub.slots, n)) for n in names}
            if shown not in seen and len(seen) < SEEN_LIMIT:
                seen.append(shown)
        return emit
    keys = tuple(sorted(inputs))
    sub = compile_plan(prefix, keys, agent.inference.ctx, finish, agent.inference.is_continuous, extra_vars=tuple(names))
    sub.run([inputs[n] for n in keys])
    return seen


def _graded_axes(plan, derivation: dict, clause: ConceptClause, tolerance: float) -> list[dict]:
    """Each axis of the best (sub-threshold) derivation with its degree; for a graded test also
    the value of its pivot side, the bound it is compared with and how far the value is from it."""
    env = derivation["env"]
    pivot = {v.name for v in clause.pivot}
    width = clause.tolerance if clause.tolerance is not None else tolerance
    graded: dict[str, Any] = {}
    for op in plan.ops:
        if op.kind == "graded":
            graded.setdefault(str(op.node), op)

    def detail(label: str, degree: float) -> dict:
        axis: dict[str, Any] = {"axis": label, "degree": degree}
        op = graded.get(label)
        if op is not None and len(op.node.args) == 2:
            a, b = op.node.args
            value_side, bound_side, use = (a, b, op.node.fn) if {v.name for v in expr_vars(a)} & pivot \
                else (b, a, MIRROR[op.node.fn])
            try:
                value = compile_expr(value_side, plan.slots)(env)
                bound = compile_expr(bound_side, plan.slots)(env)
            except EvalFailure:
                value = bound = None
            if isinstance(value, (int, float)) and isinstance(bound, (int, float)):
                off = abs(value - bound) if use == "=" else max(0.0, (bound - value) if use in (">", ">=") else
                                                               (value - bound))
                axis.update({"value": value, "bound": bound, "op": use, "off_by": off, "tolerance": width})
        return axis
    return _axes(plan, derivation["axes"], clause, detail)


__all__ = ["explain", "why_not"]
