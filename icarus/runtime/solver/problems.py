"""The solver's data: problems on the stack, the options it chose, and what it learned from them.

Contract: a :class:`Problem` is a conjunctive (``kind == "all"``) or disjunctive (``"any"``,
from falsifying a derived belief) set of goal patterns, with its failure memory, the belief
states it has seen and its current :class:`Option`. A :class:`Choice` is the record kept for
learning (docs/learning.md) when an option achieved its focus: ``Choice.as_dict()`` gives

- ``goal``: the focus achieved, e.g. ``"(holding a)"``;
- ``method``: ``"skill"`` (skill chaining) or ``"concept"`` (concept chaining);
- ``skill``: the instantiated head of the skill executed (``"(pick-up a table)"``), or for
  concept chaining the concept and clause (``"concept (clear a) (clause 1)"``); ``clause``
  its index (in ``program.skills`` or among the concept's clauses); ``bindings`` the variables
  of that clause as bound;
- ``start``: its conditions (or relations) that already held when it was chosen -- the learned
  clause's ``:start``; ``subgoals``: the ones that did not, in the order they were achieved --
  its ``:subgoals`` (followed by the skill's head for skill chaining);
- ``kind``: ``"all"``, or ``"any"`` when a disjunctive subproblem (any relation undone) was solved;
- ``problem``: the goals of the problem it served; ``cycles``: ``[chosen, achieved]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .match import Pattern, holds, text


@dataclass
class Option:
    """One way to work on a focus: a skill instance or a concept clause, with its unmet conditions."""

    focus: Pattern
    method: str  # "skill" or "concept"
    clause: int
    bindings: dict[str, Any]
    unmet: list[Pattern]
    held: list[Pattern]
    score: tuple
    kind: str
    key: tuple
    label: str
    achieved: list[str] = field(default_factory=list)
    children: list[int] = field(default_factory=list)
    outcome: str = "open"
    started: int = 0
    finished: int = 0
    state: Any = None  # the belief state it was chosen in (failure memory is per state)


@dataclass
class Problem:
    """One problem on the stack."""

    id: int
    goals: list[Pattern]
    kind: str
    parent: "Problem | None"
    via: Option | None
    created: int
    memory: set
    seen: set = field(default_factory=set)
    choice: Option | None = None
    intention: Any = None
    achieved: list[str] = field(default_factory=list)
    held_at_start: list[str] = field(default_factory=list)
    status: str = "open"
    alternatives: int = 0  # alternative options taken on the path from the root (docs/solving.md)

    def note_achieved(self, relations) -> None:
        """Append goals that hold now and did not at the start, in the order they came to hold."""
        for g in self.goals:
            t = text(g)
            if t not in self.achieved and t not in self.held_at_start and holds(relations, g):
                self.achieved.append(t)


@dataclass
class Choice:
    """How one focus was achieved (see the module docstring)."""

    goal: str
    method: str
    skill: str
    clause: int
    bindings: dict[str, Any]
    start: list[str]
    subgoals: list[str]
    kind: str
    problem: list[str]
    cycles: list[int]

    @classmethod
    def of(cls, option: Option, knowledge, problem: Problem) -> "Choice":
        subgoals = list(option.achieved)
        for u in option.unmet:  # conditions met without being the focus of a recorded subproblem
            if text(u) not in subgoals:
                subgoals.append(text(u))
        start = [text(h) for h in option.held if text(h) not in subgoals]  # held, and never had to be redone
        skill = option.label.split(" ", 1)[1] if option.method == "skill" else option.label
        return cls(text(option.focus), option.method, skill, option.clause, dict(sorted(option.bindings.items())),
                   start, subgoals, option.kind, [text(g) for g in problem.goals], [option.started, option.finished])

    def as_dict(self) -> dict:
        return {"goal": self.goal, "method": self.method, "skill": self.skill, "clause": self.clause,
                "bindings": self.bindings, "start": self.start, "subgoals": self.subgoals, "kind": self.kind,
                "problem": self.problem, "cycles": self.cycles}


@dataclass
class RootResult:
    """The outcome of one posed problem."""

    goals: list[str]
    source: str
    first_cycle: int
    last_cycle: int = 0
    cycles: int = 0
    nodes: int = 0
    failures: int = 0
    backtracks: int = 0
    restarts: int = 0
    rounds: int = 1
    solved: bool | None = None
    reason: str = ""

    def as_dict(self) -> dict:
        return {"problem": self.goals, "source": self.source, "solved": bool(self.solved), "reason": self.reason,
                "cycles": self.cycles, "nodes": self.nodes, "failures": self.failures, "backtracks": self.backtracks,
                "restarts": self.restarts, "rounds": self.rounds, "first-cycle": self.first_cycle, "last-cycle": self.last_cycle}
