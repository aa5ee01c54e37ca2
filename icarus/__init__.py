"""ICARUS: a cognitive architecture with reactive goal management.

The public API (see docs/api.md)::

    program = icarus.load("path.icr")      # ProgramError(.diagnostics) when it has errors
    program = icarus.load("path.icr", environment=env)  # also checked against env.vocabulary()
    program = icarus.load("path.icr", with_files=["learned.icr"])  # several files, one program
    program = icarus.loads(text, name="<string>")
    beliefs = icarus.infer(program, percepts)   # list of Belief(.literal, .degree)
    agent = icarus.Agent(program, environment)  # .step(), .run(), .beliefs, .goals, .query(), .explain()
    with icarus.settled_heap():                 # around your own loop of agent.step(): the setup out of gc's passes
"""

from __future__ import annotations

from pathlib import Path

from .lang import Diagnostic, Program, check_file, check_text
from .lang.loader import CheckResult
from .runtime.agent import Agent, infer
from .runtime.errors import RuntimeProblem
from .runtime.heap import settled_heap
from .runtime.inference import Belief
from .runtime.values import Percept

__version__ = "0.1.0"


class ProgramError(Exception):
    """A program could not be loaded; ``diagnostics`` holds every problem found."""

    def __init__(self, diagnostics: tuple[Diagnostic, ...] | list[Diagnostic]) -> None:
        self.diagnostics = tuple(diagnostics)
        errors = [d for d in self.diagnostics if d.is_error]
        first = errors[0] if errors else None
        where = f"{first.path}:{first.span}" if first and first.span else (first.path if first else "")
        summary = f"{where}: error[{first.code}]: {first.message}" if first else "program has errors"
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        super().__init__(summary + more)


def _program_or_raise(result: CheckResult) -> Program:
    if not result.ok:
        raise ProgramError(result.diagnostics)
    return result.program


def _vocabulary(environment):
    """The analyzer's view of an environment's ``vocabulary()`` (None when it offers none)."""
    offered = getattr(environment, "vocabulary", None)
    if environment is None or not callable(offered):
        return None
    from .lang.analyze import Vocabulary
    return Vocabulary.from_mapping(offered(), type(environment).__name__)


def load(path: str | Path, environment=None, with_files=()) -> Program:
    """Load and check a program file; raise :class:`ProgramError` when it has errors. With an
    ``environment`` that has ``vocabulary()``, its percept types, attributes and actions are
    checked too (E0310-E0313), as ``icarus check --env`` does for the city. ``with_files`` are
    more program files loaded beside it as one program (``icarus run --with``; docs/language.md)."""
    from .lang.loader import load_program
    return _program_or_raise(load_program([path, *with_files], _vocabulary(environment)))


def loads(text: str, name: str = "<string>", environment=None) -> Program:
    """Load and check a program from text; raise :class:`ProgramError` when it has errors (and
    check it against ``environment.vocabulary()`` as :func:`load` does)."""
    return _program_or_raise(check_text(text, name, _vocabulary(environment)))


__all__ = ["Agent", "Belief", "Diagnostic", "Percept", "Program", "ProgramError", "RuntimeProblem", "infer", "load",
           "loads", "settled_heap"]
