"""Executing operators (the Lisp ICARUS v3.1 dialect) as *intentions*, one cycle at a time.

Contract (docs/architecture.md, "Operators and intentions"):

- :class:`Operators` ``(program, skills, max_depth=MAX_DEPTH)`` indexes a program's operator
  clauses; ``skills`` is the agent's :class:`~icarus.runtime.skills.SkillRunner`, whose context
  holds this cycle's percepts and beliefs (so every call below reads the current cycle).
- ``applicable(index, bindings)``: the bindings (sorted, deterministic) under which operator
  clause ``index`` can start now: its ``:conditions`` hold, its ``:tests`` pass and its
  ``:percepts`` match, extending ``bindings``.
- ``achievers(goal)``: ``(index, bindings)`` for each operator clause with an effect that unifies
  with ``goal`` (``(negated, (pred, *args))``, ``"?x"`` for the goal's own variables), in program
  order, bound to the goal (the unifier keeps the binding, unlike v3.1).
- ``start(index, bindings)`` and ``call((name, *args))`` begin an :class:`Intention` (failed at
  once, with a reason, when no clause can start); ``retrieve(goal)`` starts the first achiever
  whose conditions hold (skill retrieval), or returns None.
- ``step(intention)``, once per cycle after inference: an :class:`IntentionStep` with the actions
  to execute this cycle (``status == "running"``), or ``"done"``/``"failed"`` with a reason.
  A caller that could not execute the actions (their resources were taken) calls
  ``intention.not_executed()``.

Execution: an intention is a stack of frames, the root operator instance at the bottom. Each
cycle, from the top: a frame whose work is complete is popped (a primitive when its effects
hold, or, with no effects, once its action has run; a macro when its script is exhausted and its
effects hold), passing the variables it bound back to its caller, which moves on to its next
subskill. A primitive then re-checks its conditions (failure aborts the whole intention) and
emits its action, with percept attributes read afresh; a macro calls its next subskill (the first
clause of that name, in program order, whose head unifies and whose conditions hold), which is
pushed and run in the same cycle, so a cycle always ends in a primitive's action or in done or
failed. Macro conditions are checked only when it is called. A macro whose script ends with its
effects false fails. Depth is bounded by ``max_depth`` (no Python recursion).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..lang.ir import Condition, Const, Literal, Negation, Program, SkillClause, Var, condition_vars, expr_vars
from .errors import clause_lines, line_text
from .goals import is_satisfied, is_var
from .values import ANY, bind_terms, const_value, format_literal

MAX_DEPTH = 10_000
"""Frames one intention may stack (an operator calling itself without end fails past this)."""

MAX_WORK = 100_000
"""Frame operations (pushes and pops) one intention may do in one cycle without acting."""


@dataclass
class Frame:
    """One operator instance on an intention's stack."""

    clause: int  # index into program.skills
    bindings: dict[str, Any]  # object bindings kept while it runs: head, conditions, percept names
    call: tuple | None = None  # the caller's call, as values, "?x" for the caller's unbound variables
    next: int = 0  # a macro's next subskill
    acted: bool = False  # a primitive's action has been executed at least once


@dataclass
class IntentionStep:
    """What one cycle of an intention produced."""

    status: str  # "running", "done" or "failed"
    actions: list[tuple[str, tuple]] = field(default_factory=list)
    reason: str = ""


@dataclass
class Intention:
    """An operator instance being executed, with the calls below it (see the module docstring)."""

    frames: list[Frame]
    status: str = "running"
    reason: str = ""
    bindings: dict[str, Any] = field(default_factory=dict)  # the root's bindings, final once done
    cycles: int = 0  # cycles in which it emitted actions
    goal: Any = None  # what the caller started it for (the agent keeps ``(goal key, printed goal)``)
    _acted_before: bool | None = None

    @property
    def running(self) -> bool:
        return self.status == "running"

    def not_executed(self) -> None:
        """Take back this cycle's action: it was not executed (its resources were in use)."""
        if self._acted_before is not None and self.frames:
            self.frames[-1].acted = self._acted_before
            self.cycles -= 1
        self._acted_before = None


def _lit(cond: Condition) -> Literal:
    return cond.literal if isinstance(cond, Negation) else cond


def _instantiate(literal: Literal, bindings: dict[str, Any]) -> tuple:
    """``(pred, *values)`` with the unbound variables kept as their names (``"?x"``)."""
    return (literal.pred, *(bindings.get(t.name, t.name) if isinstance(t, Var) else const_value(t)
                            for t in literal.args))


class Operators:
    """The operator clauses of one program, and the executor of their intentions."""

    def __init__(self, program: Program, skills, max_depth: int = MAX_DEPTH) -> None:
        self.program = program
        self.skills = skills
        self.max_depth = max_depth
        self.by_name: dict[str, list[int]] = {}
        self.by_effect: dict[tuple[bool, str], list[tuple[int, Literal]]] = {}
        self._kept_names: dict[int, frozenset[str]] = {}
        for i, clause in enumerate(program.skills):
            if not clause.is_operator:
                continue
            self.by_name.setdefault(clause.name, []).append(i)
            for effect in clause.effects:
                self.by_effect.setdefault((isinstance(effect, Negation), effect.pred), []).append((i, _lit(effect)))
            names = {v.name for v in condition_vars(clause.head)}
            names |= {p.name.name for p in clause.percepts if isinstance(p.name, Var)}
            for cond in clause.start:
                if isinstance(cond, Literal):
                    names |= {v.name for v in condition_vars(cond)}
            self._kept_names[i] = frozenset(names)

    # ---------------------------------------------------------------- choosing

    def applicable(self, index: int, bindings: dict[str, Any] | None = None) -> list[dict[str, Any]]:
        """Bindings under which operator clause ``index`` can start now (conditions, tests, percepts)."""
        given = {k: v for k, v in (bindings or {}).items() if not is_var(v)}
        return self.skills.match(index, given, entering=True)

    def achievers(self, goal: tuple) -> list[tuple[int, dict[str, Any]]]:
        """Operator clauses with an effect unifying with ``goal``, each bound to it, in program order."""
        negated, literal = goal
        values = tuple(ANY if is_var(v) else v for v in literal[1:])
        found = []
        for index, effect in sorted(self.by_effect.get((negated, literal[0]), ()), key=lambda e: e[0]):
            bindings = bind_terms(effect.args, values)
            if bindings is not None:
                found.append((index, bindings))
        return found

    def retrieve(self, goal: tuple) -> Intention | None:
        """Skill retrieval: an intention for the first achiever of ``goal`` whose conditions hold now."""
        for index, bindings in self.achievers(goal):
            solutions = self.applicable(index, bindings)
            if solutions:
                return self._intention(Frame(index, self._kept(index, solutions[0])))
        return None

    def start(self, index: int, bindings: dict[str, Any] | None = None) -> Intention:
        """An intention for operator clause ``index`` under ``bindings`` (failed when it cannot start)."""
        clause = self.program.skills[index]
        if not clause.is_operator:
            raise ValueError(f"skill clause {index} is not an operator")
        solutions = self.applicable(index, bindings)
        if not solutions:
            head = self._head_text(clause, bindings or {})
            return Intention([], "failed", f"{head} cannot start: {self._why_not(clause, bindings or {})}")
        return self._intention(Frame(index, self._kept(index, solutions[0])))

    def call(self, call: tuple) -> Intention:
        """An intention for an operator call ``(name, *args)`` (``"?x"`` for free arguments)."""
        frame, reason = self._enter(call)
        if frame is None:
            return Intention([], "failed", reason)
        return self._intention(frame)

    def _intention(self, frame: Frame) -> Intention:
        return Intention([frame], bindings=frame.bindings)

    def _kept(self, index: int, solution: dict[str, Any]) -> dict[str, Any]:
        names = self._kept_names[index]
        return {n: v for n, v in solution.items() if n in names}

    def _enter(self, call: tuple) -> tuple[Frame | None, str]:
        """The frame for the first clause a call can start, or None and why not."""
        name = call[0]
        values = tuple(ANY if is_var(v) else v for v in call[1:])
        candidates = self.by_name.get(name, ())
        text = format_literal(call)
        if not candidates:
            return None, f"no operator `{name}` for the call {text}"
        reasons = []
        for index in candidates:
            clause = self.program.skills[index]
            head = bind_terms(clause.head.args, values)
            if head is None:
                continue
            solutions = self.applicable(index, head)
            if solutions:
                return Frame(index, self._kept(index, solutions[0]), call), ""
            reasons.append(f"{line_text(self.program, clause.span)}: {self._why_not(clause, head)}")
        if not reasons:
            return None, f"no clause of `{name}` matches the call {text}"
        return None, f"no clause of `{name}` can start for {text} (" + "; ".join(reasons) + ")"

    # ---------------------------------------------------------------- running

    def step(self, intention: Intention) -> IntentionStep:
        """Advance ``intention`` by one cycle (see the module docstring)."""
        intention._acted_before = None
        if intention.status != "running":
            return IntentionStep(intention.status, [], intention.reason)
        skills = self.program.skills
        frames = intention.frames
        for _ in range(MAX_WORK):
            frame = frames[-1]
            clause = skills[frame.clause]
            if self._complete(frame, clause):
                frames.pop()
                if not frames:
                    intention.bindings = frame.bindings
                    return self._end(intention, "done", f"{self._head_text(clause, frame.bindings)} is done")
                parent = frames[-1]
                self._pass_back(parent, frame, clause)
                parent.next += 1
                continue
            if clause.is_primitive:
                return self._act(intention, frame, clause)
            if frame.next >= len(clause.subskills):
                unmet = self._first_unmet(clause.effects, frame.bindings)
                return self._fail(intention, f"{self._head_text(clause, frame.bindings)} ran all its subskills, "
                                  f"but its effect {unmet} does not hold")
            if len(frames) >= self.max_depth:
                return self._fail(intention, f"operator calls nest deeper than {self.max_depth} "
                                  f"(at {self._head_text(clause, frame.bindings)})")
            call = _instantiate(clause.subskills[frame.next], frame.bindings)
            child, reason = self._enter(call)
            if child is None:
                return self._fail(intention, f"subskill {format_literal(call)} of "
                                  f"{self._head_text(clause, frame.bindings)} cannot start: {reason}")
            frames.append(child)
        return self._fail(intention, f"{MAX_WORK} operator calls in one cycle without an action")

    def _complete(self, frame: Frame, clause: SkillClause) -> bool:
        if clause.is_primitive:
            if not clause.effects:
                return frame.acted
        elif frame.next < len(clause.subskills):
            return False
        return self._first_unmet(clause.effects, frame.bindings) is None

    def _act(self, intention: Intention, frame: Frame, clause: SkillClause) -> IntentionStep:
        solutions = self.applicable(frame.clause, frame.bindings)
        if not solutions:
            return self._fail(intention, f"{self._head_text(clause, frame.bindings)} stopped: "
                              f"{self._why_not(clause, frame.bindings)}")
        bindings = solutions[0]
        action = clause.actions[0]
        missing = sorted({v.name for arg in action.args for v in expr_vars(arg) if v.name not in bindings})
        if missing:
            return self._fail(intention, f"the action {action} of {self._head_text(clause, bindings)} has unbound "
                              f"{'variable' if len(missing) == 1 else 'variables'} {', '.join(missing)}")
        act = self.skills.evaluate_action(clause, action, bindings)
        intention._acted_before = frame.acted
        frame.acted = True
        intention.cycles += 1
        return IntentionStep("running", [act])

    def _pass_back(self, parent: Frame, child: Frame, clause: SkillClause) -> None:
        """Bind the caller's free call arguments to what the finished callee bound them to."""
        for term, value in zip(clause.head.args, (child.call or ())[1:]):
            if not is_var(value):
                continue
            if isinstance(term, Const):
                parent.bindings[value] = const_value(term)
            elif term.name in child.bindings:
                parent.bindings[value] = child.bindings[term.name]

    def _end(self, intention: Intention, status: str, reason: str) -> IntentionStep:
        intention.status = status
        intention.reason = reason
        return IntentionStep(status, [], reason)

    def _fail(self, intention: Intention, reason: str) -> IntentionStep:
        intention.frames.clear()
        return self._end(intention, "failed", reason)

    # ---------------------------------------------------------------- describing

    def _first_unmet(self, conditions, bindings: dict[str, Any]) -> str | None:
        """The first condition that does not hold on its own under ``bindings`` (printed), or None."""
        relations = self.skills.ctx.relations
        for cond in conditions:
            literal = _instantiate(_lit(cond), bindings)
            if not is_satisfied(relations, literal[0], literal[1:], isinstance(cond, Negation)):
                return format_literal(literal, isinstance(cond, Negation))
        return None

    def _why_not(self, clause: SkillClause, bindings: dict[str, Any]) -> str:
        unmet = self._first_unmet(clause.start, bindings)
        if unmet is not None:
            return f"its condition {unmet} does not hold"
        if clause.percepts or clause.tests:
            return "its percepts or tests do not match"
        return "no one binding satisfies all its conditions"

    def _head_text(self, clause: SkillClause, bindings: dict[str, Any]) -> str:
        return format_literal(_instantiate(clause.head, bindings))

    def describe(self, intention: Intention) -> dict:
        """The intention as the trace records a path: printed calls bottom to top and their clauses."""
        skills = self.program.skills
        heads = [self._head_text(skills[f.clause], f.bindings) for f in intention.frames]
        clauses = [f.clause for f in intention.frames]
        return {"skills": heads, "clauses": clauses, **clause_lines(self.program, clauses)}
