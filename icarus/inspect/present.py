"""Plain-text presentation of what the runtime answers, for the REPL.

Contract: pure functions from runtime values (goals, beliefs, percepts, query answers, paths,
explanations) to strings. They read values by attribute or key with a few accepted names each
(``literal``/``goal``, ``priority``, ``degree``, ...), so that they stay small and do not depend on
the runtime's classes; anything they do not recognise is shown with ``str``. Numbers print with at
most three decimals.
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping


def field_of(obj: Any, *names: str, default: Any = None) -> Any:
    """The first of ``names`` that ``obj`` has, as an attribute or a mapping key."""
    for name in names:
        if isinstance(obj, Mapping) and name in obj:
            return obj[name]
        if not isinstance(obj, Mapping) and hasattr(obj, name):
            return getattr(obj, name)
    return default


def number(value: Any) -> str:
    """A number with at most three decimals; anything else as text (nil for None)."""
    if isinstance(value, bool):
        return "t" if value else "nil"
    if isinstance(value, float):
        return f"{value:.3f}".rstrip("0").rstrip(".") if value != int(value) else f"{value:.1f}"
    if value is None:
        return "nil"
    return str(value)


def literal_text(obj: Any) -> str:
    """The s-expression text of a literal-like value."""
    text = field_of(obj, "text")
    if isinstance(text, str):
        return text
    lit = field_of(obj, "literal", "goal", "belief", default=obj)
    if isinstance(lit, str):
        return lit
    if isinstance(lit, (tuple, list)):
        return "(" + " ".join(number(v) for v in lit) + ")"
    return str(lit)


def table(headers: list[str], rows: list[list[str]]) -> str:
    """Left-aligned columns separated by two spaces."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(headers, widths)).rstrip()]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    return "\n".join(lines)


def goals_text(goals: Iterable[Any]) -> str:
    """The short-term goals as a table: goal, priority, degree, satisfied, since."""
    rows = []
    for g in goals:
        rows.append([literal_text(g), number(field_of(g, "priority")), number(field_of(g, "degree")),
                     "yes" if field_of(g, "satisfied") else "no",
                     number(field_of(g, "since", "nominated", "first"))])
    if not rows:
        return "no short-term goals"
    return table(["goal", "priority", "degree", "satisfied", "since"], rows)


def beliefs_text(beliefs: Iterable[Any]) -> str:
    """One belief per line with its degree."""
    lines = [f"{literal_text(b)}  {number(float(field_of(b, 'degree', default=1.0)))}" for b in beliefs]
    return "\n".join(lines) if lines else "no beliefs"


def percept_text(p: Any, only: Iterable[str] | None = None) -> str:
    """``(type name attr value ...)`` from a ``(type, name, attrs)`` tuple or an object. With
    ``only`` (the attributes a pattern mentions) the other attributes are left out, and ``...``
    says that there are more (``:percepts TYPE`` shows them all)."""
    if isinstance(p, (tuple, list)) and len(p) == 3:
        kind, name, attrs = p
    else:
        kind, name = field_of(p, "type"), field_of(p, "name")
        attrs = field_of(p, "attrs", "attributes", default={})
    attrs = dict(attrs or {})
    more = False
    if only is not None:
        wanted = list(only)
        more = any(k not in wanted for k in attrs)
        attrs = {k: attrs[k] for k in wanted if k in attrs}
    body = " ".join(f"{k} {number(v)}" for k, v in attrs.items()) + (" ..." if more else "")
    body = body.strip()
    return f"({kind} {name}{' ' + body if body else ''})"


def percept_type(p: Any) -> str:
    """A percept's type, from a tuple or an object."""
    return str(p[0] if isinstance(p, (tuple, list)) else field_of(p, "type")).lower()


def answers_text(query: str, answers: list[Any]) -> str:
    """Each binding of a query with its degree of match, or that nothing matches."""
    if not answers:
        return f"nothing matches {query}"
    lines = []
    for answer in answers:
        bindings = field_of(answer, "bindings", "binding", default=None)
        degree = field_of(answer, "degree", default=None)
        if bindings is None and isinstance(answer, (tuple, list)) and len(answer) == 2:
            bindings, degree = answer
        bindings = bindings or {}
        shown = ", ".join(f"{k if str(k).startswith('?') else '?' + str(k)} = {number(v)}"
                          for k, v in bindings.items())
        lines.append(f"{shown or 'yes'}  degree {number(float(1.0 if degree is None else degree))}")
    return "\n".join(lines)


def paths_text(paths: Iterable[Any], actions: Iterable[Any] = (), program_path: str = "") -> str:
    """The skill paths chosen last cycle, as the cycle record describes them (``goal``, ``skills``
    top to bottom, ``lines`` of their clauses, ``executed``), each with the actions it issued."""
    actions = list(actions)
    blocks = []
    for path in paths:
        goal = literal_text(field_of(path, "goal", default="?"))
        skills = list(field_of(path, "skills", "steps", default=()) or ())
        lines = list(field_of(path, "lines", default=()) or ())
        out = [goal]
        for depth, skill in enumerate(skills, start=1):
            where = f"  ({program_path}:{lines[depth - 1]})" if depth - 1 < len(lines) else ""
            out.append("  " * depth + "-> " + literal_text(skill) + where)
        issued = [a for a in actions if literal_text(field_of(a, "goal", default="")) == goal]
        for action in issued:
            out.append("  " * (len(skills) + 1) + "=> " + action_text(action))
        if field_of(path, "executed", default=True) is False:
            out.append("  " * (len(skills) + 1) + "(not executed: its resources were taken by a higher-priority goal)")
        blocks.append("\n".join(out))
    return "\n".join(blocks) if blocks else "no skill paths (no unsatisfied goal had an executable path)"


def action_text(action: Any) -> str:
    """``(*name arg ...)``."""
    if isinstance(action, str):
        return action
    name = field_of(action, "name", "action")
    args = field_of(action, "args", default=()) or ()
    if name is None:
        return str(action)
    return "(" + " ".join([str(name), *(number(a) for a in args)]) + ")"


def explanation_text(explanation: Any) -> str:
    """A derivation from ``agent.explain``: each deriving clause with its bindings, percepts,
    sub-beliefs and axes with their degrees and how they combined; for a goal, its nomination."""
    if not isinstance(explanation, Mapping):
        return str(explanation)
    literal = explanation.get("literal", "?")
    lines = []
    if "derivations" in explanation:
        derivations = explanation["derivations"]
        lines.append(f"{literal}: {'believed' if explanation.get('believed') else 'not believed'}")
        if not derivations and not explanation.get("goal"):
            lines.append(f"  no clause derives it this cycle; :whynot {literal} says which condition failed")
        for d in derivations:
            lines += _derivation_lines(d)
    elif "holds" in explanation:
        lines.append(f"{literal}: {'holds' if explanation['holds'] else 'does not hold'} "
                     "(a negation holds when no belief matches its literal)")
    if any(line.startswith("    percept  ") and line.endswith(" ...)") for line in lines):
        lines.append("  (a percept shows the attributes its pattern mentions; :percepts TYPE shows them all)")
    goal = explanation.get("goal")
    if goal:
        lines.append(f"  goal {goal['goal']}: nominated by the long-term goal at {goal['nominated_by']}")
        conditions = " ".join(goal.get("conditions", [])) or "nil (always relevant)"
        lines.append(f"    conditions {conditions}")
        lines.append(f"    priority = base priority x degree of the conditions = {goal['computation']}"
                     + ("  (satisfied)" if goal.get("satisfied") else ""))
    return "\n".join(lines)


def _derivation_lines(d: Mapping) -> list[str]:
    kept = "" if d.get("kept", True) else f"  (not above the threshold {number(d.get('threshold'))})"
    lines = [f"  clause at {d.get('where', '?')}: {d.get('head', '')}  degree {number(d.get('degree'))}{kept}"]
    bindings = d.get("bindings") or {}
    if bindings:
        lines.append("    bindings " + ", ".join(f"{k} = {v}" for k, v in bindings.items()))
    patterns = d.get("patterns") or []
    for k, percept in enumerate(d.get("percepts", [])):
        mentioned = patterns[k].get("attrs") if k < len(patterns) and isinstance(patterns[k], Mapping) else None
        lines.append("    percept  " + percept_text(percept, mentioned))
    for relation in d.get("relations", []):
        degree = relation.get("degree")
        lines.append(f"    relation {relation['condition']}  degree {number(degree)}")
    axes = d.get("axes") or []
    for axis in axes:
        lines.append(f"    axis     {axis['axis']}  degree {number(axis['degree'])}")
        parts = axis.get("parts") or []
        if parts:
            lines.append(f"      one axis for the pivot {axis.get('pivot', '?')}: min("
                         + ", ".join(f"{p['axis']} {number(p['degree'])}" for p in parts) + ")")
    if axes:
        values = ", ".join(number(a["degree"]) for a in axes)
        lines.append(f"    combined {d.get('combiner', '?')}({values}) = {number(d.get('degree'))}")
    else:
        lines.append("    crisp: every condition holds, degree 1")
    if d.get("plan"):
        lines.append("    plan     " + "; ".join(d["plan"]))
    return lines


def why_not_text(answer: Any) -> str:
    """The answer of ``agent.why_not``: per clause, the first condition that nothing passed, or
    the degree that stayed at or below the threshold."""
    if not isinstance(answer, Mapping):
        return str(answer)
    literal = answer.get("literal", "?")
    if "holds" in answer:
        if answer["holds"]:
            return f"{literal} holds: no belief matches the negated literal"
        return f"{literal} does not hold: it is contradicted by " + ", ".join(answer.get("because", []))
    if answer.get("defined") is False:
        return f"{literal}: no concept of this program is called `{str(literal).strip('()').split()[0]}`"
    lines = [f"{literal}: {'believed (nothing failed)' if answer.get('believed') else 'not believed'}"]
    if not answer.get("clauses") and answer.get("defined"):
        words = str(literal).strip("()").split()
        lines.append(f"  no clause of `{words[0]}` has {len(words) - 1} argument{'s' if len(words) != 2 else ''}")
    for clause in answer.get("clauses", []):
        failed = clause.get("failed")
        where = clause.get("where", "?")
        if failed is None:
            lines.append(f"  clause at {where}: holds, degree {number(clause.get('degree'))}")
        elif isinstance(failed, Mapping):
            lookup = ""
            if failed.get("keys"):
                lookup = " looked up by " + ", ".join(failed["keys"])
                if failed.get("tests"):
                    lookup += " (the key of " + " ".join(failed["tests"]) + ")"
            lines.append(f"  clause at {where}: first failed {failed.get('kind', 'condition')} "
                         f"{failed.get('condition')}{lookup}")
            seen = clause.get("saw")
            if seen:
                shown = "; ".join(", ".join(f"{k} = {v}" for k, v in binding.items()) for binding in seen)
                lines.append(f"    it saw {shown}")
            elif seen is not None:
                lines.append("    no candidate reached it")
        else:
            lines.append(f"  clause at {where}: {failed}")
            for axis in clause.get("axes") or []:
                lines.append("    " + _axis_text(axis))
                for part in axis.get("parts") or []:
                    lines.append("      " + _axis_text(part))
    return "\n".join(lines)


def _axis_text(axis: Mapping) -> str:
    """``axis (= ?level 10)  degree 0.2: value 2, bound 10, off by 8 (tolerance 10)``."""
    text = f"axis {axis.get('axis')}  degree {number(axis.get('degree'))}"
    if "value" in axis and "bound" in axis:
        text += (f": value {number(axis['value'])}, bound {number(axis['bound'])}, "
                 f"off by {number(axis.get('off_by'))} (tolerance {number(axis.get('tolerance'))})")
    return text
