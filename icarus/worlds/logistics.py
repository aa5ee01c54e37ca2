"""Logistics (the snapshot's logistics-env.lisp and logisticsproblemgenerator.lisp).

Percepts, as in logistics-env and its generator::

    (location loc01 type other city city01)   (location loc03 type airport city city01)
    (truck truck01 at loc01)   (airplane airplane01 at loc03)   (package package01 at loc01 inside nil)

A loaded package is ``at nil inside VEHICLE``. Actions (the ``dispatcher`` resource):
``*load-package package vehicle`` (the package must be at the vehicle's location),
``*unload-package package location`` (the package must be inside a vehicle at ``location``),
``*drive truck to`` (a location in the truck's city) and ``*fly airplane to`` (an airport). The
Lisp environment checks nothing; here those conditions refuse an action.

Generator (:func:`generate`, as the snapshot's temp-setup calls ``logistics-prob-generator``):
``cities``; as many ground locations, trucks and airports as cities, half as many airplanes
(rounded down); ``packages`` and ``goals``. Ground locations and airports are spread over the
cities, trucks over the ground locations, airplanes over the airports and packages over the
ground locations, all at random (the seed); each goal is ``(package-at P L)`` for a different
package and, while there are enough, a different location, never the one P starts at.

Goal predicates: ``(location l)``, ``(airport l)``, ``(truck t)``, ``(airplane a)``,
``(package p)``, ``(truck-at t l)``, ``(airplane-at a l)``, ``(package-at p l)``, ``(in p v)``,
``(same-city l1 l2)``.
"""

from __future__ import annotations

import random

from .base import NAME, OPT_NAME, Refused, World, WorldError
from .generate import at_least, numbered, spread


def _place(names: list[str], places: list[str], counts: list[int]) -> list[tuple[str, str]]:
    """Give each name a place: the first ``counts[0]`` names the first place, and so on."""
    slots = [p for p, c in zip(places, counts) for _ in range(c)]
    return list(zip(names, slots))


def generate(cities: int = 2, packages: int = 2, goals: int | None = None, seed: int = 0):
    """``(percepts, goals)`` of a generated Logistics problem (see the module docstring)."""
    at_least(cities, 1, "cities")
    at_least(packages, 1, "packages")
    goals = packages if goals is None else goals
    at_least(goals, 1, "goals")
    if goals > packages:
        raise WorldError(f"`goals` ({goals}) cannot exceed `packages` ({packages}): each goal moves a different package")
    rng = random.Random(seed)
    city_names = [numbered("city", i) for i in range(1, cities + 1)]
    grounds = [numbered("loc", i) for i in range(1, cities + 1)]
    airports = [numbered("loc", i) for i in range(cities + 1, 2 * cities + 1)]
    percepts: list = []
    for name, city in _place(grounds, city_names, spread(len(grounds), cities, rng)):
        percepts.append(("location", name, {"type": "other", "city": city}))
    for name, city in _place(airports, city_names, spread(len(airports), cities, rng)):
        percepts.append(("location", name, {"type": "airport", "city": city}))
    trucks = [numbered("truck", i) for i in range(1, cities + 1)]
    for name, loc in _place(trucks, grounds, spread(len(trucks), len(grounds), rng)):
        percepts.append(("truck", name, {"at": loc}))
    planes = [numbered("airplane", i) for i in range(1, len(airports) // 2 + 1)]
    for name, loc in _place(planes, airports, spread(len(planes), len(airports), rng)):
        percepts.append(("airplane", name, {"at": loc}))
    boxes = [numbered("package", i) for i in range(1, packages + 1)]
    start = dict(_place(boxes, grounds, spread(packages, len(grounds), rng)))
    for name in boxes:
        percepts.append(("package", name, {"at": start[name], "inside": None}))
    locations = grounds + airports
    unused, chosen = list(locations), []
    candidates = list(boxes)
    for _ in range(goals):
        package = candidates.pop(rng.randrange(len(candidates)))
        pool = [loc for loc in unused if loc != start[package]] or [loc for loc in locations if loc != start[package]]
        target = pool[rng.randrange(len(pool))]
        if target in unused:
            unused.remove(target)
        chosen.append(("package-at", package, target))
    return percepts, chosen


class Logistics(World):
    """Packages carried by trucks within cities and by airplanes between airports."""

    NAME = "logistics"
    RESOURCE = "dispatcher"
    ACTIONS = {"*load-package": (2, 2), "*unload-package": (2, 2), "*drive": (2, 2), "*fly": (2, 2)}
    SCHEMA = {"location": {"type": NAME, "city": NAME}, "truck": {"at": NAME}, "airplane": {"at": NAME},
              "package": {"at": OPT_NAME, "inside": OPT_NAME}}
    PREDICATES = {"location": 1, "airport": 1, "truck": 1, "airplane": 1, "package": 1, "truck-at": 2,
                  "airplane-at": 2, "package-at": 2, "in": 2, "same-city": 2}

    def check_state(self) -> str | None:
        locations = set(self.of_type("location"))
        vehicles = set(self.of_type("truck")) | set(self.of_type("airplane"))
        for v in sorted(vehicles):
            if self.get(v, "at") not in locations:
                return f"{v} is at `{self.get(v, 'at')}`, which is not a location"
        for p in self.of_type("package"):
            at, inside = self.get(p, "at"), self.get(p, "inside")
            if (at is None) == (inside is None):
                return f"package {p} must be either at a location or inside a vehicle (the other nil)"
            if at is not None and at not in locations:
                return f"package {p} is at `{at}`, which is not a location"
            if inside is not None and inside not in vehicles:
                return f"package {p} is inside `{inside}`, which is not a truck or an airplane"
        return None

    def vehicle(self, name) -> str:
        key = name.lower() if isinstance(name, str) else name
        if key in self.of_type("airplane"):
            return key
        return self.need(name, "truck", "vehicle")

    def _act_load_package(self, package, vehicle) -> None:
        package, vehicle = self.need(package, "package"), self.vehicle(vehicle)
        if self.get(package, "inside") is not None:
            raise Refused(f"{package} is already inside {self.get(package, 'inside')}")
        if self.get(package, "at") != self.get(vehicle, "at"):
            raise Refused(f"{package} is at {self.get(package, 'at')}, {vehicle} at {self.get(vehicle, 'at')}")
        self.set(package, "at", None)
        self.set(package, "inside", vehicle)

    def _act_unload_package(self, package, location) -> None:
        package, location = self.need(package, "package"), self.need(location, "location")
        vehicle = self.get(package, "inside")
        if vehicle is None:
            raise Refused(f"{package} is not inside a vehicle")
        if self.get(vehicle, "at") != location:
            raise Refused(f"{package} is inside {vehicle}, which is at {self.get(vehicle, 'at')}, not {location}")
        self.set(package, "at", location)
        self.set(package, "inside", None)

    def _act_drive(self, truck, to) -> None:
        truck, to = self.need(truck, "truck"), self.need(to, "location", "to")
        here = self.get(truck, "at")
        if self.get(here, "city") != self.get(to, "city"):
            raise Refused(f"{to} is in {self.get(to, 'city')}, {truck} in {self.get(here, 'city')}: trucks stay in their city")
        self.set(truck, "at", to)

    def _act_fly(self, plane, to) -> None:
        plane, to = self.need(plane, "airplane"), self.need(to, "location", "to")
        if self.get(to, "type") != "airport":
            raise Refused(f"{to} is not an airport")
        self.set(plane, "at", to)

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for t in ("location", "truck", "airplane", "package"):
            out |= {(t, n) for n in self.of_type(t)}
        locations = self.of_type("location")
        for loc in locations:
            if self.get(loc, "type") == "airport":
                out.add(("airport", loc))
            for other in locations:
                if self.get(loc, "city") == self.get(other, "city"):
                    out.add(("same-city", loc, other))
        for t in self.of_type("truck"):
            out.add(("truck-at", t, self.get(t, "at")))
        for a in self.of_type("airplane"):
            out.add(("airplane-at", a, self.get(a, "at")))
        for p in self.of_type("package"):
            if self.get(p, "at") is not None:
                out.add(("package-at", p, self.get(p, "at")))
            if self.get(p, "inside") is not None:
                out.add(("in", p, self.get(p, "inside")))
        return out
