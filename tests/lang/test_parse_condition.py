"""Queries typed by a user are read by the same reader and lowering as programs."""

from __future__ import annotations

from icarus.lang.ir import Const, Literal, Negation, Var
from icarus.lang.loader import parse_condition


def test_a_literal_reads_as_in_a_program() -> None:
    condition, diagnostics = parse_condition("(On ?X B 3 'emergency \"Ann\")")
    assert diagnostics == []
    assert condition == Literal("on", (Var("?x"), Const("b"), Const(3), Const("emergency"), Const("Ann", is_string=True)))


def test_a_negation() -> None:
    condition, _ = parse_condition("(not (clear a))")
    assert condition == Negation(Literal("clear", (Const("a"),)))


def test_problems_are_diagnostics_not_exceptions() -> None:
    for text, code in (("(on ?x", "E0101"), ("(a) (b)", "E0204"), ("(not (a) (b))", "E0204"), ("", "E0204")):
        condition, diagnostics = parse_condition(text)
        assert condition is None
        assert [d.code for d in diagnostics] == [code], (text, diagnostics)
