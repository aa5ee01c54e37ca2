"""Generating one Python function per join-plan build: the steps of :mod:`icarus.runtime.plan`
written out as nested loops, with the common tests as inline Python expressions.

Contract: :func:`generate_entry` takes a plan, the ``ops`` of one build (the planner's order and
keys, :func:`~icarus.runtime.planner.order_ops`) and the per-step parts ``plan.py`` works out for
its closures, and returns ``entry(env)``: it enumerates exactly the solutions the closure chain
of the same build enumerates, in the same order, writes the same slots (bindings live in locals
and reach the slot list just before something reads it: a closure or the finish step), the same
axes and the same meter figures, and calls the plan's finish step once per solution (a concept
clause's finish step, :class:`ConceptTail`, is written out instead: the same head, degree and
store). Where a step or a test is
outside what is generated here, the generated function calls the step's own closure (a key
builder, a test compiled by :func:`~icarus.runtime.functions.compile_expr`, the degree of a graded
chain of more than two sides; a two-sided graded test is written out), so
every program runs, and runs the same; probes (explanations) keep the closure chain.

Safety (programs are data, docs/architecture.md): the generated source is built only from this
module's templates. Every value that comes from a program -- percept types, attribute names,
predicates, symbols, strings, numbers -- and every helper closure enters the function as a
parameter of its factory (``K0``, ``K1``, ...: closure cells), never as source text; variable
names become ``v`` plus a slot number, so a program's own names never reach the source either.
Function names are looked up in a fixed table of templates; an unknown one takes the closure.
The only literals in the source are slot and argument positions (integers this module counts),
``1`` in ``1+`` / ``1-``, ``0`` and ``1`` starting a sum or a product, and ``None``. The source is compiled with no builtins; the names it calls
are the fixed table in :data:`_GLOBALS`.

Why inline tests are exact: every node of a test is evaluated by the generic path (no function
short-circuits its arguments), so a test fails exactly when one of its nodes fails. A node fails
on a non-number where a number is needed, an unbound variable, a failed shared subexpression, or
an arithmetic error. The generated test first checks the leaves (numbers where numbers are
needed; not unbound, not failed elsewhere), then evaluates the same Python operations the
closures apply, in the same order, inside ``try`` (arithmetic, domain and type errors fail the
test). A leaf is not checked where Python raises ``TypeError`` on anything but a number in its
place (``(< ?d 4)``, ``(- ?a ?b)``, ``(abs ?x)``: see ``Expression._consume``), so the raise fails
the test as the check would; it is checked where Python would compute something (two symbols
compare and add, ``2`` times a string repeats it, ``=`` compares anything);
the one difference, degrees to radians and back as a product with the constant CPython's
``math.radians`` and ``math.degrees`` multiply by, gives the same float bit for bit.
"""

from __future__ import annotations

import math
from typing import Any

from ..lang.ir import Call, Const, Var
from .codecache import code_for
from .degrees import curve
from .functions import FAILED, IMPLEMENTATIONS, UNBOUND, EvalFailure
from .planner import _gen_vars, pivot_sides
from .values import T, const_value

GENERATE = True  # plans generate one function per build (False: closure chains only; for tests)
HOT = 8  # a new build runs its closure chain this many times before its function is generated (0: at once)
MAX_DEPTH = 40  # deeper expressions take the closure (the source stays small and compiles fast)

_GLOBALS: dict[str, Any] = {
    "__builtins__": {},
    "_type": type, "_len": len, "_list": list, "_str": str,
    "_abs": abs, "_min": min, "_max": max, "_round": round,
    "_sin": math.sin, "_cos": math.cos, "_tan": math.tan, "_atan": math.atan, "_atan2": math.atan2,
    "_sqrt": math.sqrt, "_floor": math.floor,
    # math.radians(x) and math.degrees(x) are x times these very doubles (CPython's degToRad and
    # radToDeg): the product is the same float, bit for bit, without a call
    "_D2R": math.pi / 180.0, "_R2D": 180.0 / math.pi,
    "_NUMS": (float, int),  # floats first: most numbers a world reports are floats
    "_FAILS": (ArithmeticError, ValueError, TypeError, EvalFailure), "_KeyError": KeyError,
    "_EvalFailure": EvalFailure, "_UNBOUND": UNBOUND, "_FAILED": FAILED, "_T": T,
}

_ARITH = {"+": "+", "-": "-", "*": "*", "/": "/", "mod": "%"}
_COMPARE = {"=": "==", "<": "<", "<=": "<=", ">": ">", ">=": ">="}
_UNARY = {"abs": "_abs({})", "sin": "_sin(({}) * _D2R)", "cos": "_cos(({}) * _D2R)",
          "tan": "_tan(({}) * _D2R)", "sqrt": "_sqrt({})", "floor": "_floor({})", "round": "_round({})",
          "1+": "({} + 1)", "1-": "({} - 1)"}


class ConceptTail:
    """What a concept clause's finish step does (``Inference._emitter``), for writing it out at the
    end of the generated function: the head's arguments (``(True, slot)`` or ``(False, value)``),
    the degree (``combine`` over the plan's axes, ``merge``d first when given; 1.0 when not
    ``graded``), stored above ``threshold`` as ``owner`` stores it: into ``owner._sink`` during a
    recursive round, else into ``ctx.relations[pred]`` (a new ``relation_type()`` when missing)
    and ``owner._record``. The finish step itself still runs where a head variable is unbound (it
    says so)."""

    __slots__ = ("pred", "getters", "graded", "combine", "merge", "axes", "threshold", "owner", "ctx",
                 "relation_type")

    def __init__(self, **fields) -> None:
        for name, value in fields.items():
            setattr(self, name, value)


class Source:
    """The text of one generated function and the values its factory receives."""

    def __init__(self) -> None:
        self.lines: list[tuple[int, str]] = []  # (depth, statement)
        self.values: list = []
        self._ids: dict[int, str] = {}
        self._locals = 0

    def local(self) -> str:
        """A fresh local name for the generated function (``w`` and a number)."""
        self._locals += 1
        return f"w{self._locals}"

    def const(self, value) -> str:
        """The parameter name that carries ``value`` (one per distinct object)."""
        name = self._ids.get(id(value))
        if name is None:
            name = self._ids[id(value)] = f"K{len(self.values)}"
            self.values.append(value)
        return name

    def line(self, depth: int, text: str) -> None:
        self.lines.append((depth, text))

    def text(self, compact: bool = True) -> str:
        """The source; ``compact`` writes a block of one simple statement on its header's line
        (``if x: continue``): the same code, fewer tokens for ``compile`` to parse."""
        params = ", ".join(f"K{i}" for i in range(len(self.values)))
        lines = _compact(self.lines) if compact else ["    " * depth + text for depth, text in self.lines]
        return "\n".join([f"def _factory({params}):", "    def entry(env):", *lines, "    return entry", ""])

    def function(self):
        """The generated function, its values bound; code is compiled once per distinct text
        (clauses of one shape share it), and kept between runs (:mod:`.codecache`)."""
        text = self.text()
        code = _COMPILED.get(text)
        if code is None:
            if len(_COMPILED) >= 4096:
                _COMPILED.pop(next(iter(_COMPILED)))
            code = _COMPILED[text] = code_for(text)
        namespace: dict[str, Any] = {}
        exec(code, dict(_GLOBALS), namespace)  # noqa: S102 - the text is this module's own, see the docstring
        return namespace["_factory"](*self.values)


_COMPILED: dict[str, Any] = {}  # generated text -> code object


def _compact(lines: list[tuple[int, str]]) -> list[str]:
    """The ``(depth, statement)`` lines indented, every compound header (a statement ending in
    ``:``) whose block is one simple statement joined with it."""
    out: list[str] = []
    i, n = 0, len(lines)
    while i < n:
        depth, text = lines[i]
        if text[-1] == ":" and i + 1 < n:
            inner, body = lines[i + 1]
            if inner > depth and body[-1] != ":" and (i + 2 == n or lines[i + 2][0] <= depth):
                out.append("    " * depth + text + " " + body)
                i += 2
                continue
        out.append("    " * depth + text)
        i += 1
    return out


class Expression:
    """Inline Python for one test or shared subexpression, or None where the closure is taken.

    A leaf that must hold a number fails the expression when it does not. Where Python itself
    raises on a non-number (``TypeError``, failing the test as the guard would), no check is
    written: see :meth:`_consume`. ``numbers`` are the locals that must be checked before the
    expression runs; ``groups`` sets of locals of which one must be (a number there makes Python
    raise on the others); ``present`` the locals that must not be unbound (``_UNBOUND``) or
    failed (``_FAILED``); ``checked`` every local in a place that needs a number (numbers, all of
    them, once the expression has run without failing)."""

    def __init__(self, src: Source, slots: dict[str, int], cache: dict[str, int], exclude: str | None = None) -> None:
        self.src, self.slots, self.cache, self.exclude = src, slots, cache, exclude
        self.numbers: dict[str, None] = {}
        self.groups: list[tuple[str, ...]] = []
        self.checked: dict[str, None] = {}
        self.present: dict[str, str] = {}

    def guard(self, known: set[str] = frozenset()) -> str | None:
        """A condition true when some leaf would make the expression fail where Python would not
        raise (None: none can); ``known`` are locals an earlier test has already found to be numbers."""
        need = [n for n in self.numbers if n not in known]
        have = set(need) | set(known)
        open_groups = [g for g in self.groups if have.isdisjoint(g)]
        while open_groups:  # one check covers every group it is in: take the local in most of them
            counts: dict[str, int] = {}
            for g in open_groups:
                for n in g:
                    counts[n] = counts.get(n, 0) + 1
            pick = max(counts, key=counts.__getitem__)
            need.append(pick)
            have.add(pick)
            open_groups = [g for g in open_groups if pick not in g]
        parts = [f"_type({n}) not in _NUMS" for n in need]
        parts += [f"{n} is {what}" for n, what in self.present.items() if n not in have]
        return " or ".join(parts) or None

    def _leaf(self, e, numeric: bool, depth: int) -> tuple | None:
        """``(code, kind)`` of a leaf (kind ``"leaf"`` for a local, ``"int"``/``"float"`` for a
        numeric constant, ``"value"`` for another constant), ``("", None)`` for a call, or None."""
        if depth > MAX_DEPTH:
            return None
        if isinstance(e, Call) and self.cache:
            key = str(e)
            if key != self.exclude and key in self.cache:
                name = f"v{self.cache[key]}"
                if not numeric:
                    self.present[name] = "_FAILED"
                return name, "leaf"
        if isinstance(e, Var):
            slot = self.slots.get(e.name)
            if slot is None:
                return None
            name = f"v{slot}"
            if not numeric:
                self.present.setdefault(name, "_UNBOUND")
            return name, "leaf"
        if isinstance(e, Const):
            value = const_value(e)
            kind = "int" if type(value) is int else "float" if type(value) is float else "value"
            if numeric and kind == "value":
                return None
            return self.src.const(value), kind
        return "", None  # a call: not a leaf

    def value(self, e, numeric: bool, depth: int = 0) -> str | None:
        """Python for the value of ``e`` (a number, ``_T``, None or a symbol), or None. A local
        that stands alone where a number is needed is checked (nothing around it raises)."""
        got = self._operand(e, numeric, depth)
        if got is None:
            return None
        code, kind = got
        if numeric and kind == "leaf":
            self._check(code)
        return code

    def _check(self, name: str) -> None:
        self.numbers[name] = None
        self.checked[name] = None

    def _consume(self, operands: list[tuple], fn: str, nested: bool = False) -> list[str]:
        """The code of each operand of ``fn`` (each ``(code, kind)``, a number needed), with the
        checks its leaves need. Python raises ``TypeError`` on a non-number (a symbol, nil, an
        unbound or failed local) as an operand of ``-``, ``/``, the one-argument functions,
        ``atan`` and a sum that starts from 0; a comparison, a sum of two or ``min``/``max``
        raise on it when another operand is a number (strings compare and add to each other); a
        product when another operand is a float (``2 * "ab"`` is ``"abab"``) or when it is a leaf
        times itself (``"ab" * "ab"`` raises); ``=``, ``/=``,
        ``mod`` never (a leaf there is checked). In a chain of comparisons inside something else
        (``nested``) only the first pair is sure to be compared: the leaves after it are checked."""
        codes = [code for code, _ in operands]
        leaves = [(k, code) for k, (code, kind) in enumerate(operands) if kind == "leaf"]
        for _, name in leaves:
            self.checked[name] = None
        if fn in _RAISING:
            return codes
        if fn in _PAIRED:
            if fn not in _COMPARE and len(operands) > 2:  # min/max of several: one number among them
                if len(leaves) == len(operands):
                    self.groups.append(tuple(codes))
                return codes
            last = 1 if nested else len(operands) - 1  # the pairs (k, k + 1) sure to be compared
            for k in range(last):
                if operands[k][1] == "leaf" and operands[k + 1][1] == "leaf":
                    self.groups.append((codes[k], codes[k + 1]))
            for k, name in leaves:
                if k > last:
                    self._check(name)
            return codes
        if fn == "*" and (any(kind == "float" for _, kind in operands) or
                          (len(operands) > 1 and len(leaves) == len(operands) and len(set(codes)) == 1)):
            return codes  # (a square: a string times itself raises)
        for _, name in leaves:  # =, /=, mod, a product of no float: each leaf checked
            self._check(name)
        return codes

    def _operands(self, args, depth: int) -> list[tuple] | None:
        out = []
        for a in args:
            got = self._operand(a, True, depth + 1)
            if got is None:
                return None
            out.append(got)
        return out

    def _operand(self, e, numeric: bool, depth: int) -> tuple | None:
        """``(code, kind)`` of ``e``: kind ``"leaf"`` (a local, not checked yet: its consumer
        decides), ``"int"``/``"float"`` (a constant), ``"number"``/``"float"`` (a call whose value
        is a number once it did not raise), ``"value"`` (another value); or None."""
        leaf = self._leaf(e, numeric, depth)
        if leaf is None:
            return None
        if leaf[1] is not None:
            return leaf
        fn, args = e.fn, e.args
        n = len(args)
        if numeric and fn not in _ARITH and fn not in _UNARY and fn not in ("min", "max", "atan"):
            return None  # a truth value where a number is needed: always fails, as the closure says
        if fn in _ARITH:
            if n == 0 or (fn == "mod" and n != 2):
                return None
            ops = self._operands(args, depth)
            if ops is None:
                return None
            kind = "float" if fn == "/" else "number"
            if n == 1 and fn == "-":
                return f"(-{self._consume(ops, '-')[0]})", kind
            if n == 2:
                parts = self._consume(ops, fn)
                return f"({parts[0]} {_ARITH[fn]} {parts[1]})", kind
            # the library's own folds (functions.IMPLEMENTATIONS), written out: a sum starts
            # from 0 and a product from 1 as sum() and _product do, n-ary minus subtracts the sum
            # of the rest, division folds from the left (1 / x for one argument)
            if fn == "+":
                return "(0 + " + " + ".join(self._consume(ops, "0+")) + ")", kind
            if fn == "*":
                return "(1 * " + " * ".join(self._consume(ops, "*")) + ")", kind
            if fn == "-":
                parts = self._consume(ops, "-")
                return f"({parts[0]} - (0 + " + " + ".join(parts[1:]) + "))", kind
            parts = self._consume(ops, "/")
            return (f"(1 / {parts[0]})" if n == 1 else "(" + " / ".join(parts) + ")"), kind
        if fn in _UNARY:
            if n != 1:
                return None
            ops = self._operands(args, depth)
            if ops is None:
                return None
            return _UNARY[fn].format(self._consume(ops, fn)[0]), "float" if fn in _FLOATING else "number"
        if fn in ("min", "max"):
            if n == 0:
                return None
            ops = self._operands(args, depth)
            if ops is None:
                return None
            if n == 1:  # the argument itself, a number: nothing raises on a leaf here
                code, kind = ops[0]
                if kind == "leaf":
                    self._check(code)
                return code, "number" if kind == "leaf" else kind
            return f"_{fn}({', '.join(self._consume(ops, fn))})", "number"
        if fn == "atan":
            if n not in (1, 2):
                return None
            ops = self._operands(args, depth)
            if ops is None:
                return None
            parts = self._consume(ops, "atan")
            return (f"(_atan({parts[0]}) * _R2D)" if n == 1 else f"(_atan2({parts[0]}, {parts[1]}) * _R2D)"), "float"
        cond = self.boolean(e, depth, nested=True)
        return None if cond is None else (f"(_T if {cond} else None)", "value")

    def boolean(self, e, depth: int = 0, nested: bool = False) -> str | None:
        """A Python condition true when ``e``'s value is not nil (a test passes), or None.

        ``nested``: ``e`` is not a whole test but a value inside something (an argument, an
        ``or``), where a failure must not be skipped: Python's chained comparison stops at the
        first false pair, while the closures evaluate every argument first (a failing one fails
        the whole expression), so there every argument is evaluated into a tuple first. A whole
        test fails either way, and keeps the short cut."""
        if not isinstance(e, Call):
            inner = self.value(e, False, depth)
            return None if inner is None else f"({inner} is not None)"
        fn, args = e.fn, e.args
        n = len(args)
        if fn in _COMPARE and n >= 2:
            ops = self._operands(args, depth)
            if ops is None:
                return None
            parts = self._consume(ops, fn, nested)
            if nested and n > 2:
                row = self.src.local()
                parts = [f"({row} := ({', '.join(parts)}))[0]"] + [f"{row}[{k}]" for k in range(1, n)]
            return "(" + f" {_COMPARE[fn]} ".join(parts) + ")"
        if fn == "/=" and n == 2:
            ops = self._operands(args, depth)
            if ops is None:
                return None
            parts = self._consume(ops, fn)
            return f"({parts[0]} != {parts[1]})"
        if fn in ("equal", "eq", "neq") and n == 2:
            if not all(isinstance(a, (Var, Const)) for a in args):
                return None
            a, b = (self.value(x, False, depth + 1) for x in args)
            if a is None or b is None:
                return None
            same = f"((_type({a}) is _str) == (_type({b}) is _str) and {a} == {b})"
            return f"(not {same})" if fn == "neq" else same
        if fn in ("null", "not") and n == 1:
            inner = self.value(args[0], False, depth + 1)
            return None if inner is None else f"({inner} is None)"
        if fn in ("and", "or") and n >= 1:
            parts = [self.boolean(a, depth + 1, nested=True) for a in args]
            if None in parts:
                return None
            return "(" + (" & " if fn == "and" else " | ").join(parts) + ")"
        if fn in _ARITH or fn in _UNARY or fn in ("min", "max", "atan"):
            inner = self.value(e, True, depth)
            return None if inner is None else f"({inner} is not None)"
        return None


# How Python treats a non-number operand (see Expression._consume): these raise on it always ...
_RAISING = frozenset(["-", "/", "0+", "atan", "abs", "sin", "cos", "tan", "sqrt", "floor", "round", "1+", "1-"])
# ... these when another operand is a number (two strings compare, add, and are each other's min)
_PAIRED = frozenset(["<", "<=", ">", ">=", "+", "min", "max"])
_FLOATING = frozenset(["sin", "cos", "tan", "sqrt"])  # one-argument functions whose value is a float


def generate_values(exprs, slots: dict[str, int]):
    """``f(env) -> tuple`` of the values of ``exprs`` (e.g. a skill's action arguments) over a
    slot list, computed as :func:`~icarus.runtime.functions.compile_expr`'s closures compute them,
    or None (the function's result) where one of them would fail: the caller then evaluates the
    closures, which say why. None (instead of a function) when an expression is outside what is
    generated here. Program values enter as factory constants, as in :func:`generate_entry`."""
    src = Source()
    expr = Expression(src, slots, {})
    codes = [expr.value(e, False) for e in exprs]
    if None in codes:
        return None
    width = len(slots)
    if width:
        src.line(2, ", ".join(f"v{i}" for i in range(width)) + ("," if width == 1 else "") + " = env")
    guard = expr.guard()
    src.line(2, "try:")
    if guard:
        src.line(3, f"if {guard}:")
        src.line(4, "return None")
    src.line(3, "return (" + "".join(f"{c}, " for c in codes) + ")")
    src.line(2, "except _FAILS:")
    src.line(3, "return None")
    try:
        return src.function()
    except (SyntaxError, RecursionError, MemoryError):
        return None


def _graded_sides(test: Call, pivot: frozenset[str]):
    """``(op, x, c)`` of a two-sided graded test with the pivot in ``x`` (as ``plan._graded_pair``
    grades it), or None for a chain of more comparisons (their closure grades each pair)."""
    return pivot_sides(test.fn, *test.args, pivot) if len(test.args) == 2 else None


def generate_entry(plan, ops, parts, bound_before, axis_of, *, source_only: bool = False):
    """The entry function of one build (see the module docstring), or None when Python cannot
    compile it (more nested loops than it allows: the closures run instead); ``source_only``
    returns the :class:`Source` instead (for tests and for reading)."""
    from .plan import _EMPTY_RELATION, _MISSING, _graded_degree
    from .store import _EMPTY as _EMPTY_LIST
    from .functions import compile_expr

    src = Source()
    slots, cache = plan.slots, plan.cache
    ctx = src.const(plan.ctx)
    missing = src.const(_MISSING)
    empty = src.const(_EMPTY_RELATION)
    empty_list = src.const(_EMPTY_LIST)
    width = plan._width
    # Only the slots the function reads before it binds them come from ``env`` (inputs, variables
    # no generator binds): every other local is bound by its step before any later step reads it.
    written = set()
    for i, op in enumerate(ops):
        if op.kind in ("percept", "relation", "delta"):
            written.update(slots[name] for name in _gen_vars(op.kind, op.node) - bound_before[i])
            if op.kind == "percept":
                written.add(parts[i].pslot)
        elif op.kind == "let":
            written.add(cache[str(op.node)])
    read = [s for s in range(width) if s not in written]
    if len(read) == width and width:
        src.line(2, ", ".join(f"v{s}" for s in read) + ("," if width == 1 else "") + " = env")
    else:
        for s in read:
            src.line(2, f"v{s} = env[{s}]")
    src.line(2, f"meter = {ctx}.meter")
    depth = 2
    loops = 0
    pending: list[int] = []  # slots bound in locals whose list entry is not written yet
    numeric: set[str] = set()  # locals (bound once each) that a passed test found to be numbers

    def flush() -> None:
        """Write the pending slots into ``env`` before something reads it (a closure, the finish
        step): bindings cost a local store each, the list is written once per call that needs it."""
        for s in pending:
            src.line(depth, f"env[{s}] = v{s}")
        pending.clear()

    def fail() -> str:
        return "continue" if loops else "return"

    def meter(count: str) -> None:
        src.line(depth, f"meter.candidates += {count}")
        src.line(depth, "if meter.candidates > meter.next_check:")
        src.line(depth + 1, "meter.check()")

    def plain_key(key_parts) -> str | None:
        """Python for a key of plain parts (constants and bound variables, no checks), or None."""
        if not key_parts or any(p.numeric or not p.exact or not isinstance(p.expr, (Const, Var)) for p in key_parts):
            return None
        values = [src.const(const_value(p.expr)) if isinstance(p.expr, Const) else f"v{slots[p.expr.name]}"
                  for p in key_parts]
        return values[0] if len(values) == 1 else "(" + ", ".join(values) + ")"

    def key_into(name: str, key_parts, key_fn) -> None:
        """``name = key``; fails the binding when the key cannot be computed."""
        nonlocal depth
        inline = plain_key(key_parts)
        if inline is not None:
            src.line(depth, f"{name} = {inline}")
            return
        flush()
        src.line(depth, "try:")
        src.line(depth + 1, f"{name} = {src.const(key_fn)}(env)")
        src.line(depth, "except _EvalFailure:")
        src.line(depth + 1, fail())
        src.line(depth, f"if {name} is {missing}:")
        src.line(depth + 1, fail())

    def concept_tail(t: ConceptTail) -> None:
        """The finish step of a concept clause written out (see :class:`ConceptTail`)."""
        nonlocal depth
        values = [f"v{x}" if is_slot else src.const(x) for is_slot, x in t.getters]
        src.line(depth, "h0 = " + ("()" if not values else f"({values[0]},)" if len(values) == 1
                                   else "(" + ", ".join(values) + ")"))
        # A head variable a generator binds always holds a value here; the check (and the finish
        # step's message) is written only for one that none binds, e.g. an input or a test's alone.
        generated = {name for op in ops if op.kind in ("percept", "relation", "delta")
                     for name in _gen_vars(op.kind, op.node)}
        names = {slot: name for name, slot in slots.items()}
        if any(is_slot and names.get(x) not in generated for is_slot, x in t.getters):
            src.line(depth, "if _UNBOUND in h0:")
            depth += 1
            flush()
            src.line(depth, f"{src.const(plan.tail)}(env)")  # raises: a head variable is unbound
            src.line(depth, fail())
            depth -= 1
        if not t.graded:
            degree = "1.0"
        elif t.merge is None:
            degree = f"{src.const(t.combine)}({src.const(t.axes)})"
        else:
            degree = f"{src.const(t.combine)}({src.const(t.merge)}({src.const(t.axes)}))"
        owner, pred, rels = src.const(t.owner), src.const(t.pred), f"{src.const(t.ctx)}.relations"
        src.line(depth, f"g0 = {degree}")
        if t.graded or not 1.0 > t.threshold:
            src.line(depth, f"if g0 > {src.const(t.threshold)}:")
            at = depth + 1
        else:
            at = depth  # a crisp clause's degree, 1.0, is above its threshold: nothing to compare
        src.line(at, f"s0 = {owner}._sink")
        src.line(at, "if s0 is not None:")
        src.line(at + 1, f"s0.append(({pred}, h0, g0))")
        src.line(at, "else:")
        src.line(at + 1, f"r0 = {rels}.get({pred})")
        src.line(at + 1, "if r0 is None:")
        src.line(at + 2, f"r0 = {rels}[{pred}] = {src.const(t.relation_type)}()")
        src.line(at + 1, "r0.add(h0, g0)")
        src.line(at + 1, f"q0 = {owner}._record")
        src.line(at + 1, "if q0 is not None:")
        src.line(at + 2, "q0[0].append(h0)")
        src.line(at + 2, "q0[1].append(g0)")

    def write(slot: int, value: str) -> None:
        src.line(depth, f"v{slot} = {value}")
        pending.append(slot)

    tests_open = False  # an open ``try`` that consecutive inline tests share (see close_tests)

    def close_tests() -> None:
        """End the ``try`` of a run of inline tests. One ``try`` serves them all: each fails the
        binding on an arithmetic or domain error, as its own ``try`` would, and a shorter source
        compiles faster."""
        nonlocal tests_open
        if tests_open:
            src.line(depth, "except _FAILS:")
            src.line(depth + 1, fail())
            tests_open = False

    for i, op in enumerate(ops):
        kind = op.kind
        part = parts[i]
        inline_test = None
        if kind == "test":
            test_expr = Expression(src, slots, cache)
            inline_test = test_expr.boolean(op.node)
        if inline_test is None:
            close_tests()
        if kind == "percept":
            ptype = src.const(part.type)
            cands = f"c{i}"
            if part.plain:
                src.line(depth, f"{cands} = {ctx}.percepts.by_type.get({ptype})")
                src.line(depth, f"if not {cands}:")
                src.line(depth + 1, fail())
            elif part.key_fn is None:
                src.line(depth, f"{cands} = {ctx}.percepts.by_type.get({ptype}, ())")
            else:
                inline = None if part.inexact else plain_key(part.parts)
                if inline is None:
                    flush()
                    src.line(depth, f"{cands} = {src.const(part.candidates_for)}(env)")
                else:
                    # PerceptIndex.lookup with its index read here once it is built (a call less)
                    index_key = src.const((part.type, part.key_attrs))
                    src.line(depth, f"x{i} = {ctx}.percepts.by_attr.get({index_key})")
                    src.line(depth, f"{cands} = x{i}.get({inline}, {empty_list}) if x{i} is not None else "
                                    f"{ctx}.percepts.lookup({ptype}, {src.const(part.key_attrs)}, {inline})")
            meter(f"_len({cands})")
            p = f"v{part.pslot}"
            src.line(depth, f"for {p} in {cands}:")
            loops += 1
            depth += 1
            if part.earlier:
                src.line(depth, "if " + " or ".join(f"{p} is v{s}" for s in part.earlier) + ":")
                src.line(depth + 1, "continue")
            checks = part.raw_checks or part.name_const is not _MISSING or part.binds or part.post_checks
            if checks:
                attrs = f"a{i}"
                src.line(depth, f"{attrs} = {p}.attrs")
                src.line(depth, "try:")
                depth += 1
                if part.raw_checks:
                    src.line(depth, f"r{i} = {p}.raw")
                    for a, v in part.raw_checks:
                        src.line(depth, f"if r{i}[{src.const(a)}] != {src.const(v)}:")
                        src.line(depth + 1, "continue")
                if part.name_const is not _MISSING:
                    src.line(depth, f"if {p}.name != {src.const(part.name_const)}:")
                    src.line(depth + 1, "continue")
                for a, s in part.binds:
                    src.line(depth, f"v{s} = {attrs}[{src.const(a)}]")
                for a, s in part.post_checks:
                    src.line(depth, f"if {attrs}[{src.const(a)}] != v{s}:")
                    src.line(depth + 1, "continue")
                depth -= 1
                src.line(depth, "except _KeyError:")
                src.line(depth + 1, "continue")
                pending.extend(s for _a, s in part.binds)
            if part.name_bind is not None:
                write(part.name_bind, f"{p}.name")
            pending.append(part.pslot)
        elif kind in ("relation", "delta"):
            rels = f"{ctx}.{'delta' if part.delta else 'relations'}.get({src.const(part.pred)}, {empty})"
            axes = src.const(plan.axes)
            if part.full:
                meter("1")
                key = f"k{i}"
                if part.key_fn is None:
                    src.line(depth, f"{key} = ()")
                else:
                    key_into(key, sorted(op.keys, key=lambda k: k.at), part.key_fn)
                lookup = f"({key},)" if part.single else key
                src.line(depth, f"d{i} = {rels}.facts.get({lookup})")
                src.line(depth, f"if d{i} is None:")
                src.line(depth + 1, fail())
                for at, s in part.binds:
                    write(s, key if part.single else f"{key}[{at}]")
                if part.axis is not None:
                    src.line(depth, f"{axes}[{part.axis}] = d{i}")
            else:
                rel = f"r{i}"
                src.line(depth, f"{rel} = {rels}")
                cands = f"c{i}"
                if part.key_fn is not None:
                    key_into(f"k{i}", sorted(op.keys, key=lambda k: k.at), part.key_fn)
                    positions = src.const(part.positions)  # Relation.lookup, its built index read here
                    src.line(depth, f"x{i} = {rel}.indexes.get({positions})")
                    src.line(depth, f"{cands} = x{i}.get(k{i}, {empty_list}) if x{i} is not None else "
                                    f"{rel}.lookup({positions}, k{i})")
                else:
                    src.line(depth, f"{cands} = _list({rel}.facts)")
                meter(f"_len({cands})")
                if part.axis is not None:
                    src.line(depth, f"f{i} = {rel}.facts")
                row = f"t{i}"
                src.line(depth, f"for {row} in {cands}:")
                loops += 1
                depth += 1
                for at, s in part.binds:
                    write(s, f"{row}[{at}]")
                for at, s in part.repeats:
                    src.line(depth, f"if {row}[{at}] != v{s}:")
                    src.line(depth + 1, "continue")
                if part.axis is not None:
                    src.line(depth, f"{axes}[{part.axis}] = f{i}[{row}]")
        elif kind == "negation":
            if part.axis is None and part.full:
                values = [src.const(x) if k == "c" else f"v{x}" for k, x in part.plain_key]
                key = "()" if not values else f"({values[0]},)" if part.single else "(" + ", ".join(values) + ")"
                src.line(depth, f"if {ctx}.relations.get({src.const(part.pred)}, {empty}).facts.get({key}) is not None:")
                src.line(depth + 1, fail())
            elif part.axis is None:
                flush()
                src.line(depth, f"if {src.const(part.matches)}(env):")
                src.line(depth + 1, fail())
            else:
                flush()
                src.line(depth, f"m{i} = {src.const(part.matches)}(env)")
                src.line(depth, f"d{i} = 1.0 - (_max(m{i}) if m{i} else 0.0)")
                src.line(depth, f"if d{i} <= 0.0:")
                src.line(depth + 1, fail())
                src.line(depth, f"{src.const(plan.axes)}[{part.axis}] = d{i}")
        elif kind == "graded":
            sides = _graded_sides(op.node, plan.body.pivot)
            expr = Expression(src, slots, cache)
            inline = None if sides is None else [expr.value(e, True) for e in sides[1:]]
            if inline is None or None in inline:
                degree_of = _graded_degree(op.node, plan.body.pivot, plan.body.tolerance, slots, cache)
                flush()
                src.line(depth, "try:")
                src.line(depth + 1, f"d{i} = {src.const(degree_of)}(env)")
                src.line(depth, "except _EvalFailure:")
                src.line(depth + 1, fail())
            else:
                # plan._graded_pair, written out: both sides numbers (else no match), then the curve
                # (outside the try, as there: it fails on nothing that is a number)
                guard = expr.guard(numeric)
                src.line(depth, "try:")
                if guard:
                    src.line(depth + 1, f"if {guard}:")
                    src.line(depth + 2, fail())
                src.line(depth + 1, f"x{i} = {inline[0]}")
                src.line(depth + 1, f"c{i} = {inline[1]}")
                src.line(depth, "except _FAILS:")
                src.line(depth + 1, fail())
                numeric.update(expr.checked)
                src.line(depth, f"d{i} = {src.const(curve)}({src.const(sides[0])}, x{i}, c{i}, "
                                f"{src.const(plan.body.tolerance)})")
            src.line(depth, f"{src.const(plan.axes)}[{axis_of[i]}] = d{i}")
        elif kind == "let":
            key = str(op.node)
            slot = cache[key]
            expr = Expression(src, slots, cache, exclude=key)
            code = expr.value(op.node, False)
            if code is None:
                fn = compile_expr(op.node, slots, {k: v for k, v in cache.items() if k != key})
                flush()
                src.line(depth, "try:")
                src.line(depth + 1, f"v{slot} = {src.const(fn)}(env)")
                src.line(depth, "except _EvalFailure:")
                src.line(depth + 1, f"v{slot} = _FAILED")
            else:
                guard = expr.guard(numeric)  # evaluated first: a leaf that would fail gives _FAILED at once
                src.line(depth, "try:")
                src.line(depth + 1, f"v{slot} = _FAILED if {guard} else {code}" if guard else f"v{slot} = {code}")
                src.line(depth, "except _FAILS:")
                src.line(depth + 1, f"v{slot} = _FAILED")
            pending.append(slot)  # the value is in its local: env gets it when something reads env
        else:  # a crisp test
            expr, code = test_expr, inline_test
            if code is None:
                fn = compile_expr(op.node, slots, cache)
                flush()
                src.line(depth, "try:")
                src.line(depth + 1, f"if {src.const(fn)}(env) is None:")
                src.line(depth + 2, fail())
                src.line(depth, "except _EvalFailure:")
                src.line(depth + 1, fail())
            else:
                guard = expr.guard(numeric)  # first: a leaf that would fail fails the test before it is computed
                numeric.update(expr.checked)  # deeper steps run only where these are numbers
                if not tests_open:
                    src.line(depth, "try:")
                    tests_open = True
                src.line(depth + 1, f"if {guard} or not {code}:" if guard else f"if not {code}:")
                src.line(depth + 2, fail())
    close_tests()
    tail = getattr(plan.tail, "inline", None)
    if tail is None:
        flush()
        src.line(depth, f"{src.const(plan.tail)}(env)")
    else:
        concept_tail(tail)
    if source_only:
        return src
    try:
        return src.function()
    except (SyntaxError, RecursionError, MemoryError):  # e.g. more nested loops than Python allows
        return None
