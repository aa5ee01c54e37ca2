"""The problem solver on the command line: ``--problem``, ``--solve/--no-solve``, ``--format json``.

Contract: :func:`read_problems` turns each ``--problem '((on a b) (on b c))'`` into a list of IR
conditions (a usage error, exit 2, names the first problem); :func:`narrate` the lines the
account prints for a cycle's solver step (the stack as it changes, what the step did);
:func:`summary_lines` the solver's part of the summary. What a run's solving is and gives --
:func:`solve_default`, :func:`world_problem`, :func:`agent_options`, :func:`finished` and
:func:`result`, the one JSON object ``--format json`` prints at the end -- is :mod:`icarus.solving`,
which sweeps share (docs/cli.md, docs/solving.md).
"""

from __future__ import annotations

import sys

import click

from ..solving import agent_options, finished, result, solve_default, world_problem  # noqa: F401  (the commands' names)


def read_problems(texts: tuple[str, ...], command: str = "run") -> list[list]:
    """Each text, a list of literals ``((on a b) (not (on ?any c)))`` (or one literal), as IR conditions."""
    from ..lang.loader import parse_problem
    problems = []
    for text in texts:
        goals, diagnostics = parse_problem(text)
        if goals is None:
            _usage(command, text, next(d.message for d in diagnostics if d.is_error))
        problems.append(goals)
    return problems


def _usage(command: str, text: str, why: str) -> None:
    click.echo(f"icarus {command}: --problem {text!r}: {why}", err=True)
    sys.exit(2)


def narrate(step: dict | None, last_stack: list) -> tuple[list[str], list]:
    """Account lines for one solver step: what it did, then the stack when it changed."""
    if not step:
        return [], last_stack
    lines = [f"  ? {event}" for event in step.get("events", ())]
    stack = [" ".join(p["goals"]) if p["kind"] == "all" else "one of " + " ".join(p["goals"]) for p in step["stack"]]
    if stack != last_stack:
        lines.append("  ? stack: " + (" > ".join(f"({s})" for s in stack) if stack else "empty"))
    return lines, stack


def summary_lines(solver) -> list[str]:
    """The solver's part of the run's summary: one line per problem."""
    lines = []
    results = list(solver.results) + ([solver.current] if solver.current is not None else [])
    for r in results:
        state = "solved" if r.solved else ("unfinished" if r.solved is None else f"not solved ({r.reason})")
        lines.append(f"  problem {' '.join(r.goals)}: {state} in {r.cycles} cycles, {r.nodes} nodes, "
                     f"{r.failures} failures, {r.backtracks} backtracks")
    return lines
