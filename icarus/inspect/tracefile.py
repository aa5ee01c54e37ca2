"""Reading a JSON-lines trace written by ``icarus run --trace-json``.

Contract: :func:`read_trace` returns a :class:`Trace` (the header dict, the cycle dicts in order,
the summary dict or None) or raises :class:`TraceError` whose message names the line that is wrong
and what was expected. The format (docs/trace.md): one ``{"type": "header", ...}`` line, one
``{"type": "cycle", ...}`` line per cycle, and an optional final ``{"type": "summary", ...}``.
Unknown line types are ignored so that newer writers stay readable; a cycle line without the
fields the viewers need is an error, not a silent gap. The fields the viewers read (the header's
``map``, each cycle's ``world``, ``goals``, ``actions``, ``events``, ``beliefs``) are checked for
their types here, so a trace that is valid JSON with a wrong type (``"x": "east"``, a missing
``"rect"``) is a TraceError naming the line and the field, not a crash in a viewer.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable


class TraceError(ValueError):
    """A trace file cannot be read; the message says where and why."""


@dataclass
class Trace:
    """One recorded run: its header, its cycles in order, and its summary when it has one."""

    header: dict[str, Any]
    cycles: list[dict[str, Any]] = field(default_factory=list)
    summary: dict[str, Any] | None = None

    @property
    def map(self) -> dict[str, Any] | None:
        return self.header.get("map")

    @property
    def is_city(self) -> bool:
        """Whether this is a run in the city simulator: a header ``map`` with street segments to draw
        (a trace of another environment, such as a classic program's world, has none)."""
        m = self.map
        return isinstance(m, dict) and bool(m.get("segments"))


def read_trace(path: str | Path) -> Trace:
    """Read and check a trace file; raise :class:`TraceError` on any problem."""
    path = Path(path)
    try:
        with path.open(encoding="utf-8") as handle:
            return parse_trace(handle, str(path))
    except OSError as error:
        raise TraceError(f"{path}: cannot read: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise TraceError(f"{path}: not a text file (expected JSON lines)") from None


def parse_trace(lines: Iterable[str], name: str = "<trace>") -> Trace:
    """Parse trace lines (see module docstring)."""
    header: dict[str, Any] | None = None
    trace: Trace | None = None
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as error:
            raise TraceError(f"{name}:{number}: not valid JSON ({error.msg})") from None
        except RecursionError:
            raise TraceError(f"{name}:{number}: JSON nested too deeply to be a trace line") from None
        if not isinstance(record, dict) or "type" not in record:
            raise TraceError(f"{name}:{number}: expected an object with a \"type\" field")
        kind = record["type"]
        if header is None:
            if kind != "header":
                raise TraceError(f"{name}:{number}: the first line must be the header "
                                 f"(type \"header\"), found type {kind!r}")
            _check_shape(record, HEADER, name, number)
            header = record
            trace = Trace(header)
        elif kind == "cycle":
            _check_cycle(record, name, number)
            _check_shape(record, CYCLE, name, number)
            trace.cycles.append(record)
        elif kind == "summary":
            trace.summary = record
    if trace is None:
        raise TraceError(f"{name}: empty trace (no header line)")
    return trace


def _check_cycle(record: dict, name: str, number: int) -> None:
    if not isinstance(record.get("cycle"), int):
        raise TraceError(f"{name}:{number}: cycle line without an integer \"cycle\" field")
    for key in ("goals", "actions"):
        if not isinstance(record.get(key, []), list):
            raise TraceError(f"{name}:{number}: \"{key}\" must be a list")
    for goal in record.get("goals", []):
        if not isinstance(goal, dict) or "goal" not in goal:
            raise TraceError(f"{name}:{number}: each goal needs a \"goal\" field")


# ---------------------------------------------------------------------------- field types
# A shape is a function (value, where) that raises _Bad; where is the field's path, e.g. map.segments[2].from.


class _Bad(Exception):
    def __init__(self, where: str, expected: str, value: Any, missing: bool = False) -> None:
        super().__init__(where)
        self.where, self.expected, self.value, self.missing = where, expected, value, missing


def _shown(value: Any) -> str:
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _number(value: Any, where: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _Bad(where, "a finite number", value)


def _anything(value: Any, where: str) -> None:
    pass


def _numbers(count: int | None = None):
    def check(value: Any, where: str) -> None:
        if not isinstance(value, list) or (count is not None and len(value) != count):
            raise _Bad(where, f"a list of {count} numbers" if count else "a list of numbers", value)
        for i, item in enumerate(value):
            _number(item, f"{where}[{i}]")
    return check


def _list_of(item_shape, or_none: bool = False):
    def check(value: Any, where: str) -> None:
        if value is None and or_none:
            return
        if not isinstance(value, list):
            raise _Bad(where, "a list", value)
        for i, item in enumerate(value):
            item_shape(item, f"{where}[{i}]")
    return check


def _object(required: dict | None = None, optional: dict | None = None, or_none: bool = False):
    required, optional = required or {}, optional or {}

    def check(value: Any, where: str) -> None:
        if value is None and or_none:
            return
        if not isinstance(value, dict):
            raise _Bad(where, "an object", value)
        for key, shape in required.items():
            if key not in value:
                raise _Bad(f"{where}.{key}", "", None, missing=True)
            shape(value[key], f"{where}.{key}")
        for key, shape in optional.items():
            if key in value:
                shape(value[key], f"{where}.{key}")
    return check


def _rows(row_shape):
    """A list of objects (other items are skipped by the viewers) or an object of equal columns."""
    def check(value: Any, where: str) -> None:
        if isinstance(value, list):
            for i, row in enumerate(value):
                if isinstance(row, dict):
                    row_shape(row, f"{where}[{i}]")
        elif isinstance(value, dict) and value and all(isinstance(v, list) for v in value.values()):
            for i in range(min(len(v) for v in value.values())):
                row_shape({k: col[i] for k, col in value.items()}, f"{where}[{i}]")
    return check


_MOVING = _object(optional={"x": _number, "y": _number, "heading": _number})
MAP = _object(optional={
    "half_width": _number, "lanes": _number, "lane_width": _number,
    "segments": _list_of(_object(required={"from": _numbers(2), "to": _numbers(2)})),
    "intersections": _list_of(_object(required={"x": _number, "y": _number})),
    "lane_lines": _list_of(_object(required={"line": _numbers()})),
    "sidewalks": _list_of(_object(required={"outer": _numbers(4)}, optional={"width": _number})),
    "crosswalks": _list_of(_object(required={"rect": _numbers()})),
    "buildings": _list_of(_object(required={"rect": _numbers()})),
}, or_none=True)
WORLD = _object(optional={"agent": _anything, "self": _anything, "me": _anything,
                          "cars": _rows(_MOVING), "pedestrians": _rows(_MOVING), "peds": _rows(_MOVING)},
                or_none=True)
HEADER = _object(optional={"map": MAP})
CYCLE = _object(optional={
    "world": WORLD,
    "actions": _list_of(lambda a, where: _object(optional={"args": _list_of(_anything, or_none=True)})(a, where)
                        if isinstance(a, dict) else None),
    "events": _list_of(_anything, or_none=True),
    "beliefs": _list_of(_anything, or_none=True),
})


def _check_shape(record: dict, shape, name: str, number: int) -> None:
    try:
        shape(record, "")
        if record.get("type") == "cycle" and isinstance(record.get("world"), dict):
            world = record["world"]
            for key in ("agent", "self", "me"):        # the viewers use the first of these that is an object
                if isinstance(world.get(key), dict):
                    _MOVING(world[key], f".world.{key}")
                    break
    except _Bad as bad:
        field = bad.where.lstrip(".")
        if bad.missing:
            raise TraceError(f"{name}:{number}: {field} is missing") from None
        raise TraceError(f"{name}:{number}: {field} must be {bad.expected}, found {_shown(bad.value)}") from None
