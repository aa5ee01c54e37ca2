"""Inference: bottom-up, stratified, to a fixpoint, with continuous matching (docs/language.md,
"What a program means"; docs/architecture.md, "The cycle").

Contract: ``Inference(program, combiner=None, tolerance=None)`` compiles every concept clause
into join plans once; ``run(observed)`` recomputes all beliefs from one cycle's percepts (a list
of :class:`~icarus.runtime.values.Observed`) and returns ``{pred: Relation}``. Strata come from
:func:`icarus.lang.deps.strata` (dependencies first); a recursive component is evaluated
semi-naively: after a first round over full relations, each round joins one recursive relation
against only the facts that were new in the previous round. No belief supports itself: inside a
recursive component a belief keeps the degree of the round in which it is first derived (the
highest among that round's derivations); later rounds add beliefs but never raise one, so a
combiner that is not a t-norm cannot lift a degree round a cycle in the data (docs/language.md, "Continuous matching").
"""

from __future__ import annotations

from operator import itemgetter
from typing import NamedTuple

from ..lang.deps import strata
from ..lang.ir import ConceptClause, Const, Literal, Negation, Program, Var
from .budget import Budgets, Meter
from .certify import CELL, Column, cell_key, cells, certified
from .changes import PerceptColumns, fingerprint, plain, same_as_plain
from .codegen import ConceptTail
from .degrees import COMBINERS
from .errors import RuntimeProblem, location
from .functions import UNBOUND
from .plan import Body, Context, Plan, _nothing, compile_plan
from .planner import size_class
from .store import NAME, PerceptIndex, Relation
from .values import const_value, sort_key

MAX_ROUNDS = 100_000  # a safety net for fixpoints; real programs stop long before
_NONE = ((), ())  # the record of a clause that derives nothing (most runs, in the city)
_CLASSES = [size_class(n) for n in range(4096)]  # the size class of a number of percepts, looked up


class Belief(NamedTuple):
    """One inferred belief: ``literal`` such as ``("on", "a", "b")`` and its ``degree`` in (0, 1].

    A named tuple (no per-belief object beyond the tuple itself): ``Belief(literal, degree)``."""

    literal: tuple
    degree: float = 1.0


def continuous_concepts(program: Program) -> set[str]:
    """Concepts with a pivot in some clause, or depending (positively or through not) on one."""
    result = {c.name for c in program.concepts if c.pivot}
    changed = True
    while changed:
        changed = False
        for c in program.concepts:
            if c.name not in result and any(r.pred in result for r in c.relations):
                result.add(c.name)
                changed = True
    return result


def body_of(clause: ConceptClause, tolerance: float) -> Body:
    return Body(clause.percepts, clause.relations, clause.tests, frozenset(v.name for v in clause.pivot),
                clause.tolerance if clause.tolerance is not None else tolerance)


class _ClausePlans:
    """A clause's full plan and, inside a recursive component, one semi-naive variant per recursive relation."""

    def __init__(self, clause: ConceptClause, full: Plan, variants: list[Plan]) -> None:
        self.clause = clause
        self.full = full
        self.variants = variants
        self.label = (clause.head, "")  # (head, location) for budget messages (runtime/budget.py)


def reads_of(patterns, conditions) -> frozenset[tuple]:
    """The keys of :mod:`icarus.runtime.changes` that a clause with these percept ``patterns`` and
    relation ``conditions`` reads: ``(type, NAME)`` and ``(type, attr)`` for each pattern and
    attribute it mentions, ``(type, attr, "raw")`` where it compares one with a quoted string, and
    ``(1, pred)`` for each condition's predicate (skill clauses' reads too, runtime/skills.py)."""
    reads: set[tuple] = set()
    for p in patterns:
        reads.add((p.type, NAME))
        for attr, value in p.attrs:
            reads.add((p.type, attr))
            if isinstance(value, Const) and value.is_string:
                reads.add((p.type, attr, "raw"))
    for r in conditions:
        reads.add((1, (r.literal if isinstance(r, Negation) else r).pred))
    return frozenset(reads)


class _LastRun:
    """A clause of a non-recursive component as ``Inference.run`` visits it, and what it read and
    derived when it last ran: its full plan, the plan's sources (``Plan.source_keys``) and the
    meter's label; the keys of :mod:`icarus.runtime.changes` it reads, the arguments and degrees
    it derived in order (``record``: ``_NONE`` for none; whether it is ``plain``, else its
    :func:`~icarus.runtime.changes.fingerprint`), and the join candidates it counted. Its
    certified columns (``cells``: ``{(type, attr): Cuts}``) it reads as their cells
    (:func:`~icarus.runtime.certify.cell_key`)."""

    __slots__ = ("label", "plan", "sources", "width", "pred", "cells", "reads", "record", "plain", "blob",
                 "candidates", "valid")

    def __init__(self, plans: _ClausePlans, tolerance: float) -> None:
        clause = plans.clause
        self.label = plans.label
        self.plan = plans.full
        self.sources = plans.full.source_keys
        self.width = plans.full._width  # of its env (fixed for the plan's life)
        self.pred = clause.name
        # a certified column (runtime/certify.py) is read as its cells: the clause is rerun when a
        # value crosses one of the points its tests compare with, not whenever it moves
        self.cells = certified(clause, tolerance)
        self.reads = frozenset(cell_key(key, self.cells[key]) if key in self.cells else key
                               for key in reads_of(clause.percepts, clause.relations))
        self.record: tuple = _NONE  # (arguments, degrees)
        self.plain = True  # whether == tells the record apart exactly (runtime/changes.py)
        self.blob: bytes | None = None  # else its fingerprint
        self.candidates = 0
        self.valid = False

    def keep(self, record: tuple) -> bool:
        """Keep ``record``, what the clause derived in this run; True when that is not exactly
        what it derived when it last ran (as fingerprints tell values apart), or the memo was not
        valid. (``Inference.run`` calls it only when the record is not the last one itself.)"""
        last, self.record = self.record, record
        blob = None
        if self.plain:
            if self.valid and same_as_plain(record, last):
                return False
        else:
            blob = fingerprint(record)
            if self.valid and blob is not None and blob == self.blob:
                return False
        self.valid = True
        self.plain = plain(record)
        self.blob = None if self.plain else blob if blob is not None else fingerprint(record)
        return True


class _Component:
    """One component of the strata as ``Inference.run`` visits it: its clauses' plans and, for a
    non-recursive one, their memos (``fulls``, :class:`_LastRun`), the keys its clauses read, whether every memo is
    valid, the join candidates they count together and the relation they derived (None: none),
    so that reusing its relation whole asks nothing of the memos."""

    __slots__ = ("recursive", "plans", "fulls", "preds", "keys", "pred", "key", "reads", "label", "valid",
                 "candidates", "relation", "readers")

    def __init__(self, recursive: bool, plans: list, fulls: list, preds: tuple, reads: frozenset | None) -> None:
        self.recursive = recursive
        self.plans = plans
        self.fulls = fulls
        self.preds = preds
        self.keys = tuple((1, pred) for pred in preds)  # the relations' keys of dirty and size classes
        self.pred = preds[0]
        self.key = self.keys[0]
        self.reads = reads
        self.label = fulls[-1].label if fulls else None  # its last clause's (the meter's label after it)
        self.valid = False  # every memo valid (none of its runs raised since it last ran whole)
        self.candidates = 0
        self.relation: Relation | None = None
        self.readers: tuple = ()  # the components and memos that read its relation (Inference._readers)


class Inference:
    """The compiled concept memory of one program (see the module docstring)."""

    reuse = True  # add again what an unchanged clause derived last cycle (False: run every clause)

    def __init__(self, program: Program, combiner: str | None = None, tolerance: float | None = None) -> None:
        self.program = program
        self.combiner_name = combiner or program.options.combiner
        if self.combiner_name not in COMBINERS:
            raise ValueError(f"unknown combiner {self.combiner_name!r}; choose one of {', '.join(COMBINERS)}")
        self.combine = COMBINERS[self.combiner_name]
        self.tolerance = float(tolerance) if tolerance is not None else program.options.tolerance
        if self.tolerance <= 0:
            raise ValueError("the tolerance must be positive")
        self.continuous = continuous_concepts(program)
        self.ctx = Context()
        self.ctx.meter = Meter(Budgets.from_options(program.options))
        self._sink: list | None = None  # in a recursive round, new facts wait here
        self.components: list[tuple[bool, list[_ClausePlans]]] = []
        self._by_clause: dict[int, _ClausePlans] = {}
        self._component_preds: list[tuple[str, ...]] = []
        self._fulls: list[list] = []
        self._type_classes: dict = {}  # (0, type) -> size class of its percepts, last cycle
        self._type_shape: tuple | None = None  # the types last cycle in order, and their classes
        self._relation_classes: dict = {}  # (1, pred) -> size class of its relation, as it last ran
        by_name: dict[str, list[ConceptClause]] = {}
        for clause in program.concepts:
            by_name.setdefault(clause.name, []).append(clause)
        layers = strata(program)
        for names, recursive in zip(layers.components, layers.recursive):
            members = set(names)
            plans = []
            for name in names:
                for clause in by_name[name]:
                    full = self._compile(clause)
                    variants = []
                    if recursive:
                        positives = [r for r in clause.relations if isinstance(r, Literal)]
                        variants = [self._compile(clause, delta_at=i) for i, r in enumerate(positives) if r.pred in members]
                    plans.append(_ClausePlans(clause, full, variants))
                    plans[-1].label = (clause.head, location(program.path, clause.head.span))
                    self._by_clause[id(clause)] = plans[-1]
            self.components.append((recursive, plans))
            self._fulls.append([] if recursive else [_LastRun(p, self.tolerance) for p in plans])
            self._component_preds.append(tuple(names))
        columns: dict[str, set[str]] = {}
        raw: dict[str, set[str]] = {}
        cuts: dict[tuple, list] = {}  # a cell key -> the cuts of every clause that reads it
        for fulls in self._fulls:
            for last in fulls:
                for key, where in last.cells.items():
                    cuts.setdefault(cell_key(key, where), []).append(where)
                for key in last.reads:
                    if key[0] != 1:
                        columns.setdefault(key[0], set())
                        if key[1] != NAME:
                            (raw if key[2:] == ("raw",) else columns).setdefault(key[0], set()).add(key[1])
        self._columns = PerceptColumns(columns, raw)
        # (the columns its cells follow, type, attr, Column, cell key) of each certified column:
        # it follows its own column and those its same-row points read
        self._cell_columns = []
        for cell in sorted(cuts, key=repr):
            column = Column(cuts[cell])
            follows = frozenset([cell[:2], *((cell[0], attr) for attr in column.attrs)])
            self._cell_columns.append((follows, cell[0], cell[1], column, cell))
        self._cells: dict[tuple, list] = {}  # a certified column's cell key -> its cells last cycle
        self._idle_cells: set[tuple] = set()  # cell keys whose readers all ran anyway the last time
        # The percept keys ``dirty`` reports on (relations, ``(1, pred)``, are all reported): the
        # columns of clauses that may be reused (runtime/skills.py reuses skill matches by them),
        # and their cells for the certified ones.
        percept_reads = [key for fulls in self._fulls for last in fulls for key in last.reads if key[0] != 1]
        self.watched = frozenset(percept_reads).union(map(_column, percept_reads))
        self._component_reads = [frozenset().union(*(memo.reads for memo in fulls)) if not recursive else None
                                 for (recursive, _plans), fulls in zip(self.components, self._fulls)]
        self._steps = [_Component(recursive, plans, fulls, preds, reads)
                       for (recursive, plans), fulls, preds, reads in zip(self.components, self._fulls,
                                                                          self._component_preds, self._component_reads)]
        # A key of ``dirty`` -> the non-recursive components and memos that read it
        readers: dict[tuple, list] = {}
        for component in self._steps:
            for memo in component.fulls:
                for key in memo.reads:
                    reached = readers.setdefault(key, [])
                    for reader in (component, memo):
                        if reader not in reached:
                            reached.append(reader)
        self._readers = {key: tuple(reached) for key, reached in readers.items()}
        for component in self._steps:
            component.readers = self._readers.get(component.key, ())
        self._touched: dict[frozenset, frozenset] = {}  # changed percept columns -> _touched_by them
        # the label of the last clause, which the meter holds after the last component (reused or run)
        self._last_label = self._steps[-1].plans[-1].label if self._steps else None
        # After a run: the keys of what is not exactly last cycle's (percept columns, (1, pred) for
        # relations: every relation not in it holds last cycle's beliefs, degrees and order; and
        # the cell keys whose cells changed, of those some clause that did not run anyway reads);
        # None before the first run and while a run is under way (so also after one that raised).
        self.dirty: set | None = None
        self._finished = True  # the last run returned (False while one runs, and after one raised)
        self.runs = 0  # calls of run(), those that raised too: ``dirty`` compares run ``runs`` with the one before
        self._record: tuple[list, list] | None = None  # where emit notes what a running clause derives

    def is_continuous(self, pred: str) -> bool:
        return pred in self.continuous

    def plan_of(self, clause: ConceptClause) -> Plan:
        """The full (non-delta) plan of one of the program's clauses, as it last ran."""
        return self._by_clause[id(clause)].full

    def _compile(self, clause: ConceptClause, delta_at: int | None = None, probe: bool = False,
                 inputs: tuple[str, ...] = (), finish=None) -> Plan:
        body = body_of(clause, self.tolerance)
        head_vars = tuple(t.name for t in clause.head.args if isinstance(t, Var))
        return compile_plan(body, inputs, self.ctx, finish or self._emitter(clause), self.is_continuous,
                            delta_at=delta_at, probe=probe, extra_vars=head_vars)

    def _emitter(self, clause: ConceptClause):
        """The finish step of a clause plan: build the head, combine the axes, store if above threshold."""
        pred = clause.name
        threshold = clause.threshold if clause.threshold is not None else self.program.options.threshold
        combine = self.combine
        graded = self.is_continuous(pred)
        where = location(self.program.path, clause.head.span)
        ctx = self.ctx

        def finish(plan: Plan):
            getters = []
            for term in clause.head.args:
                if isinstance(term, Var):
                    getters.append((True, plan.slots[term.name]))
                else:
                    getters.append((False, const_value(term)))
            axes = plan.axes
            merge = plan.merge
            slots_only = all(is_slot for is_slot, _ in getters)
            indexes = tuple(x for _, x in getters)
            # The head's arguments as a tuple in one C call where they are all slots.
            if slots_only and len(indexes) > 1:
                pick = itemgetter(*indexes)
            elif slots_only and indexes:
                only = indexes[0]
                pick = lambda env: (env[only],)  # noqa: E731
            elif slots_only:
                pick = lambda env: ()  # noqa: E731
            else:
                pick = lambda env: tuple([env[x] if is_slot else x for is_slot, x in getters])  # noqa: E731

            def emit(env):
                args = pick(env)
                if UNBOUND in args:
                    raise RuntimeProblem(f"concept `{clause.head}` has a head variable that no percept or "
                                         "positive relation binds", where)
                degree = (combine(axes) if merge is None else combine(merge(axes))) if graded else 1.0
                if degree > threshold:
                    if self._sink is not None:
                        self._sink.append((pred, args, degree))
                    else:
                        relation = ctx.relations.get(pred)
                        if relation is None:
                            relation = ctx.relations[pred] = Relation()
                        relation.add(args, degree)
                        record = self._record
                        if record is not None:
                            record[0].append(args)
                            record[1].append(degree)
            # the same, for generated functions to write out (runtime/codegen.py)
            emit.inline = ConceptTail(pred=pred, getters=getters, graded=graded, combine=combine, merge=merge,
                                      axes=axes, threshold=threshold, owner=self, ctx=ctx, relation_type=Relation)
            return emit
        return finish

    def run(self, observed: list) -> dict[str, Relation]:
        """All beliefs for one cycle's percepts: ``{pred: Relation}``."""
        ctx = self.ctx
        self.runs += 1
        self.dirty = None
        if not self._finished:
            self._forget()
        self._finished = False
        settled = ctx.settled
        ctx.settled = None
        ctx.percepts = index = PerceptIndex(observed)
        ctx.relations = relations = {}
        ctx.delta = {}
        self._record = None  # (a run that raised last cycle may have left its own)
        # A plan whose sources (percept types, relations) are all in the size class they were in
        # last cycle keeps its build without computing its sizes (see plan.Plan.prepare). ``changed``
        # holds the sources whose class changed (None: every plan plans, on the first cycle).
        by_type = index.by_type
        last = self._type_classes
        classes = dict(self._relation_classes)  # a relation reused whole keeps last cycle's class
        try:  # the types in order and their classes: mostly last cycle's (then so is every class)
            shape = (tuple(by_type), list(map(_CLASSES.__getitem__, map(len, by_type.values()))))
        except IndexError:  # a type with more percepts than the table
            shape = None
        if shape is not None and shape == self._type_shape:
            seen = last
            changed = set()
        else:
            seen = {(0, t): size_class(len(ps)) for t, ps in by_type.items()}
            changed = {k for k, c in seen.items() if last.get(k) != c}
            changed.update(k for k in last if k not in seen)
        if not last and not classes:
            changed.add(None)  # the first cycle: every plan plans
        everything = None in changed
        meter = ctx.meter
        meter.start()  # a cycle's budgets start with its inference (runtime/budget.py)
        meter.relations = relations
        # A clause none of whose inputs changed since last cycle derives what it derived then
        # (runtime/changes.py): that is added again instead of running it. ``dirty`` holds the
        # percept columns, their cells and the relations ((1, pred)) that are not exactly last
        # cycle's; ``touched`` the components and memos that read one of them (``_readers``, kept
        # as keys join ``dirty``: a component only reads relations of components before it).
        reuse = self.reuse
        readers = self._readers
        if reuse:
            dirty = self._columns.changed(index)
            touched = set(self._touched_by(dirty))
            if self._cell_columns:
                self._cells_changed(dirty, by_type, touched)
        else:
            dirty, touched = set(), None
        # The meter's count is kept in a local between runs (plans add to ``meter.candidates``,
        # and ``meter.check`` moves ``next_check``, only while one runs); its label is set before
        # each run and, for the final check, to the last clause's (what a reused one would set).
        candidates = meter.candidates
        next_check = meter.next_check
        for component in self._steps:
            if component.recursive:
                meter.candidates = candidates
                self._fixpoint(component.plans)
                candidates, next_check = meter.candidates, meter.next_check
                for key in component.keys:
                    if key not in dirty:
                        dirty.add(key)
                        if reuse:
                            touched.update(readers.get(key, ()))
                for pred, key in zip(component.preds, component.keys):
                    _reclass(relations.get(pred), key, classes, changed)
                continue
            if reuse and component.valid and component not in touched and \
                    candidates + component.candidates <= next_check:
                # every clause unchanged: last cycle's relation itself (or none), in its class
                candidates += component.candidates
                relation = component.relation
                if relation is not None:
                    relations[component.pred] = relation
                continue
            # (a run that raises leaves memos and components as they were: the next run forgets them all)
            total = 0
            derived = False  # whether the component's relation differs from last cycle's
            for memo in component.fulls:
                if reuse and memo.valid and memo not in touched and \
                        candidates + memo.candidates <= next_check:  # no budget check falls inside
                    candidates += memo.candidates
                    total += memo.candidates
                    args, degrees = memo.record
                    if args:
                        relation = relations.get(memo.pred)
                        if relation is None:
                            relation = relations[memo.pred] = Relation()
                        add = relation.add
                        for a, degree in zip(args, degrees):
                            add(a, degree)
                    continue
                # Plan.run without its frame: prepare when a source's size class moved, then the entry
                meter.label = memo.label
                plan = memo.plan
                entry = plan.entry
                if entry is None or changed and (everything or not memo.sources.isdisjoint(changed)):
                    plan.prepare()
                    entry = plan.entry
                if entry is _nothing:  # a source is empty: it derives nothing
                    record = _NONE
                    memo.candidates = 0
                else:
                    meter.candidates = candidates
                    self._record = record = ([], [])
                    entry([UNBOUND] * memo.width)
                    if not record[0]:
                        record = _NONE
                    memo.candidates = count = meter.candidates - candidates
                    total += count
                    candidates, next_check = meter.candidates, meter.next_check
                if (record is not memo.record or not memo.valid) and memo.keep(record):
                    derived = True
            self._record = None
            component.candidates = total
            component.valid = True
            component.relation = relation = relations.get(component.pred)
            if derived:  # (else its relation is last cycle's again, so in its class)
                key = component.key
                if key not in dirty:
                    dirty.add(key)
                    if reuse:
                        touched.update(component.readers)
                _reclass(relation, key, classes, changed)
        meter.candidates = candidates
        if self._last_label is not None:
            meter.label = self._last_label
        self._type_classes, self._relation_classes, self._type_shape = seen, classes, shape
        if not reuse:  # (its columns were not compared: the next run, reusing or not, runs every clause)
            self._forget()
        ctx.settled = (settled or 0) + 1
        ctx.moved = None if everything else frozenset(changed)
        self.dirty = dirty
        meter.check()  # the figures of small cycles too, which may end before a periodic check
        self._finished = True
        return relations

    def _cells_changed(self, dirty: set, by_type: dict, touched: set) -> None:
        """Add to ``dirty`` the cell key of each certified column whose cells are not last cycle's
        (a column keeps its cells while it and the columns its same-row points read did not
        change), and its readers to ``touched``. The cells of a column whose every reader runs
        anyway (``touched`` by a changed column), now and the last time it changed, are not worked
        out: they count as changed when next asked for (a reader that ran anyway needs none)."""
        last, idle = self._cells, self._idle_cells
        readers = self._readers
        for follows, type_, attr, column, cell in self._cell_columns:
            if not follows.isdisjoint(dirty):
                if touched.issuperset(readers[cell]):  # (a touched memo's component is touched too)
                    if cell in idle:
                        last.pop(cell, None)
                        continue
                    idle.add(cell)
                else:
                    idle.discard(cell)
                now = cells(by_type.get(type_, ()), attr, column)
                if now != last.get(cell):
                    last[cell] = now
                    dirty.add(cell)
                    touched.update(readers[cell])

    def _touched_by(self, keys: set) -> frozenset:
        """The components and memos that read one of ``keys`` (a cycle's changed percept columns:
        the same few sets recur from one cycle to the next, so each is worked out once)."""
        keys = frozenset(keys)
        cache = self._touched
        touched = cache.get(keys)
        if touched is None:
            if len(cache) >= 1024:
                cache.clear()
            readers = self._readers
            touched = cache[keys] = frozenset(reader for key in keys for reader in readers.get(key, ()))
        return touched

    def _forget(self) -> None:
        """After a run that raised or was interrupted part-way: the percept columns were compared
        with (and replaced by) that run's, but not every component's relation was kept, so some
        (``_Component.relation``) are older than what the columns now say; and the clauses it ran
        changed their memos. Reuse would then add back beliefs that no longer hold. So the next
        run compares with nothing and every clause runs, as on a first cycle. (After a run that
        did not reuse, too: it compared no columns.)"""
        self._columns.forget()
        self._cells = {}
        self._idle_cells = set()
        for component in self._steps:
            component.valid = False
            for memo in component.fulls:
                memo.valid = False

    def _fixpoint(self, plans: list[_ClausePlans]) -> None:
        ctx = self.ctx
        self._sink = []
        try:
            for p in plans:
                ctx.meter.label = p.label
                p.full.run()
            delta = self._absorb()
            rounds = 0
            while delta:
                rounds += 1
                if rounds > MAX_ROUNDS:
                    raise RuntimeProblem("a recursive concept did not reach a fixpoint", self.program.path)
                ctx.delta = delta
                for p in plans:
                    ctx.meter.label = p.label
                    for variant in p.variants:
                        variant.run()
                delta = self._absorb()
            ctx.delta = {}
        finally:
            self._sink = None

    def _absorb(self) -> dict[str, Relation]:
        """Move one round's waiting facts into the relations; return the facts new in this round.

        A fact first derived in this round takes the highest degree among the round's
        derivations of it; a fact from an earlier round keeps its degree.
        """
        pending, self._sink = self._sink, []
        delta: dict[str, Relation] = {}
        relations = self.ctx.relations
        for pred, args, degree in pending:
            relation = relations.get(pred)
            if relation is None:
                relation = relations[pred] = Relation()
            d = delta.get(pred)
            if args not in relation.facts:
                relation.add(args, degree)
                if d is None:
                    d = delta[pred] = Relation()
                d.add(args, degree)
            elif d is not None and args in d.facts and degree > d.facts[args]:
                relation.facts[args] = degree  # a second derivation in the same round
                d.facts[args] = degree
        return delta


def _column(key: tuple) -> tuple:
    """The percept key of the column a read key is about: a cell key's ``(type, attr)``."""
    return key[:2] if key[2:3] == (CELL,) else key


def _reclass(relation: Relation | None, key: tuple, classes: dict, changed: set) -> None:
    """Note the size class of a relation that was derived again (``key`` is its ``(1, pred)``):
    into ``classes``, and into ``changed`` when it is not the class it had."""
    c = size_class(len(relation.facts)) if relation is not None else 0
    if classes.get(key) != c:
        classes[key] = c
        changed.add(key)


def sorted_args(facts) -> list[tuple]:
    """Argument tuples in the order of :func:`~icarus.runtime.values.sort_key`. Tuples of values
    of one kind (all symbols, all numbers) compare natively in that same order, so the native sort
    is tried first; values of mixed kinds (a symbol against a number or nil) fall back to the key."""
    try:
        return sorted(facts)
    except TypeError:
        return sorted(facts, key=sort_key)


def beliefs_of(relations: dict[str, Relation], order: dict[str, int] | None = None) -> list[Belief]:
    """Every belief as a sorted list (by predicate in program order, then arguments)."""
    order = order or {}
    out = []
    make = Belief._make
    for pred in sorted(relations, key=lambda p: (order.get(p, len(order)), p)):
        facts = relations[pred].facts
        get = facts.__getitem__
        out += [make(((pred, *args), get(args))) for args in sorted_args(facts)]
    return out


__all__ = ["Belief", "Inference", "beliefs_of", "continuous_concepts"]
