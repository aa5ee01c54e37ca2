"""Generated plan code kept between runs: the compiled form of codegen's texts, on disk.

Contract: :func:`code_for` returns ``compile(text, "<icarus plan>", "exec")`` for a text of
:mod:`icarus.runtime.codegen`. When the cache folder holds a sound entry for exactly that text, the
code object is read from it (``marshal``, as Python reads its ``__pycache__``); otherwise the text
is compiled and the entry written. What runs is the same either way: a code object round-trips
through ``marshal`` unchanged, and an entry is keyed by the SHA-256 of the whole text.

The folder: ``$ICARUS_CACHE_DIR`` when set (``off`` or empty: no cache at all), else
``$XDG_CACHE_HOME/icarus``, else ``~/.cache/icarus``; in it, one subfolder per Python and ``-O``
level (``plans-cpython-311-o0``). It is looked up once a process.

Safety (programs are data): an entry only ever holds what this process's own ``compile`` made of a
text codegen wrote, and entries are read only from a folder that the user owns and that nobody
else may write (checked on POSIX; the folder is made ``0700``). An entry carries the digest of its
text and of its payload, and is used only when both match: a damaged or truncated entry, one
renamed to another text's name, or one written by a Python of another bytecode version, is
compiled afresh and written again. Every entry is written to a temporary file and renamed into
place, so parallel runs (sweeps) may share the folder and never read half an entry.

Failure is quiet: a folder that cannot be made, read or written, or a full disk, only means
compiling as before; after a failed write the process stops trying. Size: at most
:data:`MAX_ENTRIES` entries (each 1-4 KB); the first write of a process that finds more removes
the oldest half.

Why: a driving run compiles 45 texts in its first 400 cycles (14 ms, 7% of the agent's time there)
and about 95 by cycle 3000 (32 ms); read back, they cost about a tenth of that.
"""

from __future__ import annotations

import hashlib
import importlib.util
import marshal
import os
import sys
import tempfile
import types
from pathlib import Path

FILENAME = "<icarus plan>"
MAGIC = b"icarus-plan 1 " + importlib.util.MAGIC_NUMBER + b"\n"  # the format, and the bytecode's version
MAX_ENTRIES = 8192
OFF = ("", "off", "0", "no", "false", "none")

_where: Path | None = None
_looked = False   # whether _where has been looked up this process
_pruned = False   # whether this process has looked at the folder's size


def folder() -> Path | None:
    """The cache folder of this process, or None when there is none (off, or unusable)."""
    global _where, _looked
    if not _looked:
        _where, _looked = _find(), True
    return _where


def reset() -> None:
    """Look the folder up again on next use (the environment changed; tests)."""
    global _where, _looked, _pruned
    _where, _looked, _pruned = None, False, False


def _find() -> Path | None:
    setting = os.environ.get("ICARUS_CACHE_DIR")
    try:
        if setting is not None:
            if setting.strip().lower() in OFF:
                return None
            base = Path(setting).expanduser()
        else:
            xdg = os.environ.get("XDG_CACHE_HOME")
            base = (Path(xdg) if xdg else Path.home() / ".cache") / "icarus"
        where = base / f"plans-{sys.implementation.cache_tag}-o{sys.flags.optimize}"
        where.mkdir(mode=0o700, parents=True, exist_ok=True)
        return where if _private(where) else None
    except (OSError, RuntimeError, ValueError):  # no home, a file in the way, no permission
        return None


def _private(where: Path) -> bool:
    """Whether only this user can write ``where`` (always true where there are no user ids)."""
    if not hasattr(os, "getuid"):
        return True
    st = where.stat()
    return where.is_dir() and st.st_uid == os.getuid() and not st.st_mode & 0o022


def code_for(text: str) -> types.CodeType:
    """The code object of ``text`` (see the module docstring)."""
    where = folder()
    if where is None:
        return compile(text, FILENAME, "exec")
    digest = hashlib.sha256(text.encode()).digest()
    path = where / f"{digest.hex()}.plan"
    try:
        with open(path, "rb") as entry:
            code = _decoded(entry.read(), digest)
    except OSError:  # no entry yet (or unreadable)
        code = None
    if code is None:
        code = compile(text, FILENAME, "exec")
        _store(where, path, digest, code)
    return code


def _decoded(data: bytes, digest: bytes) -> types.CodeType | None:
    head = len(MAGIC)
    if data[:head] != MAGIC or data[head:head + 32] != digest:
        return None
    payload = data[head + 64:]
    if hashlib.sha256(payload).digest() != data[head + 32:head + 64]:
        return None
    try:
        code = marshal.loads(payload)
    except (ValueError, EOFError, TypeError):
        return None
    return code if isinstance(code, types.CodeType) else None


def _store(where: Path, path: Path, digest: bytes, code: types.CodeType) -> None:
    """Write the entry of ``code`` through a temporary file renamed into place (over a damaged one),
    so that no run ever reads half an entry."""
    global _where
    payload = marshal.dumps(code)
    try:
        _prune(where)
        handle, temporary = tempfile.mkstemp(dir=where, prefix=".", suffix=".tmp")
        try:
            with os.fdopen(handle, "wb") as out:
                out.write(MAGIC + digest + hashlib.sha256(payload).digest() + payload)
            os.replace(temporary, path)
        except BaseException:
            try:
                os.unlink(temporary)
            except OSError:
                pass
            raise
    except OSError:
        _where = None  # cannot write here: compile only, for the rest of the process


def _prune(where: Path) -> None:
    """Once a process, before its first write: keep the folder under MAX_ENTRIES entries."""
    global _pruned
    if _pruned:
        return
    _pruned = True
    entries = [e for e in os.scandir(where) if e.name.endswith(".plan")]
    if len(entries) < MAX_ENTRIES:
        return
    entries.sort(key=lambda e: (_age(e), e.name))
    for entry in entries[:len(entries) - MAX_ENTRIES // 2]:
        try:
            os.unlink(entry.path)
        except OSError:
            pass


def _age(entry: os.DirEntry) -> float:
    try:
        return entry.stat().st_mtime
    except OSError:  # removed meanwhile by another process's pruning
        return 0.0
