"""Reading a literal typed by a user, such as ``(on ?x b)`` or ``(not (clear a))``, for queries.

Contract: :func:`parse_literal` returns an IR :class:`~icarus.lang.ir.Literal` or
:class:`~icarus.lang.ir.Negation` or raises ``ValueError`` with a plain message. It reads only
this tiny grammar (parentheses, symbols, numbers, double-quoted strings, ``?variables``), so the
runtime needs no parser of its own beyond it.
"""

from __future__ import annotations

import re

from ..lang.ir import Const, Literal, Negation, Var

_TOKEN = re.compile(r'\s*(?:(\()|(\))|("(?:[^"\\]|\\.)*")|([^\s()"]+))')
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?)$")


def _tokens(text: str) -> list[str]:
    out, pos = [], 0
    text = text.strip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ValueError(f"cannot read {text[pos:]!r}")
        out.append(m.group(0).strip())
        pos = m.end()
    return out


def _term(token: str):
    if token.startswith('"'):
        return Const(token[1:-1].replace('\\"', '"').replace("\\\\", "\\"), is_string=True)
    if token.startswith("?"):
        return Var(token.lower())
    if _NUMBER.match(token):
        number = float(token)
        return Const(int(number) if number.is_integer() and not any(c in token for c in ".eE") else number)
    name = token.lower().lstrip("'")
    if name == "nil":
        return Const(None)
    if name == "t":
        return Const(True)
    return Const(name)


def parse_literal(text: str) -> Literal | Negation:
    """``"(on ?x b)"`` -> ``Literal("on", (Var("?x"), Const("b")))``."""
    tokens = _tokens(text)
    if len(tokens) < 3 or tokens[0] != "(" or tokens[-1] != ")":
        raise ValueError(f"expected a literal such as (on ?x ?y), got {text.strip()!r}")
    if tokens[1].lower() == "not":
        inner = parse_literal(" ".join(tokens[2:-1]))
        if isinstance(inner, Negation):
            raise ValueError("`not` takes one literal")
        return Negation(inner)
    body = tokens[1:-1]
    if "(" in body or ")" in body:
        raise ValueError(f"a literal's arguments are variables or constants, got {text.strip()!r}")
    return Literal(body[0].lower(), tuple(_term(t) for t in body[1:]))
