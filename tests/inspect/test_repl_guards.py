"""`icarus repl` on hostile input (issue 13, section 3): closed stdin, deep queries, huge counts,
and piped input with an unclosed `(` (which used to rescan everything at every line)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect import session as session_module
from icarus.inspect.session import Balance, needs_more

HERE = Path(__file__).parent / "programs"
PROGRAM, SCENARIO = HERE / "emergency.icr", HERE / "calm.toml"


def repl(script: str):
    result = CliRunner().invoke(cli, ["repl", str(PROGRAM), "--scenario", str(SCENARIO)], input=script)
    assert result.exit_code == 0 and "Traceback" not in result.output and "internal error" not in result.output
    return result.output.splitlines()[1:]


def test_closed_stdin_ends_the_session_quietly():
    result = subprocess.run([sys.executable, "-m", "icarus", "repl", str(PROGRAM), "--scenario", str(SCENARIO)],
                            capture_output=True, text=True, timeout=120, preexec_fn=lambda: os.close(0))
    assert result.returncode == 0, result.stderr
    assert "no cycle run yet" in result.stdout and result.stderr == ""


def test_a_query_nested_400_deep_is_a_diagnostic_and_the_session_goes_on():
    out = repl("(on " + "(" * 400 + ")" * 400 + ")\n:step\n")
    assert any("error[E0107]" in line for line in out)
    assert out[-1] == "ran 1 cycle; now at cycle 1"


def test_step_counts_beyond_a_billion_are_refused():
    out = repl(":step 10**20\n:step 100000000000000000000\n:run 1000000001\n:step 2\n")
    assert out[0] == "error: expected a positive number of cycles, got `10**20`"
    assert out[1:3] == ["error: at most 1,000,000,000 cycles at a time, got `100000000000000000000`",
                        "error: at most 1,000,000,000 cycles at a time, got `1000000001`"]
    assert out[-1] == "ran 2 cycles; now at cycle 2"


def test_20000_lines_inside_an_unclosed_paren_are_scanned_once(monkeypatch):
    scanned = []
    feed = Balance.feed

    def counting(self, text):
        scanned.append(len(text))
        return feed(self, text)
    monkeypatch.setattr(session_module.Balance, "feed", counting)
    script = "(on a\n" + "b\n" * 20_000
    out = repl(script)
    assert out == ["error: input ended inside an unclosed `(`: (on a"]
    assert sum(scanned) == len(script)  # each character once (it was 20,000 rescans: quadratic)


def test_incremental_balance_agrees_with_needs_more_on_every_prefix():
    text = '(a "b ( \\" c" ; (\n (d)) (e'
    balance = Balance()
    for i, ch in enumerate(text):
        assert balance.feed(ch).needs_more == needs_more(text[:i + 1]), text[:i + 1]
