"""A run's problem solving, shared by `icarus run`, the REPL and sweeps (no printing).

Contract: :func:`world_problem` gives a classic world's own goals as a problem;
:func:`solve_default` says whether solving is on when not asked (with a classic world, or when
there is a problem: the program's ``create-problems`` or a given one; off in the city);
:func:`agent_options` the solver's ``Agent`` options of a run from those; :func:`finished` when a
run stops early (the world's goals hold and the solver is idle, or every problem is solved or
given up and no goal keeps the agent busy); :func:`result` the outcome object that
``icarus run --format json`` prints and a sweep's rows take their figures from (docs/cli.md,
docs/solving.md). The same rules everywhere, so a sweep's row says what ``icarus run`` says.
"""

from __future__ import annotations

from .lang.ir import Var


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


def finished(agent, world, program, classic: bool) -> bool:
    """Whether a run stops after this cycle: in a classic world once its goals hold and the solver
    is idle; anywhere once every problem is solved or given up, unless (in a classic world) the
    program's own goals keep the agent busy."""
    solver = agent.solver
    if classic and world.finished() and (solver is None or not solver.active):
        return True
    return solver is not None and bool(solver.results) and not solver.active and (not classic or not program.goals)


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
