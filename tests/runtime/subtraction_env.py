"""A paper-and-pencil subtraction problem as an environment for programs/subtraction.icr."""

from __future__ import annotations


class SubtractionEnv:
    """Columns of ``top - bottom`` (right to left c1, c2, ...); actions edit the page."""

    def __init__(self, top: int, bottom: int) -> None:
        digits = len(str(top))
        self.tops = [int(d) for d in reversed(str(top))]
        self.bottoms = [int(d) for d in reversed(str(bottom).rjust(digits, "0"))]
        self.results: list[int | None] = [None] * digits
        self.pending: list[tuple[str, tuple]] = []
        self.history: list[tuple[str, tuple]] = []

    def name(self, i: int) -> str:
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
            i = int(args[0][1:]) - 1
            if name == "*write-difference":
                self.results[i] = args[1]
            elif name == "*decrement":
                self.tops[i] -= 1
            elif name == "*add-ten":
                self.tops[i] += 10
            self.history.append((name, args))
        self.pending = []

    def answer(self) -> int | None:
        if any(r is None for r in self.results):
            return None
        return int("".join(str(r) for r in reversed(self.results)))
