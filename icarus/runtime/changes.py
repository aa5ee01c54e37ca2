"""What changed since the last cycle, exactly: percept columns and clause outputs.

Contract: :class:`PerceptColumns` is made with the (type, attribute) columns a program's concepts
read; ``changed(index)`` returns the keys whose column differs from the last cycle's: ``(type,
NAME)`` for the names of the percepts of a type in order (so also their number and order),
``(type, attr)`` for one attribute's canonical values in that order (a missing attribute is a
value of its own), ``(type, attr, "raw")`` for the environment's own values (what a quoted string
in a pattern is compared with). :func:`fingerprint` gives a clause's output (lists of values or
of tuples of values) a form that is equal exactly when the values are: ``==`` alone would take
``1`` for ``1.0`` and ``0.0`` for ``-0.0``, which print (and may compute) differently. A
clause's output (``(arguments, degrees)``) that is :func:`plain` needs no fingerprint: ``==``
with it tells another output apart exactly so (:func:`same_as_plain`).

Why this is enough to reuse a clause's output (``Inference.run``): a clause's beliefs, their
degrees and the order it derives them in depend only on the percepts of its patterns' types --
their names, order and the attributes the patterns mention -- and the relations it reads; if none
of those changed, running it again would derive exactly what it derived last cycle.
"""

from __future__ import annotations

import marshal
from math import copysign
from itertools import repeat
from operator import attrgetter, is_, itemgetter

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


def plain(record: tuple) -> bool:
    """Whether a clause's output ``record`` (a list of argument tuples, a list of degrees) is
    told apart from another by ``==`` exactly as :func:`fingerprint` would tell them apart (see
    :func:`same_as_plain`): its arguments hold only strings and None, its degrees only floats
    other than zero and NaN. Arguments are canonical values (exact ``str``, ``int``, ``float``,
    None): one equals a string only if it is that string, None only if it is None; an exact float
    equal to a float other than zero and NaN has its very bits."""
    args, degrees = record
    for values in args:
        for v in values:
            if type(v) is not str and v is not None:
                return False
    for d in degrees:
        if type(d) is not float or d == 0 or d != d:
            return False
    return True


def same_as_plain(record: tuple, last: tuple) -> bool:
    """Whether a clause's output ``record`` is exactly ``last``, a :func:`plain` output, as their
    fingerprints would tell: equal, and its degrees floats (``1`` equals ``1.0``)."""
    if record != last:
        return False
    for d in record[1]:
        if type(d) is not float:
            return False
    return True


class PerceptColumns:
    """The columns of this cycle's percepts that the program reads, against last cycle's."""

    def __init__(self, columns: dict[str, set[str]], raw: dict[str, set[str]]) -> None:
        self.columns = {t: sorted(a) for t, a in sorted(columns.items())}
        self.raw = {t: sorted(a) for t, a in sorted(raw.items())}
        # (type, raw?, attributes, their keys, a getter of their values from a dict in that order)
        self._tables = [(type_, raw, attrs, [(type_, a, "raw") if raw else (type_, a) for a in attrs],
                         itemgetter(*attrs) if attrs else None)
                        for raw, table in ((False, self.columns), (True, self.raw)) for type_, attrs in table.items()]
        self._last: dict[tuple, tuple] = {}  # (type, raw?) -> last cycle's (_ONE, name, row) or (_COLUMNS, names, columns)

    def forget(self) -> None:
        """Compare the next cycle with nothing, as the first one: every column counts as changed."""
        self._last = {}

    def changed(self, index) -> set[tuple]:
        """The keys (see the module docstring) whose column is not exactly last cycle's.

        Each column (a type's names, or one attribute's values in the percepts' order) is
        compared with last cycle's exactly as ``marshal`` tells values apart (type and every bit
        of a float, so ``1`` is not ``1.0`` nor ``0.0`` ``-0.0``). A column of canonical values
        is kept as a tuple: one that is not ``==`` to last cycle's changed (a NaN not the very
        same object counts as changed too), one that is has its values compared by
        :func:`_exact` (the very same objects, mostly: observe gives one string object for one
        environment string; else as marshal writes them). A column of the environment's raw
        values is compared as marshal writes it. A type of one percept (canonical values) has
        its values compared one by one, by :func:`_same`. When a type's names changed, every
        clause that reads the type reads its names, so all its columns count as changed."""
        out: set[tuple] = set()
        last = self._last
        now: dict[tuple, tuple] = {}
        by_type = index.by_type
        for type_, raw, attrs, keys, get in self._tables:
            percepts = by_type.get(type_, ())
            if len(percepts) == 1 and not raw and get is not None:
                # One percept (the agent itself, mostly): its values one by one, no columns to make
                p = percepts[0]
                values = p.attrs
                try:
                    row = get(values)
                except KeyError:  # an attribute missing: a value of its own
                    row = tuple([values.get(a, ...) for a in attrs])
                else:
                    if len(attrs) == 1:
                        row = (row,)
                now[(type_, raw)] = _ONE, p.name, row
                old = last.get((type_, raw))
                if old is None or old[0] is not _ONE or (p.name is not old[1] and not _same(p.name, old[1])):
                    out.add((type_, NAME))
                    out.update(keys)
                else:
                    for key, value, was in zip(keys, row, old[2]):
                        if value is not was and (value != was or not _same(value, was)):
                            out.add(key)
                continue
            names = tuple(map(_NAME, percepts))
            columns = [] if get is None else _columns(percepts, get, attrs, raw)
            if raw:
                try:
                    columns = list(map(marshal.dumps, columns, _TWOS))
                except ValueError:  # a raw value marshal cannot write (an environment's own number type)
                    columns = None
            now[(type_, raw)] = _COLUMNS, names, columns
            old = last.get((type_, raw))
            if old is None or old[0] is not _COLUMNS or columns is None or old[2] is None or \
                    names != old[1] or not _exact(names, old[1]):
                if not raw:
                    out.add((type_, NAME))
                out.update(keys)
            else:  # (no percepts: no columns, and the names tell whether there were some last cycle)
                for key, column, was in zip(keys, columns, old[2]):
                    if column != was or not raw and not _exact(column, was):
                        out.add(key)
        self._last = now
        return out


def _columns(percepts: list, get, attrs: list, raw: bool) -> list[tuple]:
    """The columns of ``attrs`` (their ``get``) over ``percepts`` in order, as tuples of their
    canonical values (``raw``: the environment's own); a missing attribute is ``...``."""
    source = _RAW if raw else _ATTRS
    try:
        rows = list(map(get, map(source, percepts)))
    except KeyError:  # an attribute missing from some percept: a value of its own
        rows = [tuple([d.get(a, ...) for a in attrs]) for d in map(source, percepts)]
        if len(attrs) == 1:
            rows = [row[0] for row in rows]
    return [tuple(rows)] if len(attrs) == 1 else list(zip(*rows))


def _exact(column: tuple, was: tuple) -> bool:
    """Whether two ``==`` columns of canonical values are the same values as marshal tells them
    apart: the very same objects, or the same writing."""
    return all(map(is_, column, was)) or marshal.dumps(column, 2) == marshal.dumps(was, 2)


def _same(value, was) -> bool:
    """Whether two canonical values (exact ``str``, ``int``, ``float`` or None) are the same value
    as marshal tells them apart: equal, of one type, and a zero float of the same sign (``==``
    alone takes ``1`` for ``1.0`` and ``0.0`` for ``-0.0``; equal floats that are not zero have
    the same bits)."""
    return value == was and type(value) is type(was) and \
        (type(value) is not float or value != 0 or copysign(1.0, value) == copysign(1.0, was))


_ONE, _COLUMNS = "one percept", "columns"  # how a type's entry of last cycle is kept

_ATTRS = attrgetter("attrs")
_RAW = attrgetter("raw")
_NAME = attrgetter("name")
_TWOS = repeat(2)  # marshal's version 2 for every column (no references: equal values, equal bytes)
