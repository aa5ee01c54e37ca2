"""bind_terms: the one matcher of IR terms against values (queries, explanations, skill heads)."""

from icarus.lang.ir import Const, Var
from icarus.runtime.values import ANY, bind_terms


def test_variables_bind_and_repeat_consistently() -> None:
    assert bind_terms((Var("?x"), Var("?y")), ("a", "b")) == {"?x": "a", "?y": "b"}
    assert bind_terms((Var("?x"), Var("?x")), ("a", "a")) == {"?x": "a"}
    assert bind_terms((Var("?x"), Var("?x")), ("a", "b")) is None


def test_constants_must_equal_and_any_matches_without_binding() -> None:
    assert bind_terms((Const("me"), Var("?c")), ("me", "c1")) == {"?c": "c1"}
    assert bind_terms((Const("me"), Var("?c")), ("you", "c1")) is None
    assert bind_terms((Const("me"), Var("?c")), (ANY, ANY)) == {}
    assert bind_terms((Var("?x"),), ("a", "b")) is None  # arity differs
