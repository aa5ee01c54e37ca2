"""Cross-reference analysis of a lowered program (names, arities, variables, strata, lints).

Placeholder interface while the analyzer is being written: returns no diagnostics.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .diagnostics import Diagnostic
from .ir import Program


@dataclass(frozen=True)
class Vocabulary:
    """What an environment offers: percept types with their attributes, and action arities."""

    percepts: dict[str, frozenset[str]] = field(default_factory=dict)
    actions: dict[str, int] = field(default_factory=dict)


def analyze(program: Program, vocabulary: Vocabulary | None = None) -> list[Diagnostic]:
    return []
