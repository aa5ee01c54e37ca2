"""Writing traces: a header line, one JSON line per cycle, an optional summary (docs/trace.md).

Contract: :class:`TraceWriter` writes to any text file object; ``header(**fields)`` first (adds
``"type": "header", "version": 1``), then ``cycle(record)`` per cycle, then ``summary(**fields)``.
Output is deterministic: keys in a fixed order (records) or sorted (header and summary fields),
floats rounded to 6 significant digits, so the same run gives byte-identical files.
"""

from __future__ import annotations

import json
import math
from typing import Any, TextIO

VERSION = 1


def clean(value: Any) -> Any:
    """A JSON-able copy with floats rounded to 6 significant digits (NaN/inf become None)."""
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        rounded = float(f"{value:.6g}")
        return rounded
    if isinstance(value, dict):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean(v) for v in value]
    if hasattr(value, "item"):  # numpy scalars
        return clean(value.item())
    if hasattr(value, "tolist"):
        return clean(value.tolist())
    return str(value)


def dumps(obj: Any, sort_keys: bool = False) -> str:
    return json.dumps(clean(obj), sort_keys=sort_keys, separators=(",", ":"), ensure_ascii=False)


class TraceWriter:
    """Writes a JSON-lines trace."""

    def __init__(self, file: TextIO) -> None:
        self.file = file

    def header(self, **fields: Any) -> None:
        self._line({"type": "header", "version": VERSION, **fields}, sort_keys=True)

    def cycle(self, record) -> None:
        data = record.as_dict() if hasattr(record, "as_dict") else dict(record)
        data.setdefault("type", "cycle")
        self._line(data)

    def summary(self, **fields: Any) -> None:
        self._line({"type": "summary", **fields}, sort_keys=True)

    def _line(self, data: dict, sort_keys: bool = False) -> None:
        self.file.write(dumps(data, sort_keys=sort_keys) + "\n")
