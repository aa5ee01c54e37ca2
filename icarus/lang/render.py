"""Rendering diagnostics as text (rustc-like, with source and carets), concise lines, or JSON.

Contract: pure functions from diagnostics (and the sources they point into) to strings; nothing
here prints. The JSON document is versioned (``JSON_VERSION``) and documented in docs/cli.md.
"""

from __future__ import annotations

import json
from typing import Iterable, Mapping

from .diagnostics import Diagnostic
from .source import Source

JSON_VERSION = 1
TAB_WIDTH = 4
QUOTE_WIDTH = 160  # a quoted source line is cut to this many columns around the span
QUOTE_BEFORE = 60  # of which at most this many before the span's start


def header(diagnostic: Diagnostic) -> str:
    """``path:line:col: severity[CODE]: message`` (no position when the span is unknown)."""
    where = f"{diagnostic.path}:{diagnostic.span.line}:{diagnostic.span.col}" if diagnostic.span else diagnostic.path
    return f"{where}: {diagnostic.severity}[{diagnostic.code}]: {diagnostic.message}"


def render_text(diagnostic: Diagnostic, source: Source | None) -> str:
    """The header, the source line with a gutter and carets under the span, then help and note lines."""
    lines = [header(diagnostic)]
    span = diagnostic.span
    gutter = " " * (len(str(span.line)) + 1) if span else "  "
    if span is not None and source is not None and 1 <= span.line <= source.line_count:
        raw = source.line_text(span.line)
        shown = raw.expandtabs(TAB_WIDTH)
        start = len(raw[:span.col - 1].expandtabs(TAB_WIDTH))
        end_col = span.end_col if span.end_line == span.line else len(raw) + 1
        end = len(raw[:max(end_col, span.col) - 1].expandtabs(TAB_WIDTH))
        shown, start, end = _window(shown, start, end)
        width = max(1, end - start)
        lines += [f"{gutter}|", f"{span.line} | {shown}".rstrip(), f"{gutter}| {' ' * start}{'^' * width}"]
    for help_ in diagnostic.helps:
        lines.append(f"{gutter}= help: {help_}")
    for note in diagnostic.notes:
        lines.append(f"{gutter}= note: {note}")
    return "\n".join(lines)


def _window(line: str, start: int, end: int) -> tuple[str, int, int]:
    """At most ``QUOTE_WIDTH`` columns of ``line`` around ``start`` (``...`` marks a cut), with the
    caret columns moved and clipped to match, so a diagnostic on a huge line stays small."""
    if len(line) <= QUOTE_WIDTH:
        return line, start, end
    low = max(0, min(start - QUOTE_BEFORE, len(line) - QUOTE_WIDTH))
    high = low + QUOTE_WIDTH
    head = "..." if low > 0 else ""
    tail = "..." if high < len(line) else ""
    shift = len(head) - low
    return head + line[low:high] + tail, start + shift, min(end, high) + shift


def render_concise(diagnostic: Diagnostic) -> str:
    """One line per diagnostic, for editors and grep."""
    return header(diagnostic)


def summary(diagnostics: Iterable[Diagnostic], files: int) -> str:
    """``found 2 errors, 1 warning in 1 file``, or ``no problems found in 3 files``."""
    items = list(diagnostics)
    errors = sum(d.is_error for d in items)
    warnings = len(items) - errors
    in_files = f"in {files} file" + ("" if files == 1 else "s")
    if not items:
        return f"no problems found {in_files}"
    parts = []
    if errors:
        parts.append(f"{errors} error" + ("" if errors == 1 else "s"))
    if warnings:
        parts.append(f"{warnings} warning" + ("" if warnings == 1 else "s"))
    return f"found {', '.join(parts)} {in_files}"


def render_all_text(diagnostics: list[Diagnostic], sources: Mapping[str, Source], files: int) -> str:
    """Every diagnostic in text form, a blank line between them, then the summary."""
    blocks = [render_text(d, sources.get(d.path)) for d in diagnostics]
    return "\n\n".join([*blocks, summary(diagnostics, files)]) + "\n"


def render_all_concise(diagnostics: list[Diagnostic], files: int) -> str:
    return "".join(render_concise(d) + "\n" for d in diagnostics) + summary(diagnostics, files) + "\n"


def diagnostic_json(diagnostic: Diagnostic) -> dict:
    """One diagnostic as a JSON-ready dict (schema in docs/cli.md)."""
    span = diagnostic.span
    return {
        "code": diagnostic.code,
        "severity": diagnostic.severity,
        "message": diagnostic.message,
        "path": diagnostic.path,
        "span": None if span is None else {
            "line": span.line, "col": span.col, "end_line": span.end_line, "end_col": span.end_col,
            "start": span.start, "end": span.end,
        },
        "helps": list(diagnostic.helps),
        "notes": list(diagnostic.notes),
    }


def render_json(diagnostics: list[Diagnostic], paths: list[str], failed: bool) -> str:
    """The whole check as one JSON document: version, files, diagnostics and a summary."""
    errors = sum(d.is_error for d in diagnostics)
    document = {
        "version": JSON_VERSION,
        "files": paths,
        "diagnostics": [diagnostic_json(d) for d in diagnostics],
        "summary": {"errors": errors, "warnings": len(diagnostics) - errors, "files": len(paths), "ok": not failed},
    }
    return json.dumps(document, indent=2, ensure_ascii=False) + "\n"
