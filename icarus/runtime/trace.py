"""Writing traces: a header line, one JSON line per cycle, an optional summary (docs/trace.md).

Contract: :class:`TraceWriter` writes to any text file object; ``header(**fields)`` first (adds
``"type": "header", "version": 1``), then ``cycle(record)`` per cycle, then ``summary(**fields)``.
Output is deterministic: keys in a fixed order (records) or sorted (header and summary fields),
floats rounded to 6 significant digits, so the same run gives byte-identical files.

:class:`LineFile` is the file object to give it when the trace must survive a full disk: it
writes only whole lines (buffered, flushed in chunks of whole lines), and when a write fails
(``ENOSPC``, ``EFBIG``, a closed pipe) it cuts a regular file back to its last complete line and
raises :class:`TraceWriteError`, which says how many lines the file holds.
"""

from __future__ import annotations

import errno
import json
import math
import os
import stat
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


class TraceWriteError(OSError):
    """Writing the trace failed; ``lines`` complete lines are in the file (``name``)."""

    def __init__(self, error: OSError, name: str, lines: int) -> None:
        super().__init__(error.errno, error.strerror or str(error))
        self.name = name
        self.lines = lines

    @property
    def broken_pipe(self) -> bool:
        return self.errno == errno.EPIPE


class LineFile:
    """A write-only text file on a file descriptor that never ends inside a line (see module docstring).

    ``write(text)`` takes whole lines (TraceWriter writes one per call); ``flush()`` writes what is
    buffered; ``close()`` flushes and closes the descriptor when this object opened it.
    """

    CHUNK = 1 << 16

    def __init__(self, fd: int, name: str, owned: bool) -> None:
        self.fd = fd
        self.name = name
        self.owned = owned
        self.lines = 0          # complete lines in the file
        self.offset = 0         # bytes in the file (always just after a newline)
        self._buffer: list[bytes] = []
        self._size = 0
        self._failed: TraceWriteError | None = None
        try:
            self._regular = stat.S_ISREG(os.fstat(fd).st_mode)
        except OSError:
            self._regular = False

    @classmethod
    def create(cls, path: str) -> "LineFile":
        return cls(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666), path, owned=True)

    def write(self, text: str) -> int:
        if self._failed is not None:
            raise self._failed
        data = text.encode("utf-8")
        self._buffer.append(data)
        self._size += len(data)
        if self._size >= self.CHUNK:
            self.flush()
        return len(text)

    def flush(self) -> None:
        if self._failed is not None:
            raise self._failed
        if not self._buffer:
            return
        data = b"".join(self._buffer)
        self._buffer, self._size = [], 0
        done = 0
        try:
            while done < len(data):
                done += os.write(self.fd, memoryview(data)[done:])
        except OSError as error:
            whole = data.rfind(b"\n", 0, done) + 1   # bytes of complete lines that got out
            self.lines += data.count(b"\n", 0, whole)
            if self._regular and done > whole:
                try:
                    os.ftruncate(self.fd, self.offset + whole)   # drop the partial line
                except OSError:
                    pass
            self.offset += whole
            self._failed = TraceWriteError(error, self.name, self.lines)
            raise self._failed from None
        self.lines += data.count(b"\n")
        self.offset += len(data)

    def close(self) -> None:
        try:
            if self._failed is None:
                self.flush()
        finally:
            if self.owned:
                self.owned = False
                os.close(self.fd)
