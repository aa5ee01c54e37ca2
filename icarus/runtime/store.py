"""Working memories for one inference: percepts indexed for joins, and beliefs by predicate.

Contract: a :class:`PerceptIndex` holds one cycle's observed percepts by type, plus the hash
indexes the compiled plans look up (built on first use each cycle), by ``(type, attributes)``
with ``NAME`` for the percept's name, on one attribute or several at once (composite keys). A
:class:`Relation` holds the beliefs of one predicate as ``{args: degree}`` plus hash indexes on
the argument positions the plans join on (one or several); adding keeps the highest degree.
"""

from __future__ import annotations

from typing import Iterable

NAME = "#name"  # the index key for a percept's name


class PerceptIndex:
    """Percepts of one cycle, by type and by the (type, attributes) keys plans look up."""

    __slots__ = ("percepts", "by_type", "by_attr", "_integral")

    def __init__(self, observed: list) -> None:
        self.percepts = observed
        by_type: dict[str, list] = {}
        type_ = group = None
        for p in observed:  # an environment lists a type's percepts together, mostly
            if p.type != type_:
                type_ = p.type
                group = by_type.get(type_)
                if group is None:
                    group = by_type[type_] = []
            group.append(p)
        self.by_type = by_type
        self.by_attr: dict[tuple, dict] = {}
        self._integral: dict[tuple, bool] = {}

    def lookup(self, type_: str, attrs: tuple[str, ...], key) -> list:
        """Percepts of ``type_`` whose ``attrs`` (``NAME`` for the name) equal ``key`` -- a value
        for one attribute, a tuple for several; the index is built on first use each cycle."""
        index = self.by_attr.get((type_, attrs))
        if index is None:
            index = self._build(type_, attrs)
        return index.get(key, _EMPTY)

    def integral(self, type_: str, attrs: frozenset) -> bool:
        """True when no percept of ``type_`` has a non-integer number at one of ``attrs``
        (solved arithmetic keys are exact only then)."""
        known = self._integral.get((type_, attrs))
        if known is None:
            known = True
            for p in self.by_type.get(type_, ()):
                values = p.attrs
                for a in attrs:
                    v = values.get(a)
                    if type(v) is float or (v is not None and type(v) is not int and type(v) is not str):
                        known = False
                        break
                if not known:
                    break
            self._integral[(type_, attrs)] = known
        return known

    def _build(self, type_: str, attrs: tuple[str, ...]) -> dict:
        # Most indexes are on one attribute, the name or two attributes, over a few percepts:
        # each of those has a loop of its own (a key put together part by part costs more).
        index: dict = {}
        percepts = self.by_type.get(type_, ())
        n = len(attrs)
        if n == 1 or (n == 2 and NAME not in attrs):
            if n == 2:
                first, second = attrs
            else:
                first, second, name = attrs[0], None, attrs[0] == NAME
            for p in percepts:
                if second is not None:
                    values = p.attrs
                    try:
                        key = (values[first], values[second])
                    except KeyError:  # a percept without one of the attributes is in no bucket
                        continue
                elif name:
                    key = p.name
                else:
                    key = p.attrs.get(first, _MISSING)
                    if key is _MISSING:
                        continue
                bucket = index.get(key)
                if bucket is None:
                    index[key] = [p]
                else:
                    bucket.append(p)
        else:
            for p in percepts:
                values = p.attrs
                parts = []
                for attr in attrs:
                    if attr == NAME:
                        parts.append(p.name)
                    else:
                        v = values.get(attr, _MISSING)
                        if v is _MISSING:
                            break
                        parts.append(v)
                else:
                    key = tuple(parts)
                    bucket = index.get(key)
                    if bucket is None:
                        index[key] = [p]
                    else:
                        bucket.append(p)
        self.by_attr[(type_, attrs)] = index
        return index


_MISSING = object()


class Relation:
    """The beliefs of one predicate: ``facts`` maps an argument tuple to its degree."""

    __slots__ = ("facts", "indexes")

    def __init__(self, index_positions: Iterable[tuple[int, ...]] = ()) -> None:
        self.facts: dict[tuple, float] = {}
        # (most relations are made with none: a clause's first belief makes its relation)
        self.indexes: dict[tuple[int, ...], dict] = {pos: {} for pos in index_positions} if index_positions else {}

    def add(self, args: tuple, degree: float) -> bool:
        """Add a belief, keeping the highest degree; True when it is new or its degree rose."""
        facts = self.facts
        old = facts.get(args)
        if old is not None:
            if degree > old:
                facts[args] = degree
                return True
            return False
        facts[args] = degree
        for positions, index in self.indexes.items():
            key = args[positions[0]] if len(positions) == 1 else tuple(args[i] for i in positions)
            bucket = index.get(key)
            if bucket is None:
                index[key] = [args]
            else:
                bucket.append(args)
        return True

    def lookup(self, positions: tuple[int, ...], key) -> list:
        """Argument tuples whose values at ``positions`` equal ``key`` (a value for one position).

        An index is built on first use and maintained by :meth:`add` from then on.
        """
        index = self.indexes.get(positions)
        if index is None:
            index = {}
            for args in self.facts:
                k = args[positions[0]] if len(positions) == 1 else tuple(args[i] for i in positions)
                bucket = index.get(k)
                if bucket is None:
                    index[k] = [args]
                else:
                    bucket.append(args)
            self.indexes[positions] = index
        return index.get(key, _EMPTY)

    def __len__(self) -> int:
        return len(self.facts)


_EMPTY: list = []
