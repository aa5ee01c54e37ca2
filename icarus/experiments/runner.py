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
           "distance", "average-speed")
TIMING_COLUMNS = ("cycles-per-second", "wall-seconds")
HEAD = ("index", "program", "scenario")
IDENTITY = ("seed", "cycles", "program-hash", "scenario-hash")

_programs: dict[tuple[str, str], Any] = {}


def columns(setting_keys: list[str]) -> list[str]:
    return [*HEAD, *setting_keys, *IDENTITY, *METRICS, *TIMING_COLUMNS, "error"]


def _program(spec: RunSpec):
    import icarus

    key = (spec.program, spec.program_hash)
    if key not in _programs:
        _programs[key] = icarus.load(spec.program)
    return _programs[key]


def run_one(spec: RunSpec) -> dict[str, Any]:
    import icarus
    import sim

    row: dict[str, Any] = {"index": spec.index, "program": spec.program, "scenario": spec.scenario}
    row.update(dict(spec.settings))
    row.update({"seed": spec.seed, "cycles": spec.cycles, "program-hash": spec.program_hash,
                "scenario-hash": spec.scenario_hash})
    row.update({m: None for m in METRICS})
    row.update({t: None for t in TIMING_COLUMNS})
    row["error"] = None
    t0 = time.perf_counter()
    try:
        world = sim.load_scenario(spec.scenario, overrides={**dict(spec.settings), "seed": spec.seed})
        agent = icarus.Agent(_program(spec), world)
        for _ in range(spec.cycles):
            agent.step()
        metrics = world.metrics()
        row.update({m: metrics[m] for m in METRICS})
        elapsed = time.perf_counter() - t0
        row["cycles-per-second"] = spec.cycles / elapsed if elapsed > 0 else None
    except Exception as error:  # a failing run is a row, never the end of the sweep
        row["error"] = f"{type(error).__name__}: {error}"
    row["wall-seconds"] = time.perf_counter() - t0
    return row
