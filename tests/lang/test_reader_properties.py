"""Property tests of the reader: it never crashes, and printing then reading gives the value back."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

from icarus.lang.diagnostics import DiagnosticSink
from icarus.lang.loader import check_text
from icarus.lang.reader import read
from icarus.lang.sexpr import Number, Quote, SList, String, Symbol, Variable, strip_spans, to_text
from icarus.lang.source import Source, UNKNOWN_SPAN

S = UNKNOWN_SPAN
symbols = st.from_regex(r"[a-z*:+<>=/-][a-z0-9*+<>=/-]{0,6}", fullmatch=True).filter(
    lambda s: not _looks_numeric(s))
variables = st.from_regex(r"\?[a-z0-9_-]{1,6}", fullmatch=True)


def _looks_numeric(text: str) -> bool:
    from icarus.lang.reader import _NUMBER
    return bool(_NUMBER.match(text))


atoms = st.one_of(
    symbols.map(lambda s: Symbol(s, S)),
    variables.map(lambda s: Variable(s, S)),
    st.integers(-10**6, 10**6).map(lambda n: Number(n, S)),
    st.floats(allow_nan=False, allow_infinity=False, width=32).map(lambda f: Number(float(f), S)),
    st.text(st.characters(blacklist_categories=("Cs",)), max_size=8).map(lambda s: String(s, S)),
)
sexprs = st.recursive(atoms, lambda inner: st.one_of(
    st.lists(inner, max_size=5).map(lambda xs: SList(tuple(xs), S)),
    symbols.map(lambda s: Quote(Symbol(s, S), S)),
), max_leaves=25)


@settings(max_examples=300, deadline=None)
@given(st.lists(sexprs, min_size=1, max_size=4))
def test_print_then_read_round_trips(forms) -> None:
    text = "\n".join(to_text(f) for f in forms)
    sink = DiagnosticSink("<t>")
    back = read(Source("<t>", text), sink)
    assert sink.items == []
    assert [strip_spans(f) for f in back] == [strip_spans(f) for f in forms]


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("()'\";#|` ,?:ab1.-\n\t")) | st.characters(), max_size=80))
def test_checker_never_crashes_on_arbitrary_text(text) -> None:
    result = check_text(text)
    for d in result.diagnostics:
        assert d.code[0] in "EW" and d.message
        if d.span is not None:
            assert 0 <= d.span.start <= d.span.end <= len(text)
