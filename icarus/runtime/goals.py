"""Reactive goal management: nomination, priorities, retraction and the record of retracted goals.

Contract (docs/language.md, "Goals"): :class:`Nominator` compiles each long-term goal's conditions into a
plan; ``nominate(relations, dirty=None)`` returns this cycle's short-term goals, one per distinct
instantiated literal (highest priority kept), in priority order (ties: the long-term goal's program
order, then the bindings' order). A variable the conditions do not bind stays a variable (``"?x"``).
``dirty`` (inference's keys of what is not exactly last cycle's, ``(1, pred)`` for a relation;
None: unknown) lets a long-term goal none of whose conditions' relations changed nominate again
what it nominated last cycle instead of running, counting the join candidates it counted then, as
an unchanged concept clause does (docs/architecture.md, "The cycle"; ``Nominator.reuse = False``
runs every goal).
:class:`GoalMemory` compares each cycle's goals with the last cycle's to give each a status
(``nominated``, ``kept``, ``retracted``) and keeps a :class:`GoalRecord` per instance that
survives retraction and is reused when the instance is nominated again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..lang.ir import GoalDef, Literal, Negation, Program, Var
from .errors import location
from .functions import UNBOUND
from .plan import Body, Context, compile_plan
from .store import Relation
from .values import const_value, format_literal, sort_key

SATISFIED_DEGREE = 1.0 - 1e-9


def is_var(value: Any) -> bool:
    return isinstance(value, str) and value.startswith("?")


@dataclass
class Goal:
    """A short-term goal: an instantiated literal with its priority, degree and status."""

    literal: tuple
    negated: bool
    priority: float
    degree: float
    satisfied: bool = False
    status: str = "nominated"
    since: int = 0
    source: int = 0  # index of the long-term goal in the program
    text: str = field(default=None, compare=False, repr=False)  # as printed, e.g. ``(at me i-1-1)``; worked out when not given
    key: tuple = field(init=False, compare=False, repr=False)  # ``(negated, literal)``, as goal memories index it

    def __post_init__(self) -> None:
        self.key = (self.negated, self.literal)
        if self.text is None:
            self.text = format_literal(self.literal, self.negated)

    def as_dict(self) -> dict:
        return {"goal": self.text, "priority": self.priority, "degree": self.degree, "satisfied": self.satisfied,
                "status": self.status, "since": self.since}


@dataclass
class GoalRecord:
    """What is remembered of one goal instance, across retractions."""

    first: int
    last: int
    nominations: int = 1  # how many separate runs of nomination it has had
    cycles: int = 0  # cycles it was nominated in total
    path: Any = None  # the skill path it last used (a skills.Path)
    since: int = 0  # first cycle of the current (or last) run of nominations

    def as_dict(self) -> dict:
        return {"first": self.first, "last": self.last, "nominations": self.nominations, "cycles": self.cycles,
                "since": self.since}


def matches_literal(relation: Relation | None, args: tuple) -> list[tuple]:
    """Beliefs of one predicate matching ``args`` (``"?x"`` matches anything, repeated ones alike)."""
    if relation is None or not relation.facts:
        return []
    if not any(is_var(a) for a in args):
        return [args] if args in relation.facts else []
    out = []
    for fact in relation.facts:
        seen: dict[str, Any] = {}
        ok = True
        for a, v in zip(args, fact):
            if is_var(a):
                if seen.setdefault(a, v) != v:
                    ok = False
                    break
            elif a != v:
                ok = False
                break
        if ok:
            out.append(fact)
    return out


def is_satisfied(relations: dict[str, Relation], pred: str, args: tuple, negated: bool) -> bool:
    """A goal holds when a belief matches it with degree 1; a negated goal when none matches
    (matching as :func:`matches_literal`: ``"?x"`` matches anything, repeated ones alike)."""
    relation = relations.get(pred)
    if relation is None:
        return negated
    facts = relation.facts
    for a in args:
        if isinstance(a, str) and a.startswith("?"):
            break
    else:  # no variable: one lookup
        degree = facts.get(args)
        return degree is None if negated else degree is not None and degree >= SATISFIED_DEGREE
    for fact, degree in facts.items():  # (matches_literal's test, without its list)
        seen: dict[str, Any] = {}
        for a, v in zip(args, fact):
            if is_var(a):
                if seen.setdefault(a, v) != v:
                    break
            elif a != v:
                break
        else:
            if negated:
                return False
            if degree >= SATISFIED_DEGREE:
                return True
    return negated


class _LastNomination:
    """What one long-term goal's plan nominated when it last ran, and the join candidates it counted."""

    __slots__ = ("reads", "found", "candidates", "valid")

    def __init__(self, goal: GoalDef) -> None:
        self.reads = frozenset((1, (c.literal if isinstance(c, Negation) else c).pred) for c in goal.nominate)
        self.found: list = []
        self.candidates = 0
        self.valid = False


class Nominator:
    """The compiled long-term goal memory."""

    reuse = True  # nominate again what a goal with unchanged inputs nominated (False: run every goal)

    def __init__(self, program: Program, ctx: Context, combine, is_continuous) -> None:
        self.defs = program.goals
        self.ctx = ctx
        self.plans = []
        self._found: list = []
        self._texts: dict[tuple, tuple] = {}  # goal key -> (the goal as printed, its arguments' sort key): symbols only
        # per long-term goal: (negated, predicate, priority) of its head
        self._heads = [(isinstance(g.head, Negation), g.name, g.priority) for g in program.goals]
        for index, goal in enumerate(program.goals):
            literal = goal.head.literal if isinstance(goal.head, Negation) else goal.head
            names = tuple(t.name for t in literal.args if isinstance(t, Var))
            body = Body(relations=goal.nominate, tolerance=program.options.tolerance)
            plan = compile_plan(body, (), ctx, self._finish(index, goal, literal, combine, is_continuous),
                                is_continuous, extra_vars=names)
            self.plans.append(plan)
        self._labelled = [((g.head, location(program.path, g.span)), plan, _LastNomination(g))
                          for g, plan in zip(program.goals, self.plans)]

    def _finish(self, index: int, goal: GoalDef, literal: Literal, combine, is_continuous):
        graded = any(is_continuous(c.pred) for c in goal.nominate)

        def finish(plan):
            getters = [(plan.slots[t.name], t.name) if isinstance(t, Var) else (None, const_value(t)) for t in literal.args]
            axes = plan.axes
            merge = plan.merge
            found = self._found

            def emit(env):
                args = []
                for slot, x in getters:
                    if slot is None:
                        args.append(x)
                    else:
                        value = env[slot]
                        args.append(x if value is UNBOUND else value)
                degree = (combine(axes) if merge is None else combine(merge(axes))) if graded else 1.0
                if degree > 0.0:
                    found.append((index, tuple(args), degree))
            return emit
        return finish

    def nominate(self, relations: dict[str, Relation], dirty: set | None = None) -> list[Goal]:
        """This cycle's short-term goals, in priority order (``dirty``: see the module docstring)."""
        found = self._found
        found.clear()
        meter = self.ctx.meter
        reuse = self.reuse and dirty is not None
        for label, plan, memo in self._labelled:
            meter.label = label
            if reuse and memo.valid and memo.reads.isdisjoint(dirty) and \
                    meter.candidates + memo.candidates <= meter.next_check:  # no budget check falls inside
                meter.candidates += memo.candidates
                found += memo.found
                continue
            start, before = len(found), meter.candidates
            memo.valid = False  # stays so if the run raises
            plan.run()
            memo.found = found[start:]
            memo.candidates = meter.candidates - before
            memo.valid = True
        best: dict[tuple, Goal] = {}
        orders: dict[tuple, tuple] = {}  # goal key -> its arguments' sort_key
        texts = self._texts
        heads = self._heads
        for index, args, degree in found:
            negated, pred, base = heads[index]
            priority = base * degree
            key = (negated, (pred, *args))
            old = best.get(key)
            if old is None or priority > old.priority:
                known = texts.get(key)
                if known is None:
                    known = (format_literal(key[1], negated), sort_key(args))
                    if all(type(a) is str for a in args):  # symbols: equal keys print and sort alike
                        if len(texts) >= 4096:
                            texts.clear()
                        texts[key] = known
                best[key] = Goal(key[1], negated, priority, degree, source=index, text=known[0])
                orders[key] = known[1]
        goals = list(best.values())
        if len(goals) > 1:  # priority descending, then the long-term goal's program order, then the bindings
            goals.sort(key=lambda g: (-g.priority, g.source, orders[g.key]))
        for g in goals:
            g.satisfied = is_satisfied(relations, g.literal[0], g.literal[1:], g.negated)
        return goals


@dataclass
class GoalMemory:
    """Short-term goals across cycles, with the retained record of every instance ever nominated."""

    current: dict[tuple, Goal] = field(default_factory=dict)
    history: dict[tuple, GoalRecord] = field(default_factory=dict)

    def update(self, goals: list[Goal], cycle: int) -> list[Goal]:
        """Set statuses and records; return this cycle's goals followed by the ones retracted now."""
        previous = self.current
        history = self.history
        now: dict[tuple, Goal] = {}
        kept = 0
        for g in goals:
            key = g.key
            record = history.get(key)
            if key in previous:
                kept += 1
                g.status = "kept"
                record.last = cycle
                record.cycles += 1
            else:
                g.status = "nominated"
                if record is None:
                    record = history[key] = GoalRecord(first=cycle, last=cycle, cycles=1, since=cycle)
                else:
                    record.nominations += 1
                    record.last = cycle
                    record.cycles += 1
                    record.since = cycle
            g.since = record.since
            now[key] = g
        self.current = now
        if kept == len(previous) and len(now) == len(goals):  # (distinct keys) every goal of last cycle is kept
            return list(goals)
        retracted = []
        for key, old in previous.items():
            if key not in now:
                gone = Goal(old.literal, old.negated, old.priority, old.degree, old.satisfied, "retracted",
                            old.since, old.source, old.text)
                retracted.append(gone)
        return list(goals) + retracted

    def retracted(self) -> dict[tuple, GoalRecord]:
        """Records of instances not nominated now."""
        return {k: r for k, r in self.history.items() if k not in self.current}
