"""Compiling a clause body into a join plan: a chain of closures over positional slots, in an
order chosen from cost estimates, never from the order the conditions are written in.

Contract: :func:`compile_plan` takes a :class:`Body` (percept patterns, relations, tests, pivot,
tolerance), the variables already bound on entry and a ``finish`` factory, and returns a
:class:`Plan` whose ``run(inputs)`` calls the final step once per solution. Each step binds slots
in one list (no dict copies) and calls the next step; nothing is undone because the order is
fixed for one build, so a step only ever reads slots that earlier steps wrote.

Planning (docs/architecture.md, "The join planner"): the plan is built at run time, from the sizes
of the percept types and relations it reads, and rebuilt when one of those sizes moves into
another size class (a factor of 8, :func:`size_class`); builds are cached by size classes. Within
a build, the order of the generators (percept patterns and positive relations) minimises an
estimated number of candidates (:func:`order_ops`); tests and negations run as soon as their
variables are bound. Everything is decided on the body's conditions sorted by their printed form,
so the order the program writes them in cannot change the plan, and ties break the same way.

Keys (:func:`lookup_keys`): a generator is looked up in a hash index on all of its key parts at
once (composite keys): constants, variables already bound, and crisp equality tests -- ``=``,
``equal``, ``eq`` -- whose other side is bound. An arithmetic equality is solved for the one
variable the generator binds (``(= ?y1 (+ ?y2 ?h))`` gives ``ypos = ?y1 - ?h`` once ``?y1 ?h`` are
bound); such a solved key is exact only over integers, so it is used when the key and the
indexed column are integers, and otherwise the step falls back to its exact keys, and the test
also stays as a filter. Graded tests (a pivot variable) are never keys: they must see near misses.

Degrees (semantics.md §3): graded tests, positive relations to continuous concepts and negations
of continuous concepts each write one axis into a fixed position of ``plan.axes``, positions
given by the sorted conditions, so the combined degree does not depend on the join order either.
``plan.axis_labels`` names the positions in the same order. ``plan.axis_groups`` says which
positions form one axis (the graded tests on one pivot variable: one axis, their ``min``;
everything else its own axis), in order of first appearance, and ``plan.merge`` maps the written
degrees to those axes (None when they are the axes). Program values only ever reach closures as
constants; no source is generated.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from ..lang.ir import Call, Condition, Const, Expr, Literal, Negation, PerceptPattern, Var, expr_vars
from .degrees import MIRROR, axis_merger, curve
from .functions import FAILED, UNBOUND, EvalFailure, compile_expr
from .store import NAME, Relation
from .values import const_value

_MISSING = object()
GRADABLE = frozenset(MIRROR)
EQUALITIES = frozenset(("=", "equal", "eq"))
_EMPTY_RELATION = Relation()
KEY_SELECTIVITY = 0.1  # the fraction of a generator's rows one key part is estimated to keep
FILTER_SELECTIVITY = 0.5  # the fraction of partial solutions one test or negation keeps
EXHAUSTIVE_LIMIT = 8  # up to this many generators the order is the cheapest of all orders


@dataclass(frozen=True)
class Body:
    """What a plan matches: the matching part of a concept clause, skill clause or goal."""

    percepts: tuple[PerceptPattern, ...] = ()
    relations: tuple[Condition, ...] = ()
    tests: tuple[Expr, ...] = ()
    pivot: frozenset[str] = frozenset()
    tolerance: float = 1.0


class Context:
    """What plans read at run time: this cycle's percepts, beliefs and (in a fixpoint) the delta.

    ``settled`` is a number that changes whenever the percepts or beliefs may have changed size,
    or None while they are changing (during inference); plans that run after inference (goals,
    skills, explanations) reuse their size classes while it stays the same."""

    __slots__ = ("percepts", "relations", "delta", "settled")

    def __init__(self) -> None:
        self.percepts = None
        self.relations: dict[str, Relation] = {}
        self.delta: dict[str, Relation] = {}
        self.settled: int | None = None

    def relation(self, pred: str) -> Relation:
        return self.relations.get(pred, _EMPTY_RELATION)

    def delta_relation(self, pred: str) -> Relation:
        return self.delta.get(pred, _EMPTY_RELATION)


@dataclass(frozen=True)
class KeyPart:
    """One part of a generator's hash key: the attribute (``NAME`` for the name) or argument
    position it looks up, the expression giving the value, and where it came from.

    ``test`` is the equality test it was taken from (None for a constant or a bound variable
    written in the pattern); ``numeric`` asks that the value be a number (``=`` compares numbers
    only); ``exact`` is False for an arithmetic equality solved for the variable (exact over
    integers only, see the module docstring)."""

    at: Any
    expr: Expr
    test: Expr | None = None
    numeric: bool = False
    exact: bool = True

    def __str__(self) -> str:
        where = "name" if self.at == NAME else str(self.at)
        return f"{where}={self.expr}"


@dataclass
class Op:
    """One step of a plan, for explanations: its kind, the IR node, its key parts and the tests
    the keys made redundant (``joined_tests``)."""

    kind: str  # "percept", "relation", "delta", "negation", "test", "graded", "let"
    node: Any
    joined_tests: tuple = ()
    keys: tuple[KeyPart, ...] = ()

    def describe(self) -> str:
        """One line for people: ``lookup (block ?y ...) by xpos=?x1`` or ``scan ...`` or ``test ...``."""
        if self.kind in ("percept", "relation", "delta"):
            what = {"percept": "", "relation": "", "delta": "new "}[self.kind] + str(self.node)
            if self.keys:
                return f"lookup {what} by " + ", ".join(map(str, self.keys))
            return f"scan {what}"
        return f"{self.kind} {self.node}"


def _lit(cond: Condition) -> Literal:
    return cond.literal if isinstance(cond, Negation) else cond


def _term_vars(terms) -> set[str]:
    return {t.name for t in terms if isinstance(t, Var)}


def _pattern_terms(p: PerceptPattern) -> list:
    return ([p.name] if p.name is not None else []) + [v for _, v in p.attrs]


def _names(expr: Expr) -> set[str]:
    return {v.name for v in expr_vars(expr)}


def _is_index_const(term) -> bool:
    """A constant usable as a hash key (quoted strings compare with raw values instead)."""
    return isinstance(term, Const) and not term.is_string


def _gen_vars(kind: str, node) -> set[str]:
    return _term_vars(_pattern_terms(node)) if kind == "percept" else _term_vars(node.args)


# ----------------------------------------------------------------------------- keys


def _solve(expr: Expr, target: Expr, var: str) -> Expr | None:
    """An expression for ``var`` given ``expr == target``, when ``var`` occurs once in ``expr``
    under ``+``, ``-``, ``1+`` and ``1-`` only (exact over integers); else None."""
    if isinstance(expr, Var):
        return target if expr.name == var else None
    if not isinstance(expr, Call):
        return None
    fn, args = expr.fn, expr.args
    holders = [i for i, a in enumerate(args) if var in _names(a)]
    if len(holders) != 1 or sum(v.name == var for v in expr_vars(expr)) != 1:
        return None
    i = holders[0]
    others = args[:i] + args[i + 1:]
    if fn == "+" and args:
        return _solve(args[i], Call("-", (target, *others)) if others else target, var)
    if fn == "-" and len(args) == 1:
        return _solve(args[0], Call("-", (target,)), var)
    if fn == "-" and len(args) >= 2:
        if i == 0:  # a - b - c = t  ->  a = t + b + c
            return _solve(args[0], Call("+", (target, *others)), var)
        # a - b - c = t  ->  b = a - c - t
        return _solve(args[i], Call("-", (args[0], *args[1:i], *args[i + 1:], target)), var)
    if fn == "1+" and len(args) == 1:
        return _solve(args[0], Call("1-", (target,)), var)
    if fn == "1-" and len(args) == 1:
        return _solve(args[0], Call("1+", (target,)), var)
    return None


def _equality_key(test: Expr, var: str, bound: set[str], pivot: frozenset[str]) -> KeyPart | None:
    """A key part giving ``var`` from a crisp equality test whose other variables are bound."""
    if not (isinstance(test, Call) and test.fn in EQUALITIES and len(test.args) == 2):
        return None
    names = _names(test)
    if var not in names or not (names - {var}) <= bound:
        return None
    numeric = test.fn == "="
    if numeric and names & pivot:
        return None  # a graded test: it must see near misses
    for side, other in ((test.args[0], test.args[1]), (test.args[1], test.args[0])):
        if var in _names(other):
            continue
        if isinstance(side, Var) and side.name == var:
            return KeyPart(None, other, test, numeric, True)
        if numeric:
            solved = _solve(side, other, var)
            if solved is not None:
                return KeyPart(None, solved, test, True, False)
    return None


def lookup_keys(kind: str, node, bound: set[str], tests, pivot: frozenset[str]) -> tuple[KeyPart, ...]:
    """Every key part a generator can be looked up by, given the variables ``bound`` before it
    and the tests not yet placed (see the module docstring); in attribute order."""
    parts: list[KeyPart] = []
    seen: set[str] = set()
    if kind == "percept":
        terms = ([(NAME, node.name)] if node.name is not None else []) + list(node.attrs)
    else:
        terms = list(enumerate(node.args))
    for at, term in terms:
        if isinstance(term, Const):
            if _is_index_const(term):
                parts.append(KeyPart(at, term))
            continue
        if term.name in bound:
            parts.append(KeyPart(at, term))
            continue
        if term.name in seen:
            continue
        seen.add(term.name)
        for test in tests:
            part = _equality_key(test, term.name, bound, pivot)
            if part is not None and (part.exact or kind == "percept"):
                parts.append(KeyPart(at, part.expr, part.test, part.numeric, part.exact))
                break
    return tuple(parts)


# ----------------------------------------------------------------------------- ordering


def size_class(n: int) -> int:
    """0 for nothing, then one class per factor of 8 (1-7, 8-63, 64-511, ...)."""
    return (n.bit_length() + 2) // 3


def _class_size(c: int) -> float:
    """A representative size for a size class (the plan depends on the class, not the count)."""
    return 0.0 if c == 0 else 2.8 * 8.0 ** (c - 1)


def canonical_key(node) -> tuple:
    """How conditions are sorted before planning: by kind, then printed form."""
    rank = 0 if isinstance(node, PerceptPattern) else 1 if isinstance(node, Literal) else \
        2 if isinstance(node, Negation) else 3
    return rank, str(node)


def _generators(body: Body, delta_at: int | None) -> list[tuple[str, Any]]:
    gens: list[tuple[str, Any]] = [("percept", p) for p in body.percepts]
    positives = [r for r in body.relations if isinstance(r, Literal)]
    gens += [("delta" if i == delta_at else "relation", r) for i, r in enumerate(positives)]
    return sorted(gens, key=lambda g: (canonical_key(g[1]), g[0]))


def sources(body: Body, delta_at: int | None = None) -> list[tuple[str, Any]]:
    """The generators of a body in canonical order (what :func:`order_ops` sequences)."""
    return _generators(body, delta_at)


def choose_order(body: Body, inputs: tuple[str, ...], sizes: list[float], delta_at: int | None = None) -> list[int]:
    """The cheapest sequence (indexes into :func:`sources`) under the cost model.

    ``sizes[i]`` is the estimated size of generator ``i``. A step looked up by ``k`` key parts
    yields ``size * KEY_SELECTIVITY ** k`` candidates (at most 1 when a percept's name is a key,
    or when a relation is fully bound); each test or negation that becomes runnable keeps
    ``FILTER_SELECTIVITY`` of the rows. The cost of an order is the sum over its steps of
    rows-before x (1 + candidates). Up to ``EXHAUSTIVE_LIMIT`` generators every order is weighed
    (dynamic programming over subsets), beyond that a greedy choice; ties go to the earlier
    generator in canonical order. A semi-naive delta always goes first.
    """
    gens = _generators(body, delta_at)
    n = len(gens)
    if n == 0:
        return []
    tests = sorted(body.tests, key=lambda t: str(t))
    crisp = [t for t in tests if not _is_graded(t, body.pivot)]
    filters = [frozenset(_names(t)) for t in tests]
    filters += [frozenset(_term_vars(r.literal.args)) for r in body.relations if isinstance(r, Negation)]
    gvars = [frozenset(_gen_vars(k, g)) for k, g in gens]
    bindable = set(inputs).union(*gvars)
    filters = [f & bindable for f in filters]
    inputs_set = frozenset(inputs)
    memo: dict[tuple, float] = {}

    def candidates(i: int, bound: frozenset) -> float:
        key = (i, bound)
        hit = memo.get(key)
        if hit is not None:
            return hit
        kind, node = gens[i]
        size = sizes[i]
        parts = lookup_keys(kind, node, set(bound), crisp, body.pivot)
        if kind == "percept" and any(p.at == NAME for p in parts):
            est = min(size, 1.0)
        elif kind != "percept" and len({p.at for p in parts}) == len(node.args):
            est = min(size, 1.0) * FILTER_SELECTIVITY
        else:
            est = size * KEY_SELECTIVITY ** len(parts)
        memo[key] = est
        return est

    def step(i: int, bound: frozenset, rows: float) -> tuple[float, float, frozenset]:
        cand = candidates(i, bound)
        after = bound | gvars[i]
        kept = sum(1 for f in filters if f <= after and not f <= bound)
        return rows * (1.0 + cand), rows * cand * FILTER_SELECTIVITY ** kept, after

    first = [i for i, g in enumerate(gens) if g[0] == "delta"]
    start_rows = FILTER_SELECTIVITY ** sum(1 for f in filters if f <= inputs_set)
    if n > EXHAUSTIVE_LIMIT:
        order, bound, rows = [], inputs_set, start_rows
        left = list(range(n))
        while left:
            pool = [i for i in left if i in first] or left
            best = None
            for i in pool:
                cost, new_rows, after = step(i, bound, rows)
                if best is None or cost < best[0]:
                    best = (cost, i, new_rows, after)
            _, i, rows, bound = best
            order.append(i)
            left.remove(i)
        return order
    table: dict[int, tuple[float, float, frozenset, tuple[int, ...]]] = {0: (0.0, start_rows, inputs_set, ())}
    for mask in range(1 << n):
        entry = table.get(mask)
        if entry is None:
            continue
        cost, rows, bound, seq = entry
        for i in range(n):
            bit = 1 << i
            if mask & bit or (mask == 0 and first and i not in first):
                continue
            extra, new_rows, after = step(i, bound, rows)
            total = cost + extra
            old = table.get(mask | bit)
            if old is None or total < old[0]:
                table[mask | bit] = (total, new_rows, after, seq + (i,))
    return list(table[(1 << n) - 1][3])


def _size(expr: Expr) -> int:
    """The number of nodes of an expression (what a test costs to evaluate, roughly)."""
    return 1 + sum(_size(a) for a in expr.args) if isinstance(expr, Call) else 1


def _is_graded(test: Expr, pivot: frozenset[str]) -> bool:
    return isinstance(test, Call) and test.fn in GRADABLE and bool(_names(test) & pivot)


def shared_subexpressions(tests) -> list[Call]:
    """The subexpressions worth computing once per binding: calls (with a variable) that occur at
    least twice in ``tests`` outside other such subexpressions; smallest first (a ``let`` step
    for each, placed before the tests, in this order, so inner ones are ready for outer ones)."""
    counts: dict[str, int] = {}
    nodes: dict[str, Call] = {}

    def walk(e) -> None:
        if isinstance(e, Call):
            if any(True for _ in expr_vars(e)):
                key = str(e)
                counts[key] = counts.get(key, 0) + 1
                nodes.setdefault(key, e)
            for a in e.args:
                walk(a)
    for t in tests:
        if isinstance(t, Call):
            for a in t.args:  # a whole test is evaluated once anyway
                walk(a)
    kept: set[str] = set()

    def free(e, target: str) -> int:
        key = str(e) if isinstance(e, Call) else None
        if key == target:
            return 1
        if not isinstance(e, Call) or key in kept:
            return 0
        return sum(free(a, target) for a in e.args)
    for key in sorted((k for k, c in counts.items() if c >= 2), key=lambda k: (-len(k), k)):
        if sum(free(a, key) for t in tests if isinstance(t, Call) for a in t.args) >= 2:
            kept.add(key)
    return sorted((nodes[k] for k in kept), key=lambda e: (len(str(e)), str(e)))


def order_ops(body: Body, inputs: tuple[str, ...], delta_at: int | None = None,
              sequence: list[int] | None = None, shared: list[Call] = ()) -> list[Op]:
    """The steps of a body for one generator sequence (default: canonical order), with keys.

    Tests and negations run as soon as their variables are bound (smaller tests first), each
    ``shared`` subexpression in a ``let`` step just before them; each generator takes every key
    part :func:`lookup_keys` finds; an exact key taken from a test makes that test redundant
    (``joined_tests``); a solved (inexact) one leaves it as a filter.
    """
    gens = _generators(body, delta_at)
    if sequence is None:
        sequence = list(range(len(gens)))
    bound = set(inputs)
    negations = sorted((r for r in body.relations if isinstance(r, Negation)), key=str)
    bindable = set(bound)
    for kind, node in gens:
        bindable |= _gen_vars(kind, node)
    tests = sorted(body.tests, key=lambda t: (_size(t), str(t)))  # cheapest first
    negs = list(negations)
    lets = list(shared)
    ops: list[Op] = []

    def flush() -> None:
        for e in list(lets):
            if _names(e) <= bound:
                lets.remove(e)
                ops.append(Op("let", e))
        for t in list(tests):
            if _names(t) <= bound:
                tests.remove(t)
                ops.append(Op("graded" if _is_graded(t, body.pivot) else "test", t))
        for n in list(negs):
            if (_term_vars(n.literal.args) & bindable) <= bound:
                negs.remove(n)
                ops.append(Op("negation", n))

    flush()
    for i in sequence:
        kind, node = gens[i]
        crisp = [t for t in tests if not _is_graded(t, body.pivot)]
        keys = lookup_keys(kind, node, bound, crisp, body.pivot)
        joined = tuple(dict.fromkeys(p.test for p in keys if p.test is not None and p.exact))
        for t in joined:
            tests.remove(t)
        bound |= _gen_vars(kind, node)
        ops.append(Op(kind, node, joined, keys))
        flush()
    for t in tests:  # variables never bound: the test fails at run time
        ops.append(Op("test", t))
    for n in negs:
        ops.append(Op("negation", n))
    return ops


# ----------------------------------------------------------------------------- plans


class Plan:
    """A compiled body: ``run(inputs)`` enumerates solutions into the finish step.

    ``slots``, ``axes`` and ``axis_labels`` are fixed for the plan's life; ``ops``, ``entry``,
    ``percept_slots`` (the percept each pattern matched, in ``ops`` order) and ``counts`` describe
    the build that ran last. ``sequence`` (indexes into :func:`sources`) forces one order, e.g.
    an explanation replaying the order inference used.
    """

    def __init__(self, body: Body, inputs: tuple[str, ...], ctx: Context, finish: Callable,
                 continuous: Callable[[str], bool], delta_at: int | None, probe: bool,
                 extra_vars: tuple[str, ...], sequence: list[int] | None) -> None:
        self.body = body
        self.inputs = tuple(inputs)
        self.ctx = ctx
        self.continuous = continuous
        self.delta_at = delta_at
        self.probe = probe
        self.sequence = sequence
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
            groups.setdefault(("pivot", pivots.pop()) if len(pivots) == 1 else k, []).append(k)
        self.axis_groups = [tuple(g) for g in groups.values()]
        self.merge = axis_merger(self.axis_groups)
        self.tail = finish(self)
        self._builds: dict = {}
        self._sig = None
        self._settled: int | None = None
        self.ops: list[Op] = []
        self.entry: Callable | None = None
        self.sequence_used: list[int] = []
        self.percept_slots: list[int] = []
        self.counts: list[int] | None = None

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
            out.append((len(items).bit_length() + 2) // 3 if items else 0)
        return tuple(out)

    def prepare(self) -> None:
        """Choose (or fetch) the build for the current sizes; ``run`` does this itself."""
        if self.sequence is not None:
            sig = ()
        else:
            settled = self.ctx.settled
            if settled is not None and settled == self._settled:
                return
            self._settled = settled
            sig = self._signature()
        if sig == self._sig:
            return
        build = self._builds.get(sig)
        if build is None:
            if self.sequence is not None:
                sequence = self.sequence
            else:
                sequence = choose_order(self.body, self.inputs, [_class_size(c) for c in sig], self.delta_at)
            build = self._builds[sig] = self._build(sequence)
        self._sig = sig
        self.sequence_used, self.ops, self.entry, self.percept_slots, self.counts = build

    def run(self, inputs=(), replan: bool = True) -> None:
        """Enumerate the solutions; ``replan=False`` keeps the last build when there is one (the
        caller knows no size class changed)."""
        if replan or self.entry is None:
            self.prepare()
        env = [UNBOUND] * len(self.slots)
        for name, value in zip(self.inputs, inputs):
            env[self.slots[name]] = value
        self.entry(env)

    def axis_values(self, pushed) -> list:
        """The clause's axes from the degrees its steps wrote (see the module docstring)."""
        return self.merge(pushed) if self.merge is not None else list(pushed)

    def describe(self) -> list[str]:
        """The build that ran last, one line per step (see :meth:`Op.describe`)."""
        return [op.describe() for op in self.ops]

    def _build(self, sequence: list[int]):
        body, slots, ctx, continuous = self.body, self.slots, self.ctx, self.continuous
        ops = order_ops(body, self.inputs, self.delta_at, sequence, self.shared)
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
        step = self.tail
        if counts is not None:
            step = _counted(step, counts, len(ops))
        axes = self.axes
        for i in range(len(ops) - 1, -1, -1):
            op = ops[i]
            before = bound_before[i]
            if op.kind == "percept":
                mine = self.pattern_slot[gen_index[i]]
                earlier = [self.pattern_slot[gen_index[j]] for j in range(i)
                           if ops[j].kind == "percept" and ops[j].node.type == op.node.type]
                step = _percept_step(op, before, slots, mine, earlier, ctx, step, cache)
            elif op.kind in ("relation", "delta"):
                step = _relation_step(op, before, slots, ctx, axis_of.get(i), axes, step, cache)
            elif op.kind == "negation":
                step = _negation_step(op.node, before, slots, ctx, axis_of.get(i), axes, step)
            elif op.kind == "graded":
                step = _graded_step(op.node, body.pivot, body.tolerance, slots, axis_of[i], axes, step, cache)
            elif op.kind == "let":
                step = _let_step(op.node, slots, cache, step)
            else:
                step = _test_step(op.node, slots, step, cache)
            if counts is not None:
                step = _counted(step, counts, i)
        return list(sequence), ops, step, percept_slots, counts


def compile_plan(body: Body, inputs: tuple[str, ...], ctx: Context, finish: Callable,
                 continuous: Callable[[str], bool] = lambda pred: False, delta_at: int | None = None,
                 probe: bool = False, extra_vars: tuple[str, ...] = (), sequence: list[int] | None = None) -> Plan:
    """Compile ``body`` into a :class:`Plan`; ``finish(plan)`` returns the final step ``f(env)``.

    ``continuous(pred)`` says whether beliefs of ``pred`` carry graded degrees (an axis).
    ``extra_vars`` get slots even if the body never binds them (for heads and actions).
    ``probe`` counts how many candidates pass each step (for why-not explanations).
    ``sequence`` fixes the generator order (indexes into :func:`sources`) instead of planning.
    """
    return Plan(body, inputs, ctx, finish, continuous, delta_at, probe, extra_vars, sequence)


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


def _percept_step(op: Op, bound: set[str], slots, pslot: int, earlier: list[int], ctx: Context, nxt, cache=None):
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

    def step(env):
        for p in candidates_for(env):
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


def _relation_step(op: Op, bound: set[str], slots, ctx: Context, axis: int | None, axes: list, nxt, cache=None):
    literal: Literal = op.node
    pred = literal.pred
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
    source = ctx.delta_relation if op.kind == "delta" else ctx.relation
    key_fn = _key_builder(parts, slots, cache) if parts else None
    graded = axis is not None

    if len(keyed) == len(literal.args):
        single = len(positions) == 1
        if key_fn is None:  # a literal with no arguments
            key_fn = lambda env: ()  # noqa: E731
        binds_after = binds  # variables keyed by a test still need binding

        def fully_bound(env):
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


def _negation_step(neg: Negation, bound: set[str], slots, ctx: Context, axis: int | None, axes: list, nxt):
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

    if not graded:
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


def _graded_step(test: Call, pivot: frozenset[str], tolerance: float, slots, axis: int, axes: list, nxt, cache=None):
    op = test.fn
    left, right = test.args[0], test.args[-1]
    if len(test.args) != 2:
        pairs = list(zip(test.args, test.args[1:]))
        inner = [_graded_pair(op, a, b, pivot, tolerance, slots, cache) for a, b in pairs]

        def chain(env):
            try:
                degree = min(f(env) for f in inner)
            except EvalFailure:
                return
            axes[axis] = degree
            nxt(env)
        return chain
    pair = _graded_pair(op, left, right, pivot, tolerance, slots, cache)

    def step(env):
        try:
            degree = pair(env)
        except EvalFailure:
            return
        axes[axis] = degree
        nxt(env)
    return step


def _graded_pair(op: str, a: Expr, b: Expr, pivot, tolerance, slots, cache=None):
    """``f(env) -> degree`` for ``(op a b)`` with the pivot on the side that mentions it."""
    if _names(a) & pivot:
        fx, fc, use = compile_expr(a, slots, cache), compile_expr(b, slots, cache), op
    else:
        fx, fc, use = compile_expr(b, slots, cache), compile_expr(a, slots, cache), MIRROR[op]

    def degree(env):
        x, c = fx(env), fc(env)
        if type(x) not in (int, float) or type(c) not in (int, float):
            raise EvalFailure("graded test on a non-number")
        return curve(use, x, c, tolerance)
    return degree
