"""The IR -> `.icr` printer: reading what it prints gives the same IR, and printing is idempotent."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from icarus.lang.ir import Action, Call, ConceptClause, Const, GoalDef, Literal, Negation, PerceptPattern, SkillClause, Var
from icarus.lang.loader import check_file, check_text, parse_source
from icarus.lang.printer import format_concept, format_goal, format_program, format_skill, format_skills
from icarus.lang.source import Source

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "programs").rglob("*.icr"))


def reparse(text: str, name: str):
    program, diagnostics = parse_source(Source(name, text))
    assert [d for d in diagnostics if d.is_error] == [], text
    return program


def test_every_shipped_program_is_found() -> None:
    assert len(SHIPPED) >= 10 and ROOT / "programs" / "blocks.icr" in SHIPPED


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_program_round_trips(path: Path) -> None:
    program = check_file(path).program
    text = format_program(program)
    back = reparse(text, str(path))
    # IR nodes compare without their spans: the same clauses, goals, problems, constraints, options
    assert back == program
    assert format_program(back) == text
    # the printed program is itself a clean program as far as the shipped one was
    assert check_text(text, str(path)).ok == check_file(path).ok


def test_a_skill_clause_is_printed_one_field_a_line_with_its_comment() -> None:
    clause = check_text("(create-skills ((on ?x ?y) :actions ((*stack ?x ?y)) :percepts ((block ?x) (block ?y))"
                        " :start ((holding ?x) (clear ?y))))").program.skills[0]
    # written by hand: fields in the documented order, whatever order the source used
    assert format_skill(clause, "learned from problem 1\nat cycle 7") == (
        "; learned from problem 1\n"
        "; at cycle 7\n"
        "((on ?x ?y)\n"
        " :percepts ((block ?x) (block ?y))\n"
        " :start ((holding ?x) (clear ?y))\n"
        " :actions ((*stack ?x ?y)))")


def test_short_clauses_stay_on_one_line_and_waiting_keeps_its_empty_actions() -> None:
    program = check_text("(create-concepts ((hand-empty) :percepts ((hand ?_h status empty))))"
                         "(create-skills ((stopped ?s) :actions ()) ((go ?s) :subgoals nil))").program
    assert format_concept(program.concepts[0]) == "((hand-empty) :percepts ((hand ?_h status empty)))"
    assert format_skill(program.skills[0]) == "((stopped ?s) :actions ())"
    assert format_skill(program.skills[1]) == "((go ?s) :subgoals ())"


def test_long_lists_continue_under_their_first_item() -> None:
    subgoals = tuple(Literal(f"reached-checkpoint-number-{i}", (Var("?x"),)) for i in range(4))
    text = format_skill(SkillClause(head=Literal("done", (Var("?x"),)), subgoals=subgoals))
    lines = text.split("\n")
    assert lines[1] == " :subgoals ((reached-checkpoint-number-0 ?x) (reached-checkpoint-number-1 ?x)"
    # the continuation starts under the first `(reached...`, column 12 (after ` :subgoals (`)
    assert lines[2] == " " * 12 + "(reached-checkpoint-number-2 ?x) (reached-checkpoint-number-3 ?x)))"
    assert all(len(line) <= 100 for line in lines)


def test_goals_classic_and_nominated() -> None:
    program = check_text("(create-concepts ((a ?x) :percepts ((b ?x))))"
                         "(create-goals (a x) ((a ?y) :nominate ((a ?y)) :priority 2.5) ((not (a z))))").program
    assert [format_goal(g) for g in program.goals] == ["(a x)", "((a ?y) :nominate ((a ?y)) :priority 2.5)",
                                                       "((not (a z)))"]
    # `((not (a z)))` is a goal clause with no fields, `(a x)` a classic literal: both kinds come back
    assert [g.classic for g in reparse(format_program(program), "<p>").goals] == [True, False, False]


def test_a_symbol_that_would_not_read_back_is_printed_as_a_string() -> None:
    # a percept value such as "Room A" (a space, capitals) or "12" (reads as a number) or "nil"
    for value in ("Room A", "12", "nil", "?x", ":key", "a(b"):
        clause = SkillClause(head=Literal("at", (Const(value),)), actions=(Action("*go", (Const(value),)),))
        text = format_skill(clause)
        back = reparse(f"(create-skills {text})", "<s>").skills[0]
        assert back.head.args[0].value == value and back.head.args[0].is_string
        assert back.actions[0].args[0].value == value


def test_a_number_with_no_spelling_is_refused() -> None:
    clause = SkillClause(head=Literal("at", (Const(float("inf")),)), actions=())
    with pytest.raises(ValueError, match="no spelling"):
        format_skill(clause)


def test_format_skills_writes_a_create_skills_form_with_comments() -> None:
    a = SkillClause(head=Literal("p", ()), actions=(Action("*x", ()),), primitive=True)  # as lowering builds it
    b = SkillClause(head=Negation(Literal("q", (Var("?y"),))), percepts=(PerceptPattern("thing", Var("?y"), ()),),
                    subgoals=(Literal("p", ()),))
    text = format_skills([a, b], ["first", None])
    assert text == ("(create-skills\n"
                    "  ; first\n"
                    "  ((p) :actions ((*x)))\n"
                    "  ((not (q ?y))\n"
                    "   :percepts ((thing ?y))\n"
                    "   :subgoals ((p))))")
    assert reparse(text, "<s>").skills == (a, b)


def test_options_problems_and_constraints_round_trip() -> None:
    text = ("(options :tolerance 10 :combiner min :threshold 0.25 :environment city :max-path-depth 50"
            " :max-search-nodes 500 :max-cycle-seconds 2.5)"
            "(create-concepts ((on ?x ?y) :percepts ((block ?x) (block ?y))) ((e ?s) :percepts ((self ?s level ?l))"
            " :tests ((= ?l 10)) :pivot (?l) :tolerance 3 :threshold 0.5))"
            "(create-problems ((on a b) (not (on ?any a))))"
            "(create-constraints ((c1) :type bindings-constraint :goal-conditions ((on ?x ?y))"
            " :belief-conditions ((on ?y ?x))) ((c2) :type goal-constraint :goal-conditions () :delete ((on a b))))")
    program = check_text(text).program
    printed = format_program(program)
    assert printed.startswith("(options :tolerance 10 :combiner min :threshold 0.25 :environment city "
                              ":max-path-depth 50 :max-cycle-seconds 2.5 :max-search-nodes 500)\n")
    assert reparse(printed, "<string>") == program
    assert format_program(reparse(printed, "<string>")) == printed


# ------------------------------------------------------------------ random clauses (what learning builds)

names = st.from_regex(r"[a-z][a-z0-9-]{0,6}", fullmatch=True).filter(lambda s: s not in ("nil", "t", "not"))
variables = st.from_regex(r"\?[a-z][a-z0-9_-]{0,5}", fullmatch=True).map(Var)
consts = st.one_of(
    names.map(Const),
    st.integers(-10**6, 10**6).map(Const),
    st.floats(allow_nan=False, allow_infinity=False).map(Const),
    st.text(st.characters(blacklist_categories=("Cs",)), max_size=8).map(lambda s: Const(s, True)),
    st.sampled_from([None, True]).map(Const),
)
terms = st.one_of(variables, consts)
literals = st.builds(lambda p, a: Literal(p, tuple(a)), names, st.lists(terms, max_size=3))
conditions = st.one_of(literals, literals.map(Negation))
exprs = st.recursive(terms, lambda inner: st.builds(lambda f, a: Call(f, tuple(a)), st.sampled_from(["+", "<", "max"]),
                                                    st.lists(inner, max_size=3)), max_leaves=6)
# a pattern without a name has no attributes either (`(self)`): nothing else can be written
patterns = st.one_of(names.map(lambda t: PerceptPattern(t, None, ())),
                     st.builds(lambda t, n, a: PerceptPattern(t, n, tuple(a)), names, terms,
                               st.lists(st.tuples(names, terms), max_size=3)))
actions = st.builds(lambda n, a: Action("*" + n, tuple(a)), names, st.lists(exprs, max_size=3))
small = lambda s: st.lists(s, max_size=4).map(tuple)
skills = st.one_of(
    st.builds(lambda h, p, s, r, t, g, e: SkillClause(head=h, percepts=p, start=s, requires=r, tests=t, subgoals=g,
                                                      effects=e),
              conditions, small(patterns), small(conditions), small(conditions), small(exprs), small(conditions),
              small(conditions)),
    st.builds(lambda h, p, s, a: SkillClause(head=h, percepts=p, start=s, actions=a, primitive=True),
              conditions, small(patterns), small(conditions), small(actions)),
)


@settings(max_examples=200, deadline=None)
@given(st.lists(skills, min_size=1, max_size=3), st.lists(st.one_of(st.none(), st.text(max_size=30)), max_size=3))
def test_random_skill_clauses_round_trip(clauses, comments) -> None:
    text = format_skills(clauses, comments)
    back = reparse(text, "<s>").skills
    assert back == tuple(clauses)
    assert format_skills(back, comments) == text


@settings(max_examples=100, deadline=None)
@given(literals, small(patterns), small(conditions), small(exprs))
def test_random_concept_clauses_round_trip(head, percepts, relations, tests) -> None:
    clause = ConceptClause(head=head, percepts=percepts, relations=relations, tests=tests)
    back = reparse(f"(create-concepts {format_concept(clause)})", "<c>").concepts
    assert back == (clause,)


def test_goal_defaults_are_not_printed() -> None:
    goal = GoalDef(head=Literal("cruising", (Const("me"),)))
    assert format_goal(goal) == "((cruising me))"
