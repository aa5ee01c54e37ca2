"""Compiling a clause body into a join plan: a chain of closures over positional slots.

Contract: :func:`compile_plan` takes a :class:`Body` (percept patterns, relations, tests, pivot,
tolerance), the variables already bound on entry and a ``finish`` factory, and returns a
:class:`Plan` whose ``run(inputs)`` calls the final step once per solution. Each step binds slots
in one list (no dict copies) and calls the next step; nothing is undone because the order is
fixed at compile time, so a step only ever reads slots that earlier steps wrote.

Join order: tests and negations run as soon as their variables are bound; the next generator
(percept pattern or positive relation) is the first in source order that can use a hash index
(a constant or bound argument, or a crisp ``(= ?attr expr)`` test on one of its attributes whose
other side is bound), otherwise the first in source order. In a semi-naive variant the relation
that reads last round's new facts goes first.

Degrees (semantics.md §3): graded tests, positive relations to continuous concepts and negations
of continuous concepts push one degree each onto ``plan.axes``; ``plan.axis_labels`` names them in
the same order. ``plan.axis_groups`` says which pushed degrees form one axis (the graded tests on
one pivot variable: one axis, their ``min``; everything else its own axis), in order of first
appearance, and ``plan.merge`` maps the pushed degrees to those axes (None when they are the axes). Program values only ever reach closures as constants; no source is generated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from ..lang.ir import Call, Condition, Const, Expr, Literal, Negation, PerceptPattern, Var, expr_vars
from .degrees import MIRROR, axis_merger, curve
from .functions import UNBOUND, EvalFailure, compile_expr
from .store import NAME, Relation
from .values import const_value

_MISSING = object()
GRADABLE = frozenset(MIRROR)
_EMPTY_RELATION = Relation()


@dataclass(frozen=True)
class Body:
    """What a plan matches: the matching part of a concept clause, skill clause or goal."""

    percepts: tuple[PerceptPattern, ...] = ()
    relations: tuple[Condition, ...] = ()
    tests: tuple[Expr, ...] = ()
    pivot: frozenset[str] = frozenset()
    tolerance: float = 1.0


class Context:
    """What plans read at run time: this cycle's percepts, beliefs and (in a fixpoint) the delta."""

    __slots__ = ("percepts", "relations", "delta")

    def __init__(self) -> None:
        self.percepts = None
        self.relations: dict[str, Relation] = {}
        self.delta: dict[str, Relation] = {}

    def relation(self, pred: str) -> Relation:
        return self.relations.get(pred, _EMPTY_RELATION)

    def delta_relation(self, pred: str) -> Relation:
        return self.delta.get(pred, _EMPTY_RELATION)


@dataclass
class Op:
    """One step of a plan, for explanations: its kind, the IR node and what it consumed."""

    kind: str  # "percept", "relation", "delta", "negation", "test", "graded"
    node: Any
    joined_tests: tuple = ()


@dataclass
class Plan:
    """A compiled body: ``run(inputs)`` enumerates solutions into the finish step."""

    slots: dict[str, int]
    inputs: tuple[str, ...]
    ops: list[Op]
    axis_labels: list[str]
    axes: list
    percept_slots: list[int]
    entry: Callable[[list], None] = None
    counts: list[int] | None = None
    axis_groups: list[tuple[int, ...]] | None = None
    merge: Callable[[list], list] | None = None

    def axis_values(self, pushed) -> list:
        """The clause's axes from the degrees its steps pushed (see the module docstring)."""
        return self.merge(pushed) if self.merge is not None else list(pushed)

    def run(self, inputs=()) -> None:
        env = [UNBOUND] * len(self.slots)
        for name, value in zip(self.inputs, inputs):
            env[self.slots[name]] = value
        self.axes.clear()
        self.entry(env)


def _lit(cond: Condition) -> Literal:
    return cond.literal if isinstance(cond, Negation) else cond


def _term_vars(terms) -> set[str]:
    return {t.name for t in terms if isinstance(t, Var)}


def _pattern_terms(p: PerceptPattern) -> list:
    return ([p.name] if p.name is not None else []) + [v for _, v in p.attrs]


def _is_index_const(term) -> bool:
    """A constant usable as a hash key (quoted strings compare with raw values instead)."""
    return isinstance(term, Const) and not term.is_string


def _eq_join(test: Expr, pattern: PerceptPattern, bound: set[str], pivot: frozenset[str]):
    """``(attr, key_expr)`` when ``test`` is a crisp ``(= ?v expr)`` joinable on an attribute of ``pattern``."""
    if not (isinstance(test, Call) and test.fn == "=" and len(test.args) == 2):
        return None
    if {v.name for v in expr_vars(test)} & pivot:
        return None
    for side, other in ((test.args[0], test.args[1]), (test.args[1], test.args[0])):
        if isinstance(side, Var) and side.name not in bound:
            if not {v.name for v in expr_vars(other)} <= bound:
                continue
            for attr, value in pattern.attrs:
                if isinstance(value, Var) and value.name == side.name:
                    return attr, other
    return None


def _has_key(pattern: PerceptPattern, bound: set[str]) -> bool:
    for term in _pattern_terms(pattern):
        if _is_index_const(term) or (isinstance(term, Var) and term.name in bound):
            return True
    return False


def _relation_has_key(literal: Literal, bound: set[str]) -> bool:
    return any(_is_index_const(t) or (isinstance(t, Var) and t.name in bound) for t in literal.args)


def order_ops(body: Body, inputs: tuple[str, ...], delta_at: int | None = None) -> list[Op]:
    """The static join order of a body (see the module docstring)."""
    bound = set(inputs)
    positives = [r for r in body.relations if isinstance(r, Literal)]
    negations = [r for r in body.relations if isinstance(r, Negation)]
    bindable = set(bound)
    for p in body.percepts:
        bindable |= _term_vars(_pattern_terms(p))
    for r in positives:
        bindable |= _term_vars(r.args)
    gens: list[tuple[str, Any]] = [("percept", p) for p in body.percepts]
    gens += [("delta" if i == delta_at else "relation", r) for i, r in enumerate(positives)]
    tests = list(body.tests)
    negs = list(negations)
    ops: list[Op] = []

    def flush() -> None:
        changed = True
        while changed:
            changed = False
            for t in list(tests):
                if {v.name for v in expr_vars(t)} <= bound:
                    tests.remove(t)
                    graded = isinstance(t, Call) and t.fn in GRADABLE and bool({v.name for v in expr_vars(t)} & body.pivot)
                    ops.append(Op("graded" if graded else "test", t))
                    changed = True
            for n in list(negs):
                if (_term_vars(n.literal.args) & bindable) <= bound:
                    negs.remove(n)
                    ops.append(Op("negation", n))
                    changed = True

    flush()
    while gens:
        pick = next((g for g in gens if g[0] == "delta"), None)
        if pick is None:
            pick = next((g for g in gens if (g[0] == "percept" and (_has_key(g[1], bound) or any(
                _eq_join(t, g[1], bound, body.pivot) for t in tests))) or
                (g[0] != "percept" and _relation_has_key(g[1], bound))), gens[0])
        gens.remove(pick)
        kind, node = pick
        joined: tuple = ()
        if kind == "percept":
            if not _has_key(node, bound):
                for t in tests:
                    hit = _eq_join(t, node, bound, body.pivot)
                    if hit:
                        tests.remove(t)
                        joined = (t, hit)
                        break
            bound |= _term_vars(_pattern_terms(node))
        else:
            bound |= _term_vars(node.args)
        ops.append(Op(kind, node, joined))
        flush()
    for t in tests:  # variables never bound: the test fails at run time
        ops.append(Op("test", t))
    for n in negs:
        ops.append(Op("negation", n))
    return ops


def compile_plan(body: Body, inputs: tuple[str, ...], ctx: Context, finish: Callable,
                 continuous: Callable[[str], bool] = lambda pred: False, delta_at: int | None = None,
                 probe: bool = False, extra_vars: tuple[str, ...] = ()) -> Plan:
    """Compile ``body`` into a :class:`Plan`; ``finish(plan)`` returns the final step ``f(env)``.

    ``continuous(pred)`` says whether beliefs of ``pred`` carry graded degrees (an axis).
    ``extra_vars`` get slots even if the body never binds them (for heads and actions).
    ``probe`` counts how many candidates pass each step (for why-not explanations).
    """
    ops = order_ops(body, inputs, delta_at)
    slots: dict[str, int] = {}
    for name in inputs:
        slots.setdefault(name, len(slots))
    for op in ops:
        if op.kind == "percept":
            for v in _pattern_terms(op.node):
                if isinstance(v, Var):
                    slots.setdefault(v.name, len(slots))
        elif op.kind in ("relation", "delta", "negation"):
            for v in _lit(op.node).args:
                if isinstance(v, Var):
                    slots.setdefault(v.name, len(slots))
        else:
            for v in expr_vars(op.node):
                slots.setdefault(v.name, len(slots))
    for name in extra_vars:
        slots.setdefault(name, len(slots))
    # One slot per percept pattern (after every variable) holds the percept it matched, so that
    # two patterns of one clause never match the same percept and explanations can show it.
    base = len(slots)
    percept_slots = [base + i for i in range(sum(op.kind == "percept" for op in ops))]
    for i, slot in enumerate(percept_slots):
        slots[f"#p{i}"] = slot
    axes: list = []
    plan = Plan(slots, tuple(inputs), ops, [], axes, percept_slots)
    plan.counts = [0] * (len(ops) + 1) if probe else None

    # Which slots are bound before each op (compile-time knowledge drives every step's shape).
    bound_before: list[set[str]] = []
    bound = set(inputs)
    for op in ops:
        bound_before.append(set(bound))
        if op.kind == "percept":
            bound |= _term_vars(_pattern_terms(op.node))
        elif op.kind in ("relation", "delta"):
            bound |= _term_vars(op.node.args)

    labels: list[str] = []
    groups: dict[Any, list[int]] = {}
    for op in ops:
        if op.kind == "graded":
            pivots = {v.name for v in expr_vars(op.node)} & body.pivot
            key = ("pivot", pivots.pop()) if len(pivots) == 1 else len(labels)
        elif op.kind in ("relation", "delta", "negation") and continuous(_lit(op.node).pred):
            key = len(labels)
        else:
            continue
        groups.setdefault(key, []).append(len(labels))
        labels.append(str(op.node))
    plan.axis_labels = labels
    plan.axis_groups = [tuple(g) for g in groups.values()]
    plan.merge = axis_merger(plan.axis_groups)

    step = finish(plan)
    if probe:
        step = _counted(step, plan.counts, len(ops))
    # Build from the last op backwards; percept slots are numbered in op order.
    pslot_of = {}
    k = 0
    for i, op in enumerate(ops):
        if op.kind == "percept":
            pslot_of[i] = percept_slots[k]
            k += 1
    for i in range(len(ops) - 1, -1, -1):
        op = ops[i]
        before = bound_before[i]
        if op.kind == "percept":
            earlier = [pslot_of[j] for j in range(i) if ops[j].kind == "percept" and ops[j].node.type == op.node.type]
            step = _percept_step(op, before, slots, pslot_of[i], earlier, ctx, step)
        elif op.kind in ("relation", "delta"):
            step = _relation_step(op, before, slots, ctx, continuous(op.node.pred), axes, step)
        elif op.kind == "negation":
            step = _negation_step(op.node, before, slots, ctx, continuous(op.node.pred), axes, step)
        elif op.kind == "graded":
            step = _graded_step(op.node, body.pivot, body.tolerance, slots, axes, step)
        else:
            step = _test_step(op.node, slots, step)
        if probe:
            step = _counted(step, plan.counts, i)
    plan.entry = step
    return plan


def _counted(step, counts, k):
    def counted(env):
        counts[k] += 1
        step(env)
    return counted


def _key_fn(parts: list):
    """A closure building a hash key from (kind, x) parts: ("c", value) or ("s", slot)."""
    if len(parts) == 1:
        kind, x = parts[0]
        if kind == "c":
            return lambda env: x
        return lambda env: env[x]
    getters = [(lambda env, x=x: x) if kind == "c" else (lambda env, x=x: env[x]) for kind, x in parts]
    return lambda env: tuple(g(env) for g in getters)


def _percept_step(op: Op, bound: set[str], slots, pslot: int, earlier: list[int], ctx: Context, nxt):
    pattern: PerceptPattern = op.node
    type_ = pattern.type
    key_attr = None
    key_fn = None
    numeric_key = False
    const_checks: list[tuple[str, Any]] = []
    raw_checks: list[tuple[str, Any]] = []
    bound_checks: list[tuple[str, int]] = []
    binds: list[tuple[str, int]] = []
    post_checks: list[tuple[str, int]] = []
    name_const = _MISSING
    name_slot = None
    name_bind = None
    seen: set[str] = set()
    if op.joined_tests:
        _test, (attr, expr) = op.joined_tests
        key_attr, key_fn, numeric_key = attr, compile_expr(expr, slots), True

    name = pattern.name
    if isinstance(name, Const):
        if key_fn is None and not name.is_string:
            key_attr, key_fn = NAME, _key_fn([("c", const_value(name))])
        else:
            name_const = const_value(name) if not name.is_string else name.value.lower()
    elif isinstance(name, Var):
        if name.name in bound:
            if key_fn is None:
                key_attr, key_fn = NAME, _key_fn([("s", slots[name.name])])
            else:
                name_slot = slots[name.name]
        else:
            name_bind = slots[name.name]
            seen.add(name.name)
    for attr, value in pattern.attrs:
        if isinstance(value, Const):
            if value.is_string:
                raw_checks.append((attr, value.value))
            elif key_fn is None:
                key_attr, key_fn = attr, _key_fn([("c", const_value(value))])
            else:
                const_checks.append((attr, const_value(value)))
        elif value.name in bound:
            if key_fn is None:
                key_attr, key_fn = attr, _key_fn([("s", slots[value.name])])
            else:
                bound_checks.append((attr, slots[value.name]))
        elif value.name in seen:
            post_checks.append((attr, slots[value.name]))
        else:
            binds.append((attr, slots[value.name]))
            seen.add(value.name)

    def step(env):
        if key_fn is not None:
            try:
                key = key_fn(env)
            except EvalFailure:
                return
            if numeric_key and type(key) is not int and type(key) is not float:
                return
            candidates = ctx.percepts.lookup(type_, key_attr, key)
        else:
            candidates = ctx.percepts.by_type.get(type_, ())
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
            ok = True
            try:
                for a, v in const_checks:
                    if attrs[a] != v:
                        ok = False
                        break
                if not ok:
                    continue
                for a, s in bound_checks:
                    if attrs[a] != env[s]:
                        ok = False
                        break
                if not ok:
                    continue
                if raw_checks:
                    raw = p.raw
                    for a, v in raw_checks:
                        if raw[a] != v:
                            ok = False
                            break
                    if not ok:
                        continue
                if name_const is not _MISSING and p.name != name_const:
                    continue
                if name_slot is not None and p.name != env[name_slot]:
                    continue
                for a, s in binds:
                    env[s] = attrs[a]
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


def _relation_step(op: Op, bound: set[str], slots, ctx: Context, graded: bool, axes: list, nxt):
    literal: Literal = op.node
    pred = literal.pred
    positions, parts, binds, repeats = _arg_parts(literal, bound, slots)
    source = ctx.delta_relation if op.kind == "delta" else ctx.relation
    key_fn = _key_fn(parts) if parts else None

    if len(positions) == len(literal.args):
        single = len(positions) == 1
        if key_fn is None:  # a literal with no arguments
            key_fn = lambda env: ()  # noqa: E731

        def fully_bound(env):
            key = key_fn(env)
            degree = source(pred).facts.get((key,) if single else key)
            if degree is None:
                return
            if graded:
                axes.append(degree)
                nxt(env)
                axes.pop()
            else:
                nxt(env)
        return fully_bound

    def step(env):
        rel = source(pred)
        candidates = rel.lookup(positions, key_fn(env)) if key_fn is not None else list(rel.facts)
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
                axes.append(facts[args])
                nxt(env)
                axes.pop()
            else:
                nxt(env)
    return step


def _negation_step(neg: Negation, bound: set[str], slots, ctx: Context, graded: bool, axes: list, nxt):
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
        axes.append(degree)
        nxt(env)
        axes.pop()
    return graded_step


def _test_step(test: Expr, slots, nxt):
    fn = compile_expr(test, slots)

    def step(env):
        try:
            value = fn(env)
        except EvalFailure:
            return
        if value is not None:
            nxt(env)
    return step


def _graded_step(test: Call, pivot: frozenset[str], tolerance: float, slots, axes: list, nxt):
    op = test.fn
    left, right = test.args[0], test.args[-1]
    if len(test.args) != 2:
        pairs = list(zip(test.args, test.args[1:]))
        inner = [_graded_pair(op, a, b, pivot, tolerance, slots) for a, b in pairs]

        def chain(env):
            try:
                degree = min(f(env) for f in inner)
            except EvalFailure:
                return
            axes.append(degree)
            nxt(env)
            axes.pop()
        return chain
    pair = _graded_pair(op, left, right, pivot, tolerance, slots)

    def step(env):
        try:
            degree = pair(env)
        except EvalFailure:
            return
        axes.append(degree)
        nxt(env)
        axes.pop()
    return step


def _graded_pair(op: str, a: Expr, b: Expr, pivot, tolerance, slots):
    """``f(env) -> degree`` for ``(op a b)`` with the pivot on the side that mentions it."""
    if {v.name for v in expr_vars(a)} & pivot:
        fx, fc, use = compile_expr(a, slots), compile_expr(b, slots), op
    else:
        fx, fc, use = compile_expr(b, slots), compile_expr(a, slots), MIRROR[op]

    def degree(env):
        x, c = fx(env), fc(env)
        if type(x) not in (int, float) or type(c) not in (int, float):
            raise EvalFailure("graded test on a non-number")
        return curve(use, x, c, tolerance)
    return degree
