"""`icarus check` for CI and projects: --format github/sarif, directories, --ignore, [tool.icarus],
colour (--color, NO_COLOR), and `icarus explain --list`."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from icarus.lang.codes import CODES

CASES = Path(__file__).parents[1] / "lang" / "cases"
REPO = Path(__file__).resolve().parents[2]
# a program with one warning: W0403, the singleton variable ?y (column 18 of line 1, counted by hand)
SINGLETON = "(create-concepts ((on ?x) :percepts ((block ?x on ?y))))\n(create-goals (on a))\n"


def icarus(*args: str, cwd: Path | None = None, env: dict | None = None) -> subprocess.CompletedProcess:
    environment = {k: v for k, v in os.environ.items() if k != "NO_COLOR"} | (env or {})
    return subprocess.run([sys.executable, "-m", "icarus", *args], cwd=cwd, env=environment, capture_output=True,
                          text=True, timeout=120)


def test_github_annotations_carry_file_line_column_and_code() -> None:
    proc = icarus("check", "--format", "github", str(CASES / "E0302_arity_mismatch.icr"))
    assert proc.returncode == 1
    lines = proc.stdout.splitlines()
    # positions as in the case file's own `;! E0302 3:55` expectation; the end column is past `(on ?x)`
    assert lines[0].startswith(f"::error file={CASES / 'E0302_arity_mismatch.icr'},line=3,col=55,endLine=3,endColumn=62,"
                               "title=E0302%3A ")
    assert lines[0].endswith("::concept `on` takes 2 arguments, but is given 1")
    assert lines[-1] == "found 3 errors in 1 file"


def test_sarif_is_a_2_1_0_log_with_rules_and_regions() -> None:
    proc = icarus("check", "--format", "sarif", str(CASES / "E0302_arity_mismatch.icr"), str(CASES / "W0403_singleton_variable.icr"))
    assert proc.returncode == 1
    log = json.loads(proc.stdout)
    assert log["version"] == "2.1.0" and len(log["runs"]) == 1
    run = log["runs"][0]
    rules = [r["id"] for r in run["tool"]["driver"]["rules"]]
    assert rules == sorted({"E0302", "W0403"})
    first = run["results"][0]
    assert first["ruleId"] == "E0302" and rules[first["ruleIndex"]] == "E0302" and first["level"] == "error"
    assert first["locations"][0]["physicalLocation"]["region"] == {"startLine": 3, "startColumn": 55, "endLine": 3,
                                                                   "endColumn": 62}
    assert {r["level"] for r in run["results"]} == {"error", "warning"}
    assert run["invocations"][0]["exitCode"] == 1


def test_a_directory_is_checked_recursively(tmp_path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / ".hidden").mkdir()
    (tmp_path / "a.icr").write_text(SINGLETON)
    (tmp_path / "sub" / "b.icr").write_text(SINGLETON)
    (tmp_path / "sub" / "notes.txt").write_text("not a program")
    (tmp_path / ".hidden" / "c.icr").write_text("(((")
    proc = icarus("check", "--format", "json", str(tmp_path))
    document = json.loads(proc.stdout)
    assert document["files"] == [str(tmp_path / "a.icr"), str(tmp_path / "sub" / "b.icr")]
    assert proc.returncode == 0 and [d["code"] for d in document["diagnostics"]] == ["W0403", "W0403"]
    empty = tmp_path / "empty"
    empty.mkdir()
    none = icarus("check", str(empty))
    assert none.returncode == 2 and "error[E0001]" in none.stdout


def test_ignore_hides_warnings_but_not_errors(tmp_path) -> None:
    program = tmp_path / "p.icr"
    program.write_text(SINGLETON)
    assert icarus("check", "--strict", str(program)).returncode == 1
    quiet = icarus("check", "--strict", "--ignore", "w0403", str(program))
    assert quiet.returncode == 0 and quiet.stdout.strip() == "no problems found in 1 file"
    refused = icarus("check", "--ignore", "E0301", str(program))
    assert refused.returncode == 2 and "errors cannot be ignored" in refused.stderr
    unknown = icarus("check", "--ignore", "W0043", str(program))
    assert unknown.returncode == 2 and "unknown code `W0043`" in unknown.stderr


def test_settings_come_from_the_nearest_pyproject(tmp_path) -> None:
    (tmp_path / "pyproject.toml").write_text('[tool.icarus]\nstrict = true\nignore = ["W0401"]\nformat = "concise"\n')
    (tmp_path / "programs").mkdir()
    program = tmp_path / "programs" / "p.icr"
    program.write_text(SINGLETON)
    proc = icarus("check", "p.icr", cwd=tmp_path / "programs")           # found one directory up
    assert proc.returncode == 1                                          # strict: the warning fails
    assert proc.stdout.splitlines()[0].startswith("p.icr:1:") and "warning[W0403]" in proc.stdout
    assert "|" not in proc.stdout                                         # concise: no source lines
    overridden = icarus("check", "--format", "json", "p.icr", cwd=tmp_path / "programs")
    assert json.loads(overridden.stdout)["summary"]["warnings"] == 1
    (tmp_path / "pyproject.toml").write_text('[tool.icarus]\nstrickt = true\n')
    bad = icarus("check", "p.icr", cwd=tmp_path / "programs")
    assert bad.returncode == 2 and "unknown key `strickt`" in bad.stderr and "`strict`" in bad.stderr


def test_colour_follows_color_and_no_color(tmp_path) -> None:
    case = str(CASES / "E0301_undefined_concept.icr")
    plain = icarus("check", case)
    always = icarus("check", "--color", "always", case)
    assert "\x1b[" not in plain.stdout and "\x1b[31m" in always.stdout       # red for errors
    # stripping the escapes gives back the plain text exactly
    import re
    assert re.sub(r"\x1b\[[0-9;]*m", "", always.stdout) == plain.stdout
    assert "\x1b[" not in icarus("--color", "never", "check", case).stdout
    assert "\x1b[" not in icarus("check", "--color", "auto", case, env={"NO_COLOR": "1"}).stdout
    ran = icarus("run", "driving", "--cycles", "3", "--color", "always")
    assert "\x1b[1mcycle 1" in ran.stdout and "\x1b[32m+ nominated" in ran.stdout


def test_explain_lists_every_code() -> None:
    proc = icarus("explain", "--list")
    assert proc.returncode == 0
    listed = [line.split()[0] for line in proc.stdout.splitlines()]
    assert listed == sorted(CODES)
    assert icarus("explain").returncode == 2
