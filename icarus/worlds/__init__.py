"""The classic ICARUS worlds, in Python behind the environment protocol of docs/api.md.

Contract: :data:`WORLDS` lists every world by name (the snapshot's domain folders in lower case
with dashes, plus ``blocks``, the small world of programs/blocks.icr); :func:`make_world` builds a
fresh world from a name and arguments, or from a state (a list of percepts, see
:mod:`icarus.worlds.state`); :func:`open_world` does the same from a command-line spec
``NAME[:ARGS]``. ARGS are ``key=value`` pairs separated by commas (``gripper:balls=4,seed=2``); a
world with a main argument takes it bare (``tower-of-hanoi:5``, ``subtraction:805-237``), and a
piece without ``=`` continues the previous value, so ``blocksworld:towers=a,c/b`` works. Every
problem -- an unknown world, argument or value, an unreadable state -- raises :class:`WorldError`
whose message names what is allowed. The worlds know nothing of ICARUS beyond the protocol; each
keeps its problem as ``world.goals`` and checks literals against its own state
(``world.holds``, ``world.satisfied``). docs/worlds.md documents them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from . import blocks, blocksworld, depots, gripper, hanoi, logistics, pegs, subtraction, tiles
from .base import Refused, World, WorldError, format_literal
from .state import load_state, read_state

__all__ = ["WORLDS", "World", "WorldError", "Refused", "make_world", "open_world", "parse_spec", "world_names",
           "listing", "load_state", "read_state", "format_literal"]


@dataclass(frozen=True)
class Param:
    """One argument of a world: its name, ``int`` or ``str``, default, and what it means."""

    name: str
    kind: type
    default: Any
    help: str

    def describe(self) -> str:
        default = "" if self.default is None else f", default {self.default}"
        return f"{self.name} ({'an integer' if self.kind is int else 'text'}{default}): {self.help}"


@dataclass(frozen=True)
class WorldSpec:
    """How to build one world: ``build(args)`` gets every parameter, defaults filled in."""

    name: str
    summary: str
    cls: type
    build: Callable[[dict[str, Any]], World]
    params: tuple[Param, ...] = ()
    positional: str | None = None
    generator: bool = False
    limits: dict[str, tuple[int, int]] = field(default_factory=dict)

    def param(self, name: str) -> Param | None:
        return next((p for p in self.params if p.name == name), None)

    def usage(self) -> str:
        if not self.params:
            return f"{self.name} takes no arguments"
        return f"{self.name} takes " + "; ".join(p.describe() for p in self.params)


def _blocksworld(cls):
    tasks = {1: ("a,c/b", [("on", "a", "b"), ("on", "b", "c")]),   # BlockEnv's task1: the Sussman anomaly
             2: ("a,b,c", [("not", ("on", "?any", "a"))])}          # task2: clear a

    def build(args: dict) -> World:
        towers, goals = args["towers"], []
        if args["task"]:
            if args["task"] not in tasks:
                raise WorldError(f"`task` must be 1 (the Sussman anomaly) or 2 (clear a), not {args['task']}")
            if args["towers"] != _DEFAULT_TOWERS:
                raise WorldError("give either `towers` or `task`: a task brings its own towers")
            towers, goals = tasks[args["task"]]
        return cls.from_towers(blocksworld.parse_towers(towers), goals, args)
    return build


_DEFAULT_TOWERS = "a,b,c,d"


def _subtraction(args: dict) -> World:
    if args["task"]:
        if args["task"] not in subtraction.TASKS:
            raise WorldError(f"`task` must be one of 1-5 (subenv's columns1* .. columns5*), not {args['task']}")
        top, bottom = subtraction.TASKS[args["task"]]
    else:
        top, bottom = subtraction.parse_problem(args["problem"])
    args = {**args, "problem": (top, bottom)}
    return subtraction.Subtraction(subtraction.column_percepts(top, bottom), [("all-processed",)], args)


def _hanoi(args: dict) -> World:
    n = args["disks"]
    if not 1 <= n <= 9:
        raise WorldError(f"`disks` must be 1 to 9, not {n}")
    return hanoi.TowerOfHanoi(hanoi.tower_percepts(n), [("on-peg", f"disk{i}", "pegc") for i in range(1, n + 1)], args)


def _generated(cls, generate, names):
    def build(args: dict) -> World:
        percepts, goals = generate(**{k: args[k] for k in names})
        return cls(percepts, goals, args)
    return build


def _tiles(args: dict) -> World:
    percepts = tiles.tiles_percepts(args["layout"])
    return tiles.Tiles(percepts, tiles.default_tile_goals(percepts), args)


def _sliding(args: dict) -> World:
    start, goal = tiles.read_grid(args["layout"]), tiles.read_grid(args["goal"])
    if sorted(c for r in start for c in r) != sorted(c for r in goal for c in r) or len(start) != len(goal):
        raise WorldError(f"the goal `{args['goal']}` must have the tiles and shape of the layout `{args['layout']}`")
    return tiles.TileSliding(tiles.grid_percepts(args["layout"]), tiles.grid_goals(args["goal"]), args)


SEED = Param("seed", int, 0, "the random seed of the generator")

WORLDS: dict[str, WorldSpec] = {spec.name: spec for spec in (
    WorldSpec("blocksworld", "Blocks World (BlockEnv): blocks on a table, a hand, the free marker",
              blocksworld.BlocksWorld, _blocksworld(blocksworld.BlocksWorld),
              (Param("towers", str, _DEFAULT_TOWERS, "stacks separated by /, each bottom to top, e.g. a,c/b"),
               Param("task", int, 0, "1: BlockEnv's task1, the Sussman anomaly; 2: task2, clear a")), "towers"),
    WorldSpec("blocksworld-step", "Blocks-Step (BlockEnv-Step): the hand moves in steps",
              blocksworld.BlocksStepWorld,
              lambda a: blocksworld.BlocksStepWorld.from_towers(blocksworld.parse_towers(a["towers"]), (), a),
              (Param("towers", str, _DEFAULT_TOWERS, "stacks separated by /, each bottom to top"),), "towers"),
    WorldSpec("tower-of-hanoi", "Tower of Hanoi (tohenv): disks on pega, to move to pegc",
              hanoi.TowerOfHanoi, _hanoi, (Param("disks", int, 3, "how many disks (1-9), all on pega"),), "disks"),
    WorldSpec("subtraction", "Subtraction (subenv, v3.1): a problem written in columns",
              subtraction.Subtraction, _subtraction,
              (Param("problem", str, "805-237", "TOP-BOTTOM"),
               Param("task", int, 0, "1-5: subenv's columns1* .. columns5* (45-32 .. 2005-237)")), "problem"),
    WorldSpec("gripper", "Gripper: robots with grippers carry balls from room01 to the other rooms",
              gripper.Gripper, _generated(gripper.Gripper, gripper.generate, ("rooms", "balls", "grippers", "robots", "seed")),
              (Param("rooms", int, 2, "rooms (at least 2)"), Param("balls", int, 4, "balls, all in room01"),
               Param("grippers", int, 2, "grippers, spread over the robots"), Param("robots", int, 1, "robots"), SEED),
              generator=True),
    WorldSpec("logistics", "Logistics: trucks and airplanes carry packages between cities",
              logistics.Logistics, _generated(logistics.Logistics, logistics.generate, ("cities", "packages", "goals", "seed")),
              (Param("cities", int, 2, "cities (each with a ground location, a truck and an airport)"),
               Param("packages", int, 2, "packages"),
               Param("goals", int, None, "how many packages must move (default: all)"), SEED),
              generator=True),
    WorldSpec("depots", "Depots: hoists and trucks move crates between depots",
              depots.Depots, _generated(depots.Depots, depots.generate, ("depots", "trucks", "crates", "goals", "seed")),
              (Param("depots", int, 2, "depots (at least 2)"), Param("trucks", int, 1, "trucks"),
               Param("crates", int, 4, "crates"), Param("goals", int, 1, "(on C1 C2) goals, two crates each"), SEED),
              generator=True),
    WorldSpec("tiles", "Tiles and Squares (TilesEnv): lettered tiles, one blank square",
              tiles.Tiles, _tiles, (Param("layout", str, "bc_a", "one character a square, _ the blank"),), "layout"),
    WorldSpec("tile-sliding", "The five-puzzle (FivePuzzleEnv): numbered tiles slide into the blank",
              tiles.TileSliding, _sliding,
              (Param("layout", str, "_21/543", "rows separated by /, digits the tiles, _ the blank"),
               Param("goal", str, "12_/345", "the layout to reach")), "layout"),
    WorldSpec("peg-solitaire", "Peg Solitaire (PegEnv): pegs jump pegs into holes",
              pegs.PegSolitaire, lambda a: pegs.PegSolitaire(pegs.board_percepts(a["board"]), (), a),
              (Param("board", str, "o.oo/oooo/oooo/oooo", "rows separated by /, o a peg, . a hole"),), "board"),
    WorldSpec("blocks", "the small blocks world of programs/blocks.icr (pickup, stack)",
              blocks.SimpleBlocks, lambda a: blocks.SimpleBlocks.from_towers(blocksworld.parse_towers(a["towers"]), (), a),
              (Param("towers", str, "a/b/c", "stacks separated by /, each bottom to top"),), "towers"),
)}


def world_names() -> list[str]:
    return list(WORLDS)


def listing() -> str:
    """One paragraph per world: its name, what it is and its arguments."""
    out = []
    for spec in WORLDS.values():
        out.append(f"{spec.name}: {spec.summary}")
        out += [f"    {p.describe()}" for p in spec.params]
    return "\n".join(out)


def _spec(name: str) -> WorldSpec:
    key = name.strip().lower()
    if key not in WORLDS:
        raise WorldError(f"unknown world `{name.strip()}`; the worlds are {', '.join(WORLDS)}")
    return WORLDS[key]


def parse_spec(spec: str) -> tuple[str, dict[str, str]]:
    """``"NAME:k=v,k=v"`` -> ``(name, {k: v})`` (values still text; see the module docstring)."""
    name, _, text = spec.partition(":")
    world = _spec(name)
    args: dict[str, str] = {}
    last: str | None = None
    for piece in text.split(",") if text.strip() else []:
        key, eq, value = piece.partition("=")
        if eq:
            key = key.strip().lower()
            if key in args:
                raise WorldError(f"{world.name}: `{key}` is given twice")
            args[key], last = value.strip(), key
        elif last is not None:
            args[last] += "," + piece.strip()
        elif world.positional is not None:
            args[world.positional], last = piece.strip(), world.positional
        else:
            raise WorldError(f"{world.name}: cannot read `{piece.strip()}`: expected key=value; {world.usage()}")
    return world.name, args


def _typed(world: WorldSpec, raw: Mapping[str, Any]) -> dict[str, Any]:
    args: dict[str, Any] = {}
    for key, value in raw.items():
        param = world.param(str(key).lower())
        if param is None:
            raise WorldError(f"{world.name} has no argument `{key}`; {world.usage()}")
        if param.kind is int and not isinstance(value, int):
            text = str(value).strip()
            if not text.lstrip("-").isdigit():
                raise WorldError(f"{world.name}: `{param.name}` must be an integer, not `{value}`")
            value = int(text)
        elif param.kind is str:
            value = str(value)
        args[param.name] = value
    return args


def make_world(name: str, args: Mapping[str, Any] | str | None = None, *, state: list | None = None,
               seed: int | None = None) -> World:
    """A fresh world: ``name`` with ``args`` (a mapping or ``"k=v,..."`` text), or from ``state``.

    ``seed`` is the seed of a generator world when ``args`` give none. With ``state`` (percepts,
    e.g. from :func:`load_state`) the world starts there and has no goals of its own.
    """
    world = _spec(name)
    raw = parse_spec(f"{world.name}:{args}")[1] if isinstance(args, str) else dict(args or {})
    given = _typed(world, raw)
    if state is not None:
        if given:
            raise WorldError(f"give either arguments ({', '.join(given)}) or a state for {world.name}, not both")
        tuples = isinstance(state, list) and all(isinstance(e, tuple) for e in state)
        return world.cls(state if tuples else read_state(state), (), {})
    if world.generator and "seed" not in given and seed is not None:
        given["seed"] = seed
    full = {p.name: p.default for p in world.params}
    full.update(given)
    for p in world.params:
        if p.kind is int and isinstance(full[p.name], int) and full[p.name] < 0:
            raise WorldError(f"{world.name}: `{p.name}` must not be negative")
    built = world.build(full)
    built.given = given
    return built


def open_world(spec: str, *, state: list | None = None, seed: int | None = None) -> World:
    """A fresh world from a command-line spec ``NAME[:ARGS]`` (see the module docstring)."""
    name, args = parse_spec(spec)
    return make_world(name, args, state=state, seed=seed)
