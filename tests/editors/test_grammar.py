"""editors/icarus.tmLanguage.json tokenises every shipped program as icarus's reader reads it.

A small TextMate engine (the subset the grammar uses: `match`, `begin`/`end` with captures,
nested `patterns`, `include` of repository rules; at each position the leftmost match wins, the
enclosing rule's `end` first on a tie, as TextMate does) runs over each file line by line. Every
character must belong to a token or be white space, and the variables, numbers and strings it
finds must be, one for one, those of the reader's s-expressions (comments excluded by both).
"""

from __future__ import annotations

import json
import re
from collections import Counter
from pathlib import Path

import pytest

from icarus.lang.diagnostics import DiagnosticSink
from icarus.lang.reader import read
from icarus.lang.sexpr import Number, Quote, SList, String, Variable
from icarus.lang.source import Source
from icarus.shipped import shipped_programs

REPO = Path(__file__).resolve().parents[2]
GRAMMAR = json.loads((REPO / "editors" / "icarus.tmLanguage.json").read_text(encoding="utf-8"))


def _patterns(rule: dict) -> list[dict]:
    out = []
    for pattern in rule.get("patterns", []):
        if "include" in pattern:
            out.extend(_patterns(GRAMMAR["repository"][pattern["include"][1:]])
                       if "match" not in GRAMMAR["repository"][pattern["include"][1:]]
                       and "begin" not in GRAMMAR["repository"][pattern["include"][1:]]
                       else [GRAMMAR["repository"][pattern["include"][1:]]])
        else:
            out.append(pattern)
    return out


def tokenise(text: str) -> list[tuple[str, str]]:
    """(scope, text) of every token; raises AssertionError at a character no rule takes."""
    tokens: list[tuple[str, str]] = []
    stack: list[dict] = [GRAMMAR]
    for number, line in enumerate(text.split("\n"), start=1):
        position = 0
        while position < len(line):
            context = stack[-1]
            candidates = []
            if "end" in context:
                m = re.compile(context["end"]).search(line, position)
                if m:
                    candidates.append((m.start(), 0, "end", context, m))
            for order, rule in enumerate(_patterns(context), start=1):
                m = re.compile(rule.get("match") or rule["begin"]).search(line, position)
                if m:
                    candidates.append((m.start(), order, "match" if "match" in rule else "begin", rule, m))
            if not candidates:
                rest = line[position:]
                assert not rest.strip() or "begin" in context and "patterns" not in context or \
                    context.get("name", "").startswith(("comment", "string")), f"line {number}: nothing takes {rest!r}"
                if context.get("name"):
                    tokens.append((context["name"], rest))
                break
            start, _, kind, rule, m = min(candidates, key=lambda c: (c[0], c[1]))
            gap = line[position:start]
            if gap.strip():
                assert context.get("name", "").startswith(("comment", "string")), \
                    f"line {number}: nothing takes {gap!r}"
                tokens.append((context["name"], gap))
            if kind == "end":
                tokens.append((context.get("name", ""), m.group(0)))
                stack.pop()
            elif kind == "begin":
                captures = rule.get("beginCaptures", {})
                for index, capture in captures.items():
                    if m.group(int(index)) is not None:
                        tokens.append((capture["name"], m.group(int(index))))
                if not captures:
                    tokens.append((rule.get("name", ""), m.group(0)))
                stack.append(rule)
            else:
                tokens.append((rule["name"], m.group(0)))
            if m.end() == position and kind != "begin":
                raise AssertionError(f"line {number}: an empty match would loop")
            position = m.end()
    return tokens


def reader_atoms(text: str, name: str) -> Counter:
    sink = DiagnosticSink(name)
    forms = read(Source(name, text), sink)
    assert forms is not None
    found: Counter = Counter()
    stack = list(forms)
    while stack:
        form = stack.pop()
        if isinstance(form, SList):
            stack.extend(form.items)
        elif isinstance(form, Quote):
            stack.append(form.datum)
        elif isinstance(form, Variable):
            found["variable"] += 1
        elif isinstance(form, Number):
            found["number"] += 1
        elif isinstance(form, String):
            found["string"] += 1
    return found


PROGRAMS = shipped_programs()


def test_there_are_programs_to_tokenise() -> None:
    assert len(PROGRAMS) >= 3


@pytest.mark.parametrize("program", PROGRAMS, ids=lambda p: p.name)
def test_the_grammar_tokenises_a_shipped_program_as_the_reader_reads_it(program) -> None:
    text = program.path.read_text(encoding="utf-8")
    tokens = tokenise(text)
    scopes = Counter()
    for scope, token in tokens:
        if scope == "variable.parameter.icarus":
            scopes["variable"] += 1
        elif scope == "constant.numeric.icarus":
            scopes["number"] += 1
        elif scope == "string.quoted.double.icarus" and token == '"':
            scopes["string"] += 1                     # the opening and the closing quote
    scopes["string"] //= 2
    expected = reader_atoms(text, program.name)
    assert {k: scopes[k] for k in ("variable", "number", "string")} == \
        {k: expected[k] for k in ("variable", "number", "string")}
    assert any(scope == "keyword.control.form.icarus" for scope, _ in tokens)
    assert any(scope.startswith("comment.") for scope, _ in tokens)


def test_block_comments_and_strings_span_lines() -> None:
    tokens = tokenise('#| a block\n(not code) |#\n(create-goals ((on a "two\nlines") :priority 1.5))')
    scopes = [s for s, _ in tokens]
    assert scopes[0] == "comment.block.icarus" and ("comment.block.icarus", "(not code) ") in tokens
    assert ("keyword.control.form.icarus", "create-goals") in tokens
    assert ("constant.numeric.icarus", "1.5") in tokens and ("constant.other.keyword.icarus", ":priority") in tokens
