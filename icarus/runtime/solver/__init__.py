"""Means-ends problem solving on impasse and for posed problems (docs/solving.md).

Modules: :mod:`.match` (patterns and partial matching against beliefs), :mod:`.knowledge`
(achievers, unchainable conditions, argument types: computed once per program),
:mod:`.problems` (the stack's data and the record kept for learning), :mod:`.execute`
(running a chosen skill), :mod:`.search` (the solver itself).
"""

from .search import MAX_CYCLES, MAX_NODES, Solver

__all__ = ["Solver", "MAX_NODES", "MAX_CYCLES"]
