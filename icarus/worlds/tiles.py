"""Tiles and Squares (the snapshot's TilesEnv.lisp) and the Five Puzzle (Tile Sliding, FivePuzzleEnv.lisp).

``tiles``: a row of squares S1, S2, ... at x 1, 2, ...; lettered tiles on all but one, which the
blank holds. Percepts, as in TilesEnv: ``(square S1 xpos 1)``, ``(tile A xpos 4)``,
``(blank X xpos 3)``. Action (the ``hand`` resource): ``*move tile from to``, refused (as TilesEnv
says) when the tile is not on ``from`` or ``to`` is not blank; any tile may move to the blank
square, however far. Layouts are written one character a square: ``bc_a`` is TilesEnv's state1*
(B on S1, C on S2, the blank on S3, A on S4). The world's problem puts the tiles in letter order
from S1 (``((on a s1) (on b s2) (on c s3))``). Goal predicates: ``(on tile square)``,
``(clear square)`` (no tile on it), ``(tile t)``, ``(square s)``.

``tile-sliding``: a grid of cells C11 (row 1, column 1) ... with their neighbours, numbered tiles
and one blank. Percepts, as in FivePuzzleEnv::

    (cell C11 row 1 col 1 right C12 left nil up nil down C21)
    (tile T1 position C13 number 1)   (blank X position C11)

Action (the ``hand`` resource): ``*move-blank to-cell``, which swaps the blank with the tile on
the neighbouring ``to-cell`` (refused when ``to-cell`` is not a neighbour of the blank's cell).
Layouts are written row by row, rows separated by ``/``, ``_`` the blank: ``_21/543`` is
FivePuzzleEnv's start; the default problem is ``12_/345`` (FivePuzzleEnv's picture of the goal).
Goal predicates: ``(on tile cell)``, ``(blank cell)``, ``(neighbor c1 c2)``, ``(tile t)``, ``(cell c)``.
"""

from __future__ import annotations

from .base import INT, NAME, OPT_NAME, Refused, World, WorldError

BLANKS = "_x."


def tiles_percepts(layout: str) -> list[tuple[str, str, dict]]:
    layout = layout.strip().lower()
    letters = [c for c in layout if c not in BLANKS]
    if (sum(c in BLANKS for c in layout) != 1 or not all(c.isalpha() for c in letters)
            or len(set(letters)) != len(letters)):
        raise WorldError(f"cannot read the layout `{layout}`: one character a square, distinct letters for the "
                         "tiles and one `_` for the blank, e.g. bc_a")
    out = [("square", f"s{i}", {"xpos": i}) for i in range(1, len(layout) + 1)]
    out += sorted(("tile", c, {"xpos": i}) for i, c in enumerate(layout, start=1) if c not in BLANKS)
    out.append(("blank", "x", {"xpos": layout.index(next(c for c in layout if c in BLANKS)) + 1}))
    return out


class Tiles(World):
    """Lettered tiles on a row of squares, one square blank."""

    NAME = "tiles"
    RESOURCE = "hand"
    ACTIONS = {"*move": (3, 3)}
    SCHEMA = {"square": {"xpos": INT}, "tile": {"xpos": INT}, "blank": {"xpos": INT}}
    PREDICATES = {"on": 2, "clear": 1, "tile": 1, "square": 1}

    def check_state(self) -> str | None:
        if len(self.of_type("blank")) != 1:
            return f"{self.NAME} needs exactly one blank percept"
        squares = {self.get(s, "xpos") for s in self.of_type("square")}
        taken = [self.get(t, "xpos") for t in self.of_type("tile")] + [self.get(self.blank, "xpos")]
        if any(x not in squares for x in taken) or len(set(taken)) != len(taken):
            return "every tile and the blank must be on a square of its own"
        return None

    @property
    def blank(self) -> str:
        return self.of_type("blank")[0]

    def _act_move(self, tile, source, target) -> None:
        tile, source, target = self.need(tile, "tile"), self.need(source, "square", "from"), self.need(target, "square", "to")
        if self.get(tile, "xpos") != self.get(source, "xpos"):
            raise Refused(f"the tile {tile} is not on square {source}")
        if self.get(target, "xpos") != self.get(self.blank, "xpos"):
            raise Refused(f"the to square {target} is not blank")
        self.set(tile, "xpos", self.get(target, "xpos"))
        self.set(self.blank, "xpos", self.get(source, "xpos"))

    def facts(self) -> set[tuple]:
        out: set[tuple] = {("tile", t) for t in self.of_type("tile")} | {("square", s) for s in self.of_type("square")}
        for s in self.of_type("square"):
            here = [t for t in self.of_type("tile") if self.get(t, "xpos") == self.get(s, "xpos")]
            out |= {("on", t, s) for t in here}
            if not here:
                out.add(("clear", s))
        return out


def default_tile_goals(percepts) -> list[tuple]:
    """Tiles in letter order from the first square."""
    tiles = sorted(n for t, n, _ in percepts if t == "tile")
    return [("on", t, f"s{i}") for i, t in enumerate(tiles, start=1)]


# ---------------------------------------------------------------------------- the five puzzle


def read_grid(layout: str) -> list[list[str]]:
    rows = [list(r.strip()) for r in layout.strip().lower().split("/")]
    cells = [c for r in rows for c in r]
    numbers = [c for c in cells if c not in BLANKS]
    if (len({len(r) for r in rows}) != 1 or not rows[0] or len(rows) > 9 or len(rows[0]) > 9
            or sum(c in BLANKS for c in cells) != 1 or not all(c.isdigit() and c != "0" for c in numbers)
            or len(set(numbers)) != len(numbers)):
        raise WorldError(f"cannot read the layout `{layout}`: rows of equal length separated by `/`, distinct digits "
                         "1-9 for the tiles and one `_` for the blank, e.g. _21/543")
    return rows


def grid_percepts(layout: str) -> list[tuple[str, str, dict]]:
    rows = read_grid(layout)
    height, width = len(rows), len(rows[0])

    def cell(r: int, c: int) -> str | None:
        return f"c{r}{c}" if 1 <= r <= height and 1 <= c <= width else None

    out: list = []
    for r in range(1, height + 1):
        for c in range(1, width + 1):
            out.append(("cell", cell(r, c), {"row": r, "col": c, "right": cell(r, c + 1), "left": cell(r, c - 1),
                                              "up": cell(r - 1, c), "down": cell(r + 1, c)}))
    tiles, blank = [], None
    for r, row in enumerate(rows, start=1):
        for c, ch in enumerate(row, start=1):
            if ch in BLANKS:
                blank = cell(r, c)
            else:
                tiles.append((int(ch), cell(r, c)))
    out += [("tile", f"t{n}", {"position": where, "number": n}) for n, where in sorted(tiles)]
    out.append(("blank", "x", {"position": blank}))
    return out


def grid_goals(layout: str) -> list[tuple]:
    return [("on", n, a["position"]) for t, n, a in grid_percepts(layout) if t == "tile"]


class TileSliding(World):
    """Numbered tiles in a grid with one blank; the blank swaps with a neighbouring tile."""

    NAME = "tile-sliding"
    RESOURCE = "hand"
    ACTIONS = {"*move-blank": (1, 1)}
    SCHEMA = {"cell": {"row": INT, "col": INT, "right": OPT_NAME, "left": OPT_NAME, "up": OPT_NAME, "down": OPT_NAME},
              "tile": {"position": NAME, "number": INT}, "blank": {"position": NAME}}
    PREDICATES = {"on": 2, "blank": 1, "neighbor": 2, "tile": 1, "cell": 1}

    def check_state(self) -> str | None:
        if len(self.of_type("blank")) != 1:
            return f"{self.NAME} needs exactly one blank percept"
        cells = set(self.of_type("cell"))
        taken = [self.get(t, "position") for t in self.of_type("tile")] + [self.get(self.blank, "position")]
        if any(p not in cells for p in taken) or len(set(taken)) != len(taken):
            return "every tile and the blank must be on a cell of its own"
        return None

    @property
    def blank(self) -> str:
        return self.of_type("blank")[0]

    def neighbours(self, a: str, b: str) -> bool:
        return abs(self.get(a, "row") - self.get(b, "row")) + abs(self.get(a, "col") - self.get(b, "col")) == 1

    def _act_move_blank(self, target) -> None:
        target = self.need(target, "cell", "to-cell")
        here = self.get(self.blank, "position")
        if not self.neighbours(here, target):
            raise Refused(f"the blank's cell {here} is not a neighbor of the to-cell {target}")
        tile = next(t for t in self.of_type("tile") if self.get(t, "position") == target)
        self.set(tile, "position", here)
        self.set(self.blank, "position", target)

    def layout(self) -> str:
        """The grid as a layout string (``_21/543``)."""
        cells = self.of_type("cell")
        rows = max(self.get(c, "row") for c in cells)
        cols = max(self.get(c, "col") for c in cells)
        grid = [["_"] * cols for _ in range(rows)]
        for t in self.of_type("tile"):
            p = self.get(t, "position")
            grid[self.get(p, "row") - 1][self.get(p, "col") - 1] = str(self.get(t, "number"))
        return "/".join("".join(r) for r in grid)

    def facts(self) -> set[tuple]:
        cells = self.of_type("cell")
        out: set[tuple] = {("tile", t) for t in self.of_type("tile")} | {("cell", c) for c in cells}
        out |= {("on", t, self.get(t, "position")) for t in self.of_type("tile")}
        out.add(("blank", self.get(self.blank, "position")))
        out |= {("neighbor", a, b) for a in cells for b in cells if self.neighbours(a, b)}
        return out
