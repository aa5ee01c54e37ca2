"""Errors the runtime raises for problems it meets while running a program.

A :class:`RuntimeProblem` always names where in the program it arose (a skill, a clause, a span)
so that the CLI can print it as a one-line message instead of a traceback; :func:`location`,
:func:`line_text` and :func:`clause_lines` say where a node, a clause or a path's clauses are.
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


def line_text(program, span) -> str:
    """``line 12`` for a clause's span; ``line 12 of learned.icr`` when it is in another file than
    the main program (``--with``)."""
    if span.file and span.file != program.path:
        return f"line {span.line} of {span.file}"
    return f"line {span.line}"


def clause_lines(program, clauses) -> dict:
    """Where a path's skill clauses (indices into ``program.skills``) are, as the trace records it:
    ``{"lines": [...]}``, each clause's line, plus ``"files"`` (one entry per line: the file the
    clause comes from, or None for the main program's, ``program.path``) when any comes from another
    file (``--with``). A clause with no file of its own (one learned during the run) counts as the
    main program's."""
    spans = [program.skills[i].span for i in clauses]
    files = [span.file if span.file and span.file != program.path else None for span in spans]
    out: dict = {"lines": [span.line for span in spans]}
    if any(f is not None for f in files):
        out["files"] = files
    return out
