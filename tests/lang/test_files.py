"""File-level problems: too large (E0003), and the unclosed paren reported where it opens."""

from __future__ import annotations

from icarus.lang import reader
from icarus.lang.loader import check_file, check_text


def test_too_large_text_is_e0003(monkeypatch) -> None:
    monkeypatch.setattr(reader, "MAX_SOURCE_CHARS", 100)
    result = check_text("(create-concepts " + "((a ?x) :percepts ((b ?x))) " * 10 + ")")
    assert [d.code for d in result.diagnostics] == ["E0003"]
    assert "too large" in result.diagnostics[0].message


def test_too_large_file_is_e0003_without_reading_it(tmp_path, monkeypatch) -> None:
    from icarus.lang import loader
    monkeypatch.setattr(loader, "MAX_SOURCE_CHARS", 10)
    path = tmp_path / "big.icr"
    path.write_text(";" * 100, encoding="utf-8")
    assert [d.code for d in check_file(path).diagnostics] == ["E0003"]


def test_unclosed_paren_points_at_the_outermost_open_one() -> None:
    text = "(create-concepts\n  ((a ?x) :percepts ((b ?x)))\n\n  ((c ?y) :percepts ((d ?y)\n"
    (diagnostic,) = check_text(text).diagnostics
    assert diagnostic.code == "E0101"
    assert (diagnostic.span.line, diagnostic.span.col) == (1, 1)
    assert diagnostic.helps == ("add 3 `)` to close it and the lists inside it",)


def test_one_bad_clause_does_not_hide_the_next() -> None:
    text = "(create-concepts ((a ?x) :percept ((b ?x))) ((c ?y) :percepts ((d ?y)) :relations ((e ?y))))"
    assert [d.code for d in check_text(text).diagnostics] == ["E0203", "E0301"]
