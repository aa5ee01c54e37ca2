"""Choosing a join plan: the order of a clause body's conditions and the keys each lookup uses,
from cost estimates, never from the order the conditions are written in (docs/architecture.md,
"The planner").

Contract: :func:`choose_order` gives the cheapest generator sequence for a :class:`Body` under
the cost model, given the estimated size of each generator (:func:`sources` numbers them);
:func:`order_ops` turns one sequence into the list of :class:`Op` steps -- generators with their
:class:`KeyPart` keys, tests, negations and ``let`` steps for :func:`shared_subexpressions` --
that :mod:`icarus.runtime.plan` compiles into closures. Everything is decided on the body's
conditions sorted by their printed form (:func:`canonical_key`), so the order the program
writes them in cannot change the plan, and ties break the same way.

Keys (:func:`lookup_keys`): a generator is looked up in a hash index on all of its key parts at
once (composite keys): constants, variables already bound, and crisp equality tests -- ``=``,
``equal``, ``eq`` -- whose other side is bound. An arithmetic equality is solved for the one
variable the generator binds (``(= ?y1 (+ ?y2 ?h))`` gives ``ypos = ?y1 - ?h`` once ``?y1 ?h`` are
bound); such a solved key is exact only over integers, so it is used when the key and the
indexed column are integers, and otherwise the step falls back to its exact keys, and the test
also stays as a filter. Graded tests (a pivot variable) are never keys: they must see near misses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..lang.ir import Call, Condition, Const, Expr, Literal, Negation, PerceptPattern, Var, expr_vars
from .degrees import MIRROR
from .store import NAME

GRADABLE = frozenset(MIRROR)
EQUALITIES = frozenset(("=", "equal", "eq"))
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


def _remembered(cache: dict[int, tuple], node, compute):
    """``compute(node)``, remembered per IR node object in ``cache`` (planning asks the same
    questions of the same conditions many times). The node is kept beside its answer, so its id
    is not reused for another node meanwhile; a full cache starts again."""
    known = cache.get(id(node))
    if known is not None and known[0] is node:
        return known[1]
    value = compute(node)
    if len(cache) >= 65536:
        cache.clear()
    cache[id(node)] = (node, value)
    return value


def _names(expr: Expr) -> frozenset[str]:
    """The names of the variables in ``expr``."""
    return _remembered(_NAMES, expr, _variable_names)


def _variable_names(expr: Expr) -> frozenset[str]:
    return frozenset(v.name for v in expr_vars(expr))


_NAMES: dict[int, tuple] = {}


def _is_index_const(term) -> bool:
    """A constant usable as a hash key (quoted strings compare with raw values instead)."""
    return isinstance(term, Const) and not term.is_string


def _gen_vars(kind: str, node) -> frozenset[str]:
    """The variables a generator binds (remembered per node: planning asks it of every step)."""
    return _remembered(_GEN_VARS, node, _pattern_vars if kind == "percept" else _literal_vars)


def _pattern_vars(node) -> frozenset[str]:
    return frozenset(_term_vars(_pattern_terms(node)))


def _literal_vars(node) -> frozenset[str]:
    return frozenset(_term_vars(node.args))


_GEN_VARS: dict[int, tuple] = {}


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


def _is_equality(test: Expr) -> bool:
    """An equality test of two sides: the only tests :func:`_equality_key` can take a key from."""
    return isinstance(test, Call) and test.fn in EQUALITIES and len(test.args) == 2


def _equality_key(test: Expr, var: str, bound: set[str], pivot: frozenset[str], at: Any = None) -> KeyPart | None:
    """A key part at ``at`` giving ``var`` from a crisp equality test whose other variables are bound."""
    if not _is_equality(test):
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
            return KeyPart(at, other, test, numeric, True)
        if numeric:
            solved = _solve(side, other, var)
            if solved is not None:
                return KeyPart(at, solved, test, True, False)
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
            part = _equality_key(test, term.name, bound, pivot, at)
            if part is not None and (part.exact or kind == "percept"):
                parts.append(part)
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
    return _remembered(_KEYS, node, _kind_and_text)


def _kind_and_text(node) -> tuple:
    rank = 0 if isinstance(node, PerceptPattern) else 1 if isinstance(node, Literal) else \
        2 if isinstance(node, Negation) else 3
    return rank, str(node)


_KEYS: dict[int, tuple] = {}


def _generators(body: Body, delta_at: int | None) -> list[tuple[str, Any]]:
    gens: list[tuple[str, Any]] = [("percept", p) for p in body.percepts]
    positives = [r for r in body.relations if isinstance(r, Literal)]
    gens += [("delta" if i == delta_at else "relation", r) for i, r in enumerate(positives)]
    return sorted(gens, key=lambda g: (canonical_key(g[1]), g[0]))


def sources(body: Body, delta_at: int | None = None) -> list[tuple[str, Any]]:
    """The generators of a body in canonical order (what :func:`order_ops` sequences)."""
    return _generators(body, delta_at)


class Shape:
    """What planning a body asks again and again, worked out once per plan: its generators in
    canonical order and what each binds, its tests by cost, those that can give keys, its
    negations and, for a body of several generators (:meth:`weighing`), its tests by printed form,
    the filters the cost model counts and the size-independent part of every cost-model step
    weighed so far (:meth:`step`), so that :func:`choose_order` and :func:`order_ops` of one body,
    for every size class it meets, share them."""

    __slots__ = ("body", "inputs", "delta_at", "shared", "gens", "gvars", "bindable", "negations", "by_cost",
                 "key_ids", "key_tests", "filters", "inputs_set", "start_rows", "_relevant", "_estimates", "_steps")

    def __init__(self, body: Body, inputs: tuple[str, ...], delta_at: int | None = None,
                 shared: list[Call] = (), gens: list[tuple[str, Any]] | None = None) -> None:
        self.body, self.inputs, self.delta_at, self.shared = body, tuple(inputs), delta_at, shared
        self.gens = gens = _generators(body, delta_at) if gens is None else gens  # gens: :func:`sources`
        self.gvars = gvars = [_gen_vars(k, g) for k, g in gens]
        self.bindable = frozenset(inputs).union(*gvars)
        self.negations = sorted((r for r in body.relations if isinstance(r, Negation)), key=str)
        computed = frozenset(str(e) for e in shared)
        self.by_cost = sorted(body.tests, key=lambda t: (_size(t, computed), str(t)))  # cheapest first
        # Only crisp equality tests give keys (:func:`_equality_key`): lookup_keys is given those
        # alone, in the order it would have met them among all the tests.
        pivot = body.pivot
        self.key_ids = frozenset(id(t) for t in body.tests if _is_equality(t) and not _is_graded(t, pivot))
        self.filters = None  # the cost model's part, made by weighing()

    def weighing(self) -> None:
        """Work out what :meth:`step` reads (once; a body of one generator never needs it)."""
        if self.filters is not None:
            return
        tests = sorted(self.body.tests, key=str)
        self.key_tests = keyable = [t for t in tests if id(t) in self.key_ids]
        # lookup_keys reads of ``bound`` only the generator's own variables and the key tests'
        key_names = frozenset().union(*map(_names, keyable))
        self._relevant = [g | key_names for g in self.gvars]
        filters = [frozenset(_names(t)) for t in tests]
        filters += [frozenset(_term_vars(r.literal.args)) for r in self.body.relations if isinstance(r, Negation)]
        bindable = self.bindable
        self.filters = [f & bindable for f in filters]
        self.inputs_set = frozenset(self.inputs)
        self.start_rows = FILTER_SELECTIVITY ** sum(1 for f in self.filters if f <= self.inputs_set)
        self._estimates: dict[tuple, tuple[int, int]] = {}
        self._steps: dict[tuple, tuple] = {}

    def step(self, i: int, bound: frozenset) -> tuple:
        """Generator ``i`` after ``bound``: how its candidates are estimated (0: at most one, by
        name; 1: a fully bound relation; 2: by the number of key parts, the third field), the
        variables bound after it and how many filters become runnable there."""
        key = (i, bound)
        known = self._steps.get(key)
        if known is not None:
            return known
        seen = (i, bound & self._relevant[i])  # the same keys for every bound that agrees on these
        estimate = self._estimates.get(seen)
        if estimate is None:
            kind, node = self.gens[i]
            parts = lookup_keys(kind, node, set(seen[1]), self.key_tests, self.body.pivot)
            if kind == "percept" and any(p.at == NAME for p in parts):
                mode = 0
            elif kind != "percept" and len({p.at for p in parts}) == len(node.args):
                mode = 1
            else:
                mode = 2
            estimate = self._estimates[seen] = (mode, len(parts))
        after = bound | self.gvars[i]
        kept = sum(1 for f in self.filters if f <= after and not f <= bound)
        known = self._steps[key] = (*estimate, after, kept)
        return known


def choose_order(body: Body, inputs: tuple[str, ...], sizes: list[float], delta_at: int | None = None,
                 shape: Shape | None = None) -> list[int]:
    """The cheapest sequence (indexes into :func:`sources`) under the cost model.

    ``sizes[i]`` is the estimated size of generator ``i``. A step looked up by ``k`` key parts
    yields ``size * KEY_SELECTIVITY ** k`` candidates (at most 1 when a percept's name is a key,
    or when a relation is fully bound); each test or negation that becomes runnable keeps
    ``FILTER_SELECTIVITY`` of the rows. The cost of an order is the sum over its steps of
    rows-before x (1 + candidates). Up to ``EXHAUSTIVE_LIMIT`` generators every order is weighed
    (dynamic programming over subsets), beyond that a greedy choice; ties go to the earlier
    generator in canonical order. A semi-naive delta always goes first. ``shape`` is the body's
    :class:`Shape` for these ``inputs`` and ``delta_at`` (made here when not given).
    """
    if shape is None:
        shape = Shape(body, inputs, delta_at)
    gens = shape.gens
    n = len(gens)
    if n <= 1:
        return list(range(n))  # one generator (or none) has one order
    shape.weighing()
    shape_step = shape.step

    def step(i: int, bound: frozenset, rows: float) -> tuple[float, float, frozenset]:
        mode, nparts, after, kept = shape_step(i, bound)
        size = sizes[i]
        if mode == 0:
            cand = min(size, 1.0)
        elif mode == 1:
            cand = min(size, 1.0) * FILTER_SELECTIVITY
        else:
            cand = size * KEY_SELECTIVITY ** nparts
        return rows * (1.0 + cand), rows * cand * FILTER_SELECTIVITY ** kept, after

    first = [i for i, g in enumerate(gens) if g[0] == "delta"]
    inputs_set, start_rows = shape.inputs_set, shape.start_rows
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


# What one call of these costs beside an arithmetic node (a library call, degree conversions)
_CALL_COST = {"sin": 5, "cos": 5, "tan": 5, "atan": 5, "sqrt": 3}


def _size(expr: Expr, computed: frozenset[str] = frozenset()) -> int:
    """What a test costs to evaluate, roughly: one per node, more for a trigonometric or square
    root call, and one for a subexpression in ``computed`` (printed forms of the ``let`` steps:
    computed once before the tests, then read)."""
    if not isinstance(expr, Call):
        return 1
    if computed and str(expr) in computed:
        return 1
    return _CALL_COST.get(expr.fn, 1) + sum(_size(a, computed) for a in expr.args)


def pivot_sides(op: str, a: Expr, b: Expr, pivot: frozenset[str]) -> tuple[str, Expr, Expr]:
    """``(op, x, c)`` for the graded comparison ``(op a b)``: ``x`` the side that mentions a pivot
    variable (``a`` when it does, else ``b`` with the comparison mirrored), ``c`` the other."""
    if _names(a) & pivot:
        return op, a, b
    return MIRROR[op], b, a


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
              sequence: list[int] | None = None, shared: list[Call] = (), shape: Shape | None = None) -> list[Op]:
    """The steps of a body for one generator sequence (default: canonical order), with keys.

    Tests and negations run as soon as their variables are bound (cheaper tests first: :func:`_size`), each
    ``shared`` subexpression in a ``let`` step just before them; each generator takes every key
    part :func:`lookup_keys` finds; an exact key taken from a test makes that test redundant
    (``joined_tests``); a solved (inexact) one leaves it as a filter. ``shape`` is the body's
    :class:`Shape` for these ``inputs``, ``delta_at`` and ``shared`` (made here when not given).
    """
    if shape is None:
        shape = Shape(body, inputs, delta_at, shared)
    gens = shape.gens
    if sequence is None:
        sequence = list(range(len(gens)))
    bound = set(inputs)
    bindable = shape.bindable
    tests = list(shape.by_cost)
    key_ids = shape.key_ids
    negs = list(shape.negations)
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
        keys = lookup_keys(kind, node, bound, [t for t in tests if id(t) in key_ids], body.pivot)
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
