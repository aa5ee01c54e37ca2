"""Loading programs for the commands: one place that knows the environments and prints diagnostics.

``ENVIRONMENTS`` maps the environment names a program may give in ``(options :environment NAME)``
(or ``icarus check --env NAME``) to their vocabularies, each loaded only when asked for, so that
every command checks a program the same way. ``load_or_exit`` is how ``run`` gets a program:
it prints the full diagnostics (source line and caret) and exits 1 when there are errors, 2
when the file cannot be read. Every command that takes a PROGRAM accepts a shipped program's
name as well as a path (:func:`program_path`; ``icarus programs`` lists the names).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping

import click

from ..lang.analyze import Vocabulary
from ..lang.ir import Program
from ..lang.loader import CheckResult, check_file
from ..lang.render import render_all_text
from ..shipped import program_names, resolve

ENVIRONMENT_NAMES = ("city",)
IO_CODES = ("E0001",)


class _Environments(Mapping):
    """The environments ``icarus`` knows, each vocabulary imported only when a program asks for it."""

    def __init__(self) -> None:
        self._loaded: dict[str, Vocabulary] = {}

    def __getitem__(self, name: str) -> Vocabulary:
        if name not in ENVIRONMENT_NAMES:
            raise KeyError(name)
        if name not in self._loaded:
            from sim import vocabulary  # the simulator's tables, only when needed
            self._loaded[name] = Vocabulary.from_mapping(vocabulary.vocabulary(), name)
        return self._loaded[name]

    def __iter__(self):
        return iter(ENVIRONMENT_NAMES)

    def __len__(self) -> int:
        return len(ENVIRONMENT_NAMES)


ENVIRONMENTS: Mapping[str, Vocabulary] = _Environments()


def program_path(argument: str) -> str:
    """The file a PROGRAM argument names: the path itself if it exists, else the shipped program of
    that name (``driving``, ``examples/blocks``), else the argument unchanged (reading it fails)."""
    found = resolve(argument)
    return str(found) if found is not None else argument


def not_found_hint(argument: str) -> str:
    """What to add to "no such file" for an argument that is neither a file nor a shipped name."""
    return f" (nor a shipped program: {', '.join(program_names())}; `icarus programs` lists them)"


def check_program(path: str, vocabulary: Vocabulary | None = None) -> CheckResult:
    """Check one program (a file, or a shipped program's name) against the environment it names
    (or ``vocabulary``)."""
    return check_file(program_path(path), vocabulary, ENVIRONMENTS)


def echo_diagnostics(result: CheckResult) -> None:
    """Print a result's diagnostics in the text form, with the summary, on stderr."""
    sources = {result.source.name: result.source} if result.source is not None else {}
    from .style import colour_wanted, paint_diagnostics
    text = render_all_text(list(result.diagnostics), sources, 1).rstrip("\n")
    click.echo(paint_diagnostics(text, sys.stderr), err=True, color=colour_wanted(sys.stderr))


def load_or_exit(command: str, path: str, vocabulary: Vocabulary | None = None) -> Program:
    """The checked program (against ``vocabulary`` when given), or print why not and exit (2: cannot
    read the file; 1: errors in it)."""
    result = check_program(path, vocabulary)
    io_errors = [d for d in result.diagnostics if d.code in IO_CODES]
    if io_errors:
        hint = not_found_hint(path) if resolve(path) is None else ""
        click.echo(f"icarus {command}: {path}: {io_errors[0].message}{hint}", err=True)
        sys.exit(2)
    if not result.ok:
        echo_diagnostics(result)
        click.echo(f"icarus {command}: the program has errors; nothing was run", err=True)
        sys.exit(1)
    return result.program


def user_world_or_exit(command: str, spec: str):
    """``(UserWorld, vocabulary)`` for an ``--env`` spec, or print why not and exit 2."""
    from ..userenv import EnvSpecError, UserWorld, load_env, vocabulary_of

    try:
        env = load_env(spec)
        return UserWorld(env, spec), vocabulary_of(env, spec)
    except EnvSpecError as error:
        click.echo(f"icarus {command}: {error}", err=True)
        sys.exit(2)
