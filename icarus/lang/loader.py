"""The front-end pipeline: file -> source -> s-expressions -> IR -> analysis.

Nothing here raises for a user's mistake: every function returns what it could build together
with the diagnostics it collected.

A program may come from several files (``icarus run PROGRAM --with more.icr``):
:func:`load_program` reads them as one program, as if their texts were one file in the order
given (concepts, skills, goals and problems of all files together, in file order; a name defined
in two files is two clauses of one definition, as within one file; an ``(options ...)`` form sets
the fields it gives over those of the files before). Every node's span and every diagnostic names
the file it is in (:attr:`Span.file`), so messages point into their own file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from .analyze import Vocabulary, analyze
from .diagnostics import Diagnostic, DiagnosticSink, did_you_mean, sort_key
from .ir import Condition, Program
from .lower import lower_condition, lower_files
from .reader import MAX_SOURCE_CHARS, read
from .sexpr import SList, Symbol
from .source import Source


@dataclass(frozen=True)
class CheckResult:
    """What the front end made of a program: the program (None if it could not be built).

    ``source`` is the program's (first) file; ``sources`` every file read, that one first (the
    files given with it follow, in order); a diagnostic's ``path`` is one of their names.
    """

    source: Source | None
    program: Program | None
    diagnostics: tuple[Diagnostic, ...]
    sources: tuple[Source, ...] = ()

    def __post_init__(self) -> None:
        if not self.sources and self.source is not None:
            object.__setattr__(self, "sources", (self.source,))

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if not d.is_error]

    @property
    def ok(self) -> bool:
        return self.program is not None and not self.errors

    def source_named(self, name: str) -> Source | None:
        """The source a diagnostic's ``path`` names (for quoting its line), or None."""
        return next((s for s in self.sources if s.name == name), None)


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
    return parse_sources([source])


def parse_sources(sources: Sequence[Source]) -> tuple[Program | None, list[Diagnostic]]:
    """Read and lower several sources as one program (no cross-reference analysis); None when any
    of them cannot be read (every one is still read, so that all their syntax errors are reported)."""
    parts, sinks, readable = [], [], True
    for source in sources:
        sink = DiagnosticSink(source.name)
        sinks.append(sink)
        forms = read(source, sink)
        if forms is None:
            readable = False
        elif not forms:
            sink.error("E0004", "the file holds no program (only whitespace and comments)", None,
                       "a program has at least one (create-concepts ...), (create-skills ...) or (create-goals ...) form")
            readable = False
        else:
            parts.append((forms, sink))
    program = lower_files(parts) if readable and parts else None
    if program is not None:
        learned = learned_origins(program, sources)
        if learned:
            program = replace(program, learned=learned)
    return program, [d for sink in sinks for d in sink.items]


LEARNED_ORIGIN = re.compile(r"^learned at cycle (?P<cycle>\d+) from problem \((?P<problem>.*)\), achieving "
                            r"(?P<goal>.+) \((?P<how>[^()]+), chosen at cycle (?P<chosen>\d+)\)$")
"""The comment ``icarus run --learn`` writes above each learned clause (``Learned.origin``)."""


def comment_above(source: Source, line: int) -> list[str]:
    """The texts of the comment lines right above 1-based ``line`` of ``source`` (``;`` stripped), in order."""
    lines = source.text.splitlines()
    out: list[str] = []
    n = line - 2
    while 0 <= n < len(lines) and lines[n].strip().startswith(";"):
        out.insert(0, lines[n].strip().lstrip(";").strip())
        n -= 1
    return out


def learned_origins(program: Program, sources: Sequence[Source]) -> tuple[tuple[int, str], ...]:
    """``(skill index, origin)`` for each skill clause under a learned-clause comment (Program.learned)."""
    by_name = {source.name: source for source in sources}
    out = []
    for index, clause in enumerate(program.skills):
        source = by_name.get(clause.span.file) or (sources[0] if len(sources) == 1 else None)
        if source is None or clause.span.line < 1:
            continue
        found = [c for c in comment_above(source, clause.span.line) if LEARNED_ORIGIN.match(c)]
        if found:
            out.append((index, found[-1]))
    return tuple(out)


def check_source(source: Source, vocabulary: Vocabulary | None = None,
                 environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    """Parse and analyze; diagnostics sorted by position.

    ``vocabulary`` checks the program against one environment. Otherwise, when ``environments`` is
    given (the CLI passes the environments it knows) and the program's ``(options :environment
    NAME)`` names one, that one is used; a name not among them is E0211.
    """
    return check_sources([source], vocabulary, environments)


def check_sources(sources: Sequence[Source], vocabulary: Vocabulary | None = None,
                  environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    """Parse and analyze several sources as one program (:func:`check_source` for one); the
    diagnostics are sorted by file (in the order given), then position."""
    program, diagnostics = parse_sources(sources)
    if program is not None:
        if vocabulary is None and environments is not None and program.options.environment is not None:
            vocabulary, problems = _named_environment(program, environments)
            diagnostics = diagnostics + problems
        diagnostics = diagnostics + analyze(program, vocabulary)
    order = {source.name: i for i, source in enumerate(sources)}
    ordered = sorted(diagnostics, key=lambda d: (order.get(d.path, len(order)), *sort_key(d)))
    return CheckResult(sources[0] if sources else None, program, tuple(ordered), tuple(sources))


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
    return load_program([path], vocabulary, environments)


def load_program(paths: Iterable[str | Path], vocabulary: Vocabulary | None = None,
                 environments: Mapping[str, Vocabulary] | None = None) -> CheckResult:
    """Read and check the files ``paths`` (the program first) as one program (module docstring).

    A file named twice (the same file, however its path is spelled) is read once, where it first
    appears. When a file cannot be read, the result has no program and the diagnostics of every
    file (the others are still read and parsed, for their syntax errors).
    """
    sources, diagnostics, seen, first = [], [], set(), None
    for path in paths:
        key = _identity(path)
        if key in seen:
            continue
        seen.add(key)
        source, problems = read_source(path)
        diagnostics += problems
        if source is not None:
            sources.append(source)
            first = source if len(seen) == 1 else first
    if diagnostics:  # a file could not be read: report it, and whatever the others' texts hold
        parsed = [d for source in sources for d in parse_source(source)[1]]
        return CheckResult(first, None, tuple(diagnostics + parsed), tuple(sources))
    return check_sources(sources, vocabulary, environments)


def _identity(path: str | Path):
    try:
        return Path(path).resolve()
    except (OSError, RuntimeError):
        return str(path)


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


PROBLEM_SHAPE = "give one list of literals, e.g. '((on a b) (on b c))'"


def parse_problem(text: str, name: str = "--problem") -> tuple[list[Condition] | None, list[Diagnostic]]:
    """Read one problem typed by a user: a list of literals ``((on a b) (not (on ?any c)))``, or one
    literal on its own; None (with an error, ``PROBLEM_SHAPE`` when it is not such a list) otherwise."""
    sink = DiagnosticSink(name)
    forms = read(Source(name, text), sink)
    if not forms or len(forms) != 1 or not isinstance(forms[0], SList) or not forms[0].items:
        sink.error("E0204", PROBLEM_SHAPE, None)
        return None, sink.items
    items = forms[0].items
    if isinstance(items[0], Symbol):  # one literal on its own: (on a b)
        items = (forms[0],)
    goals = []
    for item in items:
        condition = lower_condition(item, sink)
        if condition is None:
            if not sink.has_errors:
                sink.error("E0204", "not a literal", item.span)
            return None, sink.items
        goals.append(condition)
    return goals, sink.items
