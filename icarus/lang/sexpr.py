"""S-expression values with spans, and printing them back to text.

The reader (:mod:`icarus.lang.reader`) produces these; lowering (:mod:`icarus.lang.lower`) turns
them into the IR. Symbols are already lower-cased; strings keep their case.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

from .source import Span


@dataclass(frozen=True, slots=True)
class Symbol:
    """A symbol, lower-cased (``yellow``, ``*gas``, ``:percepts``, ``>=``)."""

    name: str
    span: Span

    @property
    def is_keyword(self) -> bool:
        return self.name.startswith(":") and len(self.name) > 1


@dataclass(frozen=True, slots=True)
class Variable:
    """A pattern variable such as ``?x``; ``name`` includes the question mark."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Number:
    """An integer or float literal."""

    value: int | float
    span: Span


@dataclass(frozen=True, slots=True)
class String:
    """A double-quoted string, escapes resolved, case kept."""

    value: str
    span: Span


@dataclass(frozen=True, slots=True)
class Quote:
    """``'datum``: a quoted symbol (``'emergency``) or list."""

    datum: "SExpr"
    span: Span


@dataclass(frozen=True, slots=True)
class SList:
    """A parenthesised list."""

    items: tuple["SExpr", ...]
    span: Span

    def __len__(self) -> int:
        return len(self.items)


SExpr = Union[Symbol, Variable, Number, String, Quote, SList]


def to_text(expr: SExpr) -> str:
    """Print an s-expression so that reading the text gives the same structure back."""
    if isinstance(expr, SList):
        return "(" + " ".join(to_text(item) for item in expr.items) + ")"
    if isinstance(expr, (Symbol, Variable)):
        return expr.name
    if isinstance(expr, Number):
        return repr(expr.value)
    if isinstance(expr, String):
        return '"' + expr.value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(expr, Quote):
        return "'" + to_text(expr.datum)
    raise TypeError(f"not an s-expression: {expr!r}")


def strip_spans(expr: SExpr):
    """The structure of ``expr`` as plain tuples, for comparing values regardless of position."""
    if isinstance(expr, SList):
        return ("list", tuple(strip_spans(item) for item in expr.items))
    if isinstance(expr, Quote):
        return ("quote", strip_spans(expr.datum))
    return (type(expr).__name__.lower(), expr.value if isinstance(expr, (Number, String)) else expr.name)
