"""The programs shipped with icarus, found by name (``icarus run driving``) wherever icarus is installed.

Contract: :func:`programs_dir` is the directory holding them -- ``icarus/programs/`` inside an
installed wheel (setup.py copies the repository's ``programs/`` there), else the checkout's
``programs/`` (editable installs). A program's *name* is its path below that directory without
``.icr``, with ``/`` between folders (``driving``, ``examples/blocks``). :func:`resolve` turns a
command-line argument into a file: an existing path is itself; otherwise a shipped name (with or
without ``.icr``) is its file; otherwise None. Nothing here prints.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

SUFFIXES = (".icr", ".lisp")


def programs_dir() -> Path:
    """Where the shipped programs are: in the installed package, else in the checkout."""
    installed = Path(__file__).resolve().parent / "programs"
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parents[1] / "programs"


@dataclass(frozen=True)
class ShippedProgram:
    """One shipped program: its name, its file and the first line of its opening comment."""

    name: str
    path: Path
    summary: str


def _summary(path: Path) -> str:
    try:
        with open(path, encoding="utf-8") as handle:
            for line in handle:
                text = line.strip().lstrip(";").strip()
                if not line.strip().startswith(";"):
                    return ""
                if text:
                    prefix = f"{path.name} -- "           # "driving.icr -- a basic ..." says its name twice
                    return text[len(prefix):] if text.startswith(prefix) else text
    except (OSError, UnicodeDecodeError):
        return ""
    return ""


def shipped_programs() -> list[ShippedProgram]:
    """Every shipped program, sorted by name (top-level programs before those in folders)."""
    root = programs_dir()
    if not root.is_dir():
        return []
    found = [p for p in root.rglob("*") if p.is_file() and p.suffix in SUFFIXES]
    found.sort(key=lambda p: (len(p.relative_to(root).parts), p.relative_to(root).as_posix()))
    return [ShippedProgram(p.relative_to(root).with_suffix("").as_posix(), p, _summary(p)) for p in found]


def program_names() -> list[str]:
    """The names :func:`resolve` accepts."""
    return [p.name for p in shipped_programs()]


def resolve(argument: str) -> Path | None:
    """The file a command-line PROGRAM argument means: a path that exists, else a shipped program."""
    path = Path(argument)
    if path.exists():
        return path
    name = argument[:-len(path.suffix)] if path.suffix in SUFFIXES else argument
    for program in shipped_programs():
        if program.name == name:
            return program.path
    return None
