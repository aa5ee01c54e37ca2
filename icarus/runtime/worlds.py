"""Small environments for the classic programs (programs/subtraction.icr, programs/blocks.icr).

Contract: each class implements the environment protocol of docs/api.md (``percepts()``,
``actions()``, ``execute(name, args)``, ``advance()``, plus ``snapshot()``); actions take effect
at ``advance()``, in the order executed. They know nothing of ICARUS beyond that protocol, so
they double as examples of how to write an environment.
"""

from __future__ import annotations


class SubtractionWorld:
    """A paper-and-pencil problem ``top - bottom``: columns c1 (units), c2, ... right to left.

    Percepts: ``(problem p)`` and per column ``(column cI top T bottom B result R left L right Q)``
    with L/Q the neighbouring columns (None at the ends) and R None until written. Actions
    (all use the ``pencil``): ``*write-difference col value``, ``*decrement col``, ``*add-ten col``.
    """

    def __init__(self, top: int, bottom: int) -> None:
        if top < bottom or bottom < 0:
            raise ValueError("the problem must be top - bottom with top >= bottom >= 0")
        digits = len(str(top))
        self.tops = [int(d) for d in reversed(str(top))]
        self.bottoms = [int(d) for d in reversed(str(bottom).rjust(digits, "0"))]
        self.results: list[int | None] = [None] * digits
        self.pending: list[tuple[str, tuple]] = []
        self.history: list[tuple[str, tuple]] = []

    @staticmethod
    def name(i: int) -> str:
        return f"c{i + 1}"

    def percepts(self):
        n = len(self.tops)
        out = [("problem", "p", {})]
        for i in range(n):
            out.append(("column", self.name(i), {
                "top": self.tops[i], "bottom": self.bottoms[i], "result": self.results[i],
                "left": self.name(i + 1) if i + 1 < n else None, "right": self.name(i - 1) if i > 0 else None}))
        return out

    def actions(self):
        return {"*write-difference": ("pencil",), "*decrement": ("pencil",), "*add-ten": ("pencil",)}

    def execute(self, name, args):
        self.pending.append((name, tuple(args)))

    def advance(self):
        for name, args in self.pending:
            i = int(str(args[0])[1:]) - 1
            if name == "*write-difference":
                self.results[i] = args[1]
            elif name == "*decrement":
                self.tops[i] -= 1
            elif name == "*add-ten":
                self.tops[i] += 10
            self.history.append((name, args))
        self.pending = []

    def answer(self) -> int | None:
        """The number written so far, once every column has a result."""
        if any(r is None for r in self.results):
            return None
        return int("".join(str(r) for r in reversed(self.results)))

    def snapshot(self) -> dict:
        return {"tops": list(self.tops), "bottoms": list(self.bottoms), "results": list(self.results)}


class BlocksWorld:
    """Blocks on a table and one hand. ``towers`` lists stacks bottom to top, e.g. ``[["b", "a"], ["c"]]``.

    Percepts: ``(block X xpos N ypos M height 1)`` (xpos/ypos None while held) and
    ``(hand h1 status S)`` with S the held block or ``empty``. Actions (all use the ``hand``):
    ``*pickup x`` (from the table), ``*unstack x y``, ``*stack x y``, ``*putdown x``. An action
    whose preconditions fail does nothing and is logged in ``events()``.
    """

    def __init__(self, towers: list[list[str]]) -> None:
        self.towers = [list(t) for t in towers]
        self.held: str | None = None
        self.pending: list[tuple[str, tuple]] = []
        self._events: list[dict] = []
        self.history: list[tuple[str, tuple]] = []

    def percepts(self):
        out = []
        for x, tower in enumerate(self.towers):
            for y, block in enumerate(tower):
                out.append(("block", block, {"xpos": x, "ypos": y, "height": 1}))
        if self.held is not None:
            out.append(("block", self.held, {"xpos": None, "ypos": None, "height": 1}))
        out.append(("hand", "h1", {"status": self.held or "empty"}))
        return out

    def actions(self):
        return {"*pickup": ("hand",), "*unstack": ("hand",), "*stack": ("hand",), "*putdown": ("hand",)}

    def execute(self, name, args):
        self.pending.append((name, tuple(args)))

    def _top_tower(self, block: str):
        for tower in self.towers:
            if tower and tower[-1] == block:
                return tower
        return None

    def advance(self):
        self._events = []
        for name, args in self.pending:
            ok = self._apply(name, args)
            self.history.append((name, args))
            if not ok:
                self._events.append({"event": "failed-action", "action": name, "args": list(args)})
        self.pending = []
        self.towers = [t for t in self.towers if t]

    def _apply(self, name, args) -> bool:
        x = args[0]
        if name in ("*pickup", "*unstack"):
            tower = self._top_tower(x)
            if self.held is not None or tower is None:
                return False
            if name == "*pickup" and len(tower) != 1:
                return False
            if name == "*unstack" and (len(tower) < 2 or tower[-2] != args[1]):
                return False
            tower.pop()
            self.held = x
            return True
        if name == "*stack":
            tower = self._top_tower(args[1])
            if self.held != x or tower is None:
                return False
            tower.append(x)
            self.held = None
            return True
        if name == "*putdown":
            if self.held != x:
                return False
            self.towers.append([x])
            self.held = None
            return True
        return False

    def events(self):
        return list(self._events)

    def snapshot(self) -> dict:
        return {"towers": [list(t) for t in self.towers], "held": self.held}
