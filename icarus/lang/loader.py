"""The front-end pipeline: file -> source -> s-expressions -> IR -> analysis.

Nothing here raises for a user's mistake: every function returns what it could build together
with the diagnostics it collected.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from .analyze import Vocabulary, analyze
from .diagnostics import Diagnostic, DiagnosticSink, did_you_mean, sort_key
from .ir import Condition, Program
from .lower import lower, lower_condition
from .reader import MAX_SOURCE_CHARS, read
from .source import Source


@dataclass(frozen=True)
class CheckResult:
    """What the front end made of one file: the program (None if it could not be built)."""

    source: Source | None
    program: Program | None
    diagnostics: tuple[Diagnostic, ...]

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if not d.is_error]

    @property
    def ok(self) -> bool:
        return self.program is not None and not self.errors


def read_source(path: str | Path) -> tuple[Source | None, list[Diagnostic]]:
    """Read a program file as UTF-8; a missing, binary, huge or empty file is a diagnostic."""
    name = str(path)
    sink = DiagnosticSink(name)
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_SOURCE_CHARS * 4:
            sink.error("E0003", f"file is too large to be a program ({size:,} bytes)", None)
            return None, sink.items
        data = p.read_bytes()
    except FileNotFoundError:
        sink.error("E0001", "cannot read the file: no such file", None)
        return None, sink.items
    except IsADirectoryError:
        sink.error("E0001", "is a directory, not a program file", None)
        return None, sink.items
    except OSError as error:
        sink.error("E0001", f"cannot read the file: {error.strerror or error}", None)
        return None, sink.items
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        sink.error("E0002", f"the file is not UTF-8 text (byte {error.start} is 0x{data[error.start]:02x})", None,
                   "save the file as UTF-8")
        return None, sink.items
    return Source(name, text), sink.items


def parse_source(source: Source) -> tuple[Program | None, list[Diagnostic]]:
    """Read and lower a source (no cross-reference analysis)."""
    sink = DiagnosticSink(source.name)
    forms = read(source, sink)
    if forms is None:
        return None, sink.items
    if not forms:
        sink.error("E0004", "the file holds no program (only whitespace and comments)", None,
                   "a program has at least one (create-concepts ...), (create-skills ...) or (create-goals ...) form")
        return None, sink.items
    return lower(forms, sink), sink.items


def check_source(source: Source, vocabulary: Vocabulary | None = None,
                 environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    """Parse and analyze; diagnostics sorted by position.

    ``vocabulary`` checks the program against one environment. Otherwise, when ``environments`` is
    given (the CLI passes the environments it knows) and the program's ``(options :environment
    NAME)`` names one, that one is used; a name not among them is E0211.
    """
    program, diagnostics = parse_source(source)
    if program is not None:
        if vocabulary is None and environments is not None and program.options.environment is not None:
            vocabulary, problems = _named_environment(program, environments)
            diagnostics = diagnostics + problems
        diagnostics = diagnostics + analyze(program, vocabulary)
    return CheckResult(source, program, tuple(sorted(diagnostics, key=sort_key)))


def _named_environment(program: Program, environments: Mapping[str, Vocabulary]) -> tuple[Vocabulary | None, list[Diagnostic]]:
    name = program.options.environment
    if name in environments:
        return environments[name], []
    sink = DiagnosticSink(program.path)
    sink.error("E0211", f"unknown environment `{name}`", program.options.environment_span,
               did_you_mean(name, environments, "an environment"),
               "the known environments are " + ", ".join(f"`{n}`" for n in sorted(environments)))
    return None, sink.items


def check_text(text: str, name: str = "<string>", vocabulary: Vocabulary | None = None,
               environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    return check_source(Source(name, text), vocabulary, environments)


def check_file(path: str | Path, vocabulary: Vocabulary | None = None,
               environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    source, diagnostics = read_source(path)
    if source is None:
        return CheckResult(None, None, tuple(diagnostics))
    return check_source(source, vocabulary, environments)


def parse_condition(text: str, name: str = "<input>") -> tuple[Condition | None, list[Diagnostic]]:
    """Read one literal or negation typed by a user, such as ``(on ?x b)`` or ``(not (clear a))``.

    The same reader and lowering as programs use, so a query means what it would mean in a
    program; problems come back as diagnostics against ``name``.
    """
    source = Source(name, text)
    sink = DiagnosticSink(name)
    forms = read(source, sink)
    if forms is None:
        return None, sink.items
    if len(forms) != 1:
        where = source.span_at(0, len(text)) if text else None
        sink.error("E0204", f"expected one literal such as `(on ?x ?y)`, found {len(forms)} forms", where)
        return None, sink.items
    return lower_condition(forms[0], sink), sink.items
