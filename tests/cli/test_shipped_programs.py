"""Shipped programs by name: `icarus programs`, and `run`/`check`/`repl` taking a name for a path."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from icarus.shipped import programs_dir, resolve, shipped_programs

REPO = Path(__file__).resolve().parents[2]


def icarus(*args: str, cwd: Path, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "icarus", *args], cwd=cwd, input=stdin, capture_output=True,
                          text=True, timeout=120,
                          env={"NO_COLOR": "1", "PATH": "/usr/bin:/bin", "ICARUS_CACHE_DIR": os.environ["ICARUS_CACHE_DIR"]})


def test_the_checkout_programs_are_the_shipped_ones() -> None:
    assert programs_dir() == REPO / "programs"
    names = {p.name for p in shipped_programs()}
    # one name per .icr file below programs/, its path without the suffix
    assert names >= {p.relative_to(REPO / "programs").with_suffix("").as_posix() for p in REPO.glob("programs/**/*.icr")}
    assert resolve("driving") == REPO / "programs" / "driving.icr"
    assert resolve("examples/blocks.icr") == REPO / "programs" / "examples" / "blocks.icr"
    assert resolve("no-such-program") is None


def test_a_file_in_the_working_directory_wins_over_a_shipped_name(tmp_path) -> None:
    (tmp_path / "driving").write_text("(create-concepts ((x) :percepts ((thing ?t)))) (create-goals (x))\n")
    assert resolve(str(tmp_path / "driving")) == tmp_path / "driving"


def test_icarus_programs_lists_names_and_summaries(tmp_path) -> None:
    proc = icarus("programs", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    by_name = {line.split()[0]: line for line in lines[:-1]}
    # the summary is the first line of the file's opening comment, without "driving.icr -- "
    assert by_name["driving"].split(None, 1)[1] == "a basic ICARUS driving agent for the built-in city simulator."
    assert lines[-1].startswith(f"({len(by_name)} programs in ")
    path = icarus("programs", "driving", cwd=tmp_path)
    assert path.returncode == 0 and path.stdout.strip() == str(REPO / "programs" / "driving.icr")
    wrong = icarus("programs", "drivng", cwd=tmp_path)
    assert wrong.returncode == 2 and "`driving`" in wrong.stderr


def test_run_check_and_repl_take_a_name_from_anywhere(tmp_path) -> None:
    ran = icarus("run", "driving", "--cycles", "5", "-q", cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    assert "cycles             5  (0.5 s simulated)" in ran.stdout
    checked = icarus("check", "blocks", "subtraction.icr", cwd=tmp_path)
    assert checked.returncode == 0 and checked.stdout.strip().endswith("in 2 files"), checked.stdout
    repl = icarus("repl", "blocks", "--world", "blocks", cwd=tmp_path, stdin=":quit\n")
    assert repl.returncode == 0 and "loaded" in repl.stdout, repl.stdout + repl.stderr


def test_an_unknown_name_says_what_is_shipped(tmp_path) -> None:
    proc = icarus("run", "drivin", cwd=tmp_path)
    assert proc.returncode == 2
    assert "no such file (nor a shipped program: " in proc.stderr and "driving" in proc.stderr
