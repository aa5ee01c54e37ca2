"""Depots (the snapshot's depots-env.lisp and depotsproblemgenerator.lisp).

Percepts, as in depots-env and its generator::

    (depot depot01)   (truck truck01 at depot01)   (hoist hoist01 status nil at depot01)
    (pallet pallet01 xpos 0 ypos 0 width 4 height 2 at depot01)
    (crate crate01 xpos 0 ypos 2 width 4 height 4 at depot01 inside nil)

Crates stand in stacks on pallets; a crate in a truck is at x -1, y -1; a lifted crate at y 100.
A hoist's status is the crate it holds, or nil. Actions (the ``dispatcher`` resource):
``*grasp-and-lift hoist crate [y]`` (the hoist empty and at the crate's depot, the crate on top of
its stack), ``*put-down-at-x-y hoist crate x y`` (onto a pallet or crate of that depot, at its x
and top), ``*load-crate hoist crate truck`` (the truck at the hoist's depot),
``*unload-crate hoist crate`` (the crate in a truck at the hoist's depot; the hoist then holds it)
and ``*drive truck to`` (the crates inside go along). The Lisp environment checks nothing; here
those conditions refuse an action. Where depots-env's ``*ungrasp`` writes ``empty``, this world
writes nil, the value its generator starts with.

Generator (:func:`generate`, ``depots-prob-generator`` and ``generate-goals``): ``depots``,
``trucks``, ``crates``, ``goals``; two hoists per depot; one pallet per depot is loaded (the
crates spread over these at random), stacked 4 high from y 2, and each depot has as many empty
pallets again, 6 apart in x; trucks are spread over the depots at random. Each goal is
``(on C1 C2)`` for two crates of different depots, every crate in at most one goal.

Goal predicates: ``(depot d)``, ``(truck t)``, ``(hoist h)``, ``(pallet p)``, ``(crate c)``,
``(truck-at t d)``, ``(hoist-at h d)``, ``(pallet-at p d)``, ``(crate-at c d)``, ``(on c s)``
(s a crate or pallet of the same depot, c resting on it), ``(in c t)``, ``(holding h c)``,
``(clear s)`` (nothing on the crate or pallet s, and a crate neither held nor in a truck).
"""

from __future__ import annotations

import random

from .base import NAME, NUMBER, OPT_NAME, Refused, World, WorldError
from .generate import at_least, numbered, spread

BOX = {"xpos": NUMBER, "ypos": NUMBER, "width": NUMBER, "height": NUMBER, "at": NAME}
LIFTED, LOADED = 100, -1


def generate(depots: int = 2, trucks: int = 1, crates: int = 4, goals: int = 1, seed: int = 0):
    """``(percepts, goals)`` of a generated Depots problem (see the module docstring)."""
    at_least(depots, 2, "depots")
    at_least(trucks, 1, "trucks")
    at_least(goals, 1, "goals")
    at_least(crates, 2 * goals, "crates (two per goal)")
    rng = random.Random(seed)
    names = [numbered("depot", i) for i in range(1, depots + 1)]
    percepts: list = [("depot", d, {}) for d in names]
    truck_counts = spread(trucks, depots, rng)
    per_pallet = spread(crates, depots, rng)
    number = 1
    for depot, count in zip(names, truck_counts):
        for _ in range(count):
            percepts.append(("truck", numbered("truck", number), {"at": depot}))
            number += 1
    for i, depot in enumerate(names):
        for k in (1, 2):
            percepts.append(("hoist", numbered("hoist", 2 * i + k), {"status": None, "at": depot}))
    crate_depot: dict[str, str] = {}
    number = 1
    for depot, count in zip(names, per_pallet):
        for level in range(count):
            name = numbered("crate", number)
            percepts.append(("crate", name, {"xpos": 0, "ypos": 2 + 4 * level, "width": 4, "height": 4,
                                             "at": depot, "inside": None}))
            crate_depot[name] = depot
            number += 1
    number = 1
    for depot in names:
        for k in range(2):
            percepts.append(("pallet", numbered("pallet", number),
                             {"xpos": 6 * k, "ypos": 0, "width": 4, "height": 2, "at": depot}))
            number += 1
    pool, chosen = sorted(crate_depot), []
    for _ in range(goals):
        firsts = [c for c in pool if any(crate_depot[o] != crate_depot[c] for o in pool)]
        if not firsts:
            raise WorldError(f"cannot pick {goals} pairs of crates in different depots from this spread of "
                             f"{crates} crates (try another seed or more crates)")
        first = firsts[rng.randrange(len(firsts))]
        pool.remove(first)
        seconds = [o for o in pool if crate_depot[o] != crate_depot[first]]
        second = seconds[rng.randrange(len(seconds))]
        pool.remove(second)
        chosen.append(("on", first, second))
    return percepts, chosen


class Depots(World):
    """Crates stacked on pallets in depots, moved by hoists and trucks."""

    NAME = "depots"
    RESOURCE = "dispatcher"
    ACTIONS = {"*grasp-and-lift": (2, 3), "*put-down-at-x-y": (4, 4), "*load-crate": (3, 3),
               "*unload-crate": (2, 2), "*drive": (2, 2)}
    SCHEMA = {"depot": {}, "truck": {"at": NAME}, "hoist": {"status": OPT_NAME, "at": NAME},
              "pallet": BOX, "crate": {**BOX, "inside": OPT_NAME}}
    PREDICATES = {"depot": 1, "truck": 1, "hoist": 1, "pallet": 1, "crate": 1, "truck-at": 2, "hoist-at": 2,
                  "pallet-at": 2, "crate-at": 2, "on": 2, "in": 2, "holding": 2, "clear": 1}

    def check_state(self) -> str | None:
        depots, trucks = set(self.of_type("depot")), set(self.of_type("truck"))
        for kind in ("truck", "hoist", "pallet", "crate"):
            for n in self.of_type(kind):
                if self.get(n, "at") not in depots:
                    return f"{kind} {n} is at `{self.get(n, 'at')}`, which is not a depot"
        for h in self.of_type("hoist"):
            status = self.get(h, "status")
            if status not in (None, "empty") and status not in self.of_type("crate"):
                return f"hoist {h} holds `{status}`, which is not a crate"
            if status == "empty":
                self.set(h, "status", None)
        for c in self.of_type("crate"):
            inside = self.get(c, "inside")
            if inside is not None and inside not in trucks:
                return f"crate {c} is inside `{inside}`, which is not a truck"
        return None

    def holder(self, crate: str) -> str | None:
        return next((h for h in self.of_type("hoist") if self.get(h, "status") == crate), None)

    def on(self, crate: str, surface: str) -> bool:
        a, b = self.attrs(crate), self.attrs(surface)
        return (crate != surface and a["at"] == b["at"] and a.get("inside") is None and b.get("inside") is None
                and self.holder(crate) is None and a["xpos"] == b["xpos"] and a["ypos"] == b["ypos"] + b["height"])

    def covered_by(self, surface: str) -> str | None:
        return next((c for c in self.of_type("crate") if self.on(c, surface)), None)

    def _hoist_holding(self, hoist, crate) -> tuple[str, str]:
        hoist, crate = self.need(hoist, "hoist"), self.need(crate, "crate")
        if self.get(hoist, "status") != crate:
            raise Refused(f"{hoist} does not hold {crate}")
        return hoist, crate

    def _empty_hoist(self, hoist) -> str:
        hoist = self.need(hoist, "hoist")
        if self.get(hoist, "status") is not None:
            raise Refused(f"{hoist} already holds {self.get(hoist, 'status')}")
        return hoist

    def _act_grasp_and_lift(self, hoist, crate, y=LIFTED) -> None:
        hoist, crate = self._empty_hoist(hoist), self.need(crate, "crate")
        y = self.number(y, "the y position")
        if self.get(crate, "inside") is not None:
            raise Refused(f"{crate} is inside {self.get(crate, 'inside')}; unload it")
        if self.holder(crate) is not None:
            raise Refused(f"{self.holder(crate)} already holds {crate}")
        if self.get(crate, "at") != self.get(hoist, "at"):
            raise Refused(f"{crate} is at {self.get(crate, 'at')}, {hoist} at {self.get(hoist, 'at')}")
        above = self.covered_by(crate)
        if above is not None:
            raise Refused(f"{above} is on {crate}")
        self.set(hoist, "status", crate)
        self.set(crate, "ypos", y)

    def _act_put_down_at_x_y(self, hoist, crate, x, y) -> None:
        hoist, crate = self._hoist_holding(hoist, crate)
        x, y = self.number(x, "the x position"), self.number(y, "the y position")
        depot = self.get(hoist, "at")
        surfaces = [s for s in (*self.of_type("pallet"), *self.of_type("crate"))
                    if s != crate and self.get(s, "at") == depot and self.get(s, "xpos") == x
                    and self.get(s, "ypos") + self.get(s, "height") == y
                    and self.get(s, "inside") is None and self.holder(s) is None]
        if not surfaces:
            raise Refused(f"there is no pallet or crate top at x {x}, y {y} in {depot}")
        above = self.covered_by(surfaces[0])
        if above is not None:
            raise Refused(f"{above} is already on {surfaces[0]}")
        self.set(crate, "xpos", x)
        self.set(crate, "ypos", y)
        self.set(crate, "at", depot)
        self.set(hoist, "status", None)

    def _act_load_crate(self, hoist, crate, truck) -> None:
        hoist, crate = self._hoist_holding(hoist, crate)
        truck = self.need(truck, "truck")
        if self.get(truck, "at") != self.get(hoist, "at"):
            raise Refused(f"{truck} is at {self.get(truck, 'at')}, {hoist} at {self.get(hoist, 'at')}")
        self.set(crate, "xpos", LOADED)
        self.set(crate, "ypos", LOADED)
        self.set(crate, "inside", truck)
        self.set(hoist, "status", None)

    def _act_unload_crate(self, hoist, crate) -> None:
        hoist, crate = self._empty_hoist(hoist), self.need(crate, "crate")
        truck = self.get(crate, "inside")
        if truck is None:
            raise Refused(f"{crate} is not in a truck")
        if self.get(truck, "at") != self.get(hoist, "at"):
            raise Refused(f"{crate} is in {truck}, which is at {self.get(truck, 'at')}, not at {self.get(hoist, 'at')}")
        self.set(crate, "xpos", 0)
        self.set(crate, "ypos", LIFTED)
        self.set(crate, "inside", None)
        self.set(crate, "at", self.get(hoist, "at"))
        self.set(hoist, "status", crate)

    def _act_drive(self, truck, to) -> None:
        truck, to = self.need(truck, "truck"), self.need(to, "depot", "to")
        self.set(truck, "at", to)
        for c in self.of_type("crate"):
            if self.get(c, "inside") == truck:
                self.set(c, "at", to)

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for t in ("depot", "truck", "hoist", "pallet", "crate"):
            out |= {(t, n) for n in self.of_type(t)}
            if t != "depot":
                out |= {(f"{t}-at", n, self.get(n, "at")) for n in self.of_type(t)}
        crates, surfaces = self.of_type("crate"), self.of_type("pallet") + self.of_type("crate")
        for c in crates:
            for s in surfaces:
                if self.on(c, s):
                    out.add(("on", c, s))
            if self.get(c, "inside") is not None:
                out.add(("in", c, self.get(c, "inside")))
        for h in self.of_type("hoist"):
            if self.get(h, "status") is not None:
                out.add(("holding", h, self.get(h, "status")))
        for s in surfaces:
            if (not any(("on", c, s) in out for c in crates)
                    and self.get(s, "inside") is None and self.holder(s) is None):
                out.add(("clear", s))
        return out
