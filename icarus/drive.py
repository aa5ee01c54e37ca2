"""Driving an ICARUS agent in the built-in city simulator: the glue between ``icarus.Agent`` and ``sim``.

Contract: :class:`Drive` pairs one agent (a loaded program) with one ``sim.World`` (or any other
environment with ``events()``, ``snapshot()`` and ``metrics()``, such as the classic worlds); ``cycle()`` runs
one ICARUS cycle against the world (perceive, infer, nominate, execute; the agent sends its actions
to the world, which advances one tick) and returns a :class:`CycleOutcome` holding the agent's
cycle record as a dict (with ``world`` = the simulator's ``snapshot()`` and the tick's world
events) and the goal changes since the previous cycle. :func:`summary` turns the world's metrics into the run
summary. Nothing here prints: the CLI and the benchmark present the outcomes.

Layering: this module is the only place where the runtime meets the simulator. The runtime never
imports ``sim`` and ``sim`` never imports ``icarus``; both are used through their public APIs.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import sim

from . import Agent
from .lang.ir import Program


@dataclass
class GoalChanges:
    """Goals that appeared or disappeared this cycle, and those whose priority moved noticeably."""

    nominated: list[dict] = field(default_factory=list)
    retracted: list[str] = field(default_factory=list)
    reprioritised: list[tuple[str, float, float]] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.nominated or self.retracted or self.reprioritised)


@dataclass
class CycleOutcome:
    """One cycle: the agent's record as a dict (the trace line) and what changed among the goals."""

    record: dict
    changes: GoalChanges

    @property
    def cycle(self) -> int:
        return self.record["cycle"]


class _TimedWorld:
    """The world as the agent sees it, timing the simulator's share of each cycle: advancing,
    and building percepts and snapshots (so the agent's time is the agent's own)."""

    def __init__(self, world: "sim.World") -> None:
        self.world = world
        self.seconds = 0.0

    def percepts(self):
        t0 = time.perf_counter()
        out = self.world.percepts()
        self.seconds += time.perf_counter() - t0
        return out

    def actions(self):
        return self.world.actions()

    def execute(self, name, args=()):
        self.world.execute(name, args)

    def advance(self) -> None:
        t0 = time.perf_counter()
        self.world.advance()
        self.seconds += time.perf_counter() - t0

    def events(self):
        return self.world.events()

    def snapshot(self):
        t0 = time.perf_counter()
        out = self.world.snapshot()
        self.seconds += time.perf_counter() - t0
        return out


class Drive:
    """One agent driving in one simulated city."""

    def __init__(self, program: Program, world: "sim.World", *, record_world: bool = True,
                 record_beliefs: bool = False, agent_options: dict | None = None) -> None:
        self.program = program
        self.world = world
        self._timed = _TimedWorld(world)
        self.agent = Agent(program, self._timed, record_world=record_world, record_beliefs=record_beliefs,
                           **(agent_options or {}))
        self.cycles = 0
        self.seconds = 0.0
        self._last_priorities: dict[str, float] = {}

    def cycle(self) -> CycleOutcome:
        """Run one agent cycle (which executes its actions and advances the world one tick)."""
        t0 = time.perf_counter()
        record = self.agent.step()
        self.seconds += time.perf_counter() - t0
        self.cycles += 1
        data = record.as_dict()
        return CycleOutcome(data, self._changes(data["goals"]))

    def _changes(self, goals: list[dict]) -> GoalChanges:
        now = {g["goal"]: g["priority"] for g in goals}
        before = self._last_priorities
        changes = GoalChanges(
            nominated=[g for g in goals if g["goal"] not in before],
            retracted=[name for name in before if name not in now],
            reprioritised=[(name, before[name], p) for name, p in now.items()
                           if name in before and abs(p - before[name]) > 0.05 * max(abs(before[name]), 1e-9)],
        )
        self._last_priorities = now
        return changes

    @property
    def sim_seconds(self) -> float:
        return self._timed.seconds

    @property
    def agent_seconds(self) -> float:
        return self.seconds - self._timed.seconds

    @property
    def cycles_per_second(self) -> float:
        return self.cycles / self.seconds if self.seconds > 0 else 0.0


def open_world(scenario: str, seed: int | None, overrides: dict | None = None) -> "sim.World":
    """Build the world of a shipped scenario name or a scenario file, with dotted-key overrides
    (``{"pedestrians.jaywalk": 0.1}``); raise ``sim.ScenarioError`` naming a bad key."""
    overrides = dict(overrides or {})
    if "seed" in overrides and seed is not None:
        raise sim.ScenarioError("give the seed with --seed or --set seed=..., not both")
    if seed is not None:
        overrides["seed"] = seed
    return sim.load_scenario(scenario, overrides=overrides)


def summary(drive: Drive) -> dict[str, Any]:
    """The run's figures: the world's metrics plus cycles and speed of the run.

    A world other than the city (a classic world of :mod:`icarus.worlds`) gives its own metrics
    (actions, refused, goals-hold) with the cycles and timings.
    """
    m = drive.world.metrics()
    if not isinstance(drive.world, sim.World):
        return {"cycles": drive.cycles, **m, "cycles-per-second": drive.cycles_per_second,
                "agent-seconds": drive.agent_seconds, "sim-seconds": drive.sim_seconds}
    return {
        "cycles": drive.cycles,
        "simulated-seconds": m["time"],
        "distance": m["distance"],
        "average-speed": m["average-speed"],
        "collisions": m["collisions"],
        "collisions-caused": m["collisions-caused"],
        "collisions-involved": m["collisions-involved"],
        "pedestrians-hit": m["pedestrians-hit"],
        "red-lights-run": m["red-lights-run"],
        "stop-signs-run": m["stop-signs-run"],
        "tows": m["tows"],
        "cycles-per-second": drive.cycles_per_second,
        "agent-seconds": drive.agent_seconds,
        "sim-seconds": drive.sim_seconds,
    }
