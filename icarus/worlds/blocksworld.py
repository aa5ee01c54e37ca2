"""Blocks World (the snapshot's BlockEnv.lisp) and Blocks-Step (BlockEnv-Step.lisp).

``blocksworld``: blocks of width and height 2 on a table, one hand, and a ``free`` marker saying
where the next block put on the table goes. Percepts, as in BlockEnv::

    (block A xpos 0 ypos 2 width 2 height 2)      (table T1 xpos 0 ypos 0 width 20 height 2)
    (marker FREE xpos 4 ypos 0 width 0 height 0)  (hand H1 status empty)

Actions (the ``hand`` resource): ``*grasp b``, ``*ungrasp b``, ``*vertical-move b y``,
``*horizontal-move b x``, ``*update-free marker x``, ``*grasp-and-lift b [y]`` (grasp, then raise
to ``y``, default 100) and ``*put-down-at-x-y b x y [width]`` (move, release, and when ``width``
is given move the ``free`` marker to ``x + width``). BlockEnv checks nothing; here an action is
refused when the hand already holds another block, the block is not clear, is not held, or would be
released where it overlaps a block or rests on nothing.

``blocksworld-step``: the hand has a position and moves in steps (BlockEnv-Step): percepts add
``(hand H1 xpos 0 ypos 20 status empty width 2)`` and ``(world w bottom 0 top 20 left 0 right 20)``
(no marker unless a state gives one); actions ``*grasp b`` (the hand must touch the top of ``b``),
``*ungrasp b``, ``*hand-step-down``/``-up``/``-right``/``-left [step]`` (default 2; a held block
moves with the hand; a step into a block, the table or out of the world is refused), and the
Blocks World's ``*grasp-and-lift`` and ``*put-down-at-x-y``, which its knowledge file uses (the
hand follows the block).

Goal predicates (as the snapshot's concepts define them): ``(block x)``, ``(table t)``,
``(on x y)``, ``(ontable x t)``, ``(clear x)``, ``(holding x)``, ``(hand-empty)``.
"""

from __future__ import annotations

from typing import Any

from .base import OneHand, INT, NAME, NUMBER, Refused, World, WorldError

BLOCK = {"xpos": NUMBER, "ypos": NUMBER, "width": NUMBER, "height": NUMBER}
SIZE = 2  # blocks are 2 x 2, the table 2 high, as in BlockEnv


def parse_towers(text: str) -> list[list[str]]:
    """``"a,c/b"``: stacks separated by ``/``, each bottom to top with ``,`` between blocks."""
    towers = [[b.strip().lower() for b in tower.split(",")] for tower in text.split("/")]
    if any(not b for tower in towers for b in tower):
        raise WorldError(f"cannot read the towers `{text}`: expected stacks separated by `/`, blocks bottom to "
                         "top separated by `,`, e.g. a,c/b (c on a; b alone)")
    blocks = [b for tower in towers for b in tower]
    doubled = sorted({b for b in blocks if blocks.count(b) > 1})
    if doubled:
        raise WorldError(f"the towers `{text}` name {', '.join(doubled)} twice")
    return towers


def tower_percepts(towers: list[list[str]]) -> list[tuple[str, str, dict]]:
    """Blocks of ``towers`` side by side from x = 0, each tower 2 wider than the last, on a table at y 0..2."""
    out = []
    for i, tower in enumerate(towers):
        for j, block in enumerate(tower):
            out.append(("block", block, {"xpos": SIZE * i, "ypos": SIZE + SIZE * j, "width": SIZE, "height": SIZE}))
    return out


class BlocksWorld(OneHand, World):
    """Blocks on a table, one hand, the ``free`` marker (BlockEnv.lisp)."""

    NAME = "blocksworld"
    RESOURCE = "hand"
    ACTIONS = {"*grasp": (1, 1), "*ungrasp": (1, 1), "*vertical-move": (2, 2), "*horizontal-move": (2, 2),
               "*update-free": (2, 2), "*grasp-and-lift": (1, 2), "*put-down-at-x-y": (3, 4)}
    SCHEMA = {"block": BLOCK, "table": BLOCK, "marker": BLOCK, "hand": {"status": NAME}}
    PREDICATES = {"block": 1, "table": 1, "on": 2, "ontable": 2, "clear": 1, "holding": 1, "hand-empty": 0}

    @classmethod
    def from_towers(cls, towers: list[list[str]], goals=(), args=None) -> "BlocksWorld":
        n = sum(len(t) for t in towers)
        table = max(20, SIZE * (len(towers) + 2 * n))
        percepts = tower_percepts(towers) + [
            ("marker", "free", {"xpos": SIZE * len(towers), "ypos": 0, "width": 0, "height": 0}),
            ("table", "t1", {"xpos": 0, "ypos": 0, "width": table, "height": SIZE}),
            ("hand", "h1", {"status": "empty"})]
        return cls(percepts, goals, args)

    def check_state(self) -> str | None:
        problem = self.hand_problem()
        if problem:
            return problem
        if not self.of_type("table"):
            return f"{self.NAME} needs a table percept"
        status = self.get(self.hand, "status")
        if status != "empty" and status not in self.of_type("block"):
            return f"the hand's status must be `empty` or a block, not `{status}`"
        return None

    # ------------------------------------------------------------------ geometry

    def box(self, name: str) -> tuple:
        a = self.attrs(name)
        return a["xpos"], a["ypos"], a["width"], a["height"]

    def on(self, x: str, y: str) -> bool:
        a, b = self.attrs(x), self.attrs(y)
        return a["xpos"] == b["xpos"] and a["ypos"] == b["ypos"] + b["height"]

    def ontable(self, x: str, t: str) -> bool:
        a, b = self.attrs(x), self.attrs(t)
        return (b["xpos"] <= a["xpos"] <= b["xpos"] + b["width"]
                and b["ypos"] <= a["ypos"] <= b["ypos"] + b["height"])

    def above(self, block: str) -> list[str]:
        return [o for o in self.of_type("block") if o != block and self.on(o, block)]

    def overlapping(self, block: str) -> list[str]:
        x, y, w, h = self.box(block)
        out = []
        for other in self.of_type("block"):
            if other == block:
                continue
            ox, oy, ow, oh = self.box(other)
            if x < ox + ow and ox < x + w and y < oy + oh and oy < y + h:
                out.append(other)
        return out

    def supported(self, block: str) -> bool:
        a = self.attrs(block)
        for t in self.of_type("table"):
            b = self.attrs(t)
            if a["ypos"] == b["ypos"] + b["height"] and b["xpos"] <= a["xpos"] <= b["xpos"] + b["width"]:
                return True
        return any(self.on(block, o) for o in self.of_type("block") if o != block)

    # ------------------------------------------------------------------ actions

    def _grasp(self, b) -> str:
        block = self.need(b, "block")
        if self.held is not None:
            raise Refused(f"the hand already holds {self.held}")
        covering = self.above(block)
        if covering:
            raise Refused(f"{covering[0]} is on {block}")
        self.set(self.hand, "status", block)
        return block

    def _held(self, b) -> str:
        block = self.need(b, "block")
        if self.held != block:
            raise Refused(f"the hand does not hold {block}" + (f" (it holds {self.held})" if self.held else ""))
        return block

    def _release(self, block: str) -> None:
        hit = self.overlapping(block)
        if hit:
            raise Refused(f"{block} at x {self.get(block, 'xpos')}, y {self.get(block, 'ypos')} would overlap {hit[0]}")
        if not self.supported(block):
            raise Refused(f"{block} at x {self.get(block, 'xpos')}, y {self.get(block, 'ypos')} would rest on nothing")
        self.set(self.hand, "status", "empty")

    def _act_grasp(self, b) -> None:
        self._grasp(b)

    def _act_ungrasp(self, b) -> None:
        self._release(self._held(b))

    def _act_vertical_move(self, b, y) -> None:
        self.set(self._held(b), "ypos", self.number(y, "the y position"))

    def _act_horizontal_move(self, b, x) -> None:
        self.set(self._held(b), "xpos", self.number(x, "the x position"))

    def _act_update_free(self, m, x) -> None:
        self.set(self.need(m, "marker"), "xpos", self.number(x, "the x position"))

    def _act_grasp_and_lift(self, b, y=100) -> None:
        y = self.number(y, "the y position")
        self.set(self._grasp(b), "ypos", y)

    def _act_put_down_at_x_y(self, b, x, y, width=None) -> None:
        block = self._held(b)
        self.set(block, "xpos", self.number(x, "the x position"))
        self.set(block, "ypos", self.number(y, "the y position"))
        self._release(block)
        if width is not None:
            markers = self.of_type("marker")
            if "free" in markers:
                self.set("free", "xpos", self.get(block, "xpos") + self.number(width, "the width"))

    # ------------------------------------------------------------------ goals

    def facts(self) -> set[tuple]:
        blocks, tables = self.of_type("block"), self.of_type("table")
        out: set[tuple] = {("block", b) for b in blocks} | {("table", t) for t in tables}
        for x in blocks:
            for y in blocks:
                if x != y and self.on(x, y):
                    out.add(("on", x, y))
            for t in tables:
                if self.ontable(x, t):
                    out.add(("ontable", x, t))
        for x in blocks:
            if not any(("on", o, x) in out for o in blocks):
                out.add(("clear", x))
        if self.held is not None:
            out.add(("holding", self.held))
        else:
            out.add(("hand-empty",))
        return out


class BlocksStepWorld(BlocksWorld):
    """Blocks World whose hand moves in steps and grasps what it touches (BlockEnv-Step.lisp)."""

    NAME = "blocksworld-step"
    ACTIONS = {"*grasp": (1, 1), "*ungrasp": (1, 1), "*hand-step-down": (0, 1), "*hand-step-up": (0, 1),
               "*hand-step-right": (0, 1), "*hand-step-left": (0, 1), "*grasp-and-lift": (1, 2),
               "*put-down-at-x-y": (3, 4)}
    SCHEMA = {"block": BLOCK, "table": BLOCK, "marker": BLOCK,
              "hand": {"xpos": NUMBER, "ypos": NUMBER, "status": NAME, "width": NUMBER},
              "world": {"bottom": NUMBER, "top": NUMBER, "left": NUMBER, "right": NUMBER}}

    @classmethod
    def from_towers(cls, towers: list[list[str]], goals=(), args=None) -> "BlocksStepWorld":
        n = sum(len(t) for t in towers)
        width = max(20, SIZE * (len(towers) + 2 * n))
        top = max(20, SIZE + SIZE * max((len(t) for t in towers), default=0) + 2 * SIZE)
        percepts = tower_percepts(towers) + [
            ("table", "t1", {"xpos": 0, "ypos": 0, "width": width, "height": SIZE}),
            ("hand", "h1", {"xpos": 0, "ypos": top, "status": "empty", "width": SIZE}),
            ("world", "w", {"bottom": 0, "top": top, "left": 0, "right": width})]
        return cls(percepts, goals, args)

    def check_state(self) -> str | None:
        if len(self.of_type("world")) != 1:
            return f"{self.NAME} needs exactly one world percept (bottom, top, left, right)"
        return super().check_state()

    @property
    def bounds(self) -> dict[str, Any]:
        return self.attrs(self.of_type("world")[0])

    def _act_grasp(self, b) -> None:
        block = self.need(b, "block")
        hx, hy = self.get(self.hand, "xpos"), self.get(self.hand, "ypos")
        x, y, _, h = self.box(block)
        if hx != x:
            raise Refused(f"the hand is at x {hx}, {block} at x {x}")
        if hy != y + h:
            raise Refused(f"the hand is at y {hy}, the top of {block} at y {y + h}")
        self._grasp(block)

    def _step(self, dx: int, dy: int, step) -> None:
        step = self.number(step, "the step")
        dx, dy = dx * step, dy * step
        hand, held, world = self.hand, self.held, self.bounds
        hx, hy = self.get(hand, "xpos") + dx, self.get(hand, "ypos") + dy
        if not (world["left"] <= hx and hx + self.get(hand, "width") <= world["right"]
                and world["bottom"] <= hy <= world["top"]):
            raise Refused(f"the hand would leave the world (x {hx}, y {hy})")
        self.set(hand, "xpos", hx)
        self.set(hand, "ypos", hy)
        if held is not None:
            self.set(held, "xpos", self.get(held, "xpos") + dx)
            self.set(held, "ypos", self.get(held, "ypos") + dy)
            hit = self.overlapping(held)
            if hit:
                raise Refused(f"{held} would run into {hit[0]}")
            if any(self.get(held, "ypos") < self.get(t, "ypos") + self.get(t, "height") for t in self.of_type("table")):
                raise Refused(f"{held} would go into the table")
            return
        for other in self.of_type("block"):
            x, y, w, h = self.box(other)
            if x <= hx < x + w and y <= hy < y + h:
                raise Refused(f"the hand would run into {other}")
        if any(hy < self.get(t, "ypos") + self.get(t, "height") for t in self.of_type("table")):
            raise Refused("the hand would go into the table")

    def _act_hand_step_down(self, step=2) -> None:
        self._step(0, -1, step)

    def _act_hand_step_up(self, step=2) -> None:
        self._step(0, 1, step)

    def _act_hand_step_right(self, step=2) -> None:
        self._step(1, 0, step)

    def _act_hand_step_left(self, step=2) -> None:
        self._step(-1, 0, step)

    def _hand_on(self, block: str) -> None:
        x, y, _, h = self.box(block)
        self.set(self.hand, "xpos", x)
        self.set(self.hand, "ypos", y + h)

    def _act_grasp_and_lift(self, b, y=100) -> None:
        super()._act_grasp_and_lift(b, y)
        self._hand_on(self.held)

    def _act_put_down_at_x_y(self, b, x, y, width=None) -> None:
        super()._act_put_down_at_x_y(b, x, y, width)
        self._hand_on(self.need(b, "block"))
