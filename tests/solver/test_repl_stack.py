"""The problem solver in the REPL: `icarus repl --world/--problem/--solve`, `:stack` and `:rejected`.

The expected stacks and choices follow from the solver's documented rules (docs/solving.md) and
are worked by hand in each test; the FlagWorld programs are those of tests/solver/test_rules.py.
"""

from pathlib import Path

from click.testing import CliRunner

import icarus
from icarus.cli import cli
from icarus.inspect.session import Factories, Session
from icarus.lang.loader import check_text
from icarus.runtime.query import parse_literal

from .flags import FlagWorld
from .test_rules import CONCEPTS

BLOCKS = str(Path(__file__).parent / "programs" / "blocksworld-ops.icr")


def repl(*options: str, script: str):
    result = CliRunner().invoke(cli, ["repl", BLOCKS, *options], input=script)
    assert "Traceback" not in result.output
    return result


def test_stack_shows_problems_foci_options_bindings_and_depth():
    # c on a, b alone; problem ((on a b) (on b c)). Cycle 1: focus (on a b), stack a on b, which
    # needs (holding a); cycle 2: pick a up from the table, which needs (clear a); cycle 3: clear
    # is a defined concept: its relation (not (on ?_other a)) is the subproblem (depth 4)
    result = repl("--world", "blocksworld:towers=a,c/b", "--problem", "((on a b) (on b c))", script=":step 3\n:stack\n")
    assert result.exit_code == 0, result.output
    out = result.output.splitlines()[2:]
    assert out[:13] == [
        "cycle 3: problem stack, depth 4 (root first)",
        "  [1] ((on a b) (on b c))",
        "      focus (on a b): operator (stack a b)  (subproblem below: its unmet conditions)",
        "      bindings ?block = a, ?to = b",
        "  [2] ((holding a))",
        "      focus (holding a): operator (pick-up a t1)  (subproblem below: its unmet conditions)",
        "      bindings ?block = a, ?table = t1",
        "  [3] ((clear a))",
        "      focus (clear a): concept (clear a) (clause 1)  (subproblem below: its unmet conditions)",
        "      bindings ?block = a",
        "  [4] ((not (on ?_other a)))",
        "      no option chosen yet: the solver chooses its focus next step",
        "  this cycle: (clear a): concept (clear a) (clause 1); subproblem ((not (on ?_other a)))",
    ]
    assert out[13] == "  root problem ((on a b) (on b c)): 3 nodes, 0 failures, 0 backtracks"


def test_stack_while_a_skill_executes_and_run_stops_when_the_solver_is_done():
    # cycle 4 unstacks c from a (the one belief (on c a) the negated focus denies): executing
    result = repl("--world", "blocksworld:towers=a,c/b", "--problem", "((on a b) (on b c))",
                  script=":step 4\n:stack\n:run\n:run\n")
    out = result.output.splitlines()
    executing = [line for line in out if "(executing)" in line]
    assert executing == ["      focus (not (on c a)): operator (unstack c a)  (executing)"]
    # the Sussman anomaly is solved at cycle 20 (tests/cli/test_run_solving.py): :run stops there
    assert "the problem solver is done: ((on a b) (on b c)) solved (:stack shows the last step)" in out
    assert "ran 16 cycles; now at cycle 20" in out
    assert out[-1] == "the problem solver is done and the program has no goals; :step [n] runs cycles anyway"


def test_the_repl_takes_the_solver_options_of_run():
    # without --problem a --world's own goals are the problem, as for `icarus run` (task 1: Sussman)
    out = repl("--world", "blocksworld:task=1", script=":step\n:stack\n").output
    assert "  [1] ((on a b) (on b c))" in out
    off = repl("--world", "blocksworld:task=1", "--no-solve", script=":step\n:stack\n:rejected\n").output.splitlines()
    assert off[2].startswith("the problem solver is off in this session")
    assert off[3] == off[2]
    bad = repl("--world", "blocksworld", "--problem", "((on a b) 3)", script="")
    assert bad.exit_code == 2 and "icarus repl: --problem '((on a b) 3)': expected a literal" in bad.output


def session(skills: str, flags: dict, goals: list[str], things=(), extra="", **options) -> Session:
    text = CONCEPTS + extra + "(create-skills " + skills + ")"
    return Session(Factories(lambda: check_text(text, "flags.icr"), lambda: FlagWorld(flags, things),
                             lambda program, world: icarus.Agent(program, world, solve=True,
                                                                 problems=[[parse_literal(g) for g in goals]],
                                                                 solver_options=options)))


def test_rejected_names_the_constraint_that_rejected_a_candidate():
    # test_rules' constraint case: both ways to (on c) leave one flag unmet and rank equal, so
    # program order puts the (on a) one first; the constraint forbids the goal (on a) (a is a
    # thing), so it is rejected and the (on b) one is chosen
    s = session("""((on c) :start ((on a)) :actions ((*set c)))
                   ((on c) :start ((on b)) :actions ((*set c)))
                   ((on a) :actions ((*set a)))
                   ((on b) :actions ((*set b)))""", {"a": False, "b": False, "c": False}, ["(on c)"], things=["a"],
                extra="(create-constraints ((not-things) :type bindings-constraint :goal-conditions ((on ?f)) "
                      ":belief-conditions ((thing ?f))))")
    s.handle(":step")
    assert ":rejected 1 says why" in s.handle(":stack")
    assert s.handle(":rejected").splitlines() == [
        "problem [1] at cycle 1: focus (on c), chose skill (on c)",
        "  candidates, best first:",
        "    skill (on c) for (on c)  (covers 1, clobbers 0; unmet (on a))  -> rejected: constraint not-things "
        "rejects its subproblem",
        "    skill (on c) for (on c)  (covers 1, clobbers 0; unmet (on b))  -> chosen",
    ]
    assert s.handle(":rejected 1") == s.handle(":why-not-chosen")
    assert s.handle(":rejected 7") == "no choice recorded for problem [7]; problems with a choice: [1]"
    assert s.handle(":rejected x").startswith("error: :rejected takes a problem's number")


def test_rejected_says_a_candidate_failed_before_and_one_was_rejected_before_ranking():
    # test_rules' failure memory case: the no-op skill fails after 2 stalled cycles and is not taken
    # again in that state (cycle 4); the second skill is chosen
    s = session("""((on a) :actions ((*noop a)))
                   ((on a) :start ((on b)) :actions ((*set a)))""", {"a": False, "b": True}, ["(on a)"], stall=2)
    s.handle(":run")
    text = s.handle(":rejected")
    assert "skill (on a) for (on a)  (covers 1, clobbers 0; no unmet condition)  -> rejected: failed before in this " \
           "problem" in text
    assert text.splitlines()[-1] == "    skill (on a) for (on a)  (covers 1, clobbers 0; no unmet condition)  -> chosen"
    # an unchainable condition rejects a skill before it is ranked (test_rules' unchainable case)
    s = session("((on ?f) :percepts ((flag ?f)) :start ((thing ?f)) :actions ((*set ?f)))",
                {"a": False, "b": False}, ["(on a)"], things=["b"])
    s.handle(":step")
    assert s.handle(":rejected").splitlines() == [
        "problem [1] at cycle 1: no option left (the problem failed)",
        "  also rejected (not among the candidates listed):",
        "    skill (on a) for (on a): an unchainable condition does not hold",
    ]


def test_trace_on_shows_the_solvers_depth_and_steps():
    # the first two steps of the Sussman anomaly (docs/solving.md's walk-through, operator version)
    out = repl("--world", "blocksworld:task=1", script=":trace on\n:step 2\n").output.splitlines()
    assert out[2] == ("cycle 1: goals none | actions none | solver depth 2: new problem ((on a b) (on b c)); "
                      "(on a b): operator (stack a b); subproblem ((holding a))")
    assert out[3].endswith("solver depth 3: (holding a): operator (pick-up a t1); subproblem ((clear a))")
