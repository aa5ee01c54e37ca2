"""Tower of Hanoi (the snapshot's tohenv.lisp).

Percepts, as in tohenv::

    (peg pegA xpos 10 ypos 0 width 1 height 1 pegheight 5)
    (disk disk1 xpos 10 ypos 3 width 2 height 1)

Pegs pega, pegb, pegc stand at x 10, 20, 30 with a base of height 1; disk ``diskI`` is ``2I`` wide,
so disk1 is the smallest; a disk is on the peg whose x it has, resting on the base or on the disk
below it. Action (the ``hand`` resource): ``*move disk from to``, refused (as tohenv warns) when the
disk is not the top disk of ``from`` or is wider than the top disk of ``to``.

Goal predicates: ``(peg p)``, ``(disk d)``, ``(on-peg d p)``, ``(on-disk d1 d2)`` (d1 directly on
d2), ``(smaller-than d1 d2)``.
"""

from __future__ import annotations

from .base import NUMBER, Refused, World

PEGS = (("pega", 10), ("pegb", 20), ("pegc", 30))


def tower_percepts(disks: int) -> list[tuple[str, str, dict]]:
    """All ``disks`` disks on pega, largest at the bottom (tohenv's state2* .. state4* for 2 .. 4)."""
    out = [("peg", name, {"xpos": x, "ypos": 0, "width": 1, "height": 1, "pegheight": max(5, disks)})
           for name, x in PEGS]
    for i in range(1, disks + 1):
        out.append(("disk", f"disk{i}", {"xpos": 10, "ypos": disks - i + 1, "width": 2 * i, "height": 1}))
    return out


class TowerOfHanoi(World):
    """Disks on three pegs, moved one at a time, never a wider one onto a narrower one."""

    NAME = "tower-of-hanoi"
    RESOURCE = "hand"
    ACTIONS = {"*move": (3, 3)}
    SCHEMA = {"peg": {"xpos": NUMBER, "ypos": NUMBER, "width": NUMBER, "height": NUMBER, "pegheight": NUMBER},
              "disk": {"xpos": NUMBER, "ypos": NUMBER, "width": NUMBER, "height": NUMBER}}
    PREDICATES = {"peg": 1, "disk": 1, "on-peg": 2, "on-disk": 2, "smaller-than": 2}

    def check_state(self) -> str | None:
        xs = {self.get(p, "xpos"): p for p in self.of_type("peg")}
        for d in self.of_type("disk"):
            if self.get(d, "xpos") not in xs:
                return f"disk {d} is at x {self.get(d, 'xpos')}, where no peg stands (pegs at {', '.join(map(str, xs))})"
        return None

    def peg_of(self, disk: str) -> str | None:
        x = self.get(disk, "xpos")
        return next((p for p in self.of_type("peg") if self.get(p, "xpos") == x), None)

    def top(self, peg: str) -> str | None:
        """The highest disk on ``peg`` (tohenv's highest-disk-with-xpos)."""
        on = [d for d in self.of_type("disk") if self.get(d, "xpos") == self.get(peg, "xpos")]
        return max(on, key=lambda d: self.get(d, "ypos"), default=None)

    def _act_move(self, disk, source, target) -> None:
        disk = self.need(disk, "disk")
        source, target = self.need(source, "peg", "from"), self.need(target, "peg", "to")
        if self.top(source) != disk:
            where = self.peg_of(disk)
            raise Refused(f"{disk} is not the top disk of {source}"
                          + (f" ({disk} is on {where})" if where != source else f" ({self.top(source)} is)"))
        if source == target:
            raise Refused(f"{disk} is already on {target}")
        top = self.top(target)
        if top is not None and not self.get(disk, "width") < self.get(top, "width"):
            raise Refused(f"{disk} is too large to move onto {top} of {target}")
        y = (self.get(top, "ypos") + self.get(top, "height") if top is not None
             else self.get(target, "ypos") + self.get(target, "height"))
        self.set(disk, "xpos", self.get(target, "xpos"))
        self.set(disk, "ypos", y)

    def facts(self) -> set[tuple]:
        pegs, disks = self.of_type("peg"), self.of_type("disk")
        out: set[tuple] = {("peg", p) for p in pegs} | {("disk", d) for d in disks}
        for d in disks:
            p = self.peg_of(d)
            if p is not None:
                out.add(("on-peg", d, p))
            for e in disks:
                if self.get(d, "width") < self.get(e, "width"):
                    out.add(("smaller-than", d, e))
                if (d != e and self.get(d, "xpos") == self.get(e, "xpos")
                        and self.get(d, "ypos") == self.get(e, "ypos") + self.get(e, "height")):
                    out.add(("on-disk", d, e))
        return out
