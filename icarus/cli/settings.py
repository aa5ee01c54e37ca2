"""Project settings for ``icarus check`` from the ``[tool.icarus]`` table of a pyproject.toml.

Contract: :func:`find_settings` looks for ``pyproject.toml`` in the working directory and then in
each parent, stopping at the first one found (as ruff and black do); its ``[tool.icarus]`` table,
if any, is checked against :data:`KEYS` and returned as a :class:`Settings` (which also names the
file). A bad table raises :class:`SettingsError` naming the key and what it allows. Options on
the command line override ``format``, ``strict`` and ``env``; ``--ignore`` adds to ``ignore``.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

FORMATS = ("text", "concise", "json", "github", "sarif")
KEYS = {
    "ignore": "a list of warning codes not to report, e.g. [\"W0403\"]",
    "strict": "true or false: warnings fail too",
    "format": "one of " + ", ".join(FORMATS),
    "env": "an environment name such as \"city\"",
}


class SettingsError(ValueError):
    """A ``[tool.icarus]`` table that cannot be used; the message names the file and the key."""


@dataclass(frozen=True)
class Settings:
    path: Path | None = None
    ignore: tuple[str, ...] = ()
    strict: bool = False
    format: str | None = None
    env: str | None = None
    unknown: tuple[str, ...] = field(default=())


def find_settings(start: Path | None = None) -> Settings:
    """The settings of the nearest pyproject.toml at or above ``start`` (default: the working directory)."""
    here = (start or Path.cwd()).resolve()
    for directory in (here, *here.parents):
        candidate = directory / "pyproject.toml"
        if candidate.is_file():
            return read_settings(candidate)
    return Settings()


def read_settings(path: Path) -> Settings:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise SettingsError(f"{path}: cannot read it as TOML ({error})") from None
    table = data.get("tool", {}).get("icarus")
    if table is None:
        return Settings(path)
    if not isinstance(table, dict):
        raise SettingsError(f"{path}: [tool.icarus] must be a table")
    for key in table:
        if key not in KEYS:
            allowed = "; ".join(f"`{k}`: {v}" for k, v in KEYS.items())
            raise SettingsError(f"{path}: [tool.icarus] has an unknown key `{key}` (allowed: {allowed})")
    ignore = table.get("ignore", [])
    if not isinstance(ignore, list) or not all(isinstance(c, str) for c in ignore):
        raise SettingsError(f"{path}: [tool.icarus] `ignore` must be {KEYS['ignore']}")
    strict = table.get("strict", False)
    if not isinstance(strict, bool):
        raise SettingsError(f"{path}: [tool.icarus] `strict` must be {KEYS['strict']}")
    fmt = table.get("format")
    if fmt is not None and fmt not in FORMATS:
        raise SettingsError(f"{path}: [tool.icarus] `format` must be {KEYS['format']}, not {fmt!r}")
    env = table.get("env")
    if env is not None and not isinstance(env, str):
        raise SettingsError(f"{path}: [tool.icarus] `env` must be {KEYS['env']}")
    return Settings(path, tuple(c.strip().upper() for c in ignore), strict, fmt, env)
