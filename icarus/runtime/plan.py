"""Compiling a clause body into a join plan: a chain of closures over positional slots, in the
order :mod:`icarus.runtime.planner` chooses from cost estimates.

Contract: :func:`compile_plan` takes a :class:`Body` (percept patterns, relations, tests, pivot,
tolerance), the variables already bound on entry and a ``finish`` factory, and returns a
:class:`Plan` whose ``run(inputs)`` calls the final step once per solution. Each step binds slots
in one list (no dict copies) and calls the next step; nothing is undone because the order is
fixed for one build, so a step only ever reads slots that earlier steps wrote.

Building (docs/architecture.md, "The planner"): a plan is built at run time, from the sizes of
the percept types and relations it reads, and rebuilt when one of those sizes moves into another
size class (a factor of 8, :func:`~icarus.runtime.planner.size_class`); builds are cached by
size classes, and each depends on the classes only.

Degrees (docs/language.md, "Continuous matching"): graded tests, positive relations to continuous concepts and negations
of continuous concepts each write one axis into a fixed position of ``plan.axes``, positions
given by the sorted conditions, so the combined degree does not depend on the join order either.
``plan.axis_labels`` names the positions in the same order. ``plan.axis_groups`` says which
positions form one axis (the graded tests on one pivot variable: one axis, their ``min``;
everything else its own axis), in order of first appearance, and ``plan.merge`` maps the written
degrees to those axes (None when they are the axes). Program values only ever reach closures as
constants. A build runs as one generated function (:mod:`icarus.runtime.codegen`, which receives
program values as constants too, never as source text) or, for probes, as the closure chain.
"""

from __future__ import annotations

from typing import Any, Callable

from ..lang.ir import Call, Const, Expr, Literal, Negation, PerceptPattern, Var, expr_vars
from .budget import Meter
from . import codegen
from .codegen import generate_entry
from .degrees import axis_merger, curve
from .functions import FAILED, UNBOUND, EvalFailure, compile_expr
from .planner import (Body, KeyPart, Op, Shape, _class_size, _gen_vars, _generators, _is_graded, _lit, _names,
                      _pattern_terms, canonical_key, choose_order, order_ops, pivot_sides, shared_subexpressions,
                      size_class, sources)
from .store import NAME, Relation
from .values import const_value

_MISSING = object()
_EMPTY_RELATION = Relation()

__all__ = ["Body", "Context", "KeyPart", "Op", "Plan", "compile_plan", "size_class", "sources"]


class Context:
    """What plans read at run time: this cycle's percepts, beliefs and (in a fixpoint) the delta.

    ``settled`` is a number that changes whenever the percepts or beliefs may have changed size,
    or None while they are changing (during inference); plans that run after inference (goals,
    skills, explanations) reuse their size classes while it stays the same. ``moved`` holds the
    sources (``(0, type)``, ``(1, pred)``) whose size class the last inference changed (None:
    unknown), so a plan that last prepared at the previous ``settled`` and reads none of them
    keeps its classes too."""

    __slots__ = ("percepts", "relations", "delta", "settled", "meter", "moved")

    def __init__(self) -> None:
        self.percepts = None
        self.relations: dict[str, Relation] = {}
        self.delta: dict[str, Relation] = {}
        self.settled: int | None = None
        self.moved: frozenset | None = None
        self.meter = Meter()  # join candidates against the cycle's budgets (runtime/budget.py)

    def relation(self, pred: str) -> Relation:
        return self.relations.get(pred, _EMPTY_RELATION)

    def delta_relation(self, pred: str) -> Relation:
        return self.delta.get(pred, _EMPTY_RELATION)



class Plan:
    """A compiled body: ``run(inputs)`` enumerates solutions into the finish step.

    ``slots``, ``axes`` and ``axis_labels`` are fixed for the plan's life; ``ops``, ``entry``,
    ``percept_slots`` (the percept each pattern matched, in ``ops`` order) and ``counts`` describe
    the build that ran last. ``sequence`` (indexes into :func:`sources`) forces one order, e.g.
    an explanation replaying the order inference used.
    """

    def __init__(self, body: Body, inputs: tuple[str, ...], ctx: Context, finish: Callable,
                 continuous: Callable[[str], bool], delta_at: int | None, probe: bool,
                 extra_vars: tuple[str, ...], sequence: list[int] | None, warmup: int = 1) -> None:
        self.body = body
        self.inputs = tuple(inputs)
        self.ctx = ctx
        self.continuous = continuous
        self.delta_at = delta_at
        self.probe = probe
        self.sequence = sequence
        self.warmup = warmup  # a new build runs its closure chain codegen.HOT x warmup times first
        self.generate = codegen.GENERATE  # one generated function per build (codegen.py), else a closure chain
        self.gens = _generators(body, delta_at)
        self._sources = [(0, node.type) if kind == "percept" else (1 if kind == "relation" else 2, node.pred)
                         for kind, node in self.gens]
        self.source_keys = frozenset(self._sources)  # (0, percept type) and (1, relation) it reads
        slots: dict[str, int] = {}
        for name in inputs:
            slots.setdefault(name, len(slots))
        for kind, node in self.gens:
            for t in (_pattern_terms(node) if kind == "percept" else node.args):
                if isinstance(t, Var):
                    slots.setdefault(t.name, len(slots))
        for r in sorted((r for r in body.relations if isinstance(r, Negation)), key=str):
            for t in r.literal.args:
                if isinstance(t, Var):
                    slots.setdefault(t.name, len(slots))
        for t in sorted(body.tests, key=str):
            for v in expr_vars(t):
                slots.setdefault(v.name, len(slots))
        for name in extra_vars:
            slots.setdefault(name, len(slots))
        self.shared = shared_subexpressions(body.tests)
        self.cache: dict[str, int] = {}
        for k, e in enumerate(self.shared):
            self.cache[str(e)] = len(slots)
            slots[f"#e{k}"] = len(slots)
        # One slot per percept pattern (after every variable) holds the percept it matched, so that
        # two patterns of one clause never match the same percept and explanations can show it.
        self.pattern_slot: dict[int, int] = {}
        for i, (kind, _node) in enumerate(self.gens):
            if kind == "percept":
                self.pattern_slot[i] = len(slots)
                slots[f"#p{len(self.pattern_slot) - 1}"] = len(slots)
        self.slots = slots
        self._width = len(slots)
        # Axes: one fixed position per axis-producing condition, in canonical order.
        producers: list[tuple[tuple, Any]] = []
        for t in body.tests:
            if _is_graded(t, body.pivot):
                producers.append((canonical_key(t), t))
        for r in body.relations:
            if continuous(_lit(r).pred):
                producers.append((canonical_key(r), r))
        producers.sort(key=lambda x: x[0])
        self.axis_labels = [str(node) for _, node in producers]
        self._axis_nodes = [node for _, node in producers]
        self.axes: list = [1.0] * len(producers)
        groups: dict[Any, list[int]] = {}
        for k, node in enumerate(self._axis_nodes):
            pivots = _names(node) & body.pivot if not isinstance(node, (Literal, Negation)) else set()
            groups.setdefault(("pivot", next(iter(pivots))) if len(pivots) == 1 else k, []).append(k)
        self.axis_groups = [tuple(g) for g in groups.values()]
        self.merge = axis_merger(self.axis_groups)
        self.tail = finish(self)
        self._builds: dict = {}
        self._by_sequence: dict = {}  # (sequence, generate) -> build: sizes that plan alike share it
        self._sig = None
        self._settled: int | None = None
        self._build_now: list = [[], [], None, [], None]  # sequence, ops, entry, percept slots, counts
        self._pending: tuple | None = None  # sizes of a build with an empty source, not worked out yet
        self._shape: Shape | None = None  # what planning asks of the body, made at the first build
        self.entry: Callable | None = None

    def _planning(self) -> Shape:
        shape = self._shape
        if shape is None:
            shape = self._shape = Shape(self.body, self.inputs, self.delta_at, self.shared, self.gens)
        return shape

    def _signature(self) -> tuple:
        """The size class of every generator's source, in canonical generator order."""
        ctx = self.ctx
        by_type = ctx.percepts.by_type if ctx.percepts is not None else {}
        relations, delta = ctx.relations, ctx.delta
        out = []
        for kind, name in self._sources:
            if kind == 0:
                items = by_type.get(name)
            else:
                r = (relations if kind == 1 else delta).get(name)
                items = r.facts if r is not None else None
            out.append(size_class(len(items)) if items else 0)
        return tuple(out)

    def prepare(self) -> None:
        """Choose (or fetch) the build for the current sizes; ``run`` does this itself."""
        if self.sequence is not None:
            sig = ()
        else:
            ctx = self.ctx
            settled = ctx.settled
            if settled is not None:
                if settled == self._settled:
                    return
                if self._sig is not None and self._settled is not None and settled == self._settled + 1 \
                        and ctx.moved is not None and self.source_keys.isdisjoint(ctx.moved):
                    self._settled = settled  # none of its sources changed class: the same signature
                    return
            self._settled = settled
            sig = self._signature()
        if sig == self._sig:
            return
        self._sig = sig
        if 0 in sig and not self.probe:
            # A generator reads an empty source: no solution, nothing to run. The build (what an
            # explanation shows as the plan that ran) is worked out only when someone asks.
            self._pending = sig
            self.entry = _nothing
            return
        self._pending = None
        self._build_now = build = self._build_for(sig)
        self.entry = build[2]

    def _build_for(self, sig: tuple) -> list:
        build = self._builds.get(sig)
        if build is None:
            if self.sequence is not None:
                sequence = self.sequence
            else:
                sequence = choose_order(self.body, self.inputs, [_class_size(c) for c in sig], self.delta_at,
                                        self._planning())
            generate = 0 not in sig
            key = (tuple(sequence), generate)
            build = self._by_sequence.get(key)
            if build is None:
                build = self._by_sequence[key] = self._build(sequence, generate=generate)
            self._builds[sig] = build
        return build

    def _current(self) -> list:
        if self._pending is not None:
            self._build_now, self._pending = self._build_for(self._pending), None
        return self._build_now

    @property
    def sequence_used(self) -> list[int]:
        """The generator order of the build that ran last (indexes into :func:`sources`)."""
        return self._current()[0]

    @property
    def ops(self) -> list[Op]:
        """The steps of the build that ran last."""
        return self._current()[1]

    @property
    def percept_slots(self) -> list[int]:
        """The slot of the percept each pattern matched, in ``ops`` order (the build that ran last)."""
        return self._current()[3]

    @property
    def counts(self) -> list[int] | None:
        """A probe's candidates passing each step (the build that ran last); None for other plans."""
        return self._current()[4]

    def run(self, inputs=(), replan: bool = True) -> None:
        """Enumerate the solutions; ``replan=False`` keeps the last build when there is one (the
        caller knows no size class changed)."""
        if replan or self.entry is None:
            self.prepare()
        env = [UNBOUND] * self._width
        if inputs:
            slots = self.slots
            for name, value in zip(self.inputs, inputs):
                env[slots[name]] = value
        self.entry(env)

    def axis_values(self, pushed) -> list:
        """The clause's axes from the degrees its steps wrote (see the module docstring)."""
        return self.merge(pushed) if self.merge is not None else list(pushed)

    def describe(self) -> list[str]:
        """The build that ran last, one line per step (see :meth:`Op.describe`)."""
        return [op.describe() for op in self.ops]

    def _build(self, sequence: list[int], generate: bool = True):
        """One build for ``sequence``: ``generate`` False for a build one of whose sources is empty
        (it runs nothing; a probe still gets its closure chain, to count what passes)."""
        body, slots, ctx, continuous = self.body, self.slots, self.ctx, self.continuous
        ops = order_ops(body, self.inputs, self.delta_at, sequence, self.shared, self._planning())
        cache = self.cache
        bound_before: list[set[str]] = []
        bound = set(self.inputs)
        gen_index: list[int | None] = []
        seq_iter = iter(sequence)
        for op in ops:
            bound_before.append(set(bound))
            if op.kind in ("percept", "relation", "delta"):
                gen_index.append(next(seq_iter))
                bound |= _gen_vars(op.kind, op.node)
            else:
                gen_index.append(None)
        # Axis positions: equal conditions take consecutive positions in join order.
        free = {}
        for k, node in enumerate(self._axis_nodes):
            free.setdefault(canonical_key(node), []).append(k)
        axis_of: dict[int, int] = {}
        for i, op in enumerate(ops):
            producing = op.kind == "graded" or (op.kind in ("relation", "delta", "negation") and
                                                continuous(_lit(op.node).pred))
            if producing:
                axis_of[i] = free[canonical_key(op.node)].pop(0)
        percept_slots = [self.pattern_slot[gen_index[i]] for i, op in enumerate(ops) if op.kind == "percept"]
        counts = [0] * (len(ops) + 1) if self.probe else None
        if not generate and counts is None:  # an empty source: the build's steps are never run
            return [list(sequence), ops, _nothing, percept_slots, counts]
        parts: list = []
        for i, op in enumerate(ops):
            before = bound_before[i]
            if op.kind == "percept":
                mine = self.pattern_slot[gen_index[i]]
                earlier = [self.pattern_slot[gen_index[j]] for j in range(i)
                           if ops[j].kind == "percept" and ops[j].node.type == op.node.type]
                parts.append(_percept_parts(op, before, slots, mine, earlier, ctx, cache))
            elif op.kind in ("relation", "delta"):
                parts.append(_relation_parts(op, before, slots, axis_of.get(i), cache))
            elif op.kind == "negation":
                parts.append(_negation_parts(op.node, before, slots, ctx, axis_of.get(i)))
            else:
                parts.append(None)
        warm = counts is None and self.generate
        if warm and codegen.HOT <= 0:
            step = generate_entry(self, ops, parts, bound_before, axis_of)
            if step is not None:
                return [list(sequence), ops, step, percept_slots, counts]
            warm = False
        step = self.tail
        if counts is not None:
            step = _counted(step, counts, len(ops))
        axes = self.axes
        for i in range(len(ops) - 1, -1, -1):
            op = ops[i]
            if op.kind == "percept":
                step = _percept_step(parts[i], ctx, step)
            elif op.kind in ("relation", "delta"):
                step = _relation_step(parts[i], ctx, axes, step)
            elif op.kind == "negation":
                step = _negation_step(parts[i], axes, step)
            elif op.kind == "graded":
                step = _graded_step(op.node, body.pivot, body.tolerance, slots, axis_of[i], axes, step, cache)
            elif op.kind == "let":
                step = _let_step(op.node, slots, cache, step)
            else:
                step = _test_step(op.node, slots, step, cache)
            if counts is not None:
                step = _counted(step, counts, i)
        build = [list(sequence), ops, step, percept_slots, counts]
        if warm:
            build[2] = self._warming(build, step, ops, parts, bound_before, axis_of)
        return build

    def _warming(self, build: list, chain, ops, parts, bound_before, axis_of):
        """The entry of a new build: its closure chain for the first :data:`codegen.HOT` runs (times
        the plan's ``warmup``), then
        its generated function (which enumerates the same solutions the same way), so that a build
        used for a few cycles only is never compiled."""
        left = codegen.HOT * self.warmup

        def warming(env) -> None:
            nonlocal left
            if left > 0:
                left -= 1
                chain(env)
                return
            entry = generate_entry(self, ops, parts, bound_before, axis_of) or chain
            build[2] = entry
            if self.entry is warming:
                self.entry = entry
            entry(env)
        return warming


def compile_plan(body: Body, inputs: tuple[str, ...], ctx: Context, finish: Callable,
                 continuous: Callable[[str], bool] = lambda pred: False, delta_at: int | None = None,
                 probe: bool = False, extra_vars: tuple[str, ...] = (), sequence: list[int] | None = None,
                 warmup: int = 1) -> Plan:
    """Compile ``body`` into a :class:`Plan`; ``finish(plan)`` returns the final step ``f(env)``.

    ``continuous(pred)`` says whether beliefs of ``pred`` carry graded degrees (an axis).
    ``extra_vars`` get slots even if the body never binds them (for heads and actions).
    ``probe`` counts how many candidates pass each step (for why-not explanations).
    ``sequence`` fixes the generator order (indexes into :func:`sources`) instead of planning.
    ``warmup`` multiplies the runs a build takes on its closure chain before its function is
    generated (for plans whose generated function saves little a run).
    """
    return Plan(body, inputs, ctx, finish, continuous, delta_at, probe, extra_vars, sequence, warmup)


def _nothing(env) -> None:
    """The entry of a build one of whose generators reads an empty source."""


def _counted(step, counts, k):
    def counted(env):
        counts[k] += 1
        step(env)
    return counted


def _getter(part: KeyPart, slots, cache=None):
    """``f(env) -> value`` for one key part (EvalFailure when it cannot be computed)."""
    expr = part.expr
    if isinstance(expr, Const):
        value = const_value(expr)
        return lambda env: value
    if isinstance(expr, Var):
        s = slots[expr.name]
        return lambda env: env[s]
    return compile_expr(expr, slots, cache)


def _key_builder(parts: list[KeyPart], slots, cache=None):
    """``f(env) -> key`` (a value for one part, a tuple for several); raises EvalFailure or
    returns _MISSING when a part's value cannot be a key (a non-number for ``=``, a non-integer
    for a solved part)."""
    getters = [_getter(p, slots, cache) for p in parts]
    checks = [(k, p.exact) for k, p in enumerate(parts) if p.numeric or not p.exact]
    plain = [isinstance(p.expr, (Const, Var)) for p in parts]
    if len(parts) == 1 and not checks and plain[0]:
        return getters[0]
    if not checks and all(plain):
        if len(parts) == 2:
            g0, g1 = getters
            return lambda env: (g0(env), g1(env))
        return lambda env: tuple([g(env) for g in getters])
    single = len(parts) == 1

    def key(env):
        values = [g(env) for g in getters]
        for k, exact in checks:
            v = values[k]
            if exact:
                if type(v) is not int and type(v) is not float or v != v:
                    return _MISSING
            elif type(v) is not int:
                return _MISSING
        return values[0] if single else tuple(values)
    return key


class _PerceptParts:
    """What one percept step does, worked out once for a build: its keys, the checks and binds per
    candidate, and ``candidates_for(env)``. The closure step (:func:`_percept_step`) and the
    generated step (:mod:`icarus.runtime.codegen`) both run exactly this."""

    __slots__ = ("type", "parts", "inexact", "key_attrs", "key_fn", "candidates_for", "raw_checks", "binds",
                 "post_checks", "name_const", "name_bind", "pslot", "earlier", "plain")


def _percept_parts(op: Op, bound: set[str], slots, pslot: int, earlier: list[int], ctx: Context,
                   cache=None) -> _PerceptParts:
    pattern: PerceptPattern = op.node
    type_ = pattern.type
    parts = list(op.keys)
    exact_parts = [p for p in parts if p.exact]
    inexact = len(exact_parts) != len(parts)
    key_attrs = tuple(p.at for p in parts)
    key_fn = _key_builder(parts, slots, cache) if parts else None
    fallback_attrs = tuple(p.at for p in exact_parts)
    fallback_fn = _key_builder(exact_parts, slots, cache) if exact_parts else None
    solved_attrs = frozenset(p.at for p in parts if not p.exact)
    raw_checks: list[tuple[str, Any]] = []
    binds: list[tuple[str, int]] = []
    post_checks: list[tuple[str, int]] = []
    name_const = _MISSING
    name_bind = None
    seen: set[str] = set(bound)
    keyed = {p.at for p in parts}
    name = pattern.name
    if isinstance(name, Const):
        if NAME not in keyed:
            name_const = name.value.lower() if name.is_string else const_value(name)
    elif isinstance(name, Var) and name.name not in seen:
        name_bind = slots[name.name]
        seen.add(name.name)
    for attr, value in pattern.attrs:
        if isinstance(value, Const):
            if value.is_string:
                raw_checks.append((attr, value.value))
        elif value.name in seen:
            if attr not in keyed:
                post_checks.append((attr, slots[value.name]))
        else:
            binds.append((attr, slots[value.name]))
            seen.add(value.name)
    percepts_of = ctx  # read .percepts at run time: it changes every cycle

    def candidates_for(env):
        index = percepts_of.percepts
        if key_fn is None:
            return index.by_type.get(type_, ())
        try:
            key = key_fn(env)
        except EvalFailure:
            return ()
        if key is not _MISSING:
            if not inexact:
                return index.lookup(type_, key_attrs, key)
            if index.integral(type_, solved_attrs):
                return index.lookup(type_, key_attrs, key)
        if not inexact:
            return ()
        # A solved key that is not exact here: the exact keys only (its test still filters).
        if fallback_fn is None:
            return index.by_type.get(type_, ())
        try:
            key = fallback_fn(env)
        except EvalFailure:
            return ()
        return () if key is _MISSING else index.lookup(type_, fallback_attrs, key)

    out = _PerceptParts()
    out.type, out.parts, out.inexact, out.key_attrs, out.key_fn = type_, parts, inexact, key_attrs, key_fn
    out.candidates_for = candidates_for
    out.raw_checks, out.binds, out.post_checks = raw_checks, binds, post_checks
    out.name_const, out.name_bind, out.pslot, out.earlier = name_const, name_bind, pslot, earlier
    out.plain = key_fn is None and not raw_checks and name_const is _MISSING and not post_checks
    return out


def _percept_step(parts: _PerceptParts, ctx: Context, nxt):
    type_, earlier, binds, name_bind, pslot = parts.type, parts.earlier, parts.binds, parts.name_bind, parts.pslot
    raw_checks, name_const, post_checks = parts.raw_checks, parts.name_const, parts.post_checks
    candidates_for = parts.candidates_for
    percepts_of = ctx

    if parts.plain:
        # The common scan: every percept of the type, binding fresh variables only (no checks
        # but that it is not a percept an earlier pattern of the clause matched).
        def scan(env):
            by_type = percepts_of.percepts.by_type.get(type_)
            if not by_type:
                return
            meter = ctx.meter
            meter.candidates += len(by_type)
            if meter.candidates > meter.next_check:
                meter.check()
            for p in by_type:
                if earlier:
                    clash = False
                    for s in earlier:
                        if env[s] is p:
                            clash = True
                            break
                    if clash:
                        continue
                attrs = p.attrs
                try:
                    for a, s in binds:
                        env[s] = attrs[a]
                except KeyError:  # the percept lacks an attribute the pattern names: no match
                    continue
                if name_bind is not None:
                    env[name_bind] = p.name
                env[pslot] = p
                nxt(env)
        return scan

    def step(env):
        candidates = candidates_for(env)
        meter = ctx.meter
        meter.candidates += len(candidates)
        if meter.candidates > meter.next_check:
            meter.check()
        for p in candidates:
            if earlier:
                clash = False
                for s in earlier:
                    if env[s] is p:
                        clash = True
                        break
                if clash:
                    continue
            attrs = p.attrs
            try:
                if raw_checks:
                    raw = p.raw
                    ok = True
                    for a, v in raw_checks:
                        if raw[a] != v:
                            ok = False
                            break
                    if not ok:
                        continue
                if name_const is not _MISSING and p.name != name_const:
                    continue
                for a, s in binds:
                    env[s] = attrs[a]
                if post_checks:
                    ok = True
                    for a, s in post_checks:
                        if attrs[a] != env[s]:
                            ok = False
                            break
                    if not ok:
                        continue
            except KeyError:  # the percept lacks an attribute the pattern names: no match
                continue
            if name_bind is not None:
                env[name_bind] = p.name
            env[pslot] = p
            nxt(env)
    return step


class _RelationParts:
    """What one relation step does, worked out once for a build (see :class:`_PerceptParts`)."""

    __slots__ = ("pred", "delta", "positions", "binds", "repeats", "key_fn", "full", "single", "axis")


def _relation_parts(op: Op, bound: set[str], slots, axis: int | None, cache=None) -> _RelationParts:
    literal: Literal = op.node
    parts = sorted(op.keys, key=lambda p: p.at)
    positions = tuple(p.at for p in parts)
    keyed = set(positions)
    binds: list[tuple[int, int]] = []
    repeats: list[tuple[int, int]] = []
    seen: set[str] = set(bound)
    for i, term in enumerate(literal.args):
        if isinstance(term, Const):
            continue
        if term.name in seen:
            if i not in keyed:
                repeats.append((i, slots[term.name]))
        else:
            binds.append((i, slots[term.name]))
            seen.add(term.name)
    # A bound variable in the pattern is keyed; its first occurrence binds nothing.
    out = _RelationParts()
    out.pred, out.delta, out.positions, out.binds, out.repeats = literal.pred, op.kind == "delta", positions, binds, repeats
    out.key_fn = _key_builder(parts, slots, cache) if parts else None
    out.full = len(keyed) == len(literal.args)
    out.single = len(positions) == 1
    out.axis = axis
    return out


def _relation_step(parts: _RelationParts, ctx: Context, axes: list, nxt):
    pred, positions, binds, repeats, axis = parts.pred, parts.positions, parts.binds, parts.repeats, parts.axis
    source = ctx.delta_relation if parts.delta else ctx.relation
    key_fn = parts.key_fn
    graded = axis is not None

    if parts.full:
        single = parts.single
        if key_fn is None:  # a literal with no arguments
            key_fn = lambda env: ()  # noqa: E731
        binds_after = binds  # variables keyed by a test still need binding

        def fully_bound(env):
            meter = ctx.meter
            meter.candidates += 1
            if meter.candidates > meter.next_check:
                meter.check()
            try:
                key = key_fn(env)
            except EvalFailure:
                return
            if key is _MISSING:
                return
            degree = source(pred).facts.get((key,) if single else key)
            if degree is None:
                return
            for i, s in binds_after:  # positions are 0..n-1 here, so the key holds argument i at i
                env[s] = key if single else key[i]
            if graded:
                axes[axis] = degree
            nxt(env)
        return fully_bound

    def step(env):
        rel = source(pred)
        if key_fn is not None:
            try:
                key = key_fn(env)
            except EvalFailure:
                return
            if key is _MISSING:
                return
            candidates = rel.lookup(positions, key)
        else:
            candidates = list(rel.facts)
        meter = ctx.meter
        meter.candidates += len(candidates)
        if meter.candidates > meter.next_check:
            meter.check()
        facts = rel.facts
        for args in candidates:
            for i, s in binds:
                env[s] = args[i]
            if repeats:
                ok = True
                for i, s in repeats:
                    if args[i] != env[s]:
                        ok = False
                        break
                if not ok:
                    continue
            if graded:
                axes[axis] = facts[args]
            nxt(env)
    return step


def _arg_parts(literal: Literal, bound: set[str], slots):
    """Split a literal's arguments into key parts, first-occurrence binds and repeat checks."""
    positions: list[int] = []
    parts: list[tuple[str, Any]] = []
    binds: list[tuple[int, int]] = []
    repeats: list[tuple[int, int]] = []
    seen: set[str] = set()
    for i, term in enumerate(literal.args):
        if isinstance(term, Const):
            positions.append(i)
            parts.append(("c", const_value(term)))
        elif term.name in bound:
            positions.append(i)
            parts.append(("s", slots[term.name]))
        elif term.name in seen:
            repeats.append((i, slots[term.name]))
        else:
            binds.append((i, slots[term.name]))
            seen.add(term.name)
    return tuple(positions), parts, binds, repeats


def _key_fn(parts: list):
    """A closure building a hash key from (kind, x) parts: ("c", value) or ("s", slot)."""
    if len(parts) == 1:
        kind, x = parts[0]
        if kind == "c":
            return lambda env: x
        return lambda env: env[x]
    getters = [(lambda env, x=x: x) if kind == "c" else (lambda env, x=x: env[x]) for kind, x in parts]
    return lambda env: tuple(g(env) for g in getters)


class _NegationParts:
    """What one negation step does (see :class:`_PerceptParts`): ``matches(env)`` lists the
    degrees of the beliefs the negated literal matches (``[1.0]`` for any match when crisp)."""

    __slots__ = ("pred", "key_fn", "full", "single", "same", "axis", "matches", "plain_key")


def _negation_parts(neg: Negation, bound: set[str], slots, ctx: Context, axis: int | None) -> _NegationParts:
    literal = neg.literal
    pred = literal.pred
    positions, parts, _binds, repeats = _arg_parts(literal, bound, slots)
    # Existential variables repeated inside the negation, e.g. (not (on ?z ?z)).
    groups: dict[str, list[int]] = {}
    for i, term in enumerate(literal.args):
        if isinstance(term, Var) and term.name not in bound:
            groups.setdefault(term.name, []).append(i)
    same = [tuple(ix) for ix in groups.values() if len(ix) > 1]
    key_fn = _key_fn(parts) if parts else None
    full = len(positions) == len(literal.args)
    single = len(positions) == 1
    graded = axis is not None

    def matches(env):
        rel = ctx.relation(pred)
        if full:
            key = key_fn(env) if key_fn is not None else ()
            degree = rel.facts.get((key,) if single else key)
            return [] if degree is None else [degree]
        candidates = rel.lookup(positions, key_fn(env)) if key_fn is not None else rel.facts
        if same:
            candidates = [a for a in candidates if all(len({a[i] for i in g}) == 1 for g in same)]
        if not graded:
            return [1.0] if candidates else []
        facts = rel.facts
        return [facts[a] for a in candidates]

    out = _NegationParts()
    out.pred, out.key_fn, out.full, out.single, out.same, out.axis = pred, key_fn, full, single, same, axis
    out.matches = matches
    out.plain_key = parts  # (kind, x) pairs: ("c", value) or ("s", slot)
    return out


def _negation_step(parts: _NegationParts, axes: list, nxt):
    matches, axis = parts.matches, parts.axis

    if axis is None:
        def crisp(env):
            if not matches(env):
                nxt(env)
        return crisp

    def graded_step(env):
        found = matches(env)
        degree = 1.0 - (max(found) if found else 0.0)
        if degree <= 0.0:
            return
        axes[axis] = degree
        nxt(env)
    return graded_step


def _let_step(expr: Call, slots, cache: dict, nxt):
    """Compute a shared subexpression once for this binding into its slot (FAILED on failure)."""
    key = str(expr)
    slot = cache[key]
    fn = compile_expr(expr, slots, {k: v for k, v in cache.items() if k != key})

    def step(env):
        try:
            env[slot] = fn(env)
        except EvalFailure:
            env[slot] = FAILED
        nxt(env)
    return step


def _test_step(test: Expr, slots, nxt, cache=None):
    fn = compile_expr(test, slots, cache)

    def step(env):
        try:
            value = fn(env)
        except EvalFailure:
            return
        if value is not None:
            nxt(env)
    return step


def _graded_degree(test: Call, pivot: frozenset[str], tolerance: float, slots, cache=None):
    """``f(env) -> degree`` of a graded test (raises EvalFailure); a comparison of more than two
    arguments grades each adjacent pair and takes the smallest degree."""
    op = test.fn
    if len(test.args) != 2:
        pairs = list(zip(test.args, test.args[1:]))
        inner = [_graded_pair(op, a, b, pivot, tolerance, slots, cache) for a, b in pairs]
        return lambda env: min(f(env) for f in inner)
    return _graded_pair(op, test.args[0], test.args[-1], pivot, tolerance, slots, cache)


def _graded_step(test: Call, pivot: frozenset[str], tolerance: float, slots, axis: int, axes: list, nxt, cache=None):
    degree_of = _graded_degree(test, pivot, tolerance, slots, cache)

    def step(env):
        try:
            degree = degree_of(env)
        except EvalFailure:
            return
        axes[axis] = degree
        nxt(env)
    return step


def _graded_pair(op: str, a: Expr, b: Expr, pivot, tolerance, slots, cache=None):
    """``f(env) -> degree`` for ``(op a b)`` with the pivot on the side that mentions it."""
    use, x, c = pivot_sides(op, a, b, pivot)
    fx, fc = compile_expr(x, slots, cache), compile_expr(c, slots, cache)

    def degree(env):
        x, c = fx(env), fc(env)
        if type(x) not in (int, float) or type(c) not in (int, float):
            raise EvalFailure("graded test on a non-number")
        return curve(use, x, c, tolerance)
    return degree
