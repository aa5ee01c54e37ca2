"""Reading a JSON-lines trace written by ``icarus run --trace-json``.

Contract: :func:`read_trace` returns a :class:`Trace` (the header dict, the cycle dicts in order,
the summary dict or None) or raises :class:`TraceError` whose message names the line that is wrong
and what was expected. The format (docs/trace.md): one ``{"type": "header", ...}`` line, one
``{"type": "cycle", ...}`` line per cycle, and an optional final ``{"type": "summary", ...}``.
Unknown line types are ignored so that newer writers stay readable; a cycle line without the
fields the viewers need is an error, not a silent gap.
"""

from __future__ import annotations

import json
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
        if not isinstance(record, dict) or "type" not in record:
            raise TraceError(f"{name}:{number}: expected an object with a \"type\" field")
        kind = record["type"]
        if header is None:
            if kind != "header":
                raise TraceError(f"{name}:{number}: the first line must be the header "
                                 f"(type \"header\"), found type {kind!r}")
            header = record
            trace = Trace(header)
        elif kind == "cycle":
            _check_cycle(record, name, number)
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
