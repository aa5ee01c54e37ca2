"""Peg Solitaire (the snapshot's PegEnv.lisp).

Percepts, one per cell of the board, as in PegEnv: ``(cell C11 peg? t row 1 col 1)`` (a peg) or
``peg? nil`` (a hole). Actions (the ``hand`` resource): ``*jump-up``, ``*jump-down``,
``*jump-right``, ``*jump-left``, each ``from over to``: the peg on ``from`` jumps the peg on
``over`` into the hole ``to``, removing it; refused, as PegEnv warns, when ``from`` or ``over``
has no peg, ``to`` is not empty, or the three cells are not in a line in that direction (up is
towards row 1). Layouts are written row by row, rows separated by ``/``, ``o`` a peg and ``.`` a
hole: the default ``o.oo/oooo/oooo/oooo`` is PegEnv's 4 x 4 board with C12 empty. The world has no
problem of its own (PegEnv gives none). Goal predicates: ``(peg c)``, ``(hole c)``, ``(cell c)``,
``(pegs-left n)`` (n pegs remain).
"""

from __future__ import annotations

from .base import FLAG, INT, Refused, World, WorldError

DIRECTIONS = {"*jump-up": (-1, 0), "*jump-down": (1, 0), "*jump-right": (0, 1), "*jump-left": (0, -1)}


def board_percepts(layout: str) -> list[tuple[str, str, dict]]:
    rows = [r.strip().lower() for r in layout.strip().split("/")]
    if (len({len(r) for r in rows}) != 1 or not rows[0] or len(rows) > 9 or len(rows[0]) > 9
            or any(ch not in "o." for r in rows for ch in r)):
        raise WorldError(f"cannot read the board `{layout}`: rows of equal length (at most 9) separated by `/`, "
                         "`o` a peg and `.` a hole, e.g. o.oo/oooo/oooo/oooo")
    return [("cell", f"c{r}{c}", {"peg?": True if ch == "o" else None, "row": r, "col": c})
            for r, row in enumerate(rows, start=1) for c, ch in enumerate(row, start=1)]


class PegSolitaire(World):
    """Pegs on a board of cells; a peg jumps a neighbour into a hole, removing it."""

    NAME = "peg-solitaire"
    RESOURCE = "hand"
    ACTIONS = {name: (3, 3) for name in DIRECTIONS}
    SCHEMA = {"cell": {"peg?": FLAG, "row": INT, "col": INT}}
    PREDICATES = {"peg": 1, "hole": 1, "cell": 1, "pegs-left": 1}

    def _jump(self, direction: str, source, over, target) -> None:
        word = direction.removeprefix("*jump-")
        source, over, target = (self.need(source, "cell", "FROM"), self.need(over, "cell", "OVER"),
                                self.need(target, "cell", "TO"))
        if not self.get(source, "peg?"):
            raise Refused(f"FROM cell {source} does not have a peg")
        if not self.get(over, "peg?"):
            raise Refused(f"OVER cell {over} does not have a peg")
        if self.get(target, "peg?"):
            raise Refused(f"TO cell {target} is not empty")
        dr, dc = DIRECTIONS[direction]
        for a, b, what in ((source, over, f"OVER cell {over}"), (over, target, f"TO cell {target}")):
            if (self.get(b, "row") - self.get(a, "row"), self.get(b, "col") - self.get(a, "col")) != (dr, dc):
                raise Refused(f"{what} is not the {word} neighbour of {a}")
        self.set(source, "peg?", None)
        self.set(over, "peg?", None)
        self.set(target, "peg?", True)

    def _act_jump_up(self, *cells) -> None:
        self._jump("*jump-up", *cells)

    def _act_jump_down(self, *cells) -> None:
        self._jump("*jump-down", *cells)

    def _act_jump_right(self, *cells) -> None:
        self._jump("*jump-right", *cells)

    def _act_jump_left(self, *cells) -> None:
        self._jump("*jump-left", *cells)

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for c in self.of_type("cell"):
            out.add(("cell", c))
            out.add(("peg", c) if self.get(c, "peg?") else ("hole", c))
        out.add(("pegs-left", sum(1 for f in out if f[0] == "peg")))
        return out
