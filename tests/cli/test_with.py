"""`--with FILE.icr` on run, check and repl: program files loaded beside PROGRAM as one program."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli
from icarus.lang.ir import Program
from icarus.lang.loader import check_file
from icarus.lang.printer import format_program

ROOT = Path(__file__).resolve().parents[2]
OPS = ROOT / "tests" / "solver" / "programs" / "blocksworld-ops.icr"


def invoke(*args, input=None):
    result = CliRunner().invoke(cli, [str(a) for a in args], input=input, catch_exceptions=False)
    assert "Traceback" not in result.output
    return result


def split(tmp_path: Path, path: Path) -> tuple[Path, Path]:
    """Our own split of a program: its concepts in one file, everything else in another."""
    whole = check_file(path).program
    concepts, rest = tmp_path / "concepts.icr", tmp_path / "skills.icr"
    concepts.write_text(format_program(Program(concepts=whole.concepts)), encoding="utf-8")
    rest.write_text(format_program(Program(skills=whole.skills, goals=whole.goals, problems=whole.problems)),
                    encoding="utf-8")
    return concepts, rest


def test_check_accepts_skills_that_use_another_files_concepts(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    alone = invoke("check", skills, "--format", "concise")
    assert alone.exit_code == 1 and "error[E0301]: undefined concept `on`" in alone.stdout
    for args in ((skills, "--with", concepts), (concepts, "--with", skills)):
        result = invoke("check", *args)
        assert result.exit_code == 0, result.stdout
        assert result.stdout.strip().endswith("in 2 files")


def test_check_reports_a_with_files_problem_once_in_that_file(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    bad = tmp_path / "bad.icr"
    bad.write_text("(create-concepts\n  ((lonely ?x) :percepts ((block ?x)) :relations ((nowhere ?x))))\n")
    other = tmp_path / "other.icr"
    other.write_text(skills.read_text())
    result = invoke("check", skills, other, "--with", concepts, "--with", bad, "--format", "json")
    document = json.loads(result.stdout)
    errors = [d for d in document["diagnostics"] if d["severity"] == "error"]
    # bad.icr's undefined concept is found in both programs, and reported once, where it is
    assert [(d["code"], Path(d["path"]).name, d["span"]["line"]) for d in errors] == [("E0301", "bad.icr", 2)]
    assert sorted(Path(p).name for p in document["files"]) == ["bad.icr", "concepts.icr", "other.icr", "skills.icr"]
    text = invoke("check", skills, "--with", concepts, "--with", bad).stdout
    assert f"{bad}:2:51: error[E0301]" in text and "2 |   ((lonely ?x) :percepts" in text


def test_check_standard_input_with_a_file(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    result = invoke("check", "-", "--with", concepts, input=skills.read_text())
    assert result.exit_code == 0, result.stdout


def test_run_with_split_files_is_the_run_of_the_whole_program(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    args = ("--world", "blocksworld:task=1", "--format", "json")
    whole = invoke("run", OPS, *args)
    parts = invoke("run", concepts, "--with", skills, *args)
    assert whole.exit_code == parts.exit_code == 0
    assert json.loads(parts.stdout) == json.loads(whole.stdout)
    assert json.loads(whole.stdout)["solved"] is True        # the Sussman anomaly (tests/cli/test_run_solving.py)


def test_run_names_the_with_files_in_the_trace_header(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    trace = tmp_path / "t.jsonl"
    invoke("run", concepts, "--with", skills, "--world", "blocksworld:task=1", "-q", "--trace-json", trace)
    header = json.loads(trace.read_text().splitlines()[0])
    assert header["program"] == str(concepts) and header["with"] == [str(skills)]


def test_run_reports_errors_and_missing_with_files(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    missing = invoke("run", concepts, "--with", tmp_path / "nope.icr", "--world", "blocksworld:task=1")
    assert missing.exit_code == 2 and f"icarus run: {tmp_path / 'nope.icr'}: cannot read the file: no such file" \
        in missing.stderr
    bad = tmp_path / "bad.icr"
    bad.write_text("(create-goals (nowhere a))\n")
    result = invoke("run", concepts, "--with", skills, "--with", bad, "--world", "blocksworld:task=1")
    assert result.exit_code == 1
    assert f"{bad}:1:15: error[E0301]: undefined concept `nowhere` in a goal" in result.stderr
    assert "1 | (create-goals (nowhere a))" in result.stderr


def test_repl_with_a_file(tmp_path) -> None:
    concepts, skills = split(tmp_path, OPS)
    result = invoke("repl", concepts, "--with", skills, "--world", "blocksworld:task=1", input=":step\n(on ?x ?y)\n")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].startswith(f"loaded {concepts} with {skills}: 7 concepts, ")
    assert lines[-1] == "?x = c, ?y = a  degree 1.0"   # task 1: c on a (the Sussman anomaly)
    gone = invoke("repl", concepts, "--with", tmp_path / "nope.icr")
    assert gone.exit_code == 2 and "cannot read" in gone.stderr


def test_the_api_and_run_time_locations_name_the_file_of_the_clause(tmp_path) -> None:
    import icarus
    from icarus.runtime.errors import location

    concepts, skills = split(tmp_path, OPS)
    program = icarus.load(concepts, with_files=[skills])
    assert program.path == str(concepts) and len(program.skills) == len(check_file(OPS).program.skills)
    # a runtime error about a skill clause names the file and line the clause is at
    assert location(program.path, program.skills[0].span) == f"{skills}:2:3"
    assert location(program.path, program.concepts[0].span) == f"{concepts}:2:3"


COUNTER = ROOT / "tests" / "cli" / "userenv" / "counter_world.py"
SPLIT_PATHS = {   # dialect: (main program, the --with file), each clause on a line we count by hand
    "teleoreactive": ("; Counts to the limit through a skill that another file gives.\n"
                      "(concepts\n"
                      "  ((done ?c) :percepts ((counter ?c value ?v limit ?l)) :tests ((>= ?v ?l)))\n"
                      "  ((counted ?c) :percepts ((counter ?c value ?v limit ?l)) :tests ((>= ?v ?l))))\n"
                      "(skills\n"
                      "  ((done ?c) :percepts ((counter ?c)) :subgoals ((counted ?c))))\n"      # line 6
                      "(goals (done ?c))\n",
                      "; The primitive skill the main program's calls.\n"
                      "\n"
                      "(skills\n"
                      "  ((counted ?c) :percepts ((counter ?c)) :actions ((*inc))))\n"),          # line 4
    "operator": ("; Counts to the limit with operators, one from another file.\n"
                 "(create-concepts\n"
                 "  ((done ?c) :percepts ((counter ?c value ?v limit ?l)) :tests ((>= ?v ?l))))\n"
                 "(create-skills\n"
                 "  ((done ?c) :percepts ((counter ?c)) :effects ((done ?c)) :subskills ((bump ?c))))\n"  # line 5
                 "(create-goals (done ?c))\n",
                 "; The primitive operator.\n"
                 "\n"
                 "(create-skills\n"
                 "  ((bump ?c) :percepts ((counter ?c)) :action (*inc)))\n"),                # line 4
}


def test_a_paths_clauses_from_a_with_file_name_that_file(tmp_path) -> None:
    for dialect, (main_text, more_text) in SPLIT_PATHS.items():
        main, more = tmp_path / f"{dialect}-main.icr", tmp_path / f"{dialect}-more.icr"
        main.write_text(main_text, encoding="utf-8")
        more.write_text(more_text, encoding="utf-8")
        env = ("--env", f"{COUNTER}:make:limit=2")
        trace = tmp_path / f"{dialect}.jsonl"
        ran = invoke("run", main, "--with", more, *env, "--cycles", "5", "-q", "--trace-json", trace)
        assert ran.exit_code == 0, ran.output
        cycle = next(json.loads(x) for x in trace.read_text().splitlines() if '"paths"' in x)
        (path,) = cycle["paths"]
        top = 6 if dialect == "teleoreactive" else 5
        # the top clause is the main program's (None: no file named), the one below it the --with file's line 4
        assert (path["clauses"], path["lines"], path["files"]) == ([0, 1], [top, 4], [None, str(more)])
        verbose = invoke("run", main, "--with", more, *env, "--cycles", "1", "-vv")
        assert f"(line {top}) > " in verbose.stdout and f"({more} line 4)" in verbose.stdout
        session = invoke("repl", main, "--with", more, *env, input=":step\n:path\n")
        upper, lower = path["skills"]
        assert f"-> {upper}  ({main}:{top})" in session.stdout and f"-> {lower}  ({more}:4)" in session.stdout
        # one file: no `files`, the record is what it always was
        whole = tmp_path / f"{dialect}-whole.icr"
        whole.write_text(main_text + more_text, encoding="utf-8")
        trace.unlink()
        invoke("run", whole, *env, "--cycles", "5", "-q", "--trace-json", trace)
        cycle = next(json.loads(x) for x in trace.read_text().splitlines() if '"paths"' in x)
        assert "files" not in cycle["paths"][0] and cycle["paths"][0]["lines"] == [top, len(main_text.splitlines()) + 4]


def test_an_intentions_failure_names_the_with_file_of_the_clause_that_cannot_start(tmp_path) -> None:
    main, more = tmp_path / "main.icr", tmp_path / "more.icr"
    main.write_text(SPLIT_PATHS["operator"][0], encoding="utf-8")
    # bump's condition (done c) is what count-up is for, so it never holds when bump is called
    more.write_text("; A primitive operator that cannot start.\n"
                    "(create-skills\n"
                    "  ((bump ?c) :conditions ((done ?c)) :action (*inc)))\n", encoding="utf-8")   # line 3
    trace = tmp_path / "t.jsonl"
    ran = invoke("run", main, "--with", more, "--env", f"{COUNTER}:make:limit=2", "--cycles", "1", "--no-solve",
                 "-q", "--trace-json", trace)
    assert ran.exit_code == 0, ran.output
    cycle = json.loads(trace.read_text().splitlines()[1])
    (failed,) = [e for e in cycle["intentions"] if e["status"] == "failed"]
    assert failed["reason"] == ("subskill (bump c) of (done c) cannot start: no clause of `bump` can start for "
                                f"(bump c) (line 3 of {more}: its condition (done c) does not hold)")
