"""``icarus check FILE...`` (report every problem in programs) and ``icarus explain CODE``.

check: stdout carries the diagnostics (pure JSON with ``--format json``), a file that cannot be
read (E0001) among them; stderr only usage errors. Exit 0 when clean (warnings allowed unless ``--strict``), 1 when problems were found,
2 for usage or I/O errors (a file that cannot be opened), whatever else was found.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Mapping
from pathlib import Path

import click

from ..lang.analyze import Vocabulary
from ..lang.codes import CODES
from ..lang.diagnostics import Diagnostic, did_you_mean
from ..lang.loader import CheckResult, check_sources, check_text, load_program, read_source
from ..lang.source import Source
from ..lang.annotations import render_github, render_sarif
from ..lang.render import render_all_concise, render_all_text, render_json, render_text
from .. import __version__
from . import cli
from .settings import FORMATS, SettingsError, find_settings
from .style import color_option, colour_wanted, paint_diagnostics
from .programs import ENVIRONMENT_NAMES, ENVIRONMENTS, IO_CODES, program_path

# Where the diagnostic pages are: the checkout's docs/ (editable installs), else where the wheel put them.
PAGE_DIRS = (Path(__file__).resolve().parents[2] / "docs" / "diagnostics",
             Path(sys.prefix) / "share" / "icarus" / "diagnostics")


PROGRAM_SUFFIXES = (".icr", ".lisp")


@cli.command()
@color_option
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True, allow_dash=True))
@click.option("--format", "output_format", type=click.Choice(FORMATS), default=None,
              help="How to print the diagnostics: text (default), concise, json, github (workflow "
                   "annotations) or sarif (SARIF 2.1.0).")
@click.option("--strict", is_flag=True, default=None, help="Fail (exit 1) on warnings too.")
@click.option("--ignore", "ignored", metavar="CODE[,CODE...]", multiple=True,
              help="Do not report these warning codes (repeatable; errors cannot be ignored).")
@click.option("--env", "env", default=None, metavar="NAME|MODULE:FACTORY[:ARGS]",
              help="Check percept types, attributes and actions against this environment's vocabulary: "
                   f"{', '.join(ENVIRONMENT_NAMES)}, or your own environment (module:factory[:key=value,...]) "
                   "(default: the one the program's (options :environment ...) names, if any).")
@click.option("--with", "with_files", multiple=True, metavar="FILE.icr", type=click.Path(dir_okay=False),
              help="Check each FILE together with this program file, as one program (repeatable): "
                   "e.g. learned skills that use another file's concepts.")
def check(files: tuple[str, ...], output_format: str | None, strict: bool | None, ignored: tuple[str, ...],
          env: str | None, with_files: tuple[str, ...]) -> None:
    """Check ICARUS programs and report every problem found (use `-` for standard input; a directory
    is checked recursively, every .icr and .lisp file in it; a shipped program's name, such as
    `driving`, is checked from where icarus is installed). With --with, each FILE is checked as one
    program together with those files (their problems are reported once). Settings: [tool.icarus]
    in pyproject.toml."""
    try:
        settings = find_settings()
    except SettingsError as error:
        click.echo(f"icarus check: {error}", err=True)
        sys.exit(2)
    output_format = output_format or settings.format or "text"
    strict = settings.strict if strict is None else strict
    env = env or settings.env
    ignore = _ignored_codes([*settings.ignore, *ignored])
    environments = ENVIRONMENTS
    vocabulary = _vocabulary(env) if env else None
    names = [n for name in files for n in _expand(name)]
    results = [_check_one(name, vocabulary, environments, with_files) for name in names]
    # a --with file's problems show in every result that loads it: report each once
    diagnostics = list(dict.fromkeys(d for r in results for d in r.diagnostics if d.code not in ignore))
    names += [program_path(f) for f in with_files if program_path(f) not in names]
    # a file that cannot be read (E0001) is reported like any other problem, and makes the exit code 2
    io_failed = any(d.code in IO_CODES for d in diagnostics)
    failed = any(d.is_error for d in diagnostics) or (strict and bool(diagnostics))
    sources = {source.name: source for r in results for source in r.sources}
    if output_format == "json":
        click.echo(render_json(diagnostics, names, failed or io_failed), nl=False)
    elif output_format == "concise":
        click.echo(render_all_concise(diagnostics, len(names)), nl=False)
    elif output_format == "github":
        click.echo(render_github(diagnostics, len(names)), nl=False)
    elif output_format == "sarif":
        click.echo(render_sarif(diagnostics, __version__, failed or io_failed), nl=False)
    else:
        click.echo(paint_diagnostics(render_all_text(diagnostics, sources, len(names))), nl=False,
                   color=colour_wanted())
    sys.exit(2 if io_failed else 1 if failed else 0)


def _vocabulary(env: str) -> Vocabulary | None:
    """The vocabulary ``--env`` names: a built-in environment's, or a user environment's own."""
    from ..userenv import EnvSpecError, is_env_spec, load_env, vocabulary_of

    if not is_env_spec(env):
        if env not in ENVIRONMENT_NAMES:
            raise click.BadParameter(f"{env!r} is not one of {', '.join(ENVIRONMENT_NAMES)}, nor module:factory",
                                     param_hint="--env")
        return ENVIRONMENTS[env]
    try:
        vocabulary = vocabulary_of(load_env(env), env)
    except EnvSpecError as error:
        click.echo(f"icarus check: {error}", err=True)
        sys.exit(2)
    if vocabulary is None:
        click.echo(f"icarus check: note: --env {env} offers no vocabulary(); percept types and actions are not checked",
                   err=True)
    return vocabulary


def _ignored_codes(given: list[str]) -> set[str]:
    """The codes of ``--ignore`` and ``[tool.icarus] ignore`` (comma lists allowed); exit 2 for an
    unknown code or an error code (a program with errors does not run, so hiding one helps nobody)."""
    codes = {c.strip().upper() for item in given for c in item.split(",") if c.strip()}
    for code in sorted(codes):
        if code not in CODES:
            hint = did_you_mean(code, CODES, "a code")
            click.echo(f"icarus check: --ignore: unknown code `{code}`" + (f" ({hint})" if hint else ""), err=True)
            sys.exit(2)
        if CODES[code][0] == "error":
            click.echo(f"icarus check: --ignore: `{code}` is an error, and errors cannot be ignored "
                       "(a program with errors does not run); only warning codes can", err=True)
            sys.exit(2)
    return codes


def _expand(name: str) -> list[str]:
    """A directory stands for every program file below it (sorted; hidden directories skipped);
    one without any is reported as itself (E0001). Anything else is itself."""
    path = Path(name)
    if name == "-" or not path.is_dir():
        return [name]
    found = sorted(str(p) for p in path.rglob("*")
                   if p.suffix in PROGRAM_SUFFIXES and p.is_file()
                   and not any(part.startswith(".") for part in p.relative_to(path).parts))
    return found or [name]


def _stdin_bytes() -> bytes:
    """Standard input's bytes (its binary buffer; a text-only stand-in's text as UTF-8); OSError when
    there is no standard input (Python sets ``sys.stdin`` to None when it is closed)."""
    if sys.stdin is None:
        raise OSError("standard input is closed")
    data = getattr(sys.stdin, "buffer", sys.stdin).read()
    return data.encode("utf-8") if isinstance(data, str) else data


def _check_one(name: str, vocabulary: Vocabulary | None, environments: Mapping[str, Vocabulary],
               with_files: tuple[str, ...] = ()) -> CheckResult:
    if name == "-":
        try:
            data = _stdin_bytes()
        except (RuntimeError, OSError, ValueError):     # standard input is closed (`<&-`) or unreadable
            return CheckResult(None, None, (Diagnostic("E0001", "error", "cannot read standard input: it is closed",
                                                       "<stdin>", None),))
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            diagnostic = Diagnostic("E0002", "error", f"the input is not UTF-8 text (byte {error.start} is "
                                    f"0x{data[error.start]:02x})", "<stdin>", None, ("save the file as UTF-8",))
            return CheckResult(None, None, (diagnostic,))
        if with_files:
            return _check_beside(Source("<stdin>", text), with_files, vocabulary, environments)
        return check_text(text, "<stdin>", vocabulary, environments)
    return load_program([program_path(name), *(program_path(f) for f in with_files)], vocabulary, environments)


def _check_beside(source: Source, with_files: tuple[str, ...], vocabulary: Vocabulary | None,
                  environments: Mapping[str, Vocabulary]) -> CheckResult:
    """Standard input checked as one program with the --with files."""
    sources, problems = [source], []
    for name in with_files:
        read, unreadable = read_source(program_path(name))
        sources += [read] if read is not None else []
        problems += unreadable
    if problems:
        return CheckResult(source, None, tuple(problems), tuple(sources))
    return check_sources(sources, vocabulary, environments)


@cli.command()
@click.argument("code", required=False)
@click.option("--list", "list_codes", is_flag=True, help="List every code with its severity and title.")
def explain(code: str | None, list_codes: bool) -> None:
    """Print the explanation page of a diagnostic code (e.g. `icarus explain E0301`), or list them all;
    `icarus explain FILE.icr[:LINE]`: where the skill clauses of a file (the one at LINE) were learned."""
    if code is not None and not list_codes and _names_a_file(code):
        _explain_clauses(code)
        return
    if list_codes or code is None:
        if code is not None:
            raise click.UsageError("give a CODE or --list, not both")
        if not list_codes:
            raise click.UsageError("give a CODE (e.g. E0301), or --list for every code")
        for name, (severity, title) in sorted(CODES.items()):
            click.echo(f"{name}  {severity:<7}  {title}")
        return
    code = code.strip().upper()
    if code not in CODES:
        hint = did_you_mean(code, CODES, "a code")
        click.echo(f"icarus explain: unknown code `{code}`" + (f" ({hint})" if hint else "")
                   + "; codes look like E0301 or W0403", err=True)
        sys.exit(2)
    pages = [d / f"{code}.md" for d in PAGE_DIRS if (d / f"{code}.md").is_file()]
    try:
        click.echo(pages[0].read_text(encoding="utf-8"), nl=False)
    except (IndexError, OSError):
        severity, title = CODES[code]
        click.echo(f"{code} ({severity}): {title}\n\n(the full page, docs/diagnostics/{code}.md, is not installed)")


def _names_a_file(target: str) -> bool:
    path = target.rsplit(":", 1)[0] if re.search(r":\d+$", target) else target
    return path.lower().endswith(PROGRAM_SUFFIXES) or Path(path).is_file()


def _explain_clauses(target: str) -> None:
    """``icarus explain FILE[:LINE]``: each skill clause of FILE (or the one LINE falls in) with the
    origin its comment gives -- the problem, goal and cycle it was learned from (docs/learning.md)."""
    from . import learned
    match = re.fullmatch(r"(.*):(\d+)", target)
    path, line = (match.group(1), int(match.group(2))) if match else (target, None)
    clauses, problems = learned.origins(path)
    if clauses is None:
        click.echo(render_all_text(problems, {}, 1), err=True, nl=False)
        sys.exit(2)
    if line is not None:
        clauses = [c for c in clauses if c[1] <= line <= c[2]]
        if not clauses:
            click.echo(f"icarus explain: no skill clause at {path}:{line}", err=True)
            sys.exit(2)
    elif not clauses:
        click.echo(f"{path}: no skill clauses")
        return
    from ..lang.printer import format_skill
    for clause, first, _last, origin in clauses:
        click.echo(f"{path}:{first}: skill {clause.head}")
        parts = learned.ORIGIN.match(origin) if origin else None
        if parts is None:
            click.echo("  not a learned clause (no `; learned at cycle ...` comment above it)")
        else:
            click.echo(f"  learned at cycle {parts['cycle']} (chosen at cycle {parts['chosen']}) from problem "
                       f"({parts['problem']})")
            click.echo(f"  achieving {parts['goal']} by {parts['how']}")
        click.echo("\n".join("    " + text for text in format_skill(clause).splitlines()))


__all__ = ["check", "explain", "render_text"]
