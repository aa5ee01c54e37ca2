"""`icarus run` under hostile conditions (issue 13, section 3): Ctrl-C, a closed pipe, a full disk.

These run the real command in a subprocess, because signals, pipes and file-size limits are
properties of a process. Each asserts the documented exit code, a message instead of a traceback,
and a trace that ends on a complete line.
"""

from __future__ import annotations

import json
import os
import re
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli

PROGRAM = str(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")
COMMAND = [sys.executable, "-m", "icarus", "run", PROGRAM]


def lines_of(path: Path) -> list[dict]:
    data = path.read_bytes()
    assert data == b"" or data.endswith(b"\n"), "the trace ends inside a line"
    return [json.loads(line) for line in data.decode("utf-8").splitlines()]


def test_sigint_exits_130_with_the_summary_and_a_complete_trace(tmp_path):
    trace = tmp_path / "t.jsonl"
    proc = subprocess.Popen([*COMMAND, "--cycles", "1000000", "-q", "--trace-json", str(trace)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while (not trace.exists() or trace.stat().st_size == 0) and time.monotonic() < deadline:
        time.sleep(0.1)  # wait until some cycles are on disk: the run is well under way
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "summary:" in out and "Traceback" not in err
    cycles = int(re.search(r"interrupted after cycle (\d+)", err)[1])
    records = lines_of(trace)
    assert records[0]["type"] == "header" and records[-1]["type"] == "summary"
    assert [r["cycle"] for r in records if r["type"] == "cycle"] == list(range(1, cycles + 1))


def test_a_closed_stdout_pipe_exits_quietly():
    proc = subprocess.Popen([*COMMAND, "--cycles", "2000"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()  # like `| head -1`
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert proc.returncode == 1 and err == ""


def test_dev_full_is_cannot_write_no_space_exit_2():
    result = subprocess.run([*COMMAND, "--cycles", "30", "-q", "--trace-json", "/dev/full", "--force"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert "cannot write /dev/full: No space left on device" in result.stderr
    assert "the run stopped after cycle" in result.stderr and "Traceback" not in result.stderr
    assert "summary:" in result.stdout


def _limit_file_size():
    limit = 150_000  # bytes: the trace's header and some cycles fit, then writes fail with EFBIG
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))


@pytest.mark.skipif(not hasattr(resource, "RLIMIT_FSIZE"), reason="needs RLIMIT_FSIZE")
def test_a_disk_that_fills_mid_line_leaves_a_trace_of_complete_lines(tmp_path):
    # RLIMIT_FSIZE makes a write fail part-way, as a full disk does (Python ignores SIGXFSZ).
    trace = tmp_path / "t.jsonl"
    result = subprocess.run([*COMMAND, "--cycles", "500", "-q", "--trace-json", str(trace)],
                            capture_output=True, text=True, timeout=300, preexec_fn=_limit_file_size)
    assert result.returncode == 2, result.stderr
    assert f"cannot write {trace}: File too large" in result.stderr
    held = re.search(r"stopped after cycle (\d+); the trace holds the header and cycles 1 to (\d+)", result.stderr)
    assert held, result.stderr
    records = lines_of(trace)
    assert 0 < trace.stat().st_size <= 150_000
    assert [r["cycle"] for r in records[1:]] == list(range(1, int(held[2]) + 1))
    assert int(held[1]) < 500


def test_cycles_beyond_a_billion_are_refused():
    result = CliRunner().invoke(cli, ["run", PROGRAM, "--cycles", str(10 ** 21)])
    assert result.exit_code == 2 and "1<=x<=1000000000" in result.output


def test_trace_to_a_closed_pipe_exits_quietly():
    proc = subprocess.Popen([*COMMAND, "--cycles", "3000", "--trace-json", "-"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.read(100)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert proc.returncode == 1 and "Traceback" not in err and "internal error" not in err
    assert os.path.exists(PROGRAM)
