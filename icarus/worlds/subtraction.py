"""Multi-column subtraction on paper (the snapshot's v3.1 subenv.lisp).

Percepts, one per column, C1 the units, as in subenv::

    (column C1 xpos 1 top 5 bottom 7 below nil decremented nil)

``xpos`` counts columns from the right (1 = units), so the column to the left of ``c`` has
``xpos + 1``; ``bottom`` is nil where the lower number has no digit; ``below`` is nil until the
column's difference is written; ``decremented`` is t once one was taken from the top. Actions (the
``pencil`` resource): ``*find-diff col`` (writes top - bottom, a nil bottom counting as 0; refused
while top < bottom), ``*sub-one col`` (refused, as subenv warns, when the top is not positive or the
column was already decremented) and ``*add-ten col``.

Goal predicates: ``(column c)``, ``(processed c)``, ``(unprocessed c)``, ``(decremented c)``,
``(all-processed)``. The world's problem is ``((all-processed))``; :meth:`answer` reads the result.
"""

from __future__ import annotations

from .base import FLAG, INT, Refused, World, WorldError

OPT_INT = "integer or nil"
TASKS = {1: (45, 32), 2: (45, 17), 3: (40, 17), 4: (805, 237), 5: (2005, 237)}  # subenv's columns1* .. columns5*


def parse_problem(text: str) -> tuple[int, int]:
    top, dash, bottom = str(text).partition("-")
    if not (dash and top.strip().isdigit() and bottom.strip().isdigit()):
        raise WorldError(f"cannot read the problem `{text}`: expected TOP-BOTTOM, e.g. 805-237")
    return int(top), int(bottom)


def column_percepts(top: int, bottom: int) -> list[tuple[str, str, dict]]:
    if top < bottom or bottom < 0:
        raise WorldError(f"the problem {top}-{bottom} must be TOP-BOTTOM with top >= bottom >= 0")
    tops, bottoms = str(top)[::-1], str(bottom)[::-1]
    return [("column", f"c{i + 1}", {"xpos": i + 1, "top": int(t),
                                      "bottom": int(bottoms[i]) if i < len(bottoms) else None,
                                      "below": None, "decremented": None})
            for i, t in enumerate(tops)]


class Subtraction(World):
    """A subtraction problem written in columns, solved one pencil stroke at a time."""

    NAME = "subtraction"
    RESOURCE = "pencil"
    ACTIONS = {"*find-diff": (1, 1), "*sub-one": (1, 1), "*add-ten": (1, 1)}
    SCHEMA = {"column": {"xpos": INT, "top": INT, "bottom": OPT_INT, "below": OPT_INT, "decremented": FLAG}}
    PREDICATES = {"column": 1, "processed": 1, "unprocessed": 1, "decremented": 1, "all-processed": 0}

    def check_state(self) -> str | None:
        for c in self.of_type("column"):
            for attr in ("bottom", "below"):
                value = self.get(c, attr)
                if value is not None and (not isinstance(value, int) or isinstance(value, bool)):
                    return f"column {c}: `{attr}` must be an integer or nil, not `{value}`"
        xs = sorted(self.get(c, "xpos") for c in self.of_type("column"))
        if xs != list(range(1, len(xs) + 1)):
            return f"the columns' xpos must be 1, 2, ... without gaps, not {xs}"
        return None

    def _act_find_diff(self, col) -> None:
        col = self.need(col, "column")
        top, bottom = self.get(col, "top"), self.get(col, "bottom") or 0
        if top < bottom:
            raise Refused(f"the top of {col} ({top}) is less than its bottom ({bottom}); borrow first")
        self.set(col, "below", top - bottom)

    def _act_sub_one(self, col) -> None:
        col = self.need(col, "column")
        if self.get(col, "top") < 1:
            raise Refused(f"the top of {col} is not positive")
        if self.get(col, "decremented"):
            raise Refused(f"{col} was already decremented")
        self.set(col, "top", self.get(col, "top") - 1)
        self.set(col, "decremented", True)

    def _act_add_ten(self, col) -> None:
        col = self.need(col, "column")
        self.set(col, "top", self.get(col, "top") + 10)

    def columns(self) -> list[str]:
        return sorted(self.of_type("column"), key=lambda c: self.get(c, "xpos"))

    def answer(self) -> int | None:
        """The number written below the line, once every column has its difference."""
        below = [self.get(c, "below") for c in self.columns()]
        if any(b is None for b in below) or any(b < 0 or b > 9 for b in below[:-1]):
            return None
        return sum(b * 10 ** i for i, b in enumerate(below))

    def numbers(self) -> tuple[int, int] | None:
        """The problem as given, when the world was made from one."""
        return self.args.get("problem")

    def facts(self) -> set[tuple]:
        out: set[tuple] = set()
        for c in self.of_type("column"):
            out.add(("column", c))
            out.add(("processed", c) if self.get(c, "below") is not None else ("unprocessed", c))
            if self.get(c, "decremented"):
                out.add(("decremented", c))
        if not any(f[0] == "unprocessed" for f in out):
            out.add(("all-processed",))
        return out

    def describe(self) -> str:
        numbers, answer = self.numbers(), self.answer()
        if numbers is None:
            return f"the answer is {answer if answer is not None else '?'}"
        return f"{numbers[0]} - {numbers[1]} = {answer if answer is not None else '?'}"
