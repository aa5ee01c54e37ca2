"""Reading a literal typed by a user, such as ``(on ?x b)`` or ``(not (clear a))``, for queries.

Contract: :func:`parse_literal` returns an IR :class:`~icarus.lang.ir.Literal` or
:class:`~icarus.lang.ir.Negation`, read by the front end exactly as a program's literal would be
(:func:`icarus.lang.loader.parse_condition`), or raises ``ValueError`` with the first problem.
"""

from __future__ import annotations

from ..lang.ir import Literal, Negation
from ..lang.loader import parse_condition


def parse_literal(text: str) -> Literal | Negation:
    """``"(on ?x b)"`` -> ``Literal("on", (Var("?x"), Const("b")))``."""
    condition, diagnostics = parse_condition(text)
    if condition is None:
        problem = next((d for d in diagnostics if d.is_error), None)
        raise ValueError(problem.message if problem else f"cannot read {text.strip()!r} as a literal")
    return condition
