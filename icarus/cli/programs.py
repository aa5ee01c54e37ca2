"""Loading programs for the commands: one place that knows the environments and prints diagnostics.

``ENVIRONMENTS`` maps the environment names a program may give in ``(options :environment NAME)``
(or ``icarus check --env NAME``) to their vocabularies, each loaded only when asked for, so that
every command checks a program the same way. ``load_or_exit`` is how ``run`` gets a program:
it prints the full diagnostics (source line and caret) and exits 1 when there are errors, 2
when the file cannot be read.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping

import click

from ..lang.analyze import Vocabulary
from ..lang.ir import Program
from ..lang.loader import CheckResult, check_file
from ..lang.render import render_all_text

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


def check_program(path: str, vocabulary: Vocabulary | None = None) -> CheckResult:
    """Check one program file against the environment it names (or ``vocabulary``)."""
    return check_file(path, vocabulary, ENVIRONMENTS)


def echo_diagnostics(result: CheckResult) -> None:
    """Print a result's diagnostics in the text form, with the summary, on stderr."""
    sources = {result.source.name: result.source} if result.source is not None else {}
    click.echo(render_all_text(list(result.diagnostics), sources, 1).rstrip("\n"), err=True)


def load_or_exit(command: str, path: str) -> Program:
    """The checked program, or print why not and exit (2: cannot read the file; 1: errors in it)."""
    result = check_program(path)
    io_errors = [d for d in result.diagnostics if d.code in IO_CODES]
    if io_errors:
        click.echo(f"icarus {command}: {path}: {io_errors[0].message}", err=True)
        sys.exit(2)
    if not result.ok:
        echo_diagnostics(result)
        click.echo(f"icarus {command}: the program has errors; nothing was run", err=True)
        sys.exit(1)
    return result.program
