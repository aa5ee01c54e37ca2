"""Goal priorities over a run, per goal instance, from a trace's cycles.

Contract: :func:`goal_series` turns the cycles of a :class:`~icarus.inspect.tracefile.Trace` into
a :class:`GoalSeries`: the cycle numbers, and for each goal instance (its literal text, in order of
first nomination) a list with its priority at each cycle, ``None`` where it is not nominated. A
*nomination* is a cycle where an instance is present and was absent the cycle before (or it is the
first cycle); a *retraction* is a cycle where it is absent and was present before. Plots and the
replay page draw from this one computation so that they agree. :func:`solver_series` gives the
problem solver's stack depth, nodes and failures per cycle (a :class:`SolverSeries`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence


@dataclass
class GoalSeries:
    """Priority per goal instance per cycle; ``None`` means not nominated in that cycle."""

    cycles: list[int]
    priorities: dict[str, list[float | None]] = field(default_factory=dict)

    def nominations(self, goal: str) -> list[int]:
        """Cycles in which ``goal`` was (re)nominated."""
        values = self.priorities[goal]
        return [self.cycles[i] for i, v in enumerate(values)
                if v is not None and (i == 0 or values[i - 1] is None)]

    def retractions(self, goal: str) -> list[int]:
        """Cycles in which ``goal`` was gone after being nominated the cycle before."""
        values = self.priorities[goal]
        return [self.cycles[i] for i in range(1, len(values))
                if values[i] is None and values[i - 1] is not None]


def goal_series(cycles: Sequence[dict[str, Any]]) -> GoalSeries:
    """Collect each goal instance's priority over ``cycles`` (see module docstring)."""
    series = GoalSeries([c["cycle"] for c in cycles])
    for index, cycle in enumerate(cycles):
        for goal in cycle.get("goals", []):
            name = str(goal["goal"])
            row = series.priorities.setdefault(name, [None] * len(cycles))
            priority = goal.get("priority")
            value = float(priority) if isinstance(priority, (int, float)) else None
            if row[index] is None or (value is not None and value > row[index]):
                row[index] = value
    return series


def belief_series(cycles: Sequence[dict[str, Any]], literal: str) -> list[float | None]:
    """The degree of the belief ``literal`` at each cycle (``None`` when not believed).

    Needs cycles recorded with beliefs (``"beliefs": [{"belief": text, "degree": d}, ...]`` or
    ``[[text, d], ...]``); matching is on the literal's text, ignoring case and extra spaces.
    """
    wanted = _normal(literal)
    out: list[float | None] = []
    for cycle in cycles:
        found: float | None = None
        for item in cycle.get("beliefs", []) or []:
            text, degree = _belief_item(item)
            if text is not None and _normal(text) == wanted:
                found = degree if found is None else max(found, degree)
        out.append(found)
    return out


def has_beliefs(cycles: Sequence[dict[str, Any]]) -> bool:
    """Whether any cycle records beliefs at all."""
    return any("beliefs" in c for c in cycles)


def _belief_item(item: Any) -> tuple[str | None, float]:
    if isinstance(item, dict):
        text = item.get("belief", item.get("literal"))
        degree = item.get("degree", 1.0)
    elif isinstance(item, (list, tuple)) and item:
        text, degree = item[0], (item[1] if len(item) > 1 else 1.0)
    else:
        text, degree = (item if isinstance(item, str) else None), 1.0
    return (None if text is None else str(text)), float(degree if isinstance(degree, (int, float)) else 1.0)


def _normal(text: str) -> str:
    return " ".join(text.lower().replace("(", " ( ").replace(")", " ) ").split())


@dataclass
class SolverSeries:
    """The problem solver per cycle: stack depth (``None`` in a cycle it did not work), and the
    nodes and failures of the run so far (over every problem posed, not only the current one)."""

    cycles: list[int]
    depth: list[int | None] = field(default_factory=list)
    nodes: list[int | None] = field(default_factory=list)
    failures: list[int | None] = field(default_factory=list)


def solver_series(cycles: Sequence[dict[str, Any]]) -> SolverSeries | None:
    """The solver's figures over ``cycles`` (their ``solver`` entries, docs/trace.md), or None when
    it never worked. A step's ``nodes`` and ``failures`` count its root problem's; a new root
    problem starts from 0, so the totals of the problems before it are added."""
    if not any(isinstance(c.get("solver"), dict) for c in cycles):
        return None
    series = SolverSeries([c["cycle"] for c in cycles])
    done = {"nodes": 0, "failures": 0}        # the finished problems' totals
    current = {"nodes": 0, "failures": 0}     # the current problem's, as last recorded
    for cycle in cycles:
        step = cycle.get("solver")
        if not isinstance(step, dict):
            series.depth.append(None)
            series.nodes.append(None)
            series.failures.append(None)
            continue
        if any(str(e).startswith("new problem") for e in step.get("events", ()) or ()):
            for key in done:
                done[key] += current[key]
                current[key] = 0
        for key in done:
            value = step.get(key)
            if isinstance(value, int) and not isinstance(value, bool):
                current[key] = value
        series.depth.append(len(step.get("stack") or ()))
        series.nodes.append(done["nodes"] + current["nodes"])
        series.failures.append(done["failures"] + current["failures"])
    return series
