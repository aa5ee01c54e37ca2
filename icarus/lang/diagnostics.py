"""Diagnostics as plain data: what went wrong, where, and how to fix it.

Code that finds problems creates :class:`Diagnostic` values and collects them; it never prints or
raises. Rendering lives in :mod:`icarus.lang.render`; the meaning of each code in
:mod:`icarus.lang.codes`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from difflib import get_close_matches
from typing import Iterable

from .source import Span

ERROR = "error"
WARNING = "warning"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem in a program: a stable code, a terse lower-case message, a span and helps."""

    code: str
    severity: str
    message: str
    path: str
    span: Span | None
    helps: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def is_error(self) -> bool:
        return self.severity == ERROR


@dataclass
class DiagnosticSink:
    """Collects diagnostics for one source file in the order they are found."""

    path: str
    items: list[Diagnostic] = field(default_factory=list)

    def error(self, code: str, message: str, span: Span | None, *helps: str, notes: Iterable[str] = ()) -> None:
        self.items.append(Diagnostic(code, ERROR, message, self.path, span, tuple(h for h in helps if h), tuple(notes)))

    def warning(self, code: str, message: str, span: Span | None, *helps: str, notes: Iterable[str] = ()) -> None:
        self.items.append(Diagnostic(code, WARNING, message, self.path, span, tuple(h for h in helps if h), tuple(notes)))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)


def did_you_mean(word: str, candidates: Iterable[str], what: str = "a name") -> str:
    """A help line suggesting the candidate nearest to ``word``, or '' when none is near."""
    matches = get_close_matches(word, sorted(set(candidates)), n=1, cutoff=0.6)
    if not matches:
        return ""
    return f"{what} with a similar name exists: `{matches[0]}`"


def sort_key(diagnostic: Diagnostic) -> tuple:
    """Order diagnostics by file, then position, then code."""
    span = diagnostic.span
    return (diagnostic.path, span.start if span else -1, diagnostic.code)
