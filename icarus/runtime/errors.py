"""Errors the runtime raises for problems it meets while running a program.

A :class:`RuntimeProblem` always names where in the program it arose (a skill, a clause, a span)
so that the CLI can print it as a one-line message instead of a traceback.
"""

from __future__ import annotations


class RuntimeProblem(Exception):
    """A program or environment did something the runtime cannot carry out.

    ``where`` is a printable location such as ``"driving.icr:12:5"`` (may be empty).
    """

    def __init__(self, message: str, where: str = "") -> None:
        self.message = message
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


def location(path: str, span) -> str:
    """``file:line:col`` for a node's span: the file the span names (a program loaded from several
    files), else ``path``; just that when the span is unknown."""
    if span is None or (span.line, span.col, span.start, span.end) == (1, 1, 0, 0):
        return path
    return f"{getattr(span, 'file', '') or path}:{span.line}:{span.col}"
