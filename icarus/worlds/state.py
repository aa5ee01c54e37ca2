"""Reading a world's state from JSON: a list of percepts written as in the Lisp files.

Contract: :func:`read_state` takes the parsed JSON (or :func:`load_state` a file) and returns the
percepts as ``(type, name, {attr: value})`` tuples, raising :class:`WorldError` naming the entry
(1-based) and what is wrong with it. Each entry is a list ``[type, name, attr, value, ...]``, e.g.
``["block", "a", "xpos", 0, "ypos", 2, "width", 2, "height", 2]``: type, name and attributes are
strings; values are numbers, strings (symbols), ``null`` or ``"nil"`` for nil, ``true`` or ``"t"``
for t. Whether the percepts suit a world is the world's to check (``World.validate``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .base import WorldError


def load_state(path: str | Path) -> list[tuple[str, str, dict]]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise WorldError(f"cannot read {path}: {error.strerror or error}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise WorldError(f"{path}:{error.lineno}:{error.colno}: not JSON: {error.msg}") from None
    return read_state(data)


def read_state(data: Any) -> list[tuple[str, str, dict]]:
    if not isinstance(data, list):
        raise WorldError("a state is a JSON list of percepts, each a list like "
                         '["block", "a", "xpos", 0, "ypos", 2]')
    return [_percept(i + 1, entry) for i, entry in enumerate(data)]


def _percept(index: int, entry: Any) -> tuple[str, str, dict]:
    where = f"entry {index} ({json.dumps(entry)[:60]})"
    if not isinstance(entry, list) or len(entry) < 2:
        raise WorldError(f"{where}: a percept is a list [type, name, attribute, value, ...]")
    type_, name, rest = entry[0], entry[1], entry[2:]
    if not isinstance(type_, str) or not type_:
        raise WorldError(f"{where}: the percept type must be a string")
    if not isinstance(name, str) or not name:
        raise WorldError(f"{where}: the name must be a string")
    if len(rest) % 2:
        raise WorldError(f"{where}: the attribute `{rest[-1]}` has no value")
    attrs: dict[str, Any] = {}
    for key, value in zip(rest[::2], rest[1::2]):
        if not isinstance(key, str):
            raise WorldError(f"{where}: attribute names must be strings, not {json.dumps(key)}")
        if key.lower() in attrs:
            raise WorldError(f"{where}: the attribute `{key}` is given twice")
        attrs[key.lower()] = _value(where, key, value)
    return type_.lower(), name.lower(), attrs


def _value(where: str, key: str, value: Any) -> Any:
    if value is None or value is False or (isinstance(value, str) and value.lower() == "nil"):
        return None
    if value is True or (isinstance(value, str) and value.lower() == "t"):
        return True
    if isinstance(value, (int, float, str)):
        return value
    raise WorldError(f"{where}: the value of `{key}` must be a number, a symbol, nil or t, not {json.dumps(value)}")
