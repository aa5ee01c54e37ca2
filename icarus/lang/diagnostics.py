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
MAX_REPEATS = 50     # diagnostics of one code per file; the last one shown counts the rest
MAX_TEXT = 400       # characters of a message, help or note (program text quoted in one is cut)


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


def shorten(text: str, limit: int = MAX_TEXT) -> str:
    """``text`` cut in the middle to at most about ``limit`` characters."""
    if len(text) <= limit:
        return text
    keep = (limit - 5) // 2
    return f"{text[:keep]} ... {text[-keep:]}"


@dataclass
class DiagnosticSink:
    """Collects diagnostics in the order they are found, for ``path`` or, when a diagnostic's
    span names its file (:attr:`Span.file`), for that file.

    Guards against hostile input: texts are cut to ``MAX_TEXT`` characters, and after
    ``MAX_REPEATS`` diagnostics of one code in one file the rest are only counted, in a note on the last one
    shown (30,000 stray ``)`` give 50 diagnostics, not 30,000).
    """

    path: str
    items: list[Diagnostic] = field(default_factory=list)
    _counts: dict = field(default_factory=dict, repr=False)  # (path, code) -> [shown, hidden, index of the last shown]

    def error(self, code: str, message: str, span: Span | None, *helps: str, notes: Iterable[str] = ()) -> None:
        self._add(code, ERROR, message, span, helps, notes)

    def warning(self, code: str, message: str, span: Span | None, *helps: str, notes: Iterable[str] = ()) -> None:
        self._add(code, WARNING, message, span, helps, notes)

    def _add(self, code: str, severity: str, message: str, span: Span | None, helps, notes) -> None:
        path = span.file if span is not None and span.file else self.path  # a program of several files
        count = self._counts.setdefault((path, code), [0, 0, -1])
        if count[0] >= MAX_REPEATS and 0 <= count[2] < len(self.items) and self.items[count[2]].code == code:
            count[1] += 1
            last = self.items[count[2]]
            base = last.notes[:-1] if count[1] > 1 else last.notes
            self.items[count[2]] = Diagnostic(last.code, last.severity, last.message, last.path, last.span,
                                              last.helps, base + (f"{count[1]:,} more {code} in this file not shown",))
            return
        count[0] += 1
        count[2] = len(self.items)
        self.items.append(Diagnostic(code, severity, shorten(message), path, span,
                                     tuple(shorten(h) for h in helps if h), tuple(shorten(n) for n in notes)))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)


def did_you_mean(word: str, candidates: Iterable[str], what: str = "a name") -> str:
    """A help line suggesting the candidate nearest to ``word``, or '' when none is near."""
    matches = get_close_matches(word, sorted(set(candidates)), n=1, cutoff=0.6)
    if not matches:
        return ""
    return f"{what} with a similar name exists: `{matches[0]}`"


def line_of(span: Span, beside: Span | None = None) -> str:
    """``line 12`` for a note about ``span``; ``line 12 of base.icr`` when the diagnostic it is
    noted on (at ``beside``) is in another file."""
    if beside is not None and span.file and beside.file and span.file != beside.file:
        return f"line {span.line} of {span.file}"
    return f"line {span.line}"


def sort_key(diagnostic: Diagnostic) -> tuple:
    """Order diagnostics by file, then position, then code."""
    span = diagnostic.span
    return (diagnostic.path, span.start if span else -1, diagnostic.code)
