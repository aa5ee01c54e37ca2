"""Several files as one program (`load_program`, `--with`): one program, each diagnostic in its own file."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from icarus.lang.loader import check_file, load_program
from icarus.lang.printer import format_program
from icarus.lang.ir import Program
from icarus.lang.render import render_text

ROOT = Path(__file__).resolve().parents[2]

CONCEPTS = """; concepts only
(create-concepts
  ((on ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))
   :tests ((= ?x1 ?x2) (= ?y1 (+ ?y2 ?h))))
  ((holding ?x) :percepts ((hand ?_hand status ?x) (block ?x)))
  ((hand-empty) :percepts ((hand ?_hand status empty))))
"""

SKILLS = """(create-skills
  ((hand-empty) :percepts ((block ?x)) :start ((holding ?x)) :actions ((*putdown ?x))))
(create-goals (hand-empty))
"""


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_skills_of_one_file_use_the_concepts_of_another(tmp_path) -> None:
    concepts, skills = write(tmp_path, "concepts.icr", CONCEPTS), write(tmp_path, "skills.icr", SKILLS)
    assert not check_file(skills).ok               # alone: `hand-empty` and `holding` are undefined
    for paths in ([skills, concepts], [concepts, skills]):
        result = load_program(paths)
        assert result.ok and [(d.code, d.path) for d in result.diagnostics] == [("W0401", concepts)]  # `on`
        assert result.program.path == paths[0] and [s.name for s in result.sources] == paths
        assert [c.name for c in result.program.concepts] == ["on", "holding", "hand-empty"]
        # every node knows its file
        assert result.program.skills[0].span.file == skills and result.program.concepts[0].span.file == concepts


def test_a_diagnostic_is_located_in_its_own_file_with_its_own_line(tmp_path) -> None:
    concepts = write(tmp_path, "concepts.icr", CONCEPTS)
    skills = write(tmp_path, "skills.icr", SKILLS + "(create-goals (on a b c))\n")
    result = load_program([concepts, skills])
    [error] = result.errors
    assert (error.code, error.path, error.span.line, error.span.col) == ("E0302", skills, 4, 15)
    # the note points into the other file; the quoted line is the skills file's line 4
    assert error.notes == (f"`(on ?x ?y)` is defined at line 3 of {concepts}",)
    text = render_text(error, result.source_named(error.path))
    assert f"{skills}:4:15: error[E0302]" in text and "4 | (create-goals (on a b c))" in text


def test_a_name_defined_in_two_files_follows_the_rule_of_one_file(tmp_path) -> None:
    # two clauses of one concept are alternatives; with another arity the second is E0303, as within one file
    more = write(tmp_path, "more.icr", "(create-concepts ((holding ?x) :percepts ((gripper ?x)))"
                                       " ((on ?x) :percepts ((block ?x))))")
    concepts = write(tmp_path, "concepts.icr", CONCEPTS)
    result = load_program([concepts, more])
    assert [c.name for c in result.program.concepts].count("holding") == 2
    [error] = result.errors
    assert (error.code, error.path, error.span.line) == ("E0303", more, 1)
    assert error.notes == (f"the first clause is at line 3 of {concepts}: `(on ?x ?y)`",)
    # the same text in one file gives the same diagnostic, located in that file
    one = write(tmp_path, "one.icr", CONCEPTS + Path(more).read_text())
    assert [d.code for d in check_file(one).errors] == ["E0303"]


def test_options_of_a_later_file_set_only_the_fields_they_give(tmp_path) -> None:
    a = write(tmp_path, "a.icr", "(options :tolerance 10 :threshold 0.5)" + CONCEPTS)
    b = write(tmp_path, "b.icr", "(options :threshold 0.25)" + SKILLS)
    options = load_program([a, b]).program.options
    assert (options.tolerance, options.threshold) == (10, 0.25)


def test_a_file_named_twice_is_read_once(tmp_path) -> None:
    concepts, skills = write(tmp_path, "concepts.icr", CONCEPTS), write(tmp_path, "skills.icr", SKILLS)
    twice = load_program([skills, concepts, str(tmp_path / "." / "concepts.icr")])
    assert len(twice.program.concepts) == 3 and len(twice.sources) == 2


def test_an_unreadable_file_leaves_no_program_and_the_others_syntax_is_still_reported(tmp_path) -> None:
    broken = write(tmp_path, "broken.icr", "(create-concepts ((a) :percepts ((b)))")
    result = load_program([broken, str(tmp_path / "missing.icr")])
    assert result.program is None
    assert [(d.code, Path(d.path).name) for d in result.diagnostics] == [("E0001", "missing.icr"),
                                                                         ("E0101", "broken.icr")]
    assert result.source.name == broken


def test_diagnostics_come_file_by_file_in_the_order_given(tmp_path) -> None:
    a = write(tmp_path, "z.icr", SKILLS + "(create-goals (nothing-a))")
    b = write(tmp_path, "a.icr", CONCEPTS + "(create-goals (nothing-b))")
    result = load_program([a, b])
    assert [Path(d.path).name for d in result.errors] == ["z.icr", "a.icr"]


@pytest.mark.parametrize("name", ["programs/blocks.icr", "programs/classic/operators/tower-of-hanoi.icr",
                                  "programs/driving.icr"])
def test_a_shipped_program_split_into_files_is_the_same_program(tmp_path, name) -> None:
    # our own split files, printed from the program: options and concepts, skills, goals and the rest
    whole = check_file(ROOT / name).program
    parts = [replace(Program(), options=whole.options, concepts=whole.concepts), Program(skills=whole.skills),
             Program(goals=whole.goals, problems=whole.problems, constraints=whole.constraints)]
    paths = [write(tmp_path, f"part{i}.icr", format_program(p)) for i, p in enumerate(parts) if format_program(p) != "\n"]
    result = load_program(paths)
    assert result.ok == check_file(ROOT / name).ok and result.program is not None
    assert replace(result.program, path=whole.path) == whole
