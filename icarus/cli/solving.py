"""The problem solver on the command line: ``--problem``, ``--solve/--no-solve``, ``--format json``.

Contract: :func:`read_problems` turns each ``--problem '((on a b) (on b c))'`` into a list of IR
conditions (a usage error, exit 2, names the first problem); :func:`solve_default` says whether
solving is on when neither flag is given (with a classic world, or when there is a problem: the
program's ``create-problems`` or a ``--problem``; off in the city);
:func:`world_problem` gives a classic world's goals as a problem; :func:`agent_options` the ``Agent``
options of a run or a REPL session from those; :func:`narrate` the lines the
account prints for a cycle's solver step (the stack as it changes, what the step did);
:func:`result` the one JSON object ``--format json`` prints at the end (docs/cli.md, docs/solving.md).
"""

from __future__ import annotations

import sys

import click

from ..lang.ir import Var


def read_problems(texts: tuple[str, ...], command: str = "run") -> list[list]:
    """Each text, a list of literals ``((on a b) (not (on ?any c)))`` (or one literal), as IR conditions."""
    from ..lang.diagnostics import DiagnosticSink
    from ..lang.lower import lower_condition
    from ..lang.reader import read
    from ..lang.sexpr import SList, Symbol
    from ..lang.source import Source
    problems = []
    for text in texts:
        sink = DiagnosticSink("--problem")
        forms = read(Source("--problem", text), sink)
        if not forms or len(forms) != 1 or not isinstance(forms[0], SList) or not forms[0].items:
            _usage(command, text, "give one list of literals, e.g. '((on a b) (on b c))'")
        items = forms[0].items
        if isinstance(items[0], Symbol):  # one literal on its own: (on a b)
            items = (forms[0],)
        goals = []
        for item in items:
            condition = lower_condition(item, sink)
            if condition is None:
                problem = next((d for d in sink.items if d.is_error), None)
                _usage(command, text, problem.message if problem else "not a literal")
            goals.append(condition)
        problems.append(goals)
    return problems


def _usage(command: str, text: str, why: str) -> None:
    click.echo(f"icarus {command}: --problem {text!r}: {why}", err=True)
    sys.exit(2)


def world_problem(world) -> list | None:
    """A classic world's own goals (``world.goals``) as solver patterns, or None when it has none."""
    goals = getattr(world, "goals", None)
    if not goals:
        return None
    out = []
    for goal in goals:
        negated = goal[0] == "not"
        literal = goal[1] if negated else goal
        out.append((negated, literal[0], tuple(Var(a) if isinstance(a, str) and a.startswith("?") else a
                                                for a in literal[1:])))
    return out


def solve_default(program, problems: list, classic: bool) -> bool:
    return bool(problems) or bool(getattr(program, "problems", ())) or classic


def agent_options(program, world, problems: list, solve: bool | None, classic: bool, seed: int | None) -> dict:
    """The solver's ``Agent`` options for a run (or a REPL session): solving on by
    :func:`solve_default` unless ``solve`` says otherwise; with a classic world and no problem nor
    goal of the program's, the world's own goals are the problem; ``seed`` breaks the solver's ties."""
    if solve is None:
        solve = solve_default(program, problems, classic)
    if solve and classic and not problems and not program.problems and not program.goals:
        own = world_problem(world)  # the world's goals are the problem (a generated one, a task)
        if own:
            problems = [own]
    return {"solve": solve, "problems": problems, "solver_options": {"seed": seed} if solve else None}


def narrate(step: dict | None, last_stack: list) -> tuple[list[str], list]:
    """Account lines for one solver step: what it did, then the stack when it changed."""
    if not step:
        return [], last_stack
    lines = [f"  ? {event}" for event in step.get("events", ())]
    stack = [" ".join(p["goals"]) if p["kind"] == "all" else "one of " + " ".join(p["goals"]) for p in step["stack"]]
    if stack != last_stack:
        lines.append("  ? stack: " + (" > ".join(f"({s})" for s in stack) if stack else "empty"))
    return lines, stack


def result(agent, records_actions: list, cycles: int, world=None) -> dict:
    """The ``--format json`` object: the run's outcome, the solver's counters and every action."""
    solver = agent.solver
    results = [r.as_dict() for r in solver.results] if solver is not None else []
    if solver is not None and solver.current is not None:
        results.append({**solver.current.as_dict(), "solved": False, "reason": "unfinished when the run ended"})
    pending = [[str(c) for c in goals] for goals, _ in (solver.queue if solver is not None else [])]
    holds = world.satisfied() if world is not None and callable(getattr(world, "satisfied", None)) else None
    solved = bool(results) and all(r["solved"] for r in results) and not pending
    if holds is not None and getattr(world, "goals", None):
        solved = solved and holds if results else holds
    out = {"solved": solved, "cycles": cycles,
           "nodes": sum(r["nodes"] for r in results), "failures": sum(r["failures"] for r in results),
           "backtracks": sum(r["backtracks"] for r in results),
           "actions": [[a["action"], *a["args"]] for a in records_actions],
           "problems": results}
    if holds is not None:
        out["world-goals-hold"] = holds
    if pending:
        out["pending"] = pending
    return out


def summary_lines(solver) -> list[str]:
    """The solver's part of the run's summary: one line per problem."""
    lines = []
    results = list(solver.results) + ([solver.current] if solver.current is not None else [])
    for r in results:
        state = "solved" if r.solved else ("unfinished" if r.solved is None else f"not solved ({r.reason})")
        lines.append(f"  problem {' '.join(r.goals)}: {state} in {r.cycles} cycles, {r.nodes} nodes, "
                     f"{r.failures} failures, {r.backtracks} backtracks")
    return lines
