"""The small blocks world of programs/blocks.icr (not a snapshot domain: STRIPS-style actions).

Percepts: ``(block X xpos N ypos M height 1)`` -- towers side by side at x 0, 1, ..., a block's
``ypos`` its level in its tower from 0; nil while held -- and ``(hand h1 status S)`` with S the
held block or ``empty``. Actions (the ``hand`` resource): ``*pickup x`` (from the table),
``*unstack x y``, ``*stack x y``, ``*putdown x`` (a new tower to the right of the others); an
action whose preconditions fail is refused. :attr:`SimpleBlocks.towers` lists the stacks left to
right, bottom to top. Goal predicates: ``(on x y)``, ``(ontable x)``, ``(clear x)``,
``(holding x)``, ``(hand-empty)``.
"""

from __future__ import annotations

from .base import OneHand, NAME, OPT_NAME, INT, Refused, World


class SimpleBlocks(OneHand, World):
    """Blocks one unit high in towers, picked and stacked whole by one hand."""

    NAME = "blocks"
    RESOURCE = "hand"
    ACTIONS = {"*pickup": (1, 1), "*unstack": (2, 2), "*stack": (2, 2), "*putdown": (1, 1)}
    SCHEMA = {"block": {"xpos": "integer or nil", "ypos": "integer or nil", "height": INT}, "hand": {"status": NAME}}
    PREDICATES = {"on": 2, "ontable": 1, "clear": 1, "holding": 1, "hand-empty": 0}

    @classmethod
    def from_towers(cls, towers: list[list[str]], goals=(), args=None) -> "SimpleBlocks":
        percepts = [("block", b, {"xpos": x, "ypos": y, "height": 1})
                    for x, tower in enumerate(towers) for y, b in enumerate(tower)]
        return cls(percepts + [("hand", "h1", {"status": "empty"})], goals, args)

    def check_state(self) -> str | None:
        problem = self.hand_problem()
        if problem:
            return problem
        return None

    @property
    def towers(self) -> list[list[str]]:
        placed = [b for b in self.of_type("block") if self.get(b, "xpos") is not None]
        xs = sorted({self.get(b, "xpos") for b in placed})
        return [sorted((b for b in placed if self.get(b, "xpos") == x), key=lambda b: self.get(b, "ypos")) for x in xs]

    def _tower_of(self, block: str) -> list[str] | None:
        return next((t for t in self.towers if block in t), None)

    def _top(self, block: str) -> list[str]:
        tower = self._tower_of(block)
        if self.held is not None:
            raise Refused(f"the hand already holds {self.held}")
        if tower is None or tower[-1] != block:
            raise Refused(f"{block} is not on top of a tower")
        return tower

    def _lift(self, block: str) -> None:
        self.set(block, "xpos", None)
        self.set(block, "ypos", None)
        self.set(self.hand, "status", block)

    def _act_pickup(self, x) -> None:
        x = self.need(x, "block")
        if len(self._top(x)) != 1:
            raise Refused(f"{x} is not on the table")
        self._lift(x)

    def _act_unstack(self, x, y) -> None:
        x, y = self.need(x, "block"), self.need(y, "block")
        tower = self._top(x)
        if len(tower) < 2 or tower[-2] != y:
            raise Refused(f"{x} is not on {y}")
        self._lift(x)

    def _act_stack(self, x, y) -> None:
        x, y = self.need(x, "block"), self.need(y, "block")
        if self.held != x:
            raise Refused(f"the hand does not hold {x}")
        tower = self._tower_of(y)
        if tower is None or tower[-1] != y:
            raise Refused(f"{y} is not clear")
        self.set(x, "xpos", self.get(y, "xpos"))
        self.set(x, "ypos", self.get(y, "ypos") + 1)
        self.set(self.hand, "status", "empty")

    def _act_putdown(self, x) -> None:
        x = self.need(x, "block")
        if self.held != x:
            raise Refused(f"the hand does not hold {x}")
        xs = [self.get(b, "xpos") for b in self.of_type("block") if self.get(b, "xpos") is not None]
        self.set(x, "xpos", max(xs, default=-1) + 1)
        self.set(x, "ypos", 0)
        self.set(self.hand, "status", "empty")

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for tower in self.towers:
            out.add(("ontable", tower[0]))
            out.add(("clear", tower[-1]))
            out |= {("on", a, b) for b, a in zip(tower, tower[1:])}
        out.add(("holding", self.held) if self.held else ("hand-empty",))
        return out
