"""Reading program text into s-expressions with spans (Lark, LALR).

``read(source, sink)`` returns the top-level forms, or ``None`` when the text cannot be read; in
either case every syntax problem found is in ``sink``. An unclosed ``(`` is reported at the
opening parenthesis, a stray ``)`` where it stands.
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from .diagnostics import DiagnosticSink
from .sexpr import Number, Quote, SExpr, SList, String, Symbol, Variable
from .source import Source, Span

MAX_SOURCE_CHARS = 5_000_000

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?)\Z")
_ESCAPE = re.compile(r"\\(.)", re.DOTALL)


def _token_span(token: Token) -> Span:
    return Span(token.line, token.column, token.end_line, token.end_column, token.start_pos, token.end_pos)


def atom_value(text: str, span: Span) -> SExpr:
    """Classify an atom as a number, a variable or a (lower-cased) symbol."""
    if _NUMBER.match(text):
        if re.fullmatch(r"[+-]?\d+", text):
            return Number(int(text), span)
        return Number(float(text), span)
    lowered = text.lower()
    if lowered.startswith("?") and len(lowered) > 1:
        return Variable(lowered, span)
    return Symbol(lowered, span)


class _ToSExpr(Transformer):
    """Builds s-expressions while the LALR parser reduces (no recursion, so deep nesting is fine)."""

    def ATOM(self, token: Token) -> SExpr:  # noqa: N802 - Lark's naming
        return atom_value(str(token), _token_span(token))

    def STRING(self, token: Token) -> String:  # noqa: N802
        body = str(token)[1:-1]
        return String(_ESCAPE.sub(lambda m: m.group(1), body), _token_span(token))

    def list(self, items) -> SList:
        opening, closing = items[0], items[-1]
        span = Span(opening.line, opening.column, closing.end_line, closing.end_column, opening.start_pos, closing.end_pos)
        return SList(tuple(items[1:-1]), span)

    def quoted(self, items) -> Quote:
        mark, datum = items
        end = datum.span
        return Quote(datum, Span(mark.line, mark.column, end.end_line, end.end_col, mark.start_pos, end.end))

    def start(self, items):
        return list(items)


@lru_cache(maxsize=1)
def _parser() -> Lark:
    grammar = resources.files(__package__).joinpath("sexpr.lark").read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", lexer="basic", transformer=_ToSExpr(), maybe_placeholders=False)


@lru_cache(maxsize=1)
def _lexer() -> Lark:
    grammar = resources.files(__package__).joinpath("sexpr.lark").read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", lexer="basic")


def read(source: Source, sink: DiagnosticSink) -> list[SExpr] | None:
    """Read every top-level form of ``source``; ``None`` (with diagnostics) when it cannot be read."""
    if len(source.text) > MAX_SOURCE_CHARS:
        sink.error("E0003", f"file is too large to be a program ({len(source.text):,} characters; the limit is {MAX_SOURCE_CHARS:,})", None)
        return None
    forms = _read_fast(source.text)
    if forms is not None:
        return forms
    try:  # the text has a problem (or is unusual): the LALR parser finds and classifies it
        forms = _parser().parse(source.text)
    except UnexpectedInput as error:
        _report(source, sink, error)
        return None
    return forms


def _read_fast(text: str) -> list[SExpr] | None:
    """Build the forms from Lark's token stream with a stack; None on any irregularity.

    The same structure the LALR parser builds, several times faster on well-formed programs
    (the parser's tree builder dominated load time). Errors are left to the parser's path.
    """
    convert = _ToSExpr()
    levels: list[list] = [[]]
    opens: list[Token] = []
    try:
        for token in _lexer().lex(text):
            kind = token.type
            if kind == "LPAR":
                opens.append(token)
                levels.append([])
                continue
            if kind == "QUOTE":
                levels[-1].append(token)
                continue
            if kind == "RPAR":
                if not opens or (levels[-1] and isinstance(levels[-1][-1], Token)):
                    return None
                items = levels.pop()
                datum = convert.list([opens.pop(), *items, token])
            elif kind == "ATOM":
                datum = convert.ATOM(token)
            else:
                datum = convert.STRING(token)
            level = levels[-1]
            while level and isinstance(level[-1], Token):
                datum = convert.quoted([level.pop(), datum])
            level.append(datum)
    except UnexpectedInput:
        return None
    if opens or (levels[0] and isinstance(levels[0][-1], Token)):
        return None
    return levels[0]


def _report(source: Source, sink: DiagnosticSink, error: UnexpectedInput) -> None:
    text = source.text
    if isinstance(error, UnexpectedCharacters):
        _report_characters(source, sink, error)
        return
    # Token-level errors: find every unbalanced parenthesis, which is almost always the cause.
    if _report_parens(source, sink):
        return
    if isinstance(error, (UnexpectedToken, UnexpectedEOF)):
        token = getattr(error, "token", None)
        if token is not None and token.type != "$END":
            span = _token_span(token)
        else:
            span = source.span_at(max(0, len(text) - 1))
        sink.error("E0106", "a quote `'` must be followed by a symbol or a list", span)
        return
    sink.error("E0105", "cannot read this text as s-expressions", source.span_at(0))


def _report_characters(source: Source, sink: DiagnosticSink, error: UnexpectedCharacters) -> None:
    """A character no token can start with: an unterminated string or comment, or a stray character."""
    text = source.text
    pos = error.pos_in_stream
    if text.startswith('"', pos):
        sink.error("E0103", "unterminated string", source.span_at(pos), 'close the string with `"`')
        return
    if text.startswith("#|", pos):
        sink.error("E0104", "unterminated block comment", source.span_at(pos, pos + 2), "close the comment with `|#`")
        return
    char = text[pos]
    sink.error("E0105", f"unexpected character `{char}`", source.span_at(pos),
               "ICARUS programs have no backquote, comma or reader macros" if char in "`,#" else "")


def _report_parens(source: Source, sink: DiagnosticSink) -> bool:
    """Report stray ``)`` and unclosed ``(``; True when any was found."""
    open_stack: list[Token] = []
    found = False
    try:
        for token in _lexer().lex(source.text):
            if token.type == "LPAR":
                open_stack.append(token)
            elif token.type == "RPAR":
                if open_stack:
                    open_stack.pop()
                else:
                    sink.error("E0102", "unexpected `)` with no list open", _token_span(token), "remove it, or add the `(` it was meant to close")
                    found = True
    except UnexpectedCharacters as error:  # the parser stopped at a paren before reaching this bad character
        _report_characters(source, sink, error)
        return True
    for token in open_stack[:1]:
        still_open = len(open_stack)
        sink.error("E0101", "unclosed `(`: this list is still open at the end of the file", _token_span(token),
                   f"add {still_open} `)`" + (" to close it and the lists inside it" if still_open > 1 else " to close it"))
        found = True
    return found
