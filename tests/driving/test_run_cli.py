"""`icarus run` exit codes and messages: bad input gets a clear message, never a traceback."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from icarus.cli import cli

PROGRAM = str(Path(__file__).resolve().parents[2] / "programs" / "driving.icr")


def invoke(*args):
    return CliRunner().invoke(cli, ["run", *args])


def test_unknown_scenario_is_exit_1_with_the_names():
    result = invoke(PROGRAM, "--scenario", "cruzer", "--cycles", "1")
    assert result.exit_code == 1
    assert "cruiser" in result.output and "Traceback" not in result.output


def test_missing_program_is_exit_2():
    result = invoke("no-such-program.icr")
    assert result.exit_code == 2 and "no such file" in result.output


def test_program_with_errors_is_exit_1(tmp_path):
    bad = tmp_path / "bad.icr"
    bad.write_text("(create-concepts ((on ?x) :percepts ((block ?x)) :relations ((nothing ?x))))\n")
    result = invoke(str(bad), "--cycles", "1")
    assert result.exit_code == 1 and "E0301" in result.output


def test_existing_trace_is_kept_without_force(tmp_path):
    trace = tmp_path / "t.jsonl"
    trace.write_text("mine\n")
    result = invoke(PROGRAM, "--cycles", "2", "--trace-json", str(trace))
    assert result.exit_code == 2 and trace.read_text() == "mine\n"
    result = invoke(PROGRAM, "--cycles", "2", "-q", "--trace-json", str(trace), "--force")
    import json
    assert result.exit_code == 0 and json.loads(trace.read_text().splitlines()[0])["type"] == "header"


def test_same_seed_gives_identical_traces(tmp_path):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    for path in (a, b):
        assert invoke(PROGRAM, "--cycles", "60", "-q", "--seed", "3", "--trace-json", str(path)).exit_code == 0
    assert a.read_bytes() == b.read_bytes()


def test_summary_is_printed():
    result = invoke(PROGRAM, "--cycles", "20", "-q")
    assert result.exit_code == 0
    assert "cycles per second" in result.output and "pedestrians hit" in result.output


def test_quiet_and_verbose_together_are_a_usage_error():
    result = invoke(PROGRAM, "--cycles", "1", "-q", "-v")
    assert result.exit_code == 2 and "exclude each other" in result.output


def test_vv_adds_beliefs_and_paths_to_v():
    once = invoke(PROGRAM, "--cycles", "3", "-v").output
    twice = invoke(PROGRAM, "--cycles", "3", "-vv").output
    assert "beliefs:" not in once and "path for " not in once
    assert twice.count("  beliefs: ") == 3
    # each path line names a skill head with the line of its clause in driving.icr
    path_line = next(line for line in twice.splitlines() if line.startswith("  path for "))
    lines = Path(PROGRAM).read_text().splitlines()
    import re
    for head, number in re.findall(r"\((\S+) [^()]*\) \(line (\d+)\)", path_line):
        assert lines[int(number) - 1].lstrip().startswith(f"(({head} "), (head, number)
    stripped = [line for line in twice.splitlines() if not line.startswith(("  beliefs: ", "  path for "))]
    # apart from them (and the timing line of the summary) -vv prints what -v prints
    assert stripped[:-1] == once.splitlines()[:-1]


def test_repl_and_render_use_the_scenarios_seed_like_run(tmp_path):
    import sim
    seed = sim.load_config("ambulance")["seed"]
    repl = CliRunner().invoke(cli, ["repl", PROGRAM, "--scenario", "ambulance"], input=":quit\n")
    assert repl.exit_code == 0, repl.output
    from icarus.cli.repl import _factories
    assert _factories(PROGRAM, "ambulance", None).environment().config["seed"] == seed
    out = tmp_path / "frame.png"
    drawn = CliRunner().invoke(cli, ["render", "--scenario", "ambulance", "-o", str(out)])
    assert drawn.exit_code == 0 and out.exists()
    from icarus.cli.view import _simulate
    assert _simulate("ambulance", None, 0)[2] == seed
