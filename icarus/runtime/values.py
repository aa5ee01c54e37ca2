"""Values as the runtime sees them, and how environment data is turned into them.

Contract (docs/api.md; docs/architecture.md, "The cycle", step 1): every value a pattern binds or a literal holds is
*canonical*: a symbol or environment string is a lower-case ``str``; ``nil`` (Python ``None`` or
``False``) is ``None``; ``t`` (Python ``True``) is the string ``"t"``, so that it never collides
with the number 1 in a hash; numbers are ``int`` or ``float`` (numpy scalars are converted).
Program constants are canonicalised the same way, except double-quoted strings, which keep their
case and are compared with the raw environment value where one is at hand (see ``plan.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain
from numbers import Integral, Real
from typing import Any, Mapping

from ..lang.ir import Const, format_value

T = "t"


def canonical(value: Any) -> Any:
    """The canonical form of a value from the environment (see the module docstring)."""
    if value is None or value is False:
        return None
    if value is True:
        return T
    if isinstance(value, str):
        return value.lower()
    if type(value) is int or type(value) is float:
        return value
    if isinstance(value, Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value)
    raise TypeError(f"a percept value must be a number, string, boolean or None, not {type(value).__name__}")


def const_value(const: Const) -> Any:
    """The canonical value of a program constant (a quoted string keeps its case)."""
    if const.is_string:
        return const.value
    return canonical(const.value)


@dataclass(frozen=True, slots=True)
class Percept:
    """One percept: ``(type, name, {attribute: value})`` as an environment reports it."""

    type: str
    name: Any = None
    attrs: Mapping[str, Any] = field(default_factory=dict)


class Observed:
    """A percept in canonical form, as inference uses it (``raw`` keeps the original values)."""

    __slots__ = ("type", "name", "attrs", "raw", "order")

    def __init__(self, type_: str, name: Any, attrs: dict, raw: Mapping, order: int) -> None:
        self.type = type_
        self.name = name
        self.attrs = attrs
        self.raw = raw
        self.order = order

    def as_tuple(self) -> tuple:
        return (self.type, self.name, dict(self.attrs))

    def __repr__(self) -> str:
        return f"Observed({self.type!r}, {self.name!r}, {self.attrs!r})"


_PLAIN_NAMES: set[str] = set()  # attribute names already seen to be lower-case strings


_SIMPLE = frozenset((str, int, float, bool, type(None)))  # values canonical() accepts without a second look

# An environment string -> its lower-case form, the same object every cycle (so a column of
# strings that did not change holds the very strings it held: runtime/changes.py tells that by
# identity). Emptied when full: the strings seen since are kept.
_LOWERED: dict[str, str] = {}


def _lower(text: str) -> str:
    """``text.lower()``, remembered in ``_LOWERED``."""
    if len(_LOWERED) >= 8192:
        _LOWERED.clear()
    low = _LOWERED[text] = text.lower()
    return low


def observe(percepts, wanted: frozenset | None = None, deferred: list | None = None) -> list[Observed]:
    """Canonicalise an environment's percepts (tuples or :class:`Percept`) in the order given.

    With ``wanted`` (lower-case percept types), a percept of another type is only checked (it
    raises the same errors) and appended to ``deferred`` as ``(position, percept)``: what no
    clause reads is canonicalised only when asked for (:func:`observe_deferred`). The values of
    such percepts are checked together after the loop (the types of all of them as one set);
    when one is bad, the first bad value in the environment's order raises, as it would at its turn."""
    later: list = []  # the values of the deferred percepts, their types checked at the end in one pass
    failed = None
    try:
        out = _canonicalised(percepts, wanted, deferred, later)
    except Exception as error:
        failed = error
    if failed is None and (not later or _SIMPLE.issuperset(map(type, chain.from_iterable(later)))):
        return out
    problem = _problem(later)  # a value of an earlier percept fails first, as it did at its turn
    if problem is not None:
        raise problem
    if failed is not None:
        raise failed
    return out  # values of other types that canonical() takes (numpy's numbers)


def _problem(values_lists: list) -> Exception | None:
    """What canonicalising the first value that cannot be canonicalised raises, or None."""
    try:
        for values in values_lists:
            for v in values:
                canonical(v)
    except Exception as error:
        return error
    return None


def _canonicalised(percepts, wanted, deferred, later: list) -> list[Observed]:
    """:func:`observe`'s loop; the values of the deferred percepts go to ``later``, unchecked."""
    out = []
    append = out.append
    new = object.__new__
    types: dict = {}  # a type as given -> (lower-case, wanted?), worked out once a call
    lower_of = _LOWERED
    for i, p in enumerate(percepts):
        try:  # (type, name, attrs), mostly a tuple
            type_, name, attrs = p
        except (TypeError, ValueError):
            if not isinstance(p, Percept):
                raise TypeError(f"a percept is (type, name, {{attribute: value}}), got {p!r}") from None
            type_, name, attrs = p.type, p.name, p.attrs
        try:
            known = types[type_]
        except (KeyError, TypeError):  # a type not seen yet this call, or not a string (unhashable)
            if not isinstance(type_, str):
                raise TypeError(f"a percept's type must be a string, got {type_!r}") from None
            lowered = type_.lower()
            known = types[type_] = (lowered, wanted is None or lowered in wanted)
        if not known[1]:
            if type(name) not in _SIMPLE:
                canonical(name)  # raises what canonicalising it would
            if attrs:
                later.append(attrs.values())
            deferred.append((i, p))
            continue
        attrs = attrs or {}
        if type(attrs) is dict and attrs.keys() <= _PLAIN_NAMES:  # one set lookup a name
            raw = attrs
        else:
            keys = tuple(attrs)
            if all(type(k) is str and k == k.lower() for k in keys):
                raw = attrs
                if len(_PLAIN_NAMES) < 4096:
                    _PLAIN_NAMES.update(keys)
            else:
                raw = {str(k).lower(): v for k, v in attrs.items()}
        values = dict(raw)  # numbers and None stay as they are; the rest is canonicalised below
        for k, v in raw.items():
            if type(v) is float or v is None:  # (the most common values first)
                continue
            kind = type(v)
            if kind is not int:
                if kind is str:
                    try:
                        values[k] = lower_of[v]
                    except KeyError:
                        values[k] = _lower(v)
                elif kind is bool:
                    values[k] = T if v else None
                else:
                    values[k] = canonical(v)
        o = new(Observed)  # as Observed(...) makes it, without the call of __init__
        if type(name) is str:
            try:
                name = lower_of[name]
            except KeyError:
                name = _lower(name)
        else:
            name = canonical(name)
        o.type, o.name, o.attrs, o.raw, o.order = known[0], name, values, raw, i
        append(o)
    return out


def observe_deferred(observed: list[Observed], deferred: list) -> list[Observed]:
    """All the percepts of a cycle in their order: ``observed`` and the ``deferred`` ones of
    :func:`observe`, canonicalised now."""
    if not deferred:
        return observed
    late = observe([p for _, p in deferred])
    for (i, _), o in zip(deferred, late):
        o.order = i
    return sorted(observed + late, key=lambda o: o.order)


def format_term(value: Any) -> str:
    """Print one canonical value as a program would write it (variables stay ``?x``)."""
    if value is None:
        return "nil"
    if isinstance(value, float):
        return format_value(float(f"{value:.6g}"))
    return format_value(value)


def format_literal(literal: tuple, negated: bool = False) -> str:
    """``("on", "a", "b")`` -> ``"(on a b)"``; a negated goal prints as ``"(not (on a b))"``."""
    text = "(" + " ".join([literal[0], *map(format_term, literal[1:])]) + ")"
    return f"(not {text})" if negated else text


_TYPE_RANK = {type(None): 0, bool: 1, int: 2, float: 2, str: 3}


def sort_key(value: Any) -> tuple:
    """A total order over canonical values of mixed types (for deterministic output)."""
    if isinstance(value, tuple):
        return (4, tuple(sort_key(v) for v in value))
    return (_TYPE_RANK.get(type(value), 5), value if value is not None else 0)


_NATIVE = frozenset((str, int, float, type(None)))


def sort_bindings(found: list[dict]) -> None:
    """Sort binding dicts in place as ``key=sort_key(tuple((k, b[k]) for k in sorted(b)))`` does,
    cheaply where that is the same: when every dict binds the same names to symbols, numbers or
    nil, that key compares the values name by name, each as ``(type rank, value)``; values of one
    rank compare natively the same way, and where ranks differ (a symbol against a number or nil)
    the native comparison raises TypeError, and the full key is used."""
    if len(found) < 2:
        return
    first = found[0].keys()
    if all(b.keys() == first for b in found):
        names = sorted(first)
        rows = [tuple([b[k] for k in names]) for b in found]
        if all(_NATIVE.issuperset(map(type, row)) for row in rows):
            try:
                order = sorted(range(len(found)), key=rows.__getitem__)
            except TypeError:
                pass
            else:
                found[:] = [found[i] for i in order]
                return
    found.sort(key=lambda b: sort_key(tuple((k, b[k]) for k in sorted(b))))


ANY = object()
"""A value that matches any term without binding it (a query's own variable)."""


def bind_terms(terms, values) -> dict[str, Any] | None:
    """Bindings that make IR ``terms`` (variables and constants) match ``values``, or None.

    A variable binds its value (a repeated variable must see equal values); a constant must
    equal its value; a value that is :data:`ANY` matches either without binding.
    """
    if len(terms) != len(values):
        return None
    bindings: dict[str, Any] = {}
    for term, value in zip(terms, values):
        if value is ANY:
            continue
        if isinstance(term, Const):
            if const_value(term) != value:
                return None
        elif bindings.setdefault(term.name, value) != value:
            return None
    return bindings
