"""A sweep's grid: which runs it is made of, in a fixed order.

Contract: `parse_seeds("0:20")` gives the seeds 0..19 (`A:B` is half-open like Python's range;
`3`, `1,4,9` and `0:10,50:60` work too); `parse_setting("pedestrians.jaywalk=0,0.05,0.1")` gives the
key and its values (each read as `sim.config.parse_assignment` reads one `KEY=VALUE`). `Grid`
holds the program, scenario, settings, seeds and cycles; `Grid.runs()` lists the `RunSpec`s in a
deterministic order (settings in the order given, each key's values in the order written, seeds
innermost), each with an `index` and the `key` a resumed sweep uses to recognise a row it already
has. `Grid.validate()` resolves every combination of settings once, so a bad key or value fails
before anything runs, with the scenario file's own message naming the key (and reads every
``--problem``, a malformed one being a `GridError`).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sim.config import ScenarioError, dumps_toml, load_config, parse_assignment


class GridError(ValueError):
    """A --seeds or --set argument is malformed; the message says what is expected."""


def parse_seeds(text: str) -> tuple[int, ...]:
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if ":" in part:
                lo, hi = part.split(":", 1)
                a, b = int(lo), int(hi)
                if b <= a:
                    raise GridError(f"seeds {part!r}: A:B needs B > A (A:B means A, A+1, ..., B-1)")
                if b - a > 10_000_000:
                    raise GridError(f"seeds {part!r}: more than 10,000,000 seeds")
                seeds.extend(range(a, b))
            else:
                seeds.append(int(part))
        except ValueError as e:
            if isinstance(e, GridError):
                raise
            raise GridError(f"seeds must be A:B, N or a comma-separated list of them (e.g. 0:20 or 1,4,9); "
                            f"got {text!r}") from None
    if any(s < 0 for s in seeds):
        raise GridError(f"seeds must be non-negative; got {text!r}")
    if len(set(seeds)) != len(seeds):
        raise GridError(f"seeds {text!r} name a seed twice")
    return tuple(seeds)


def parse_setting(text: str) -> tuple[str, tuple[Any, ...]]:
    key, sep, values = text.partition("=")
    key = key.strip()
    if not sep or not key or not values.strip():
        raise GridError(f"--set needs KEY=V1,V2,... with a dotted scenario key (e.g. pedestrians.jaywalk=0,0.05); "
                        f"got {text!r}")
    parsed = tuple(parse_assignment(f"{key}={v}")[1] for v in values.split(","))
    if len(set(map(repr, parsed))) != len(parsed):
        raise GridError(f"--set {key}: a value is listed twice in {values!r}")
    return key, parsed


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def program_hash(paths: list[str]) -> str:
    """A short hash of the program files' bytes, in order (what a resumed sweep compares)."""
    h = hashlib.sha256()
    for p in paths:
        h.update(Path(p).read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: everything a worker needs, as plain data (it crosses process boundaries)."""

    index: int
    program: str
    scenario: str            # the city's scenario, or the world's name when `world` is true
    settings: tuple[tuple[str, Any], ...]
    seed: int
    cycles: int
    program_hash: str
    scenario_hash: str
    world: bool = False      # a classic world (icarus.worlds): settings are its ARGS, the seed its seed
    env: bool = False        # a user environment (--env module:factory): settings and seed are factory args
    with_files: tuple[str, ...] = ()   # program files loaded beside `program` (--with), in order
    problems: tuple[str, ...] = ()     # --problem texts, posed in order (in a world or an --env)
    solve: bool | None = None          # --solve/--no-solve; None: as `icarus run` decides

    @property
    def key(self) -> str:
        """What identifies the run's row: its parameters, seed, cycles and both hashes."""
        return json.dumps([dict(self.settings), self.seed, self.cycles, self.program_hash, self.scenario_hash],
                          sort_keys=True)


@dataclass
class Grid:
    """The runs of a sweep. With ``world`` (a ``NAME[:ARGS]`` spec of icarus.worlds) the runs are in
    that classic world instead of the city: the settings are further world ARGS and each seed is the
    world's seed (what a generated world -- Gripper, Logistics, Depots -- draws its problem from);
    ``problems`` (``--problem`` texts) and ``solve`` then mean what they mean for ``icarus run``,
    and a run is the run ``icarus run PROGRAM --world SPEC --seed SEED`` makes. ``with_files`` are
    loaded beside the program (``--with``); the program hash covers them, and the scenario hash
    the problems and ``solve``, so that ``--resume`` never takes a row of another program or task."""

    program: str
    scenario: str = "default"
    settings: list[tuple[str, tuple[Any, ...]]] = field(default_factory=list)
    seeds: tuple[int, ...] = (0,)
    cycles: int = 1000
    world: str | None = None
    env: str | None = None
    """A user environment's ``module:factory[:ARGS]`` (icarus.userenv): the settings become further
    keyword arguments of the factory, and the seed its ``seed`` argument when it takes one (and the
    solver's seed); ``problems`` and ``solve`` mean what they mean for ``icarus run --env``, and a run
    is the run ``icarus run PROGRAM --env SPEC --seed SEED`` makes, SPEC holding the run's arguments."""
    with_files: tuple[str, ...] = ()
    problems: tuple[str, ...] = ()
    solve: bool | None = None

    def env_spec(self, combo, seed: int) -> str:
        """The ``module:factory:ARGS`` of one run: the --env ARGS, the settings, and ``seed`` if taken."""
        from ..userenv import format_spec, parse_spec, takes_seed

        module, factory, args = parse_spec(self.env)
        for key, value in combo:
            if key in args:
                raise GridError(f"--set {key}: the --env spec {self.env!r} gives it already")
            args[key] = value
        if takes_seed(self.env):
            args["seed"] = seed
        elif len(self.seeds) > 1:
            raise GridError(f"--env {self.env}: the factory takes no `seed` argument, so only one seed can run")
        return format_spec(module, factory, args)

    def combinations(self) -> list[tuple[tuple[str, Any], ...]]:
        keys = [k for k, _ in self.settings]
        if len(set(keys)) != len(keys):
            raise GridError("--set names the same key twice; give all its values in one --set")
        return [tuple(zip(keys, values)) for values in itertools.product(*(v for _, v in self.settings))]

    def world_spec(self, combo) -> str:
        """The ``NAME:ARGS`` spec of one combination's world: the --world spec's ARGS plus the settings."""
        from ..worlds import parse_spec

        name, args = parse_spec(self.world)
        for key, value in combo:
            if key.lower() in args:
                raise GridError(f"--set {key}: the --world spec {self.world!r} gives it already")
            args[key.lower()] = str(value)
        return name + (":" + ",".join(f"{k}={v}" for k, v in args.items()) if args else "")

    def _scenario_hash(self, combo) -> str:
        if self.env is not None:
            from ..userenv import load_env

            load_env(self.env_spec(combo, self.seeds[0] if self.seeds else 0))   # EnvSpecError names the problem
            spec = self.env_spec(combo, 0)
            if self.problems or self.solve is not None:   # as in a world: the task is part of the run
                return _digest(json.dumps([spec, list(self.problems), self.solve]).encode())
            return _digest(spec.encode())
        if self.world is not None:
            from ..worlds import open_world

            spec = self.world_spec(combo)
            open_world(spec, seed=self.seeds[0] if self.seeds else 0)   # WorldError names a bad name, key or value
            if self.problems or self.solve is not None:   # the task is part of the run (no change for a plain world)
                return _digest(json.dumps([spec, list(self.problems), self.solve]).encode())
            return _digest(spec.encode())
        config = load_config(self.scenario, **{k.replace(".", "__"): v for k, v in combo}, seed=0)
        return _digest(dumps_toml(config).encode())

    def validate(self) -> dict:
        """Resolve every combination once; raise ScenarioError (naming the key) or GridError."""
        if (self.problems or self.solve is not None) and self.world is None and self.env is None:
            raise GridError("--problem and --solve/--no-solve are for sweeps in a classic --world or an --env")
        for text in self.problems:
            from ..lang.loader import parse_problem

            goals, diagnostics = parse_problem(text)
            if goals is None:
                raise GridError(f"--problem {text!r}: " + next(d.message for d in diagnostics if d.is_error))
        hashes = {}
        for combo in self.combinations():
            if any(k == "seed" for k, _ in combo):
                raise GridError("sweep seeds with --seeds, not --set seed=...")
            hashes[combo] = self._scenario_hash(combo)
        return hashes

    def runs(self) -> list[RunSpec]:
        hashes = self.validate()
        phash = program_hash([self.program, *self.with_files])
        out = []
        for combo in self.combinations():
            for seed in self.seeds:
                if self.env is not None:
                    where = self.env_spec(combo, seed)
                else:
                    where = self.world_spec(combo) if self.world is not None else self.scenario
                out.append(RunSpec(len(out), self.program, where, combo, seed, self.cycles, phash,
                                   hashes[combo], self.world is not None, self.env is not None,
                                   tuple(self.with_files), tuple(self.problems), self.solve))
        return out


__all__ = ["Grid", "GridError", "RunSpec", "ScenarioError", "parse_seeds", "parse_setting", "program_hash"]
