"""What changed since the last cycle, exactly: percept columns and clause outputs.

Contract: :class:`PerceptColumns` is made with the (type, attribute) columns a program's concepts
read; ``changed(index)`` returns the keys whose column differs from the last cycle's: ``(type,
NAME)`` for the names of the percepts of a type in order (so also their number and order),
``(type, attr)`` for one attribute's canonical values in that order (a missing attribute is a
value of its own), ``(type, attr, "raw")`` for the environment's own values (what a quoted string
in a pattern is compared with). :func:`same_values` compares two lists of values or of tuples of
values exactly: ``==`` alone would take ``1`` for ``1.0`` and ``0.0`` for ``-0.0``, which print (and
may compute) differently.

Why this is enough to reuse a clause's output (``Inference.run``): a clause's beliefs, their
degrees and the order it derives them in depend only on the percepts of its patterns' types --
their names, order and the attributes the patterns mention -- and the relations it reads; if none
of those changed, running it again would derive exactly what it derived last cycle.
"""

from __future__ import annotations

import marshal
import math
from .store import NAME

def same_values(xs: list, ys: list) -> bool:
    """True when ``xs`` and ``ys`` hold the same values in the same order, as the runtime tells
    values apart: same types (``1`` is not ``1.0``), zeros of the same sign; elements may be
    tuples of values (a clause's derived arguments)."""
    if xs != ys:
        return False
    if xs and type(xs[0]) is tuple:
        xs = [v for t in xs for v in t]
        ys = [v for t in ys for v in t]
    return _exactly(xs, ys)


def _exactly(xs: list, ys: list) -> bool:
    """For ``xs == ys``: also the same types, and zeros of the same sign (of any kind of number)."""
    if list(map(type, xs)) != list(map(type, ys)):
        return False
    if 0 in xs:
        return [math.copysign(1.0, v) for v in xs if v == 0] == [math.copysign(1.0, v) for v in ys if v == 0]
    return True


class PerceptColumns:
    """The columns of this cycle's percepts that the program reads, against last cycle's."""

    def __init__(self, columns: dict[str, set[str]], raw: dict[str, set[str]]) -> None:
        self.columns = {t: sorted(a) for t, a in sorted(columns.items())}
        self.raw = {t: sorted(a) for t, a in sorted(raw.items())}
        self._last: dict[tuple, tuple] = {}

    def changed(self, index) -> set[tuple]:
        """The keys (see the module docstring) whose column is not exactly last cycle's.

        Values are compared as ``marshal`` writes them (type and every bit of a float, so ``1``
        is not ``1.0`` nor ``0.0`` ``-0.0``). A type's names come first: when they changed, every
        clause that reads the type reads its names, so its attributes need no comparing. Else all
        its columns at once, and only when they differ one by one."""
        out: set[tuple] = set()
        last = self._last
        now: dict[tuple, tuple] = {}
        by_type = index.by_type
        dumps = marshal.dumps
        for raw, table in ((False, self.columns), (True, self.raw)):
            for type_, attrs in table.items():
                percepts = by_type.get(type_, ())
                if raw:
                    values = [p.raw.get(a, ...) for p in percepts for a in attrs]
                else:
                    values = [p.attrs.get(a, ...) for p in percepts for a in attrs]
                try:
                    names = dumps([p.name for p in percepts], 2)
                    blob = dumps(values, 2)
                except ValueError:  # a raw value marshal cannot write (an environment's own number type)
                    names = blob = None
                now[(type_, raw)] = names, blob, values
                old = last.get((type_, raw))
                if old is None or names is None or names != old[0]:
                    if not raw:
                        out.add((type_, NAME))
                    out.update((type_, a, "raw") if raw else (type_, a) for a in attrs)
                    continue
                if blob == old[1]:
                    continue
                k = len(attrs)
                before = old[2]
                for j, a in enumerate(attrs):
                    column, was = values[j::k], before[j::k]
                    if column != was or dumps(column, 2) != dumps(was, 2):
                        out.add((type_, a, "raw") if raw else (type_, a))
        self._last = now
        return out
