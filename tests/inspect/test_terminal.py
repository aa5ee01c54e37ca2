"""The terminal front end of `icarus repl`: the real prompt_toolkit session fed keystrokes
through a pipe input (no terminal needed), and Ctrl-C during :run in a real process."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document
from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput

from icarus.cli.repl import _factories, _interactive, prompt_session
from icarus.inspect.session import Session

HERE = Path(__file__).parent / "programs"
PROGRAM, SCENARIO = HERE / "emergency.icr", HERE / "calm.toml"
ENTER, TAB, UP = "\r", "\t", "\x1b[A"


@pytest.fixture
def data_home(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    return tmp_path


def type_into_session(keys: str, capsys) -> list[str]:
    """Run one terminal session on the test program with ``keys`` typed; the printed lines
    after the greeting."""
    session = Session(_factories(str(PROGRAM), str(SCENARIO), 1))
    with create_pipe_input() as pipe:
        pipe.send_text(keys)
        _interactive(session, prompt_session(session, input=pipe, output=DummyOutput()))
    return capsys.readouterr().out.splitlines()[1:]


def test_an_s_expression_over_two_lines_is_answered_once(data_home, capsys):
    out = type_into_session(":step" + ENTER + "(emergency" + ENTER + "  ?x)" + ENTER + ":quit" + ENTER, capsys)
    # Enter inside an open `(` continued the input instead of sending `(emergency` alone
    assert out == ["ran 1 cycle; now at cycle 1", "?x = me  degree 0.8"]


def test_history_of_one_session_is_offered_in_the_next(data_home, capsys):
    type_into_session(":step 2" + ENTER + ":goals" + ENTER + ":quit" + ENTER, capsys)
    history = data_home / "icarus" / "history"
    assert ":step 2" in history.read_text()
    # the next session: Up three times goes back past :quit and :goals to :step 2
    out = type_into_session(UP * 3 + ENTER + ":quit" + ENTER, capsys)
    assert out == ["ran 2 cycles; now at cycle 2"]


def test_completion_of_commands_and_concept_names(data_home, capsys):
    session = Session(_factories(str(PROGRAM), str(SCENARIO), 1))
    completer = prompt_session(session, input=None, output=DummyOutput()).completer

    def proposals(text):
        return [c.text for c in completer.get_completions(Document(text), CompleteEvent(completion_requested=True))]
    assert proposals(":go") == [":goals"]
    assert proposals(":w") == [":why", ":whynot"]
    assert proposals("(emerg") == ["emergency"]
    assert proposals("(not-e") == ["not-emergency"]
    assert proposals(":percepts se") == []                       # no percept seen before a cycle
    session.handle(":step")
    assert proposals(":percepts se") == ["self"]                 # then the percept types complete too


def test_tab_in_the_live_session_completes(data_home, capsys):
    # Completions are computed by a task of the prompt's event loop while typing (the menu), so
    # the typist waits, as a person would, to see the menu before Tab and the word before going on.
    session = Session(_factories(str(PROGRAM), str(SCENARIO), 1))
    with create_pipe_input() as pipe:
        prompt = prompt_session(session, input=pipe, output=DummyOutput())

        def wait_for(condition):
            deadline = time.monotonic() + 10
            while not condition() and time.monotonic() < deadline:
                time.sleep(0.01)

        def typist():
            buffer = prompt.app.current_buffer
            pipe.send_text(":step" + ENTER)
            for before, completed, rest in (("(emerg", "(emergency", " ?x)" + ENTER), (":go", ":goals", ENTER)):
                wait_for(lambda: prompt.app.is_running and buffer.text == "")     # a fresh prompt
                pipe.send_text(before)
                wait_for(lambda: buffer.complete_state is not None and buffer.complete_state.completions)
                pipe.send_text(TAB)
                wait_for(lambda: buffer.text == completed)
                pipe.send_text(rest)
            wait_for(lambda: prompt.app.is_running and buffer.text == "")
            pipe.send_text(":quit" + ENTER)
        helper = threading.Thread(target=typist, daemon=True)
        helper.start()
        _interactive(session, prompt)
        helper.join(10)
    out = capsys.readouterr().out.splitlines()[1:]
    assert out[:2] == ["ran 1 cycle; now at cycle 1", "?x = me  degree 0.8"]
    assert out[2].split() == ["goal", "priority", "degree", "satisfied", "since"]


def test_ctrl_d_leaves_and_ctrl_c_clears_the_line(data_home, capsys):
    out = type_into_session(":st" + "\x03" + ":goals" + ENTER + "\x04", capsys)
    assert out == ["no short-term goals"]          # `:st` was dropped, not sent as a command


def test_ctrl_c_during_run_stops_it_and_the_session_goes_on(tmp_path):
    env = {**os.environ, "XDG_DATA_HOME": str(tmp_path)}
    child = subprocess.Popen([sys.executable, "-c", "from icarus.cli import main; main()", "repl", str(PROGRAM), "--scenario", str(SCENARIO)],
                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        child.stdin.write(":step\n")
        child.stdin.flush()
        assert child.stdout.readline().startswith("loaded ")
        assert child.stdout.readline() == "ran 1 cycle; now at cycle 1\n"     # the session is ready
        child.stdin.write(":run\n")
        child.stdin.flush()
        time.sleep(0.3)                  # well inside the 10,000-cycle run (about 2.5 s here)
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(":step\n:quit\n", timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    lines = out.splitlines()
    assert child.returncode == 0, err
    assert "Traceback" not in err
    assert lines[0].startswith("stopped by Ctrl-C after ")
    stopped_at = int(lines[1].rsplit(" ", 1)[1])                # "ran N cycles; now at cycle M"
    assert 1 < stopped_at < 10_001
    assert lines[2] == f"ran 1 cycle; now at cycle {stopped_at + 1}"     # and the next command ran
