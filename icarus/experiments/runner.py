"""One run of a sweep, as a row of plain data.

Contract: `run_one(spec)` builds the city from the spec's scenario, settings and seed, runs the
program for `spec.cycles` cycles with nothing recorded, and returns a row: a dict with the columns
of `columns(setting_keys)` in that order. A run that raises is a row too, with the metrics `None`
and `error` holding ``"Type: message"``; nothing a run does stops the sweep. `TIMING_COLUMNS` are
the only columns that differ between two runs of the same spec (wall time and speed); every other
column is a pure function of the spec. Workers cache loaded programs by path and hash, so a pool
process loads each program once.
"""

from __future__ import annotations

import time
from typing import Any

from .grid import RunSpec

METRICS = ("collisions-caused", "collisions-involved", "pedestrians-hit", "red-lights-run", "stop-signs-run",
           "tows", "distance", "average-speed")
WORLD_METRICS = ("goals-hold", "cycles-run", "actions", "refused", "solved", "nodes", "failures", "backtracks")
"""A classic world's run, which is the run ``icarus run PROGRAM --world SPEC --seed SEED`` makes
(the same problem solving, the same stopping rule: icarus/solving.py): whether the world's goals
hold at the end (True/False; its mean is the share of runs solved), the cycles it took (what
``icarus run --format json`` calls ``cycles``), the actions the world carried out and those it
refused, then ``--format json``'s ``solved`` (every problem solved and the world's goals hold),
``nodes``, ``failures`` and ``backtracks`` (the problem solver's, over every problem of the run)."""
TIMING_COLUMNS = ("cycles-per-second", "wall-seconds")
HEAD = ("index", "program", "scenario")
IDENTITY = ("seed", "cycles", "program-hash", "scenario-hash")

_programs: dict[tuple[str, str], Any] = {}


ENV_METRICS = ("finished", "cycles-run", "actions", "solved", "nodes", "failures", "backtracks")
"""A user environment's run, which is the run ``icarus run PROGRAM --env SPEC --seed SEED`` makes
(the same problem solving, the same stopping rule): whether its ``finished()`` said so at the end
(False when it has none), the cycles run, the actions the agent sent, then ``--format json``'s
``solved``, ``nodes``, ``failures`` and ``backtracks``."""


def metrics_of(world: bool, env: bool = False) -> tuple[str, ...]:
    return ENV_METRICS if env else WORLD_METRICS if world else METRICS


def columns(setting_keys: list[str], world: bool = False, env: bool = False) -> list[str]:
    return [*HEAD, *setting_keys, *IDENTITY, *metrics_of(world, env), *TIMING_COLUMNS, "error"]


def _program(spec: RunSpec):
    import icarus

    key = (spec.program, spec.with_files, spec.program_hash)
    if key not in _programs:
        _programs[key] = icarus.load(spec.program, with_files=spec.with_files)
    return _programs[key]


def _world_agent(spec: RunSpec, program, world):
    """The agent ``icarus run PROGRAM --world SPEC --seed SEED [--problem ...]`` makes (or ``--env SPEC``)."""
    import icarus
    from .. import solving
    from ..lang.loader import parse_problem

    problems = [parse_problem(text)[0] for text in spec.problems]   # read once by Grid.validate
    return icarus.Agent(program, world, **solving.agent_options(program, world, problems, spec.solve, True, spec.seed))


def run_one(spec: RunSpec) -> dict[str, Any]:
    import icarus
    import sim

    from .. import solving
    from ..runtime.heap import settled_heap

    row: dict[str, Any] = {"index": spec.index, "program": spec.program, "scenario": spec.scenario}
    row.update(dict(spec.settings))
    row.update({"seed": spec.seed, "cycles": spec.cycles, "program-hash": spec.program_hash,
                "scenario-hash": spec.scenario_hash})
    names = metrics_of(spec.world, spec.env)
    row.update({m: None for m in names})
    row.update({t: None for t in TIMING_COLUMNS})
    row["error"] = None
    t0 = time.perf_counter()
    try:
        if spec.env:
            from ..userenv import UserWorld, load_env

            world = UserWorld(load_env(spec.scenario), spec.scenario)
        elif spec.world:
            from ..worlds import open_world

            world = open_world(spec.scenario, seed=spec.seed)
        else:
            world = sim.load_scenario(spec.scenario, overrides={**dict(spec.settings), "seed": spec.seed})
        program = _program(spec)
        classic = spec.world or spec.env
        agent = _world_agent(spec, program, world) if classic else icarus.Agent(program, world)
        ran = 0
        with settled_heap():
            for _ in range(spec.cycles):
                agent.step()
                ran += 1
                if classic and solving.finished(agent, world, program, True):
                    break
        metrics = world.metrics()
        if classic:
            outcome = solving.result(agent, [], ran, world)
        if spec.env:
            metrics = {"finished": world.finished(), "cycles-run": ran, "actions": world.actions_sent,
                       **{m: outcome[m] for m in ("solved", "nodes", "failures", "backtracks")}}
        elif spec.world:
            metrics = {"goals-hold": bool(metrics.get("goals-hold", False)), "cycles-run": ran,
                       "actions": metrics.get("actions"), "refused": metrics.get("refused"),
                       **{m: outcome[m] for m in ("solved", "nodes", "failures", "backtracks")}}
        row.update({m: metrics[m] for m in names})
        elapsed = time.perf_counter() - t0
        row["cycles-per-second"] = ran / elapsed if elapsed > 0 else None
    except Exception as error:  # a failing run is a row, never the end of the sweep
        row["error"] = f"{type(error).__name__}: {error}"
    row["wall-seconds"] = time.perf_counter() - t0
    return row
