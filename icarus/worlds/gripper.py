"""Gripper (the snapshot's gripper-env.lisp and gripperproblemgenerator.lisp).

Percepts, as in gripper-env and its generator::

    (room room01)   (robot robot01 at room01)   (ball ball01 in room01)
    (gripper gripper01 attached-to robot01 holding nil)

A held ball is ``in nil``. Actions (the ``robot`` resource): ``*pick-up ball gripper`` (the ball
must be in the room of the gripper's robot and the gripper empty), ``*drop ball room gripper``
(the gripper must hold the ball and its robot be in ``room``), ``*move robot to``. The Lisp
environment checks nothing; here those conditions refuse an action.

Generator (:func:`generate`, gripperproblemgenerator's ``gripper-prob-generator`` and
``generate-goals``): ``rooms``, ``balls``, ``grippers`` and ``robots``; every robot and ball
starts in room01; the grippers are spread over the robots at random (the seed), and the goals are
``(moved-objects room01 roomK)`` for every other room K.

Goal predicates: ``(room r)``, ``(ball b)``, ``(robot r)``, ``(gripper g)``, ``(in b r)``,
``(at robot r)``, ``(holding g b)``, ``(empty g)``, and, as gripper-con defines it,
``(moved-objects from to)``: some ball is in ``to`` (and so not in ``from``).
"""

from __future__ import annotations

import random

from .base import NAME, OPT_NAME, Refused, World
from .generate import at_least, numbered, spread


def generate(rooms: int = 2, balls: int = 4, grippers: int = 2, robots: int = 1, seed: int = 0):
    """``(percepts, goals)`` of a generated Gripper problem (see the module docstring)."""
    at_least(rooms, 2, "rooms")
    at_least(balls, 1, "balls")
    at_least(robots, 1, "robots")
    at_least(grippers, robots, "grippers")
    rng = random.Random(seed)
    percepts: list = [("room", numbered("room", i), {}) for i in range(1, rooms + 1)]
    percepts += [("robot", numbered("robot", i), {"at": "room01"}) for i in range(1, robots + 1)]
    percepts += [("ball", numbered("ball", i), {"in": "room01"}) for i in range(1, balls + 1)]
    number = 1
    for robot, count in enumerate(spread(grippers, robots, rng), start=1):
        for _ in range(count):
            percepts.append(("gripper", numbered("gripper", number),
                             {"attached-to": numbered("robot", robot), "holding": None}))
            number += 1
    goals = [("moved-objects", "room01", numbered("room", k)) for k in range(2, rooms + 1)]
    return percepts, goals


class Gripper(World):
    """Robots with grippers carrying balls between rooms."""

    NAME = "gripper"
    RESOURCE = "robot"
    ACTIONS = {"*pick-up": (2, 2), "*drop": (3, 3), "*move": (2, 2)}
    SCHEMA = {"room": {}, "robot": {"at": NAME}, "ball": {"in": OPT_NAME},
              "gripper": {"attached-to": NAME, "holding": OPT_NAME}}
    PREDICATES = {"room": 1, "ball": 1, "robot": 1, "gripper": 1, "in": 2, "at": 2, "holding": 2, "empty": 1,
                  "moved-objects": 2}

    def check_state(self) -> str | None:
        rooms, robots, balls = set(self.of_type("room")), set(self.of_type("robot")), set(self.of_type("ball"))
        for r in robots:
            if self.get(r, "at") not in rooms:
                return f"robot {r} is at `{self.get(r, 'at')}`, which is not a room"
        for b in balls:
            if self.get(b, "in") is not None and self.get(b, "in") not in rooms:
                return f"ball {b} is in `{self.get(b, 'in')}`, which is not a room"
        for g in self.of_type("gripper"):
            if self.get(g, "attached-to") not in robots:
                return f"gripper {g} is attached to `{self.get(g, 'attached-to')}`, which is not a robot"
            if self.get(g, "holding") is not None and self.get(g, "holding") not in balls:
                return f"gripper {g} holds `{self.get(g, 'holding')}`, which is not a ball"
        return None

    def _act_pick_up(self, ball, gripper) -> None:
        ball, gripper = self.need(ball, "ball"), self.need(gripper, "gripper")
        room = self.get(self.get(gripper, "attached-to"), "at")
        if self.get(gripper, "holding") is not None:
            raise Refused(f"{gripper} already holds {self.get(gripper, 'holding')}")
        if self.get(ball, "in") != room:
            where = self.get(ball, "in")
            raise Refused(f"{ball} is not in {room}, where {gripper} is" + (f" (it is in {where})" if where else " (it is held)"))
        self.set(ball, "in", None)
        self.set(gripper, "holding", ball)

    def _act_drop(self, ball, room, gripper) -> None:
        ball, room, gripper = self.need(ball, "ball"), self.need(room, "room"), self.need(gripper, "gripper")
        if self.get(gripper, "holding") != ball:
            raise Refused(f"{gripper} does not hold {ball}")
        here = self.get(self.get(gripper, "attached-to"), "at")
        if here != room:
            raise Refused(f"{gripper} is in {here}, not {room}")
        self.set(ball, "in", room)
        self.set(gripper, "holding", None)

    def _act_move(self, robot, to) -> None:
        robot, to = self.need(robot, "robot"), self.need(to, "room", "to")
        self.set(robot, "at", to)

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for t in ("room", "ball", "robot", "gripper"):
            out |= {(t, n) for n in self.of_type(t)}
        for b in self.of_type("ball"):
            if self.get(b, "in") is not None:
                out.add(("in", b, self.get(b, "in")))
        for r in self.of_type("robot"):
            out.add(("at", r, self.get(r, "at")))
        for g in self.of_type("gripper"):
            held = self.get(g, "holding")
            out.add(("holding", g, held) if held is not None else ("empty", g))
        for source in self.of_type("room"):
            for target in self.of_type("room"):
                if source != target and any(("in", b, target) in out for b in self.of_type("ball")):
                    out.add(("moved-objects", source, target))
        return out
