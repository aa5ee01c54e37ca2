"""Budgets against programs that load but never finish a cycle (docs/reliability.md).

Contract: a :class:`Budgets` holds the limits (per cycle: CPU seconds, join candidates, beliefs; per
skill search: nodes; the path depth limit is the skill runner's ``:max-path-depth``). A
:class:`Meter` lives on the plans' shared :class:`~icarus.runtime.plan.Context`: every join step
(a percept or relation lookup a clause's join makes for one partial row) adds the number of
candidates it returns to ``meter.candidates``, and every ``CHECK_EVERY`` candidates
:meth:`Meter.check` compares the figures with the
budgets, so the cost in the hot loop is one addition and one comparison. A budget that trips
raises :class:`BudgetExceeded` (a :class:`RuntimeProblem`) naming the clause that was running, the
figure reached and how to raise the budget. Limits come from the program's ``(options ...)``
(``:max-cycle-seconds``, ``:max-join-candidates``, ``:max-beliefs``, ``:max-search-nodes``), or from
``Agent(budgets=...)``; the defaults are far above what the shipped programs use.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, fields
from operator import attrgetter

from .errors import RuntimeProblem

CHECK_EVERY = 4096  # join candidates between two checks of time and beliefs
_FACTS = attrgetter("facts")


@dataclass(frozen=True)
class Budgets:
    """The limits of one cycle (see the module docstring). ``None`` switches one off."""

    # The shipped programs and benchmarks peak at 12,000 join candidates, 5,500 beliefs and 25
    # search nodes in a cycle (benchmarks/inference.py's blocks with 2,000 blocks; the classic
    # Blocks World), in milliseconds: the defaults are hundreds of times that.
    cycle_seconds: float | None = 30.0
    join_candidates: int | None = 5_000_000
    beliefs: int | None = 1_000_000
    search_nodes: int | None = 100_000

    OPTIONS = {"cycle_seconds": ":max-cycle-seconds", "join_candidates": ":max-join-candidates",
               "beliefs": ":max-beliefs", "search_nodes": ":max-search-nodes"}

    @classmethod
    def from_options(cls, options) -> "Budgets":
        """The program's budgets: its ``(options ...)`` values where given, else the defaults."""
        given = dict(getattr(options, "budgets", None) or ())
        return cls(**{f.name: given[f.name] for f in fields(cls) if f.name in given})


class BudgetExceeded(RuntimeProblem):
    """A cycle went over one of its budgets; the message names the clause and the figure."""


class Meter:
    """This cycle's figures against the budgets (see the module docstring)."""

    __slots__ = ("budgets", "candidates", "next_check", "nodes", "started", "label", "relations")

    def __init__(self, budgets: Budgets | None = None) -> None:
        self.budgets = budgets or Budgets()
        self.relations: dict = {}
        self.start()

    def start(self) -> None:
        """A new cycle: figures back to zero."""
        self.candidates = 0
        self.nodes = 0
        self.next_check = CHECK_EVERY
        self.started = time.process_time()
        self.label = ("", "")  # (clause head, location) of what runs: set by its caller, one store


    def check(self) -> None:
        """Compare the figures with the budgets (called every ``CHECK_EVERY`` join candidates)."""
        self.next_check = self.candidates + CHECK_EVERY
        b = self.budgets
        if b.join_candidates is not None and self.candidates > b.join_candidates:
            self._trip("join_candidates", f"{self.candidates:,} join candidates", f"{b.join_candidates:,}")
        if b.beliefs is not None:
            held = sum(map(len, map(_FACTS, self.relations.values())))
            if held > b.beliefs:
                self._trip("beliefs", f"{held:,} beliefs", f"{b.beliefs:,}")
        if b.cycle_seconds is not None:
            spent = time.process_time() - self.started
            if spent > b.cycle_seconds:
                self._trip("cycle_seconds", f"{spent:.1f} CPU seconds", f"{b.cycle_seconds:g}")

    def node(self) -> None:
        """One step of a skill search (a clause binding tried)."""
        self.nodes += 1
        limit = self.budgets.search_nodes
        if limit is not None and self.nodes > limit:
            self._trip("search_nodes", f"{self.nodes:,} skill search nodes", f"{limit:,}")

    def _trip(self, name: str, reached: str, limit: str) -> None:
        option = Budgets.OPTIONS[name]
        clause, where = self.label
        what = f" while matching `{clause}`" if clause else ""
        raise BudgetExceeded(f"this cycle went over a budget{what}: {reached} (the budget is {limit}); "
                             f"if the program means it, raise the budget with (options {option} N)", where)
