"""Teleoreactive execution: finding, keeping and describing skill paths (docs/language.md, "Skills").

Contract: :class:`SkillRunner` ``path_for(goal, previous, keep)`` returns an executable
:class:`Path` for an unsatisfied goal, or None (an impasse). A path is a list of
:class:`PathStep` from the goal's clause down to a primitive clause, whose actions (evaluated,
fully bound) end it; a primitive clause with ``:actions ()`` ends it with no action (the goal
waits). With ``keep``, ``previous`` (last cycle's executed path) is kept level by level while it
stays executable: clauses are not re-entered, so their start conditions are not checked again,
but their percepts and ``:requires`` are, with the object bindings kept and attribute values read
afresh. Without ``keep`` (a goal's record, when last cycle executed no path for it) ``previous``
is a preference: its clauses are tried first and entered with their start conditions checked.
Where the old path no longer works, the search goes on from that level: clauses in program order,
bindings in a deterministic order, satisfied subgoals skipped, no instantiated goal twice. The
search is iterative (no Python recursion); a path deeper than ``max_depth`` levels (the program's
``:max-path-depth``, default :data:`~icarus.lang.ir.MAX_PATH_DEPTH`) is a :class:`RuntimeProblem`
at the clause where it went too deep, naming the goal. A clause none of whose inputs changed
since it was last matched under the same bindings gives the same solutions without running
(see :class:`SkillRunner`); one whose only changed inputs are values it carries into its solution
(:func:`carried`) gives that solution with the new values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from operator import itemgetter
from typing import Any

from ..lang.ir import Condition, Const, Literal, Negation, Program, SkillClause, Var, condition_vars, expr_vars, pattern_vars
from .errors import RuntimeProblem, clause_lines, location
from .functions import UNBOUND, EvalFailure, compile_expr
from .goals import is_satisfied, is_var
from .certify import not_null_of
from .inference import reads_of
from . import codegen
from .plan import Body, Context, compile_plan
from .store import NAME

# A skill clause's plan matches a handful of bindings and emits each through a Python call (the
# generated function saves 1-2 us a run against ~0.4 ms to generate it): its builds run their
# closure chains this many times longer than a concept clause's before they are generated.
SKILL_WARMUP = 16
from .values import ANY, bind_terms, const_value, format_literal, sort_bindings


@dataclass(slots=True)
class PathStep:
    """One level of a path: the goal it serves, the clause chosen and its bindings."""

    goal: tuple  # (negated, literal)
    clause: int  # index into program.skills
    bindings: dict[str, Any] = field(default_factory=dict)

    @property
    def text(self) -> str:
        return format_literal(self.goal[1], self.goal[0])


@dataclass(slots=True)
class Path:
    """A chosen path and the actions its primitive clause produced this cycle."""

    steps: list[PathStep]
    actions: list[tuple[str, tuple]]


_SYMBOLS = frozenset((str,))


def _shape(expr) -> tuple:
    """A key equal for two expressions exactly when they compute alike: their functions, variable
    names and constants, each constant with its type and exact repr (``1`` is not ``1.0``, nor
    ``0.0`` ``-0.0``, nor ``t`` 1), and whether it is a quoted string."""
    if isinstance(expr, Var):
        return ("var", expr.name)
    if isinstance(expr, Const):
        return ("const", type(expr.value), repr(expr.value), expr.is_string)
    return ("call", expr.fn, tuple(_shape(a) for a in expr.args))


def _lit(cond: Condition) -> Literal:
    return cond.literal if isinstance(cond, Negation) else cond


def _shape_of(bindings: dict[str, Any]) -> tuple[tuple, tuple, bool]:
    """``(names, values, symbols)`` of input bindings: the names sorted, their values in that
    order, and whether every value is a symbol (then equal values are equal as keys: a match
    under them may be reused, see :class:`SkillRunner`)."""
    names = tuple(sorted(bindings))
    values = tuple([bindings[n] for n in names])
    return names, values, _SYMBOLS.issuperset(map(type, values))


def carried(clause: SkillClause) -> dict[tuple, tuple]:
    """``{(type, attr): (type, name, variable, nonnull)}`` of the clause's *carried* columns: an
    attribute bound to a variable by the clause's one pattern of its type, the variable in no
    other place that decides whether or how the clause matches (the head, a pattern, a start or
    required condition) and in no test but ``(not (null ?v))`` (``nonnull``) -- only in what the
    solutions carry on (actions, subgoals, effects, subskills). ``name`` is the pattern's name
    term (a variable or None). Why a match whose other inputs did not change needs no run when only
    carried columns moved: see :meth:`SkillRunner._carried_over`."""
    types = [p.type for p in clause.percepts]
    deciding: dict[str, int] = {}  # variable -> occurrences in the head, patterns, start and required
    for cond in (clause.head, *clause.start, *clause.requires):
        for v in condition_vars(cond):
            deciding[v.name] = deciding.get(v.name, 0) + 1
    for pattern in clause.percepts:
        for v in pattern_vars(pattern):
            deciding[v.name] = deciding.get(v.name, 0) + 1
    out = {}
    for pattern in clause.percepts:
        if types.count(pattern.type) != 1 or not (pattern.name is None or isinstance(pattern.name, Var)):
            continue
        for attr, value in pattern.attrs:
            if not isinstance(value, Var) or deciding.get(value.name) != 1:
                continue
            tests = [t for t in clause.tests if any(v.name == value.name for v in expr_vars(t))]
            if all(not_null_of(t) == value.name for t in tests):
                out[(pattern.type, attr)] = (pattern.type, pattern.name, value.name, bool(tests))
    return out


_MISSING = object()


class _LastMatch:
    """A clause's solutions under one set of input bindings, the join candidates counting them
    took, the inference run (``Inference.runs``) they were last known to hold in, and the keys
    of runtime/changes.py the clause reads (None: some are not known to inference's ``dirty``)."""

    __slots__ = ("found", "candidates", "run", "reads")

    def __init__(self, found: list, candidates: int, run: int, reads: frozenset | None) -> None:
        self.found = found
        self.candidates = candidates
        self.run = run
        self.reads = reads

    def holds(self, changes) -> bool:
        """Whether the solutions hold now: found in this inference run, or in the one before with
        nothing the clause reads changed since."""
        runs = changes.runs
        return self.run == runs or (self.run == runs - 1 and self.reads is not None and changes.reuse
                                    and self.reads.isdisjoint(changes.dirty))


class SkillRunner:
    """The compiled skill memory of one program.

    ``changes`` (the agent's :class:`~icarus.runtime.inference.Inference`: its ``runs``,
    ``dirty`` and ``watched``), when given, lets a clause matched under the same symbols as in
    the last or this inference run give the solutions it gave then, without running, when none
    of what it reads changed since: the percept columns of its patterns and the relations of its
    conditions (runtime/changes.py), counting the join candidates it counted then, as an
    unchanged concept clause does, or with the values of its carried columns read afresh when
    only those changed (:meth:`_carried_over`; ``reuse = False`` runs every match)."""

    reuse = True  # give again the solutions of a clause whose inputs did not change (False: run every match)

    def __init__(self, program: Program, ctx: Context, is_continuous, max_depth: int | None = None,
                 changes=None) -> None:
        self.program = program
        self.max_depth = max_depth or program.options.max_path_depth
        self.ctx = ctx
        self.is_continuous = is_continuous
        self.changes = changes
        self._memos: dict[tuple, _LastMatch] = {}  # (clause, entering, names, symbols) -> last solutions
        self.by_head: dict[tuple[bool, str], list[int]] = {}
        for i, clause in enumerate(program.skills):
            if clause.is_operator:
                continue  # operators live in their own namespace and run as intentions (intentions.py)
            self.by_head.setdefault((isinstance(clause.head, Negation), clause.name), []).append(i)
        self._plans: dict[tuple, Any] = {}
        self._labels: dict[int, tuple] = {}  # clause index -> (head, location), for budget messages
        self._solutions: list = []
        self._actions: dict[tuple, list] = {}  # compiled action arguments by (id(action), bound names in order)
        self._shapes: dict[tuple, list] = {}  # the same by (arguments' shapes, names they read): shared
        self._kept_names: dict[int, list] = {}  # id(clause) -> [clause, names a kept path holds on to (sorted), last shape]
        self._heads: dict[tuple, tuple] = {}  # (id(clause), goal) -> (clause, head bindings or None)
        self._goal_heads: dict[tuple, tuple] = {}  # goal -> (_version, the clauses it unifies with: _heads_for)
        self._version = 0  # moved by every add and drop (by_head changes)
        self._head_names: dict[int, list] = {}  # clause index -> its head's variable names
        self._described: dict[tuple, tuple] = {}  # (clause, head symbols) per step -> (heads, clauses, lines)
        self._subgoals: dict[int, list] = {}  # id(clause) -> [clause, its subgoals as templates, ...]: _subgoal_templates
        self._carried: dict[int, dict] = {}  # clause index -> its carried columns (:func:`carried`)

    # ---------------------------------------------------------------- skill memory

    def add(self, clause: SkillClause) -> int:
        """Add a teleoreactive clause to skill memory (after the program's clauses of its head):
        ``self.program`` becomes the program with ``clause`` appended; returns its index."""
        from dataclasses import replace
        index = len(self.program.skills)
        self.program = replace(self.program, skills=(*self.program.skills, clause))
        self._described.clear()  # (a path's lines are the program's: worked out again for the new one)
        self._version += 1
        self.by_head.setdefault((isinstance(clause.head, Negation), clause.name), []).append(index)
        return index

    def drop(self, index: int) -> None:
        """Never try clause ``index`` again (it stays in ``program.skills``, so indexes are stable)."""
        clause = self.program.skills[index]
        heads = self.by_head.get((isinstance(clause.head, Negation), clause.name), [])
        if index in heads:
            heads.remove(index)
            self._version += 1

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
                if len(slots) < 2:
                    def emit(env):
                        sink.append({n: env[s] for n, s in slots if env[s] is not UNBOUND})
                    return emit
                pick = itemgetter(*[s for _, s in slots])

                def emit(env):  # a solution: the clause's variables bound, in the clause's order
                    values = pick(env)
                    if UNBOUND in values:  # (identity first: no value of a program equals UNBOUND)
                        sink.append({n: v for n, v in zip(names, values) if v is not UNBOUND})
                    else:
                        sink.append(dict(zip(names, values)))
                return emit
            plan = self._plans[key] = compile_plan(body, inputs, self.ctx, finish, self.is_continuous, extra_vars=names,
                                                   warmup=SKILL_WARMUP)
        return plan

    def _unify_head(self, clause: SkillClause, goal: tuple) -> dict[str, Any] | None:
        """Bindings the goal gives the clause head; the goal's own variables (``"?x"``) bind nothing.
        Remembered per (clause, goal) for goals of symbols (numbers equal as keys that the runtime
        tells apart, such as 1 and 1.0): callers read the dict, never change it."""
        known = self._head_shape(clause, goal)
        return None if known is None else known[0]

    def _head_shape(self, clause: SkillClause, goal: tuple) -> tuple | None:
        """``(bindings, *their shape)`` of :meth:`_unify_head` (the shape as :meth:`_shape_of` gives
        it, worked out once with the bindings), or None when the head does not unify."""
        key = (id(clause), goal)
        known = self._heads.get(key)
        if known is not None and known[0] is clause:
            return known[1]
        bindings = bind_terms(_lit(clause.head).args, tuple(ANY if is_var(v) else v for v in goal[1][1:]))
        shaped = None if bindings is None else (bindings, *_shape_of(bindings))
        if not all(type(v) is str for v in goal[1]):
            return shaped
        if len(self._heads) >= 4096:
            self._heads.clear()
        self._heads[key] = (clause, shaped)  # the clause is kept, so its id is not reused meanwhile
        return shaped

    def _match_shaped(self, index: int, entering: bool, bindings: dict[str, Any], names: tuple, values: tuple,
                      symbols: bool) -> list[dict[str, Any]]:
        """:meth:`match` with the bindings' shape (:func:`_shape_of`) already worked out (the path
        search works it out once with the bindings it belongs to). The list returned may be the
        one a memo holds (the path search only reads it; :meth:`match` gives a copy)."""
        meter = self.ctx.meter
        label = self._labels.get(index)
        if label is None:
            clause = self.program.skills[index]
            label = self._labels[index] = (clause.head, location(self.program.path, clause.span))
        meter.label = label
        meter.node()  # one search node: a clause tried with the goal's bindings (runtime/budget.py)
        if entering and not self.program.skills[index].start:
            entering = False  # no start conditions: entering it matches what keeping it does (one plan, one memo)
        changes = self.changes
        key = None
        if symbols and changes is not None and self.reuse and changes.dirty is not None:
            key = (index, entering, names, values)  # symbols: equal keys are equal values
            memo = self._memos.get(key)
            if memo is not None and meter.candidates + memo.candidates <= meter.next_check:
                found = memo.found if memo.holds(changes) else self._carried_over(index, memo, names, changes)
                if found is not None:
                    meter.candidates += memo.candidates  # (no budget check falls inside)
                    memo.found, memo.run = found, changes.runs
                    return found
        plan = self._plan(index, entering, names)
        before = meter.candidates
        solutions = self._solutions
        solutions.clear()
        plan.run(values)
        found = solutions[:]
        if len(found) > 1:
            sort_bindings(found)
        if key is not None:
            if memo is None:
                if len(self._memos) >= 4096:
                    self._memos.clear()
                memo = self._memos[key] = _LastMatch(found, 0, 0, self._reads_of(index, entering, changes))
            memo.found, memo.candidates, memo.run = found, meter.candidates - before, changes.runs
        return found

    def _carried_over(self, index: int, memo: _LastMatch, names: tuple, changes) -> list | None:
        """The one solution ``memo`` held last cycle with the values of the clause's carried
        columns (:func:`carried`) read afresh, when those are all that changed of what it reads;
        None when the clause must run.

        Why that is the run's answer: the names of each type it reads (so the percepts' number
        and order) and every other column and relation it reads are last cycle's, so each lookup
        and each test but a carried variable's ``(not (null ...))`` has its outcome of last cycle,
        and counts the same join candidates; a carried variable decides nothing else, so the one
        solution is again the only one, bound as before but for the carried variables, whose
        values are those of the one percept of their pattern's type and name (the solution's).
        A missing attribute, a nil where ``(not (null ...))`` is asked, a carried variable given as
        an input, or a name with no or several percepts are left to a run."""
        if len(memo.found) != 1 or memo.reads is None or memo.run != changes.runs - 1 or not changes.reuse:
            return None
        columns = self._carried.get(index)
        if columns is None:
            columns = self._carried[index] = carried(self.program.skills[index])
        if not columns:
            return None
        old = memo.found[0]
        new = None
        percepts = self.ctx.percepts
        for key in memo.reads.intersection(changes.dirty):
            column = columns.get(key)
            if column is None:
                return None
            type_, name, var, nonnull = column
            if var in names:
                return None
            if name is None:
                rows = percepts.by_type.get(type_, ())
            elif name.name in old:
                rows = percepts.lookup(type_, (NAME,), old[name.name])
            else:
                return None
            if len(rows) != 1:
                return None
            value = rows[0].attrs.get(key[1], _MISSING)
            if value is _MISSING or (nonnull and value is None):
                return None
            if new is None:
                new = dict(old)
            new[var] = value
        return None if new is None else [new]

    def _reads_of(self, index: int, entering: bool, changes) -> frozenset | None:
        """What clause ``index`` reads (``entering``: its start conditions too), as the keys of
        runtime/changes.py; None when a percept column it reads is not one ``changes`` watches."""
        clause = self.program.skills[index]
        reads = reads_of(clause.percepts, (*clause.start, *clause.requires) if entering else clause.requires)
        if not all(k[0] == 1 or k in changes.watched for k in reads):
            return None  # a column no reused concept clause reads: its changes are not known
        return reads

    def match(self, index: int, bindings: dict[str, Any], entering: bool = True) -> list[dict[str, Any]]:
        """Solutions (sorted) of clause ``index``'s percepts, tests and (``entering``: start) conditions
        under ``bindings``; also how operators (:mod:`icarus.runtime.intentions`) match theirs.
        The solutions' dicts may be the ones given before (callers read them, never change them)."""
        return list(self._match_shaped(index, entering, bindings, *_shape_of(bindings)))

    def evaluate_action(self, clause: SkillClause, action, bindings: dict[str, Any]) -> tuple[str, tuple]:
        """``(name, values)`` of one action of ``clause`` under fully binding ``bindings``."""
        return self._action(clause, action, bindings)

    # ---------------------------------------------------------------- paths

    def path_for(self, goal: tuple, previous: list[PathStep] | None = None, keep: bool = True,
                 avoid=None, strict: bool = False) -> Path | None:
        """An executable path for ``goal`` (``(negated, literal)``), or None (an impasse).

        ``previous`` is tried first, level by level: with ``keep`` (last cycle's executed path)
        its clauses are not re-entered, so ``:start`` is not checked again; without (a record's
        path, for a goal that returns) it is only a preference, each clause entered with its
        ``:start`` checked. Where it fails the search goes on in program order.

        ``avoid(clause, bindings, steps)``, when given, is a preference: a path whose primitive
        clause (so bound, under the path's ``steps``) it is true for is taken only when there is
        no other, and not at all when ``strict`` (the solver's skill-memory-first uses it
        to keep the goals already achieved, docs/learning.md).
        """
        if not (previous and previous[0].goal == goal):
            previous = None
        if avoid is not None:
            path = self._walk(goal, previous, keep, avoid)
            if path is not None or strict:
                return path
        return self._walk(goal, previous, keep)

    def _walk(self, goal: tuple, previous: list[PathStep] | None, keep: bool, avoid=None) -> Path | None:
        """The one place where path search steps happen: a depth-first search over an explicit
        stack of frames (goal, its candidate clauses and bindings), so that no path depth depends
        on Python's recursion limit. A frame's candidates are generated lazily; taking one either
        ends the path (a primitive clause), pushes the first unsatisfied subgoal, or is dropped
        (all subgoals hold, or the subgoal is already on the path); an exhausted frame is popped
        and its parent's next candidate is taken."""
        old = previous or []  # the previous path, followed by level (no copies: paths may be deep)
        frames = [(goal, self._candidates(goal, old, 0 if old else None, keep))]
        on_path = {goal}
        steps: list[PathStep] = []
        relations = self.ctx.relations
        skills = self.program.skills
        while frames:
            here, candidates = frames[-1]
            taken = next(candidates, None)
            del steps[len(frames) - 1:]
            if taken is None:
                frames.pop()
                on_path.discard(here)
                continue
            index, bindings, below = taken
            clause = skills[index]
            steps.append(PathStep(here, index, bindings))
            if clause.is_primitive:
                if avoid is not None and avoid(clause, bindings, steps):
                    continue
                return Path(steps, [self._action(clause, a, bindings) for a in clause.actions])
            subgoal = self._subgoal(clause, bindings, relations)
            if subgoal is None or subgoal in on_path:
                continue  # nothing left to do here, or the goal is already on the path: not executable
            if len(frames) >= self.max_depth:
                raise RuntimeProblem(f"the skill path for {format_literal(goal[1], goal[0])} is deeper than "
                                     f"{self.max_depth} levels (here at subgoal {format_literal(subgoal[1], subgoal[0])}); "
                                     "raise the limit with (options :max-path-depth N) if the program means it",
                                     location(self.program.path, clause.span))
            if below is not None and not (below < len(old) and old[below].goal == subgoal):
                below = None
            frames.append((subgoal, self._candidates(subgoal, old, below, keep)))
            on_path.add(subgoal)
        return None

    def _subgoal(self, clause: SkillClause, bindings: dict[str, Any], relations) -> tuple | None:
        """:meth:`first_unsatisfied` in the path search: the subgoal found last time, without
        testing, for the same bindings (the very dict: a reused match gives the one it gave
        before, and no one changes a solution) found in this or the last inference run, with
        none of the subgoals' relations changed since (``relations`` are the run's)."""
        known = self._subgoal_templates(clause)
        last = known[3]
        changes = self.changes
        if last is not None and last[0] is bindings and changes is not None and self.reuse and changes.dirty is not None:
            runs = changes.runs
            if last[1] == runs or (last[1] == runs - 1 and changes.reuse and known[2].isdisjoint(changes.dirty)):
                last[1] = runs
                return last[2]
        subgoal = self.first_unsatisfied(clause, bindings, relations)
        if changes is not None:
            known[3] = [bindings, changes.runs, subgoal]
        return subgoal

    def _subgoal_templates(self, clause: SkillClause) -> list:
        """``[clause, its subgoals as templates, the keys of their relations, the last input and
        answer of _subgoal]``, worked out once per clause."""
        known = self._subgoals.get(id(clause))
        if known is None or known[0] is not clause:
            templates = []
            for sub in clause.subgoals:
                literal = _lit(sub)
                templates.append((isinstance(sub, Negation), literal.pred,
                                  [(True, t.name) if isinstance(t, Var) else (False, const_value(t)) for t in literal.args]))
            reads = frozenset((1, pred) for _, pred, _ in templates)
            known = self._subgoals[id(clause)] = [clause, templates, reads, None]  # the clause keeps its id unique
        return known

    def first_unsatisfied(self, clause: SkillClause, bindings: dict[str, Any], relations) -> tuple | None:
        """The first of ``clause``'s subgoals, instantiated by ``bindings``, that does not hold now
        (``(negated, literal)``; unbound variables stay their names), or None when all hold."""
        for negated, pred, terms in self._subgoal_templates(clause)[1]:
            args = tuple([bindings.get(x, x) if var else x for var, x in terms])
            if not is_satisfied(relations, pred, args, negated):
                return (negated, (pred, *args))
        return None

    def _candidates(self, goal: tuple, previous: list[PathStep], level: int | None, keep: bool):
        """``(clause index, bindings, level of the previous path below)`` for ``goal``: first, when
        ``level`` is given, ``previous[level]``'s clause with its object bindings (kept, or entered
        afresh when not ``keep``), then every clause in program order, entered with its start
        conditions checked (level None: the previous path is left behind)."""
        if level is not None:
            step = previous[level]
            clause = self.program.skills[step.clause]
            if self._head_shape(clause, goal) is not None:
                for bindings in self._match_shaped(step.clause, not keep, *self._kept_shape(clause, step.bindings)):
                    yield step.clause, bindings, level + 1
        for index, given, names, values, symbols in self._heads_for(goal):
            for bindings in self._match_shaped(index, True, given, names, values, symbols):
                yield index, bindings, None

    def _heads_for(self, goal: tuple) -> tuple:
        """``(index, *head shape)`` (see :meth:`_head_shape`) of each clause of ``goal``'s head, in
        program order, that the goal unifies with; remembered per goal of symbols while skill
        memory is unchanged (``add``/``drop`` move ``_version``)."""
        known = self._goal_heads.get(goal)
        if known is not None and known[0] == self._version:
            return known[1]
        skills = self.program.skills
        found = []
        for index in self.by_head.get((goal[0], goal[1][0]), ()):
            head = self._head_shape(skills[index], goal)
            if head is not None:
                found.append((index, *head))
        found = tuple(found)
        if all(type(v) is str for v in goal[1]):
            if len(self._goal_heads) >= 4096:
                self._goal_heads.clear()
            self._goal_heads[goal] = (self._version, found)
        return found

    def _kept_shape(self, clause: SkillClause, bindings: dict[str, Any]) -> tuple:
        """``(bindings, names, values, symbols)``: the object bindings a kept path holds on to (its
        head's, percept names' and start conditions' variables, those ``bindings`` binds) in the
        shape :func:`_shape_of` gives them; the match reads only their names and values."""
        known = self._kept_names.get(id(clause))
        if known is None or known[0] is not clause:
            names = {v.name for v in condition_vars(clause.head)}
            names |= {p.name.name for p in clause.percepts if isinstance(p.name, Var)}
            for cond in clause.start:
                names |= {v.name for v in condition_vars(cond)}
            known = self._kept_names[id(clause)] = [clause, tuple(sorted(names)), None]  # the clause keeps its id unique
        elif known[2] is not None and known[2][0] is bindings:  # the same dict as last time (solutions never change)
            return known[2]
        names = known[1]
        try:
            values = tuple([bindings[n] for n in names])
        except KeyError:  # (a head variable the goal left unbound and the clause does not bind)
            names = tuple([n for n in names if n in bindings])
            values = tuple([bindings[n] for n in names])
        shape = known[2] = (bindings, names, values, _SYMBOLS.issuperset(map(type, values)))
        return shape

    def _action(self, clause: SkillClause, action, bindings: dict[str, Any]) -> tuple[str, tuple]:
        key = (id(action), tuple(bindings))  # the names bound (a solution's, in its plan's order)
        compiled = self._actions.get(key)
        if compiled is None:
            used: dict[str, None] = {}
            for arg in action.args:
                missing = [v.name for v in expr_vars(arg) if v.name not in bindings]
                if missing:
                    raise RuntimeProblem(f"action `{action}` of skill `{clause.head}` has unbound "
                                         f"{'variable' if len(missing) == 1 else 'variables'} {', '.join(missing)}",
                                         location(self.program.path, action.span))
                used.update((v.name, None) for v in expr_vars(arg))
            used = tuple(sorted(used))
            shape = (tuple(_shape(arg) for arg in action.args), used)  # actions of one shape share their code
            compiled = self._shapes.get(shape)
            if compiled is None:
                slots = {n: i for i, n in enumerate(used)}
                compiled = self._shapes[shape] = [[(arg, compile_expr(arg, slots)) for arg in action.args], None, 0, used]
            self._actions[key] = compiled
        closures, fast, runs, used = compiled
        env = [bindings[n] for n in used]
        if fast is None and runs >= codegen.HOT and codegen.GENERATE:  # used often: its arguments generated
            fast = compiled[1] = codegen.generate_values([arg for arg, _ in closures],
                                                         {n: i for i, n in enumerate(used)}) or False
        compiled[2] = runs + 1
        if fast:
            values = fast(env)
            if values is not None:
                return action.name, values
        values = []
        for arg, fn in closures:
            try:
                values.append(fn(env))
            except EvalFailure as failure:
                raise RuntimeProblem(f"action `{action}` of skill `{clause.head}`: cannot evaluate `{arg}` ({failure})",
                                     location(self.program.path, action.span)) from None
        return action.name, tuple(values)

    def describe(self, path: Path, into: dict | None = None) -> dict:
        """The path as the trace records it: printed skill heads top to bottom and their clauses
        (``skills``, ``clauses``, ``lines``, perhaps ``files``), added to ``into`` when given (and
        it returned), else to a new dict. A path of the same clauses with the same symbols in
        their heads as one described before is described as that was (worked out once; the lists
        given are new each time)."""
        key = []
        head_names = self._head_names
        for step in path.steps:
            names = head_names.get(step.clause)
            if names is None:
                literal = _lit(self.program.skills[step.clause].head)
                names = head_names[step.clause] = [t.name for t in literal.args if isinstance(t, Var)]
            bindings = step.bindings
            key.append((step.clause, *[bindings.get(n, n) for n in names]))
        key = tuple(key)
        known = self._described.get(key)
        if known is None:
            heads, clauses = [], []
            for step in path.steps:
                clause = self.program.skills[step.clause]
                literal = _lit(clause.head)
                args = tuple(step.bindings.get(t.name, t.name) if isinstance(t, Var) else const_value(t)
                             for t in literal.args)
                heads.append(format_literal((literal.pred, *args), isinstance(clause.head, Negation)))
                clauses.append(step.clause)
            known = (("skills", heads), ("clauses", clauses), *clause_lines(self.program, clauses).items())
            if all(type(v) is str for k in key for v in k[1:]):  # symbols: equal keys print alike
                if len(self._described) >= 4096:
                    self._described.clear()
                self._described[key] = known
        out = {} if into is None else into
        for name, values in known:
            out[name] = values[:]
        return out
