"""`icarus check` and `icarus explain` through the real entry point: exit codes, streams, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

CASES = Path(__file__).parents[1] / "lang" / "cases"
CLEAN = """(create-concepts ((clear ?b) :percepts ((block ?b))))
(create-skills ((clear ?b) :percepts ((block ?b)) :actions ((*unstack ?b))))
(create-goals (clear a))
"""
WARNS = "(create-concepts ((clear ?b) :percepts ((block ?b)))) (goals ((clear a) :priority 0))\n"


def run(*args: str, stdin: bytes | None = None) -> subprocess.CompletedProcess:
    """Run `python -m icarus.cli`-equivalent main() in a subprocess, as a user would."""
    code = "import sys; from icarus.cli import main; main(sys.argv[1:])"
    return subprocess.run([sys.executable, "-c", code, *args], input=stdin, capture_output=True, timeout=60)


@pytest.fixture
def files(tmp_path: Path) -> dict[str, Path]:
    paths = {"clean": tmp_path / "clean.icr", "warns": tmp_path / "warns.icr"}
    paths["clean"].write_text(CLEAN, encoding="utf-8")
    paths["warns"].write_text(WARNS, encoding="utf-8")
    return paths


def assert_no_traceback(proc: subprocess.CompletedProcess) -> None:
    assert b"Traceback" not in proc.stdout + proc.stderr


def test_clean_program_exits_0(files) -> None:
    proc = run("check", str(files["clean"]))
    assert proc.returncode == 0
    assert proc.stdout.decode().strip() == "no problems found in 1 file"
    assert proc.stderr == b""


def test_warnings_exit_0_unless_strict(files) -> None:
    assert run("check", str(files["warns"])).returncode == 0
    strict = run("check", "--strict", str(files["warns"]))
    assert strict.returncode == 1
    assert b"warning[W0404]" in strict.stdout


def test_errors_exit_1_on_stdout_only() -> None:
    proc = run("check", str(CASES / "E0301_undefined_concept.icr"))
    assert proc.returncode == 1
    assert proc.stderr == b""
    out = proc.stdout.decode()
    assert "E0301_undefined_concept.icr:2:61: error[E0301]: undefined concept `touching` in a relation" in out
    assert out.rstrip().endswith("found 7 errors, 3 warnings in 1 file")
    assert_no_traceback(proc)


def test_several_files_summarised_together(files) -> None:
    proc = run("check", "--format", "concise", str(files["clean"]), str(CASES / "E0303_clause_arities.icr"))
    assert proc.returncode == 1
    lines = proc.stdout.decode().splitlines()
    assert len(lines) == 2 and "error[E0303]" in lines[0]
    assert lines[1] == "found 1 error in 2 files"


def test_json_is_pure_and_versioned(files) -> None:
    proc = run("check", "--format", "json", str(files["warns"]), str(CASES / "E0302_arity_mismatch.icr"))
    assert proc.returncode == 1
    document = json.loads(proc.stdout)
    assert document["version"] == 1
    assert document["summary"] == {"errors": 3, "warnings": 1, "files": 2, "ok": False}
    assert {d["code"] for d in document["diagnostics"]} == {"E0302", "W0404"}


def test_missing_file_is_diagnostic_e0001_and_exit_2(files) -> None:
    proc = run("check", str(files["clean"]), "no/such/file.icr")
    assert proc.returncode == 2
    out = proc.stdout.decode()
    assert "no/such/file.icr: error[E0001]: cannot read the file: no such file" in out
    assert out.rstrip().endswith("found 1 error in 2 files")
    assert proc.stderr == b""
    assert_no_traceback(proc)
    document = json.loads(run("check", "--format", "json", "no/such/file.icr").stdout)
    assert [d["code"] for d in document["diagnostics"]] == ["E0001"]
    assert document["summary"] == {"errors": 1, "warnings": 0, "files": 1, "ok": False}


def test_usage_errors_exit_2() -> None:
    for args in (("check",), ("check", "--format", "xml", "x.icr"), ("check", "--env", "moon", "x.icr")):
        proc = run(*args)
        assert proc.returncode == 2, args
        assert proc.stdout == b""
        assert_no_traceback(proc)


def test_not_utf8_and_empty_get_clear_messages() -> None:
    proc = run("check", str(CASES / "E0002_not_utf8.icr"), str(CASES / "E0004_empty_program.icr"))
    assert proc.returncode == 1
    out = proc.stdout.decode()
    assert "error[E0002]: the file is not UTF-8 text" in out and "error[E0004]" in out
    assert_no_traceback(proc)


def test_stdin_dash() -> None:
    proc = run("check", "-", stdin=b"(create-concepts ((a ?x) :percepts ((b ?x)) :relations ((c ?x)))))\n")
    assert proc.returncode == 1
    assert b"<stdin>:1:66: error[E0102]" in proc.stdout


def test_stdin_dash_uses_no_deprecated_click_api_and_reports_a_closed_stdin() -> None:
    # click 8.2 deprecated get_binary_stream ("will be removed in Click 9.0"): with deprecation
    # warnings as errors, reading `-` must still work, in a real process whose stdin is a pipe
    code = "import sys; from icarus.cli import main; main(sys.argv[1:])"
    proc = subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c", code, "check", "-"],
                          input=CLEAN.encode(), capture_output=True, timeout=60)
    assert proc.returncode == 0 and b"no problems found in 1 file" in proc.stdout, proc.stderr
    assert b"Warning" not in proc.stderr
    # `<&-`: Python starts with sys.stdin None; that is E0001, exit 2, no traceback
    proc = subprocess.run(["sh", "-c", f'"{sys.executable}" -c "{code}" check - <&-'], capture_output=True, timeout=60)
    assert proc.returncode == 2 and b"<stdin>: error[E0001]: cannot read standard input: it is closed" in proc.stdout
    assert_no_traceback(proc)


def test_env_flag_checks_the_city_vocabulary(tmp_path) -> None:
    program = tmp_path / "drive.icr"
    program.write_text("(create-concepts ((fast ?s) :percepts ((self ?s sped ?v)) :tests ((> ?v 20))))\n", encoding="utf-8")
    assert run("check", str(program)).returncode == 0
    proc = run("check", "--env", "city", str(program))
    assert proc.returncode == 1 and b"error[E0311]" in proc.stdout
    assert b"an attribute with a similar name exists: `speed`" in proc.stdout


def test_options_environment_selects_the_vocabulary(tmp_path) -> None:
    program = tmp_path / "drive.icr"
    program.write_text("(options :environment city)\n(create-concepts ((near ?c) :percepts ((cars ?c))))\n", encoding="utf-8")
    proc = run("check", str(program))
    assert proc.returncode == 1 and b"error[E0310]" in proc.stdout


def test_explain_prints_the_page() -> None:
    proc = run("explain", "e0301")
    assert proc.returncode == 0
    page = proc.stdout.decode()
    assert page.startswith("# E0301") and "## Fix" in page


def test_explain_unknown_code_exits_2() -> None:
    proc = run("explain", "E9999")
    assert proc.returncode == 2 and b"unknown code" in proc.stderr and proc.stdout == b""
