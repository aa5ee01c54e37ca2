"""Loading programs for the commands: one place that knows the environments and prints diagnostics.

``ENVIRONMENTS`` maps the environment names a program may give in ``(options :environment NAME)``
(or ``icarus check --env NAME``) to their vocabularies, each loaded only when asked for, so that
every command checks a program the same way. ``load_or_exit`` is how ``run`` gets a program:
it prints the full diagnostics (source line and caret) and exits 1 when there are errors, 2
when the file cannot be read; ``--with FILE.icr`` (:func:`with_option`) loads more files beside
the program (:func:`icarus.lang.loader.load_program`). Every command that takes a PROGRAM accepts a shipped program's
name as well as a path (:func:`program_path`; ``icarus programs`` lists the names).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping, Sequence

import click

from ..lang.analyze import Vocabulary
from ..lang.ir import Program
from ..lang.loader import CheckResult, load_program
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


def with_option(command):
    """The ``--with FILE.icr`` option (repeatable) of every command that loads a PROGRAM: more
    program files loaded beside it as one program (docs/cli.md)."""
    return click.option("--with", "with_files", multiple=True, metavar="FILE.icr", type=click.Path(dir_okay=False),
                        help="Another program file loaded beside PROGRAM as one program (repeatable; its "
                             "concepts, skills, goals and problems after PROGRAM's), e.g. learned skills.")(command)


def check_program(path: str, vocabulary: Vocabulary | None = None, with_files: Sequence[str] = ()) -> CheckResult:
    """Check one program (a file, or a shipped program's name), with the files ``with_files``
    loaded beside it, against the environment it names (or ``vocabulary``)."""
    return load_program([program_path(path), *(program_path(f) for f in with_files)], vocabulary, ENVIRONMENTS)


def echo_diagnostics(result: CheckResult) -> None:
    """Print a result's diagnostics in the text form, with the summary, on stderr."""
    sources = {source.name: source for source in result.sources}
    from .style import colour_wanted, paint_diagnostics
    text = render_all_text(list(result.diagnostics), sources, max(1, len(sources))).rstrip("\n")
    click.echo(paint_diagnostics(text, sys.stderr), err=True, color=colour_wanted(sys.stderr))


def load_or_exit(command: str, path: str, vocabulary: Vocabulary | None = None,
                 with_files: Sequence[str] = ()) -> Program:
    """The checked program (against ``vocabulary`` when given; with ``with_files`` beside it), or
    print why not and exit (2: cannot read a file; 1: errors in them)."""
    result = check_program(path, vocabulary, with_files)
    io_errors = [d for d in result.diagnostics if d.code in IO_CODES]
    if io_errors:
        named = io_errors[0].path
        argument = next((a for a in (path, *with_files) if program_path(a) == named), named)
        hint = not_found_hint(argument) if resolve(argument) is None else ""
        click.echo(f"icarus {command}: {argument}: {io_errors[0].message}{hint}", err=True)
        sys.exit(2)
    if not result.ok:
        echo_diagnostics(result)
        click.echo(f"icarus {command}: the program has errors; nothing was run", err=True)
        sys.exit(1)
    return result.program


def user_world_or_exit(command: str, spec: str, seed: int | None = None):
    """``(UserWorld, vocabulary)`` for an ``--env`` spec, or print why not and exit 2. With a
    ``seed``, a factory that takes one and is given none gets it (``userenv.seeded_spec``)."""
    from ..userenv import EnvSpecError, UserWorld, load_env, seeded_spec, vocabulary_of

    try:
        spec = seeded_spec(spec, seed)
        env = load_env(spec)
        return UserWorld(env, spec), vocabulary_of(env, spec)
    except EnvSpecError as error:
        click.echo(f"icarus {command}: {error}", err=True)
        sys.exit(2)
