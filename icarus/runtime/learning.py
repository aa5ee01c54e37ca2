"""Learning teleoreactive skill clauses from the problem solver's solutions (after Langley & Choi,
"Learning recursive control programs from problem solving", JMLR 7, 2006).

Contract (docs/learning.md):

- :func:`compose` ``(record, program, objects)`` turns one entry of ``solver.solutions`` (how a
  focus was achieved, :class:`~icarus.runtime.solver.problems.Choice`) into the teleoreactive
  clauses (``dialect == "teleoreactive"``) it teaches, in the order they must be added, or a
  reason why it teaches nothing. ``objects`` maps the names of the objects perceived that cycle
  to their percept type; only those constants are generalised.

  - *Skill chaining* (goal G, skill S with bindings, its conditions ``start`` that held and the
    ``subgoals`` it had to achieve, in order): head G, ``:start`` the conditions that held,
    ``:subgoals`` the achieved ones then S's step -- S's head for a teleoreactive S (G itself when
    S was chosen by its head: the clause ends by handing G to the clause that achieves it
    directly), or G for an operator S, whose teleoreactive form (:func:`operator_clause`: head G,
    S's percepts, conditions as ``:start``, action, other effects) is composed first. A
    teleoreactive S chosen by its head with nothing to achieve teaches nothing (it is S).
  - *Concept chaining*: head G, ``:start`` the relations that held, ``:subgoals`` the ones
    achieved, in order (for a falsified belief, ``:start`` is the derivation that held and the
    subgoal the relation undone).
  - *Generalisation*: each perceived object becomes one variable throughout the clause, named
    after the variable of S (or of the concept clause) bound to it where there is one, else after
    its type (``?block1``); variables already in the record (``?_other``) stay variables; other
    constants (numbers, ``empty``) stay constants. Every object variable is bound by a percept
    pattern of its type, so objects that appear only in subgoals are bound when the clause is
    entered.
  - A subgoal that no teleoreactive clause achieves is given one from each primitive operator
    with that effect (:func:`operator_clause`); a clause with a subgoal still unreachable is not
    learned.

- :func:`canonical` is a clause with its variables renamed by first appearance: two clauses are
  duplicates when their canonical forms are equal (:class:`Learner` adds no duplicate of a known
  clause, learned or the program's), and :func:`subsumes` says when a known clause does all a new
  one would (the same but for subgoals that held when it was learned, moved to ``:start``): such
  a clause is not added either.
- :class:`Learner` ``(program)`` keeps what an agent learned: ``learn(records, cycle, objects,
  add)`` composes the records' clauses and calls ``add(clause) -> index`` for each new one,
  returning the :class:`Learned` entries and the trace events; ``failed(indexes, cycle, reason)``
  counts a failed execution against each learned clause it used and drops a clause at its
  :data:`MAX_FAILURES`-th failure (``drop(index)`` is called; it is never tried again). Nothing
  here prints.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Callable, Iterable

from ..lang.ir import (Action, Call, Condition, Const, Literal, Negation, PerceptPattern, Program, SkillClause, Var,
                       TELEOREACTIVE)
from .values import const_value, sort_key

MAX_FAILURES = 2
"""A learned clause is dropped from skill memory at its second failed execution."""


@dataclass
class Learned:
    """One learned clause and where it came from."""

    clause: SkillClause
    index: int  # in the agent's program.skills
    goal: str  # the achieved focus it was composed from, e.g. "(holding a)"
    method: str  # "skill", "concept" or "operator" (an operator's teleoreactive form)
    problem: list[str]  # the goals of the problem that focus served
    root: list[str]  # the posed problem being solved
    cycle: int  # the cycle it was learned (the focus was achieved)
    chosen: int  # the cycle the solver chose how to achieve it
    failures: int = 0
    dropped: str | None = None  # why it was dropped, once it was
    written: str | None = None  # for a clause a learned file gave ("file"), the origin its comment says

    @property
    def origin(self) -> str:
        """``learned at cycle 8 from problem ((on a b) (on b c)), achieving (holding a) (skill chaining)``."""
        if self.method == "loaded":
            return "learned before this run (given to the agent)"
        if self.method == "file":
            return f"{self.written} (read from {self.clause.span.file or 'the program'})"
        how = {"skill": "skill chaining", "concept": "concept chaining", "operator": "an operator's form"}[self.method]
        return (f"learned at cycle {self.cycle} from problem ({' '.join(self.root)}), achieving {self.goal} "
                f"({how}, chosen at cycle {self.chosen})")

    def as_dict(self) -> dict:
        from ..lang.printer import format_skill
        out = {"clause": format_skill(self.clause), "index": self.index, "goal": self.goal, "method": self.method,
               "problem": self.root, "cycle": self.cycle, "chosen": self.chosen, "failures": self.failures}
        if self.dropped is not None:
            out["dropped"] = self.dropped
        return out


# ------------------------------------------------------------------------------ composing


def _parse(text: str) -> Condition:
    from .query import parse_literal
    return parse_literal(text)


def _lit(c: Condition) -> Literal:
    return c.literal if isinstance(c, Negation) else c


def _map(c: Condition, fn: Callable) -> Condition:
    lit = _lit(c)
    new = Literal(lit.pred, tuple(fn(a) for a in lit.args))
    return Negation(new) if isinstance(c, Negation) else new


def _instantiate(c: Condition, bindings: dict[str, Any]) -> Condition:
    return _map(c, lambda a: Const(bindings[a.name]) if isinstance(a, Var) and a.name in bindings else a)


def _same(a: Condition, b: Condition) -> bool:
    return canonical_condition(a) == canonical_condition(b)


def canonical_condition(c: Condition) -> tuple:
    lit = _lit(c)
    return (isinstance(c, Negation), lit.pred,
            tuple(("?", a.name) if isinstance(a, Var) else const_value(a) for a in lit.args))


def operator_clause(op: SkillClause, effect: Condition) -> SkillClause:
    """The teleoreactive form of primitive operator ``op`` for one of its effects: head ``effect``,
    the operator's percepts and tests, its conditions as ``:start``, its action, its other effects."""
    return SkillClause(head=effect, percepts=op.percepts, start=op.start, tests=op.tests, actions=op.actions,
                       effects=tuple(e for e in op.effects if e is not effect), dialect=TELEOREACTIVE, primitive=True)


def _effect_for(op: SkillClause, goal: Condition, bindings: dict[str, Any]) -> Condition | None:
    """The effect of ``op`` that, under ``bindings``, is ``goal``."""
    want = canonical_condition(goal)
    for e in op.effects:
        if canonical_condition(_instantiate(e, bindings)) == want:
            return e
    for e in op.effects:  # the goal's own variables (a problem's ?any) bind nothing
        g = canonical_condition(_instantiate(e, bindings))
        if g[:2] == want[:2] and all(x == y or (isinstance(y, tuple) and y[:1] == ("?",))
                                     for x, y in zip(g[2], want[2])):
            return e
    return None


def _filled(goal: Condition, achieved: list[Condition]) -> Condition:
    """``goal`` with its variables (a problem's ``?_ball``) replaced by the objects the skill
    achieved it with: the first of ``achieved`` that matches it, so the head names the object
    its subgoals work on."""
    want = canonical_condition(goal)
    for c in achieved:
        have = canonical_condition(c)
        if have[:2] == want[:2] and all(x == y or isinstance(y, tuple) for x, y in zip(have[2], want[2])):
            lit = _lit(goal)
            args = tuple(a if not isinstance(a, Var) or isinstance(b, Var) else b
                         for a, b in zip(lit.args, _lit(c).args))
            new = Literal(lit.pred, args)
            return Negation(new) if isinstance(goal, Negation) else new
    return goal


class _Generaliser:
    """Constants of perceived objects -> variables, one per object (see the module docstring)."""

    def __init__(self, objects: dict[Any, str], preferred: dict[str, Any], taken: set[str]) -> None:
        self.objects = objects
        self.names: dict[Any, str] = {}
        self.order: list[Any] = []
        self.taken = set(taken)
        self.preferred: dict[Any, str] = {}
        for var, value in sorted(preferred.items()):
            if value in objects and value not in self.preferred and not var.startswith("?_") and var not in taken:
                self.preferred[value] = var
        self.counts: dict[str, int] = {}

    def var(self, value: Any) -> Var:
        name = self.names.get(value)
        if name is None:
            name = self.preferred.get(value)
            if name is None or name in self.taken:
                base = "?" + "".join(ch if ch.isalnum() or ch in "-_" else "-" for ch in self.objects[value])
                n = self.counts.get(base, 0)
                while True:
                    n += 1
                    name = f"{base}{n}"
                    if name not in self.taken:
                        break
                self.counts[base] = n
            self.names[value] = name
            self.taken.add(name)
            self.order.append(value)
        return Var(name)

    def term(self, t):
        if isinstance(t, Const):
            value = const_value(t)
            if value in self.objects and not t.is_string:
                return self.var(value)
        return t

    def condition(self, c: Condition) -> Condition:
        return _map(c, self.term)

    def percepts(self) -> tuple[PerceptPattern, ...]:
        return tuple(PerceptPattern(self.objects[v], Var(self.names[v]), ()) for v in self.order)


def _vars_in(conds: Iterable[Condition]) -> set[str]:
    return {a.name for c in conds for a in _lit(c).args if isinstance(a, Var)}


@dataclass
class Composed:
    """What one solution record teaches: clauses (in the order to add them) with their method."""

    clauses: list[tuple[SkillClause, str]] = field(default_factory=list)
    reason: str | None = None  # why nothing (more) was learned


def compose(record: dict, program: Program, objects: dict[Any, str]) -> Composed:
    """The clauses one solution record teaches (see the module docstring)."""
    out = Composed()
    goal = _parse(record["goal"])
    start = [_parse(s) for s in record["start"]]
    subgoals = [_parse(s) for s in record["subgoals"]]
    bindings = dict(record.get("bindings") or {})
    method = record["method"]
    step: Condition | None = None
    if method == "skill":
        skill = program.skills[record["clause"]]
        if skill.is_operator:
            if not skill.actions:
                out.reason = "a macro operator has no teleoreactive form"
                return out
            effect = _effect_for(skill, goal, bindings)
            if effect is None:
                out.reason = f"no effect of the operator is {record['goal']}"
                return out
            out.clauses.append((operator_clause(skill, effect), "operator"))
            if not subgoals:
                return out  # executed at once: its teleoreactive form is all there is to learn
            goal = _filled(goal, [_instantiate(effect, bindings)])
            step = goal
        else:
            step = _instantiate(skill.head, bindings)
            goal = _filled(goal, [step, *(_instantiate(e, bindings) for e in skill.effects)])
            if not subgoals and _same(step, goal):
                out.reason = "achieved by one skill with nothing to achieve first: that skill is the clause"
                return out
    elif not subgoals:
        out.reason = "nothing had to be achieved"
        return out
    existing = _vars_in([goal, *start, *subgoals, *([step] if step is not None else [])])
    gen = _Generaliser(objects, bindings, existing)
    head = gen.condition(goal)
    starts = [gen.condition(s) for s in start]
    steps = [gen.condition(s) for s in subgoals]
    if step is not None:
        steps.append(gen.condition(step))
    clause = SkillClause(head=head, percepts=gen.percepts(), start=tuple(starts), subgoals=tuple(steps),
                         dialect=TELEOREACTIVE)
    out.clauses.append((clause, method))
    return out


def canonical(clause: SkillClause) -> SkillClause:
    """``clause`` with its variables renamed ``?1``, ``?2``... by first appearance (spans dropped)."""
    names: dict[str, Var] = {}

    def v(t):
        if isinstance(t, Var):
            if t.name not in names:
                names[t.name] = Var(f"?{len(names) + 1}")
            return names[t.name]
        if isinstance(t, Const):
            return Const(t.value, t.is_string)
        if isinstance(t, Call):
            return Call(t.fn, tuple(v(a) for a in t.args))
        return t

    def cond(c):
        return _map(c, v)

    def pattern(p: PerceptPattern):
        return PerceptPattern(p.type, v(p.name) if p.name is not None else None, tuple((a, v(x)) for a, x in p.attrs))

    head = cond(clause.head)
    percepts = tuple(pattern(p) for p in clause.percepts)
    start = tuple(cond(c) for c in clause.start)
    requires = tuple(cond(c) for c in clause.requires)
    tests = tuple(v(t) for t in clause.tests)
    subgoals = tuple(cond(c) for c in clause.subgoals)
    actions = tuple(Action(a.name, tuple(v(x) for x in a.args)) for a in clause.actions)
    effects = tuple(cond(c) for c in clause.effects)
    return SkillClause(head=head, percepts=percepts, start=start, requires=requires, tests=tests, subgoals=subgoals,
                       actions=actions, effects=effects, dialect=clause.dialect,
                       subskills=tuple(cond(s) for s in clause.subskills), primitive=clause.is_primitive)


def subsumes(general: SkillClause, special: SkillClause) -> bool:
    """Whether canonical clause ``general`` does what canonical ``special`` does wherever it
    applies: the same head, percepts and tests, no actions, ``special``'s subgoals those of
    ``general`` in order with some left out, and those left out, with all of ``general``'s start
    conditions, among ``special``'s start conditions (a subgoal that held is skipped)."""
    if (general.head != special.head or general.percepts != special.percepts or general.tests != special.tests
            or general.actions or special.actions or general.requires != special.requires
            or len(special.subgoals) >= len(general.subgoals)):
        return False
    start = set(special.start)
    if not set(general.start) <= start:
        return False
    rest = iter(general.subgoals)
    for sub in special.subgoals:
        for g in rest:
            if g == sub:
                break
            if g not in start:
                return False
        else:
            return False
    return all(g in start for g in rest)


def is_self_delegating(clause: SkillClause) -> bool:
    """A clause whose subgoals end with its own head: once the rest hold, another clause achieves it."""
    return not clause.is_operator and bool(clause.subgoals) and _same(clause.subgoals[-1], clause.head)


# ------------------------------------------------------------------------------ the learner


class Learner:
    """What one agent learned (see the module docstring)."""

    def __init__(self, program: Program) -> None:
        self.learned: list[Learned] = []
        self.by_index: dict[int, Learned] = {}
        self._known: set[SkillClause] = {canonical(s) for s in program.skills if not s.is_operator}
        self.program = program

    def register(self, program: Program, origins: dict[int, str]) -> None:
        """Clauses of ``program`` a learned file gave (``program.learned``: index -> the origin its
        comment says): learned ones, counted and dropped like the others, not written again."""
        for index, origin in sorted(origins.items()):
            clause = program.skills[index]
            entry = Learned(clause, index, str(clause.head), "file", [], [], 0, 0, written=origin)
            self.learned.append(entry)
            self.by_index[index] = entry

    def preload(self, clauses: Iterable[SkillClause], add: Callable[[SkillClause], int]) -> None:
        """Clauses learned before (another run's, from a file): skill memory treats them as learned."""
        for clause in clauses:
            key = canonical(clause)
            if key in self._known:
                continue
            self._known.add(key)
            index = add(clause)
            entry = Learned(clause, index, str(clause.head), "loaded", [], [], 0, 0)
            self.learned.append(entry)
            self.by_index[index] = entry

    def _achievable(self, program: Program, subgoal: Condition) -> bool:
        key = (isinstance(subgoal, Negation), _lit(subgoal).pred)
        return any((isinstance(s.head, Negation), s.name) == key for i, s in enumerate(program.skills)
                   if not s.is_operator and not (i in self.by_index and self.by_index[i].dropped))

    def learn(self, records: Iterable[dict], cycle: int, root: list[str], objects: dict[Any, str],
              program: Callable[[], Program], add: Callable[[SkillClause], int]) -> tuple[list[Learned], list[dict]]:
        """Compose and add the clauses of ``records`` (solutions achieved this cycle); ``program()``
        is the agent's program as it stands (learned clauses included)."""
        new: list[Learned] = []
        events: list[dict] = []
        for record in records:
            composed = compose(record, program(), objects)
            for clause, method in composed.clauses:
                missing = [s for s in clause.subgoals if not self._achievable(program(), s)]
                for subgoal in missing:
                    self._operator_forms(subgoal, record, cycle, root, program, add, new, events)
                unreachable = [s for s in clause.subgoals if not self._achievable(program(), s)]
                if unreachable:
                    events.append({"event": "not learned", "goal": record["goal"],
                                   "reason": f"no skill achieves its subgoal {unreachable[0]}"})
                    continue
                self._add(clause, method, record, cycle, root, add, new, events)
            if composed.reason is not None and not composed.clauses:
                events.append({"event": "not learned", "goal": record["goal"], "reason": composed.reason})
        return new, events

    def _operator_forms(self, subgoal, record, cycle, root, program, add, new, events) -> None:
        want = canonical_condition(subgoal)
        for op in program().skills:
            if not op.is_operator or not op.actions:
                continue
            for e in op.effects:
                if canonical_condition(e)[:2] == want[:2]:
                    self._add(operator_clause(op, e), "operator", record, cycle, root, add, new, events)

    def _add(self, clause, method, record, cycle, root, add, new, events) -> None:
        key = canonical(clause)
        if key in self._known or any(subsumes(known, key) for known in self._known):
            events.append({"event": "duplicate", "goal": record["goal"], "method": method})
            return
        self._known.add(key)
        index = add(clause)
        entry = Learned(clause, index, record["goal"], method, list(record.get("problem", ())), list(root), cycle,
                        (record.get("cycles") or [cycle])[0])
        self.learned.append(entry)
        self.by_index[index] = entry
        new.append(entry)
        from ..lang.printer import format_skill
        events.append({"event": "learned", "goal": record["goal"], "method": method, "index": index,
                       "head": str(clause.head), "clause": format_skill(clause)})

    def failed(self, indexes: Iterable[int], cycle: int, reason: str, drop: Callable[[int], None]) -> list[dict]:
        """Count a failed execution against each learned clause among ``indexes``; drop those at
        :data:`MAX_FAILURES`. Returns the trace events."""
        events = []
        for index in sorted(set(indexes)):
            entry = self.by_index.get(index)
            if entry is None or entry.dropped:
                continue
            entry.failures += 1
            event = {"event": "failed", "index": index, "goal": entry.goal, "reason": reason,
                     "failures": entry.failures}
            if entry.failures >= MAX_FAILURES:
                entry.dropped = f"failed {entry.failures} times (last at cycle {cycle}: {reason})"
                drop(index)
                event["event"] = "dropped"
            events.append(event)
        return events

    @property
    def active(self) -> list[Learned]:
        return [e for e in self.learned if not e.dropped]


__all__ = ["Learner", "Learned", "compose", "canonical", "subsumes", "operator_clause", "is_self_delegating",
           "MAX_FAILURES"]
