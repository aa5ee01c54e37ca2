"""What changed since the last cycle, exactly: percept columns and clause outputs.

Contract: :class:`PerceptColumns` is made with the (type, attribute) columns a program's concepts
read; ``changed(index)`` returns the keys whose column differs from the last cycle's: ``(type,
NAME)`` for the names of the percepts of a type in order (so also their number and order),
``(type, attr)`` for one attribute's canonical values in that order (a missing attribute is a
value of its own), ``(type, attr, "raw")`` for the environment's own values (what a quoted string
in a pattern is compared with). :func:`fingerprint` gives a clause's output (lists of values or
of tuples of values) a form that is equal exactly when the values are: ``==`` alone would take
``1`` for ``1.0`` and ``0.0`` for ``-0.0``, which print (and may compute) differently.

Why this is enough to reuse a clause's output (``Inference.run``): a clause's beliefs, their
degrees and the order it derives them in depend only on the percepts of its patterns' types --
their names, order and the attributes the patterns mention -- and the relations it reads; if none
of those changed, running it again would derive exactly what it derived last cycle.
"""

from __future__ import annotations

import marshal

from .store import NAME


def fingerprint(values) -> bytes | None:
    """``values`` (lists and tuples of values, e.g. a clause's derived arguments and degrees) as
    ``marshal`` writes them: two fingerprints are equal exactly when the values are the same as
    the runtime tells values apart (same types, so ``1`` is not ``1.0`` nor ``True``; every bit of
    a float, so ``0.0`` is not ``-0.0``; same order). None when marshal cannot write a value (an
    environment's own type): such values count as changed every time."""
    try:
        return marshal.dumps(values, 2)
    except ValueError:
        return None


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
