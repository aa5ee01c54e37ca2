"""`icarus run --learn FILE.icr`: learned clauses used at once, written as commented .icr, read back."""

import json
import re
from pathlib import Path

from click.testing import CliRunner

import icarus
from icarus.cli import cli
from icarus.lang.printer import format_skill

PROGRAMS = Path(__file__).resolve().parents[1] / "solver" / "programs"
BLOCKS = PROGRAMS / "blocksworld-ops.icr"


def run(*args):
    return CliRunner().invoke(cli, ["run", *map(str, args)], catch_exceptions=False)


def test_learn_writes_the_clauses_with_their_origin_and_reports_them(tmp_path):
    # The Sussman anomaly (blocksworld task 1) with the operator program: 20 cycles and 14 nodes
    # without learning (tests/cli/test_run_solving.py); with it, the same until (on a b), undone
    # to put b on c, is achieved again at cycle 17 through the clauses learned for it (measured:
    # 19 cycles, 11 nodes; the account shows "execute known skills for (on a b)"). Seven clauses: four operators' teleoreactive forms
    # (unstack, put-down, pick-up, stack, each for the effect it was chosen for) and three
    # composed ones ((clear a) by concept chaining, (holding a) and (on a b) by skill chaining).
    target = tmp_path / "learned.icr"
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--learn", target, "--format", "json")
    assert result.exit_code == 0
    out = json.loads(result.stdout)
    assert out["solved"] and (out["cycles"], out["nodes"]) == (19, 11)
    learned = out["learned"]
    assert learned["count"] == 7 and learned["dropped"] == 0
    assert [(c["goal"], c["method"], c["cycle"]) for c in learned["clauses"]] == [
        ("(not (on c a))", "operator", 5), ("(clear a)", "concept", 5), ("(hand-empty)", "operator", 7),
        ("(holding a)", "operator", 8), ("(holding a)", "skill", 8), ("(on a b)", "operator", 9),
        ("(on a b)", "skill", 9)]
    text = target.read_text()
    comments = re.findall(r"^  ; (learned at cycle \d+ from problem \(.*?\)\)), achieving", text, re.M)
    assert comments == [f"learned at cycle {c['cycle']} from problem ((on a b) (on b c))" for c in learned["clauses"]]
    # it loads back, beside the program, to the same clauses (printed the same)
    combined = icarus.loads(BLOCKS.read_text() + "\n" + text)
    assert [format_skill(s) for s in combined.skills[4:]] == [c["clause"] for c in learned["clauses"]]
    assert all(s.dialect == "teleoreactive" for s in combined.skills[4:])


def test_the_account_says_what_was_learned(tmp_path):
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--learn", tmp_path / "l.icr")
    assert result.exit_code == 0
    assert "  * learned clause 5 (clear ?block) from (clear a) (concept)\n" in result.stdout
    assert f"  learned 7 clauses, written to {tmp_path / 'l.icr'}\n" in result.stdout


def test_an_existing_file_is_kept_without_force(tmp_path):
    target = tmp_path / "learned.icr"
    target.write_text("; mine\n")
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--learn", target)
    assert result.exit_code == 2 and "exists; use --force to overwrite it" in result.stderr
    assert target.read_text() == "; mine\n"
    assert run(BLOCKS, "--world", "blocksworld:task=1", "--learn", target, "--force").exit_code == 0
    assert "(create-skills" in target.read_text()


def test_learn_excludes_no_solve(tmp_path):
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--learn", tmp_path / "l.icr", "--no-solve")
    assert result.exit_code == 2 and "excludes --no-solve" in result.stderr
    assert not (tmp_path / "l.icr").exists()


def test_the_trace_records_each_learning_event_and_stays_valid(tmp_path):
    import jsonschema

    from icarus.runtime.schema import trace_schema
    trace = tmp_path / "run.jsonl"
    result = run(BLOCKS, "--world", "blocksworld:task=1", "--learn", tmp_path / "l.icr", "--trace-json", trace, "-q")
    assert result.exit_code == 0
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    check = jsonschema.Draft202012Validator(trace_schema())
    for line in lines:
        check.validate(line)
    learned = [(c["cycle"], e["head"]) for c in lines if c["type"] == "cycle" for e in c.get("learning", [])
               if e["event"] == "learned"]
    # the seven clauses of the first test, in the cycles they were learned
    assert [c for c, _ in learned] == [5, 5, 7, 8, 8, 9, 9]
    assert learned[1] == (5, "(clear ?block)")


def test_a_learned_file_passes_check_with_its_program_and_is_reused_with_with(tmp_path):
    # `icarus check learned.icr --with PROGRAM` accepts the file unchanged; loaded back with
    # --with, its clauses are the ones learned (printed the same); and run with --with on the
    # 8-block problem of tests/solver/test_learning.py (blocks-tr.icr, where learned clauses are
    # tried first), the problem needs no search: 0 nodes, as that test measured (21 cycles).
    program = PROGRAMS / "blocks-tr.icr"
    target = tmp_path / "learned.icr"
    out = json.loads(run(program, "--world", "blocks:towers=a,c/b", "--problem", "((on a b) (on b c))",
                         "--learn", target, "--format", "json").stdout)
    check = CliRunner().invoke(cli, ["check", str(target), "--with", str(program)])
    assert check.exit_code == 0 and "no problems found" in check.output
    loaded = icarus.load(program, with_files=[target])
    assert [format_skill(s) for s in loaded.skills[4:]] == [c["clause"] for c in out["learned"]["clauses"]]
    again = json.loads(run(program, "--with", target, "--world", "blocks:towers=d,g/b/f,h,a/e,c", "--problem",
                           "((on d g) (on e d) (on a e) (on b a) (on f b) (on c f) (on h c))", "--format", "json").stdout)
    assert again["solved"] and (again["nodes"], again["cycles"]) == (0, 21)


def test_explain_shows_where_a_learned_clause_came_from(tmp_path):
    # The Sussman anomaly's learned file (the first test: seven clauses, each under its origin
    # comment). Its second clause, (clear ?block), was learned by concept chaining at cycle 5
    # for (clear a), chosen at cycle 3 (the json's clauses[1]). The file: three header lines, a
    # blank, "(create-skills" (line 5), the first clause's comment and its five lines (6-11),
    # then this clause's comment at line 12 and the clause at lines 13-16.
    target = tmp_path / "learned.icr"
    assert run(BLOCKS, "--world", "blocksworld:task=1", "--learn", target).exit_code == 0
    assert target.read_text().splitlines()[11].startswith("  ; learned at cycle 5 from problem")
    for line in (13, 15, 16):
        result = CliRunner().invoke(cli, ["explain", f"{target}:{line}"])
        assert result.exit_code == 0, result.output
        assert result.stdout.splitlines()[:3] == [
            f"{target}:13: skill (clear ?block)",
            "  learned at cycle 5 (chosen at cycle 3) from problem ((on a b) (on b c))",
            "  achieving (clear a) by concept chaining"]
    # the whole file: every clause with its origin, in order (the cycles of the first test)
    result = CliRunner().invoke(cli, ["explain", str(target)])
    assert result.exit_code == 0
    assert re.findall(r"^  learned at cycle (\d+) ", result.stdout, re.M) == ["5", "5", "7", "8", "8", "9", "9"]
    # a clause written by hand says so; a line between clauses, or a missing file, exits 2
    result = CliRunner().invoke(cli, ["explain", f"{BLOCKS}"])
    assert result.exit_code == 0 and "not a learned clause" in result.stdout
    assert not re.search(r"^  learned at", result.stdout, re.M)
    result = CliRunner().invoke(cli, ["explain", f"{target}:2"])
    assert result.exit_code == 2 and f"no skill clause at {target}:2" in result.stderr
    result = CliRunner().invoke(cli, ["explain", str(tmp_path / "none.icr")])
    assert result.exit_code == 2 and "error[E0001]" in result.stderr


GRIPPER = Path(__file__).resolve().parents[2] / "programs" / "classic" / "operators" / "gripper.icr"


def test_a_learned_file_reused_with_with_is_learned_clauses_not_means_ends_options(tmp_path):
    # Gripper, rooms 2, 3, 4 (the world's default balls), each run --with the files the runs
    # before it wrote and --learn its own. From scratch: 4, 9, 14 nodes (--format json of each
    # run alone). The clauses under a "; learned at cycle" comment are learned ones, as in the run
    # that learned them: tried through skill memory, not offered to skill chaining (offered,
    # their operators' teleoreactive forms doubled the solver's options: 13 and 45 nodes for
    # 3 and 4 rooms). Measured: 4, 4, 5 nodes, the benchmark's in-memory figures (docs/learning.md).
    scratch = [json.loads(run(GRIPPER, "--world", f"gripper:rooms={r}", "--format", "json").stdout)["nodes"]
               for r in (2, 3, 4)]
    assert scratch == [4, 9, 14]
    files, nodes = [], []
    for rooms in (2, 3, 4):
        target = tmp_path / f"rooms{rooms}.icr"
        withs = [arg for f in files for arg in ("--with", f)]
        out = json.loads(run(GRIPPER, "--world", f"gripper:rooms={rooms}", *withs, "--learn", target,
                             "--format", "json").stdout)
        assert out["solved"]
        nodes.append(out["nodes"])
        files.append(target)
    assert nodes == [4, 4, 5]
    # what a file gave is not written again by the next run, and the program says which they are
    program = icarus.load(GRIPPER, with_files=[files[0]])
    assert [i for i, _ in program.learned] == list(range(len(icarus.load(GRIPPER).skills), len(program.skills)))
    assert all(origin.startswith("learned at cycle ") for _, origin in program.learned)
    assert "(moved-objects ?from ?to)" not in files[1].read_text()
