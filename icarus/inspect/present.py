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
    top to bottom, ``lines`` of their clauses and, for clauses not in ``program_path``, ``files``,
    ``executed``), each with the actions it issued."""
    actions = list(actions)
    blocks = []
    for path in paths:
        goal = literal_text(field_of(path, "goal", default="?"))
        skills = list(field_of(path, "skills", "steps", default=()) or ())
        lines = list(field_of(path, "lines", default=()) or ())
        files = list(field_of(path, "files", default=()) or ())
        out = [goal]
        for depth, skill in enumerate(skills, start=1):
            file = (files[depth - 1] if depth - 1 < len(files) else None) or program_path
            where = f"  ({file}:{lines[depth - 1]})" if depth - 1 < len(lines) else ""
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
        impasse = goal.get("impasse")
        if impasse:
            lines.append(f"  at an impasse (cycle {impasse.get('cycle')}): no skill clause or operator gives it an "
                         "executable path")
            clauses = impasse.get("clauses") or []
            if not clauses:
                lines.append(f"    no skill clause has the head {goal['goal']}")
            lines += _tried_lines(clauses, "    ")
            if impasse.get("solver"):
                lines.append(f"  {impasse['solver']}")
    return "\n".join(lines)


FAILED_KIND = {"start": "start condition", "requires": "requires condition", "percept": "percept",
               "test": "test", "head": "head", "conditions": "conditions"}


def _tried_lines(clauses: list[Mapping], pad: str) -> list[str]:
    """The skill clauses tried for a goal at an impasse (``explain``'s ``impasse``), nested by subgoal."""
    lines = []
    for c in clauses:
        kind = "operator" if c.get("operator") else "skill clause"
        failed = c.get("failed")
        title = f"{pad}{kind} at {c.get('where', '?')}: {c.get('head', '')}"
        if isinstance(failed, Mapping) and failed.get("kind") == "head":
            lines.append(f"{title}: {failed.get('condition')}")
            continue
        lines.append(title)
        inner = pad + "  "
        if c.get("bindings"):
            lines.append(f"{inner}bindings {bindings_text(c['bindings'])}")
        if isinstance(failed, Mapping):
            if failed.get("kind") == "conditions":
                lines.append(f"{inner}{failed.get('condition')}")
            else:
                said = FAILED_KIND.get(failed.get("kind"), "condition")
                if c.get("operator") and failed.get("kind") == "start":
                    said = "condition"   # an operator's :conditions
                lines.append(f"{inner}first failed {said} {failed.get('condition')}")
        if c.get("executable"):
            lines.append(f"{inner}its conditions hold now: it can start")
        for attempt in c.get("tries", ()):
            where = f"with {bindings_text(attempt['bindings'])}: " if attempt.get("bindings") else ""
            if "subgoal" in attempt:
                where += f"first unsatisfied subgoal {attempt['subgoal']}"
            where = where.rstrip(": ") or "its conditions hold"
            if attempt.get("outcome"):
                lines.append(f"{inner}{where}: {attempt['outcome']}")
                continue
            lines.append(inner + where)
            below = attempt.get("below")
            if below is not None and not below:
                lines.append(f"{inner}  no skill clause has the head {attempt.get('subgoal')}")
            lines += _tried_lines(below or [], inner + "  ")
        if c.get("more"):
            lines.append(f"{inner}({c['more']} more binding{'s' if c['more'] != 1 else ''} not shown)")
    return lines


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


# ---------------------------------------------------------------------------- the problem solver

def _goals_of(problem: Mapping) -> str:
    goals = " ".join(str(g) for g in problem.get("goals", ()))
    return f"one of {goals}" if problem.get("kind") == "any" else f"({goals})"


def bindings_text(bindings: Mapping | None) -> str:
    """``?x = a, ?y = b`` (``no variables`` when there are none)."""
    if not bindings:
        return "no variables"
    return ", ".join(f"{k} = {number(v)}" for k, v in bindings.items())


def stack_text(step: Mapping | None, cycle: int, results: list[Mapping] = (), queued: list[list[str]] = (),
               choices: Mapping[int, Mapping] | None = None) -> str:
    """The solver's step of the last cycle (the ``solver`` entry of its trace record) as people read it:
    the stack root first, each problem with its goals and, once it has chosen, its focus, the option
    taken with its bindings and whether it is executing; then what the step did and the root's
    counters. ``results``: the finished problems; ``queued``: problems waiting their turn;
    ``choices``: the latest choice per problem id (to say how many candidates were rejected)."""
    choices = choices or {}
    lines: list[str] = []
    stack = list((step or {}).get("stack", ()))
    if not stack:
        lines.append(f"cycle {cycle}: the problem stack is empty")
    else:
        lines.append(f"cycle {cycle}: problem stack, depth {len(stack)} (root first)")
        for depth, problem in enumerate(stack):
            lines.append(f"  [{problem.get('id', '?')}] {_goals_of(problem)}")
            pad = "      "
            if "skill" not in problem:
                below = "" if depth == len(stack) - 1 else " (its subproblem is below)"
                lines.append(pad + "no option chosen yet: the solver chooses its focus next step" + below)
                continue
            doing = "executing" if problem.get("executing") else (
                "subproblem below: its unmet conditions" if depth < len(stack) - 1 else "chosen")
            lines.append(f"{pad}focus {problem.get('focus')}: {problem['skill']}  ({doing})")
            lines.append(f"{pad}bindings {bindings_text(problem.get('bindings'))}")
            path = problem.get("path")
            if path:
                learned = set(path.get("learned", ()))
                steps = [f"{s} [learned clause {c}]" if c in learned else s
                         for s, c in zip(path["skills"], path["clauses"])]
                lines.append(f"{pad}path " + " > ".join(steps))
            made = choices.get(problem.get("id"))
            if made and made.get("rejected"):
                count = len(made["rejected"])
                lines.append(f"{pad}{count} candidate{'s' if count != 1 else ''} rejected at its last choice: "
                             f":rejected {problem.get('id')} says why")
    if step:
        for event in step.get("events", ()):
            lines.append(f"  this cycle: {event}")
        if step.get("problem"):
            lines.append(f"  root problem ({' '.join(step['problem'])}): {step.get('nodes', 0)} nodes, "
                         f"{step.get('failures', 0)} failures, {step.get('backtracks', 0)} backtracks"
                         + (f"; {step['outcome']}" if step.get("outcome") else ""))
    elif not stack:
        lines.append("  (the solver did not work this cycle)")
    for r in results:
        state = "solved" if r.get("solved") else f"not solved: {r.get('reason', '')}"
        lines.append(f"  finished: ({' '.join(r.get('problem', ()))}) {state}, cycles {r.get('first-cycle')}-"
                     f"{r.get('last-cycle')}, {r.get('nodes')} nodes, {r.get('failures')} failures")
    for goals in queued:
        lines.append(f"  queued: ({' '.join(goals)})")
    return "\n".join(lines)


def choice_text(choice: Mapping, cycle: int) -> str:
    """One choice of the solver (the ``choice`` entry of a step): its focus, each candidate in the
    order it was considered with what it covers, clobbers and leaves unmet, marked chosen, rejected
    (with the reason) or ranked below the chosen one; then the other options rejected: before ranking
    (an unchainable condition, contradictory effects) or beyond the candidates listed (12 per focus)."""
    chosen = choice.get("chosen")
    focus = choice.get("focus")
    head = f"problem [{choice.get('problem')}] at cycle {cycle}"
    if chosen:
        head += f": focus {focus}, chose {chosen}"
    else:
        head += ": no option left (the problem failed)"
    lines = [head]
    rejected = list(choice.get("rejected", ()))
    # a rejection of a listed candidate names its position (labels may repeat: two clauses, one head)
    why = {r["candidate"]: r.get("reason") for r in rejected if isinstance(r.get("candidate"), int)}
    picked = choice.get("candidate")
    candidates = list(choice.get("candidates", ()))
    if candidates:
        lines.append("  candidates, best first:")
    for n, c in enumerate(candidates):
        parts = []
        if "covers" in c:
            parts.append(f"covers {c['covers']}, clobbers {c['clobbers']}")
        unmet = c.get("unmet") or []
        parts.append("unmet " + " ".join(unmet) if unmet else "no unmet condition")
        if n == picked:
            verdict = "chosen"
        elif n in why:
            verdict = f"rejected: {why[n]}"
        elif picked is not None and n > picked:
            verdict = "not tried: ranked below the chosen one"
        else:
            verdict = "not taken"
        lines.append(f"    {c.get('skill')} for {c.get('focus')}  ({'; '.join(parts)})  -> {verdict}")
    rest = [r for r in rejected if not isinstance(r.get("candidate"), int)]
    if rest:
        lines.append("  also rejected (not among the candidates listed):")
        for r in rest:
            what = r.get("skill") or "the problem"
            lines.append(f"    {what}{' for ' + str(r['focus']) if r.get('focus') else ''}: {r.get('reason')}")
    if not candidates and not rest:
        lines.append("  no skill or concept clause can achieve its focus")
    return "\n".join(lines)


def learned_text(entries) -> str:
    """Learned clauses (``icarus.runtime.learning.Learned``), each as ``[index] origin``, then its
    ``.icr`` text indented, and why it was dropped when it was."""
    from ..lang.printer import format_skill
    lines = []
    for e in entries:
        state = f"; dropped: {e.dropped}" if e.dropped else (f"; failed {e.failures} time(s)" if e.failures else "")
        lines.append(f"[{e.index}] {e.origin}{state}")
        lines.extend("    " + line for line in format_skill(e.clause).splitlines())
    return "\n".join(lines)
