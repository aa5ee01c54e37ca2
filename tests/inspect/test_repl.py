"""`icarus repl` driven through piped input, against the real runtime and simulator.

The program and the scenario (tests/inspect/programs/) reproduce the paper's Ambulance numbers:
level 8 with tolerance 10 gives (emergency me) 1 - |8 - 10| / 10 = 0.8, (not-emergency me)
1 - 0.8 = 0.2; goals of base priority 2 nominated by them get 2 x 0.8 = 1.6 and 2 x 0.2 = 0.4.
"""

from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli
from icarus.cli.repl import _factories, history_path
from icarus.inspect.session import Session, needs_more

HERE = Path(__file__).parent / "programs"
PROGRAM, SCENARIO = HERE / "emergency.icr", HERE / "calm.toml"


def repl(script: str, program: Path = PROGRAM, *extra: str):
    result = CliRunner().invoke(cli, ["repl", str(program), "--scenario", str(SCENARIO), *extra], input=script)
    assert "Traceback" not in result.output
    return result


def answers(script: str) -> list[str]:
    """The output split into lines, without the greeting."""
    result = repl(script)
    assert result.exit_code == 0, result.output
    return result.output.splitlines()[1:]


def test_greeting_says_nothing_has_run():
    result = repl("")
    assert result.exit_code == 0
    assert "4 concepts, 1 skill clauses, 2 goals; no cycle run yet" in result.output


def test_query_bindings_and_degrees_after_a_step():
    out = answers("(emergency ?x)\n:step\n(emergency ?x)\n(not-emergency me)\n(parked ?who)\n")
    assert out[0] == "nothing matches (emergency ?x)"
    assert "no cycle has run yet" in out[1]
    assert out[2] == "ran 1 cycle; now at cycle 1"
    assert out[3] == "?x = me  degree 0.8"
    assert out[4] == "yes  degree 0.2"
    assert out[5] == "nothing matches (parked ?who)"


def test_negated_query():
    out = answers(":step\n(not (parked me))\n(not (emergency me))\n")
    assert out[1:] == ["yes  degree 1.0", "nothing matches (not (emergency me))"]


def test_goals_after_stepping_show_priority_degree_and_since():
    out = answers(":step 2\n:goals\n")
    assert out[0] == "ran 2 cycles; now at cycle 2"
    header, fast, parked = out[1:4]
    assert header.split() == ["goal", "priority", "degree", "satisfied", "since"]
    assert fast.split() == ["(fast", "me)", "1.6", "0.8", "no", "1"]      # nominated at cycle 1, kept
    assert parked.split() == ["(parked", "me)", "0.4", "0.2", "no", "1"]


def test_why_of_a_graded_belief_shows_its_components():
    text = "\n".join(answers(":step\n:why (emergency me)\n"))
    assert "(emergency me): believed" in text
    assert "emergency.icr:7:3" in text                        # the clause that derived it
    assert "?level = 8" in text
    assert "percept  (self me" in text and "status emergency level 8" in text
    assert "axis     (= ?level 10)  degree 0.8" in text
    assert "combined l2(0.8) = 0.8" in text


def test_why_of_a_goal_shows_how_its_priority_was_computed():
    text = "\n".join(answers(":step\n:why (parked me)\n"))
    assert "nominated by the long-term goal at" in text and "emergency.icr:29:3" in text
    assert "conditions (not-emergency me)" in text
    assert "2 x 0.2 = 0.4" in text


def test_whynot_names_the_failed_condition():
    text = "\n".join(answers(":step\n:whynot (parked me)\n:whynot (nonsense me)\n:whynot (fast me you)\n"))
    assert "first failed test (> ?speed 200)" in text
    assert "no clause of `fast` has 2 arguments" in text
    assert "no concept of this program is called `nonsense`" in text


def test_path_percepts_beliefs_and_trace():
    out = answers(":path\n:step\n:path\n:percepts self\n:percepts car\n:beliefs emergency\n"
                  ":trace on\n:step\n:trace off\n")
    assert out[0] == "no cycle run yet (:step)"
    assert out[2:5] == ["(fast me)", "  -> (fast me)  (%s:23)" % PROGRAM, "    => (*gas 50)"]
    assert out[5].startswith("(self me speed 0.0 ")
    assert out[6] == "no percepts of type `car`"
    assert out[7] == "(emergency me)  0.8"
    assert out[8] == "trace on"
    assert out[9] == "cycle 2: goals (fast me) 1.6; (parked me) 0.4 | actions (*gas 50)"


def test_errors_never_end_the_session():
    out = answers(":stpe\nhello\n:step x\n(emergency\n  ?x)\n:why\n:goals\n:quit\n:goals\n")
    assert out[0] == "error: unknown command `:stpe`; a command with a similar name exists: `:step`"
    assert out[1].startswith("error: `hello` is neither a query nor a command")
    assert out[2] == "error: expected a positive number of cycles, got `x`"
    assert out[3:5] == ["nothing matches (emergency", "  ?x)"]         # the multi-line query ran
    assert out[6] == "error: :why takes a literal, e.g. :why (emergency me)"
    assert out[7] == "no short-term goals"                              # nothing nominated before a step
    assert len(out) == 8                                                # :quit stopped reading


def test_a_malformed_query_gets_a_diagnostic():
    out = answers(":step\n(emergency ?x))\n:why (emergency me))\n(emergency ?x)\n")
    assert out[1] == "<input>:1:15: error[E0102]: unexpected `)` with no list open"
    assert out[3:5] == ["1 | (emergency ?x))", "  |               ^"]
    assert out[6:9] == ["<input>:1:15: error[E0102]: unexpected `)` with no list open", "  |",
                        "1 | (emergency me))"]                          # :why's literal is checked too
    assert out[-1] == "?x = me  degree 0.8"                           # and the session goes on


def test_program_with_errors_still_opens_and_reloads(tmp_path):
    broken = tmp_path / "broken.icr"
    broken.write_text("(create-concepts\n  ((calm ?self) :percepts ((self ?self)) :relations ((ghost ?self))))\n")
    result = repl(":goals\n:reload\n", broken)
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert lines[0].startswith(f"{broken}:2:")                # path:line:col: error[CODE]: message
    assert "error[" in lines[0]
    assert "^" in result.output                                   # the caret under the span
    assert "no agent; fix the file and :reload" in result.output
    assert "error: no agent (the program has errors)" in result.output


def test_reload_picks_up_the_fixed_file(tmp_path):
    program = tmp_path / "p.icr"
    program.write_text("(create-concepts ((calm ?self) :percepts ((self ?self)) :relations ((ghost ?self))))\n")
    session = Session(_factories(str(program), str(SCENARIO), 1))
    assert "error[" in session.greeting and session.agent is None
    program.write_text("(options :environment city)\n(create-concepts ((calm ?self) :percepts ((self ?self))))\n")
    assert session.handle(":reload").startswith(f"loaded {program}: 1 concepts")
    assert session.handle(":step") == "ran 1 cycle; now at cycle 1"
    assert session.handle("(calm ?who)") == "?who = me  degree 1.0"
    assert session.handle(":reload").endswith("no cycle run yet (:step, :help)")   # a fresh agent and world
    assert session.cycle == 0


def test_missing_program_is_exit_2(tmp_path):
    result = repl("", tmp_path / "none.icr")
    assert result.exit_code == 2 and "cannot read" in result.output


def test_a_stop_request_ends_run_after_the_cycle_in_progress():
    session = Session(_factories(str(PROGRAM), str(SCENARIO), 1))
    real_step = session.agent.step

    def step():                                   # Ctrl-C arrives during the third cycle
        record = real_step()
        if session.agent.cycle == 3:
            session.request_stop()
        return record

    session.agent.step = step
    assert session.handle(":run") == "stopped by Ctrl-C after 3 cycles\nran 3 cycles; now at cycle 3"
    assert session.handle(":step") == "ran 1 cycle; now at cycle 4"      # the next command runs normally


def test_bad_scenario_is_exit_1_before_the_session_opens():
    result = CliRunner().invoke(cli, ["repl", str(PROGRAM), "--scenario", "no-such-city"], input=":goals\n")
    assert result.exit_code == 1
    assert "scenario error: unknown scenario 'no-such-city'" in result.output
    assert "loaded" not in result.output


def test_history_lives_in_the_user_data_dir(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    assert history_path() == tmp_path / "icarus" / "history"
    monkeypatch.delenv("XDG_DATA_HOME")
    assert history_path() == Path.home() / ".local" / "share" / "icarus" / "history"


@pytest.mark.parametrize("text, more", [("(a", True), ("(a)", False), ("(a \"(\" b", True), ('(a "x)" ', True),
                                        ("(a ; )\n", True), ("(a ; )\n)", False), ("", False), (":step", False)])
def test_needs_more_counts_parens_outside_strings_and_comments(text, more):
    assert needs_more(text) is more


def session_on(tmp_path, text: str) -> Session:
    program = tmp_path / "p.icr"
    program.write_text("(options :environment city)\n" + text)
    session = Session(_factories(str(program), str(SCENARIO), 1))
    assert session.agent is not None, session.greeting
    return session


def test_why_finds_a_goal_whatever_its_variables_are_called(tmp_path):
    session = session_on(tmp_path, """
      (create-concepts ((moving ?self ?a ?b) :percepts ((self ?self speed ?a heading ?b)) :tests ((> ?a 1))))
      (create-goals ((moving me ?first ?second) :priority 1) ((moving me ?same ?same) :priority 3))""")
    session.handle(":step")
    assert "nominated by the long-term goal at" in session.handle(":why (moving me ?first ?second)")
    renamed = session.handle(":why (moving me ?a ?b)")
    assert "goal (moving me ?first ?second): nominated" in renamed and "1 x 1 = 1" in renamed
    repeated = session.handle(":why (moving me ?x ?x)")            # same repetition: the other goal
    assert "goal (moving me ?same ?same): nominated" in repeated and "3 x 1 = 3" in repeated
    assert "nominated" not in session.handle(":why (moving me ?x 5)")


def test_why_shows_only_the_percept_attributes_the_clause_mentions():
    text = "\n".join(answers(":step\n:why (emergency me)\n:percepts self\n"))
    why, percepts = text.split("\n(self me ", 1)
    assert "percept  (self me status emergency level 8.0 ...)" in why     # the pattern's two attributes
    # the message body, not the locations in it: a checkout path may itself contain "speed"
    body = "\n".join(line.split(".icr:", 1)[-1] for line in why.splitlines())
    assert "speed" not in body and ":percepts TYPE shows them all" in why
    assert "speed 0.0" in percepts and "status emergency" in percepts   # the whole percept is still there


def test_whynot_shows_the_values_a_failed_test_saw_and_graded_distances(tmp_path):
    session = session_on(tmp_path, """
      (create-concepts
        ((normal ?self) :percepts ((self ?self status ?status)) :tests ((equal ?status normal)))
        ((calm ?self) :percepts ((self ?self level ?level)) :tests ((<= ?level 2)) :pivot (?level) :tolerance 5))""")
    session.handle(":step")
    normal = session.handle(":whynot (normal me)").splitlines()
    # the equality test is the lookup key of the pattern (with the head's ?self), so the lookup failed
    assert normal[1].endswith("first failed percept (self ?self status ?status) looked up by name=?self, "
                              "status=normal (the key of (equal ?status normal))")
    assert normal[2] == "    it saw ?status = emergency"                # calm.toml: status emergency
    calm = session.handle(":whynot (calm me)").splitlines()
    # level 8 against (<= ?level 2), tolerance 5: 1 - 6/5 < 0, so degree 0, not above the threshold 0
    assert calm[1].endswith("degree 0 is not above the threshold 0.0")
    assert calm[2] == "    axis (<= ?level 2)  degree 0.0: value 8.0, bound 2, off by 6.0 (tolerance 5)"


def test_run_until_stops_when_a_goal_or_a_belief_appears(tmp_path):
    # (fast me) is a goal nominated at cycle 1 (see test_goals_after_stepping_show_priority_degree_and_since)
    out = answers(":run until (fast ?who)\n")
    assert out[0] == "cycle 1 (after 1 cycle): the goal (fast me) is nominated"
    # a belief in the subtraction world: the first cycle (processed c2) is believed, found by stepping
    # a separate agent on a fresh world and querying after each cycle
    import icarus
    from icarus.worlds import open_world
    program = Path(__file__).resolve().parents[2] / "programs" / "subtraction.icr"
    agent, first = icarus.Agent(icarus.load(program), open_world("subtraction:805-237")), None
    for cycle in range(1, 50):
        agent.step()
        if agent.query("(processed c2)"):
            first = cycle
            break
    assert first is not None and first > 1
    result = CliRunner().invoke(cli, ["repl", str(program), "--world", "subtraction:805-237"],
                                input=":run until (processed c2)\n:run until\n")
    lines = result.output.splitlines()[1:]
    assert lines[0] == f"cycle {first} (after {first} cycles): believed"
    assert "takes a literal" in result.output
