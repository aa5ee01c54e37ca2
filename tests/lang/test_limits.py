"""The reader's limits and the diagnostics' caps against hostile input (docs/reliability.md).

Each test feeds the reproducer of issue 13 (deep nesting, huge integers, 30,000 stray `)`, a
multi-megabyte line) and asserts a located diagnostic instead of an internal error, with output of
bounded size. Expected columns are counted from how the text is built (stated beside each).
"""

from __future__ import annotations

import pytest

import icarus
from icarus.lang.diagnostics import MAX_REPEATS
from icarus.lang.loader import check_text, parse_condition
from icarus.lang.reader import MAX_DEPTH
from icarus.lang.render import QUOTE_WIDTH, render_all_text

PREFIX = "(create-concepts ((c ?x) :percepts ((obj ?x)) :tests ("  # 53 characters


def codes(result):
    return [(d.code, d.span.line, d.span.col) for d in result.diagnostics]


def test_331_nested_parentheses_are_e0107_at_the_first_list_too_deep():
    result = check_text(PREFIX + "(" * 331 + "x" + ")" * 331 + ")))")
    # PREFIX opens 4 lists (create-concepts, the clause, :tests' list ... and `(obj` is closed):
    # depth before the run is 3, so the run's 98th `(` is list 101: column 53 + 98 = 151, plus 1.
    assert codes(result) == [("E0107", 1, 152)]


def test_a_test_expression_493_deep_is_e0107():
    result = check_text(PREFIX + "(+ 1 " * 493 + "?x" + ")" * 493 + ")))")
    assert [c for c, _, _ in codes(result)] == ["E0107"]


def test_nesting_up_to_the_limit_is_read_lowered_analyzed_and_run():
    # The test nests MAX_DEPTH - 3 lists inside the three of PREFIX: exactly MAX_DEPTH in all.
    inner = MAX_DEPTH - 3
    text = PREFIX + "(> " + "(+ 1 " * (inner - 1) + "?v" + ")" * (inner - 1) + " 0))))"
    text = text.replace("((obj ?x))", "((obj ?x v ?v))")
    program = icarus.loads(text)
    got = icarus.infer(program, [("obj", "a", {"v": 1})])
    assert [b.literal for b in got] == [("c", "a")]  # 1 + 96 ones > 0


def test_deep_quotes_count_as_nesting():
    result = check_text("(create-goals " + "'" * 500 + "x)")
    assert [c for c, _, _ in codes(result)] == ["E0107"]


def test_a_repl_query_nested_400_deep_is_a_diagnostic():
    condition, problems = parse_condition("(on " + "(" * 400 + ")" * 400 + ")")
    assert condition is None and [d.code for d in problems] == ["E0107"]


@pytest.mark.parametrize("digits", [4301, 5000, 100_000])
def test_integer_literals_of_more_than_4300_digits_are_e0108(digits):
    result = check_text("(create-goals ((c " + "7" * digits + ")))")
    assert codes(result) == [("E0108", 1, 19)]  # `(create-goals ((c ` is 18 characters
    assert f"{digits:,} digits" in result.diagnostics[0].message


def test_an_integer_of_4300_digits_is_still_a_number():
    text = "(create-concepts ((c ?n) :percepts ((obj ?x v ?n))))\n(create-goals ((c " + "7" * 4300 + ")))"
    assert check_text(text).ok


def test_a_float_literal_beyond_the_largest_is_e0108():
    assert codes(check_text("(create-goals ((c 1e400)))")) == [("E0108", 1, 19)]


def test_a_priority_beyond_the_range_of_floats_is_e0210():
    result = check_text("(create-concepts ((c) :percepts ((obj))))\n(create-goals ((c) :priority 1" + "0" * 400 + "))")
    assert [c for c, _, _ in codes(result)] == ["E0210"]


def test_30000_stray_parentheses_give_capped_diagnostics_and_bounded_output():
    text = ")" * 30_000 + "\n"
    result = check_text(text, "stray.icr")
    assert len(result.diagnostics) == MAX_REPEATS
    assert result.diagnostics[-1].notes[-1] == f"{30_000 - MAX_REPEATS:,} more E0102 in this file not shown"
    out = render_all_text(list(result.diagnostics), {"stray.icr": result.source}, 1)
    # Each diagnostic quotes at most QUOTE_WIDTH columns (plus `...` marks), so the whole report
    # stays near MAX_REPEATS * (header + 2 * QUOTE_WIDTH); it was 1.35 GB.
    assert len(out) < MAX_REPEATS * (2 * QUOTE_WIDTH + 200)
    assert "1 | ))))" in out and out.count("...") >= MAX_REPEATS


def test_a_multi_megabyte_line_is_quoted_in_a_small_window_around_the_caret():
    line = '{"type": "header", "data": [' + ", ".join(f'{{"k": {i}}}' for i in range(300_000)) + "]}"
    assert len(line) > 3_000_000
    result = check_text(line, "trace.json")
    assert [c for c, _, _ in codes(result)] == ["E0105"]  # the first `,`
    out = render_all_text(list(result.diagnostics), {"trace.json": result.source}, 1)
    assert len(out) < 1000
    quoted = out.splitlines()[2]
    caret = out.splitlines()[3]
    # the caret still points at the comma after `"header"` (column 18)
    assert quoted[caret.index("^")] == ","


def test_messages_quoting_a_huge_form_are_cut():
    words = " ".join(f"a{i}" for i in range(50_000))
    result = check_text(f"(create-concepts ((c ?x) :percepts ((obj ?x)) :tests {words}))")
    assert result.diagnostics and all(len(d.message) <= 400 for d in result.diagnostics)
