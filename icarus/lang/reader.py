"""Reading program text into s-expressions with spans (Lark, LALR).

``read(source, sink)`` returns the top-level forms, or ``None`` when the text cannot be read; in
either case every syntax problem found is in ``sink``. An unclosed ``(`` is reported at the
opening parenthesis, a stray ``)`` where it stands.

Limits (docs/reliability.md): lists and quotes nest at most ``MAX_DEPTH`` deep (E0107; the deepest
shipped or classic program nests 13), so that every later pass may walk the forms recursively; an
integer literal has at most ``MAX_DIGITS`` digits and a float literal must be finite (E0108).
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from functools import lru_cache
from importlib import resources

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from .diagnostics import DiagnosticSink
from .sexpr import Number, Quote, SExpr, SList, String, Symbol, Variable
from .source import Source, Span

MAX_SOURCE_CHARS = 5_000_000
MAX_DEPTH = 100
MAX_DIGITS = 4300  # Python's own limit for converting between integers and text

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?)\Z")
_ESCAPE = re.compile(r"\\(.)", re.DOTALL)


def _token_span(token: Token, file: str = "") -> Span:
    return Span(token.line, token.column, token.end_line, token.end_column, token.start_pos, token.end_pos, file)


class Unreadable(Exception):
    """A form the reader refuses (too deep, a number out of range): code, message, span and help."""

    def __init__(self, code: str, message: str, span: Span, help_: str = "") -> None:
        super().__init__(message)
        self.code, self.message, self.span, self.help = code, message, span, help_


def atom_value(text: str, span: Span) -> SExpr:
    """Classify an atom as a number, a variable or a (lower-cased) symbol; raise :class:`Unreadable`
    for a number out of range (more than ``MAX_DIGITS`` digits, or a float beyond the largest)."""
    if _NUMBER.match(text):
        if re.fullmatch(r"[+-]?\d+", text):
            digits = len(text.lstrip("+-"))
            if digits > MAX_DIGITS:
                raise Unreadable("E0108", f"integer literal with {digits:,} digits (the limit is {MAX_DIGITS:,})",
                                 span, "no test or action needs such a number; write a float such as 1e300")
            return Number(int(text), span)
        value = float(text)
        if math.isinf(value):
            raise Unreadable("E0108", f"number `{text[:40]}` is beyond the largest float (about 1.8e308)", span)
        return Number(value, span)
    lowered = text.lower()
    if lowered.startswith("?") and len(lowered) > 1:
        return Variable(lowered, span)
    return Symbol(lowered, span)


class _ToSExpr(Transformer):
    """Builds s-expressions while the LALR parser reduces (no recursion, so deep nesting is fine);
    every span names ``file``."""

    def __init__(self, file: str = "") -> None:
        super().__init__()
        self.file = file

    def ATOM(self, token: Token) -> SExpr:  # noqa: N802 - Lark's naming
        return atom_value(str(token), _token_span(token, self.file))

    def STRING(self, token: Token) -> String:  # noqa: N802
        body = str(token)[1:-1]
        return String(_ESCAPE.sub(lambda m: m.group(1), body), _token_span(token, self.file))

    def list(self, items) -> SList:
        opening, closing = items[0], items[-1]
        span = Span(opening.line, opening.column, closing.end_line, closing.end_column, opening.start_pos,
                    closing.end_pos, self.file)
        return SList(tuple(items[1:-1]), span)

    def quoted(self, items) -> Quote:
        mark, datum = items
        end = datum.span
        return Quote(datum, Span(mark.line, mark.column, end.end_line, end.end_col, mark.start_pos, end.end, self.file))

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
    try:
        forms = _read_fast(source.text, source.name)
        if forms is not None:
            return forms
        try:  # the text has a problem (or is unusual): the LALR parser finds and classifies it
            forms = _parser().parse(source.text)
        except UnexpectedInput as error:
            _report(source, sink, error)
            return None
        except VisitError as error:  # the parser's transformer refused an atom
            if isinstance(error.orig_exc, Unreadable):
                raise error.orig_exc from None
            raise
        _check_depth(forms)
        forms = [_in_file(form, source.name) for form in forms]
    except Unreadable as problem:
        sink.error(problem.code, problem.message, problem.span, problem.help)
        return None
    return forms


def _too_deep(span: Span) -> Unreadable:
    return Unreadable("E0107", f"lists (or quotes) nested more than {MAX_DEPTH} deep", span,
                      "no program needs this much nesting; name the inner parts as concepts instead")


def _check_depth(forms: list[SExpr]) -> None:
    """Raise :class:`Unreadable` at the first form nested deeper than ``MAX_DEPTH`` (no recursion)."""
    stack = [(form, 1) for form in forms]
    while stack:
        form, depth = stack.pop()
        if isinstance(form, (SList, Quote)):
            if depth > MAX_DEPTH:
                raise _too_deep(form.span)
            inner = form.items if isinstance(form, SList) else (form.datum,)
            stack.extend((item, depth + 1) for item in inner)


def _in_file(form: SExpr, file: str) -> SExpr:
    """``form`` with every span naming ``file`` (the parser's path builds spans without it; the
    depth is already checked, so recursion is bounded)."""
    span = replace(form.span, file=file)
    if isinstance(form, SList):
        return SList(tuple(_in_file(item, file) for item in form.items), span)
    if isinstance(form, Quote):
        return Quote(_in_file(form.datum, file), span)
    return replace(form, span=span)


def _read_fast(text: str, file: str = "") -> list[SExpr] | None:
    """Build the forms from Lark's token stream with a stack; None on any irregularity.

    The same structure the LALR parser builds, several times faster on well-formed programs
    (the parser's tree builder dominated load time). Errors are left to the parser's path, except
    nesting deeper than ``MAX_DEPTH`` (lists and pending quotes), which raises :class:`Unreadable`.
    """
    convert = _ToSExpr(file)
    levels: list[list] = [[]]
    opens: list[Token] = []
    quotes = 0  # quotes waiting for their datum, which nest like lists
    try:
        for token in _lexer().lex(text):
            kind = token.type
            if kind == "LPAR" or kind == "QUOTE":
                if len(opens) + quotes >= MAX_DEPTH:
                    raise _too_deep(_token_span(token))
                if kind == "QUOTE":
                    quotes += 1
                    levels[-1].append(token)
                    continue
                opens.append(token)
                levels.append([])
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
                quotes -= 1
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
