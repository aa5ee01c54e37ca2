"""Quoted program text in the docs, checked against the files it comes from.

A code block preceded (on the line just before its opening fence, or the one before that) by an
HTML comment is a quotation:

- ``<!-- quoted from PATH -->``: for a ``lisp`` block, every top-level s-expression of the block is
  an s-expression somewhere in PATH (compared as read, so comments, case and layout do not matter,
  and a snippet may pick clauses from different places); for any other block, its lines are a
  contiguous run of PATH's lines.
- ``<!-- all of PATH -->``: the block is PATH's whole text, exactly.

PATH is relative to the repository root.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from icarus.lang.diagnostics import DiagnosticSink
from icarus.lang.reader import read
from icarus.lang.sexpr import SList, to_text
from icarus.lang.source import Source

REPO = Path(__file__).resolve().parents[2]
MARKER = re.compile(r"<!--\s*(quoted from|all of)\s+(\S+)\s*-->")
FENCE = re.compile(r"^```(\w*)\s*$")


@dataclass
class Quote:
    doc: Path
    line: int          # the opening fence's line in the doc
    kind: str          # "quoted from" or "all of"
    path: str
    language: str
    text: str


def blocks(doc: Path) -> list[tuple[int, str, str, list[str]]]:
    """(fence line, language, text, the two lines before the fence) of every fenced block."""
    lines = doc.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if m:
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append((i + 1, m[1], "".join(line + "\n" for line in lines[i + 1:j]), lines[max(0, i - 2):i]))
            i = j + 1
        else:
            i += 1
    return out


def quotes(doc: Path) -> list[Quote]:
    found = []
    for line, language, text, before in blocks(doc):
        for previous in reversed(before):
            m = MARKER.search(previous)
            if m:
                found.append(Quote(doc, line, m[1], m[2], language, text))
                break
    return found


def sexprs(text: str, name: str) -> list:
    sink = DiagnosticSink(name)
    forms = read(Source(name, text), sink)
    assert forms is not None and not [d for d in sink.items if d.is_error], f"{name} does not read"
    return forms


def all_lists(forms) -> set[str]:
    out: set[str] = set()
    stack = list(forms)
    while stack:
        form = stack.pop()
        if isinstance(form, SList):
            out.add(to_text(form))
            stack.extend(form.items)
    return out


def problem(quote: Quote) -> str | None:
    """Why the quotation does not match its file, or None when it does."""
    source = REPO / quote.path
    if not source.is_file():
        return f"{quote.path} does not exist"
    original = source.read_text(encoding="utf-8")
    if quote.kind == "all of":
        return None if quote.text == original else f"the block is not the whole of {quote.path}"
    if quote.language == "lisp":
        known = all_lists(sexprs(original, quote.path))
        missing = [to_text(f) for f in sexprs(quote.text, f"{quote.doc.name}:{quote.line}") if to_text(f) not in known]
        return f"not in {quote.path}: {missing[0][:200]}" if missing else None
    wanted, lines = quote.text.splitlines(), original.splitlines()
    for start in range(len(lines) - len(wanted) + 1):
        if lines[start:start + len(wanted)] == wanted:
            return None
    return f"the block's lines are not a run of lines of {quote.path}"
