"""Teleoreactive execution: finding, keeping and describing skill paths (semantics.md §5).

Contract: :class:`SkillRunner` ``path_for(goal, previous)`` returns an executable :class:`Path`
for an unsatisfied goal, or None. A path is a list of :class:`PathStep` from the goal's clause
down to a primitive clause, whose actions (evaluated, fully bound) end it. ``previous`` (last
cycle's path, or the retained record's) is kept level by level while it stays executable:
clauses are not re-entered, so their start conditions are not checked again, but their percepts
and ``:requires`` are, with the object bindings kept and attribute values read afresh. Where the
old path no longer works, the search starts afresh from that level: clauses in program order,
bindings in a deterministic order, satisfied subgoals skipped, no instantiated goal twice.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..lang.ir import Condition, Literal, Negation, Program, SkillClause, Var, condition_vars, expr_vars, pattern_vars
from .errors import RuntimeProblem, location
from .functions import UNBOUND, EvalFailure, compile_expr
from .goals import is_satisfied, is_var
from .plan import Body, Context, compile_plan
from .values import ANY, bind_terms, const_value, format_literal, sort_key


@dataclass
class PathStep:
    """One level of a path: the goal it serves, the clause chosen and its bindings."""

    goal: tuple  # (negated, literal)
    clause: int  # index into program.skills
    bindings: dict[str, Any] = field(default_factory=dict)

    @property
    def text(self) -> str:
        return format_literal(self.goal[1], self.goal[0])


@dataclass
class Path:
    """A chosen path and the actions its primitive clause produced this cycle."""

    steps: list[PathStep]
    actions: list[tuple[str, tuple]]


def _lit(cond: Condition) -> Literal:
    return cond.literal if isinstance(cond, Negation) else cond


class SkillRunner:
    """The compiled skill memory of one program."""

    def __init__(self, program: Program, ctx: Context, is_continuous) -> None:
        self.program = program
        self.ctx = ctx
        self.is_continuous = is_continuous
        self.by_head: dict[tuple[bool, str], list[int]] = {}
        for i, clause in enumerate(program.skills):
            if clause.is_operator:
                continue  # operators live in their own namespace and run as intentions (intentions.py)
            self.by_head.setdefault((isinstance(clause.head, Negation), clause.name), []).append(i)
        self._plans: dict[tuple, Any] = {}
        self._solutions: list = []
        self._actions: dict[tuple, list] = {}  # compiled action arguments by (action, bound names)

    # ---------------------------------------------------------------- matching one clause

    def _clause_vars(self, clause: SkillClause) -> tuple[str, ...]:
        names: dict[str, None] = {}
        for cond in (clause.head, *clause.start, *clause.requires, *clause.subgoals, *clause.effects):
            for v in condition_vars(cond):
                names.setdefault(v.name)
        for p in clause.percepts:
            for v in pattern_vars(p):
                names.setdefault(v.name)
        for e in clause.tests:
            for v in expr_vars(e):
                names.setdefault(v.name)
        for a in clause.actions:
            for e in a.args:
                for v in expr_vars(e):
                    names.setdefault(v.name)
        return tuple(names)

    def _plan(self, index: int, entering: bool, inputs: tuple[str, ...]):
        key = (index, entering, inputs)
        plan = self._plans.get(key)
        if plan is None:
            clause = self.program.skills[index]
            relations = (*clause.start, *clause.requires) if entering else clause.requires
            body = Body(clause.percepts, relations, clause.tests, tolerance=self.program.options.tolerance)
            names = self._clause_vars(clause)
            sink = self._solutions

            def finish(plan):
                slots = [(n, plan.slots[n]) for n in names]

                def emit(env):
                    sink.append({n: env[s] for n, s in slots if env[s] is not UNBOUND})
                return emit
            plan = self._plans[key] = compile_plan(body, inputs, self.ctx, finish, self.is_continuous, extra_vars=names)
        return plan

    def _unify_head(self, clause: SkillClause, goal: tuple) -> dict[str, Any] | None:
        """Bindings the goal gives the clause head; the goal's own variables (``"?x"``) bind nothing."""
        return bind_terms(_lit(clause.head).args, tuple(ANY if is_var(v) else v for v in goal[1][1:]))

    def _match(self, index: int, bindings: dict[str, Any], entering: bool) -> list[dict[str, Any]]:
        names = tuple(sorted(bindings))
        plan = self._plan(index, entering, names)
        self._solutions.clear()
        plan.run([bindings[n] for n in names])
        found = list(self._solutions)
        found.sort(key=lambda b: sort_key(tuple((k, b[k]) for k in sorted(b))))
        return found

    def match(self, index: int, bindings: dict[str, Any], entering: bool = True) -> list[dict[str, Any]]:
        """Solutions (sorted) of clause ``index``'s percepts, tests and (``entering``: start) conditions
        under ``bindings``; also how operators (:mod:`icarus.runtime.intentions`) match theirs."""
        return self._match(index, bindings, entering)

    def evaluate_action(self, clause: SkillClause, action, bindings: dict[str, Any]) -> tuple[str, tuple]:
        """``(name, values)`` of one action of ``clause`` under fully binding ``bindings``."""
        return self._action(clause, action, bindings)

    # ---------------------------------------------------------------- paths

    def path_for(self, goal: tuple, previous: list[PathStep] | None = None) -> Path | None:
        """An executable path for ``goal`` (``(negated, literal)``), keeping ``previous`` where it holds."""
        if previous and previous[0].goal == goal:
            kept = self._continue(goal, previous, ())
            if kept is not None:
                return kept
        return self._search(goal, ())

    def _search(self, goal: tuple, above: tuple) -> Path | None:
        negated, literal = goal
        for index in self.by_head.get((negated, literal[0]), ()):
            clause = self.program.skills[index]
            head = self._unify_head(clause, goal)
            if head is None:
                continue
            for bindings in self._match(index, head, entering=True):
                path = self._descend(goal, index, bindings, above, None)
                if path is not None:
                    return path
        return None

    def _continue(self, goal: tuple, previous: list[PathStep], above: tuple) -> Path | None:
        step = previous[0]
        clause = self.program.skills[step.clause]
        if self._unify_head(clause, goal) is None:
            return None
        kept = self._kept(clause, step.bindings)
        for bindings in self._match(step.clause, kept, entering=False):
            path = self._descend(goal, step.clause, bindings, above, previous[1:])
            if path is not None:
                return path
        return None

    def _kept(self, clause: SkillClause, bindings: dict[str, Any]) -> dict[str, Any]:
        """The object bindings a kept path holds on to: head, percept names and start conditions."""
        names = {v.name for v in condition_vars(clause.head)}
        names |= {p.name.name for p in clause.percepts if isinstance(p.name, Var)}
        for cond in clause.start:
            names |= {v.name for v in condition_vars(cond)}
        return {n: v for n, v in bindings.items() if n in names}

    def _descend(self, goal: tuple, index: int, bindings: dict[str, Any], above: tuple,
                 previous: list[PathStep] | None) -> Path | None:
        clause = self.program.skills[index]
        here = PathStep(goal, index, bindings)
        chain = above + (goal,)
        if clause.is_primitive:
            return Path([here], [self._action(clause, a, bindings) for a in clause.actions])
        relations = self.ctx.relations
        for sub in clause.subgoals:
            literal = _lit(sub)
            args = tuple(bindings.get(t.name, t.name) if isinstance(t, Var) else const_value(t) for t in literal.args)
            subgoal = (isinstance(sub, Negation), (literal.pred, *args))
            if is_satisfied(relations, literal.pred, args, subgoal[0]):
                continue
            if subgoal in chain:
                return None
            below = None
            if previous and previous[0].goal == subgoal:
                below = self._continue(subgoal, previous, chain)
            if below is None:
                below = self._search(subgoal, chain)
            if below is None:
                return None
            return Path([here] + below.steps, below.actions)
        return None  # every subgoal holds but the head does not: nothing left to do here

    def _action(self, clause: SkillClause, action, bindings: dict[str, Any]) -> tuple[str, tuple]:
        names = tuple(sorted(bindings))
        key = (id(action), names)
        compiled = self._actions.get(key)
        where = location(self.program.path, action.span)
        if compiled is None:
            slots = {n: i for i, n in enumerate(names)}
            for arg in action.args:
                missing = [v.name for v in expr_vars(arg) if v.name not in bindings]
                if missing:
                    raise RuntimeProblem(f"action `{action}` of skill `{clause.head}` has unbound "
                                         f"{'variable' if len(missing) == 1 else 'variables'} {', '.join(missing)}",
                                         where)
            compiled = self._actions[key] = [(arg, compile_expr(arg, slots)) for arg in action.args]
        env = [bindings[n] for n in names]
        values = []
        for arg, fn in compiled:
            try:
                values.append(fn(env))
            except EvalFailure as failure:
                raise RuntimeProblem(f"action `{action}` of skill `{clause.head}`: cannot evaluate `{arg}` ({failure})",
                                     where) from None
        return action.name, tuple(values)

    def describe(self, path: Path) -> dict:
        """The path as the trace records it: printed skill heads top to bottom and their clauses."""
        heads, clauses, lines = [], [], []
        for step in path.steps:
            clause = self.program.skills[step.clause]
            literal = _lit(clause.head)
            args = tuple(step.bindings.get(t.name, t.name) if isinstance(t, Var) else const_value(t) for t in literal.args)
            heads.append(format_literal((literal.pred, *args), isinstance(clause.head, Negation)))
            clauses.append(step.clause)
            lines.append(clause.span.line)
        return {"skills": heads, "clauses": clauses, "lines": lines}
