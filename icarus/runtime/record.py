"""The per-cycle record: what one cycle perceived, believed, wanted and did (docs/trace.md).

Contract: :class:`CycleRecord` holds plain JSON-able data; ``as_dict()`` gives the trace object
(key order fixed), ``to_json()`` its deterministic one-line JSON (floats rounded to 6 significant
digits, as :func:`icarus.runtime.trace.clean` does).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class CycleRecord:
    """One cycle. ``beliefs``, ``percepts`` and ``world`` are None unless requested."""

    cycle: int
    goals: list[dict] = field(default_factory=list)
    actions: list[dict] = field(default_factory=list)
    paths: list[dict] = field(default_factory=list)
    impasses: list[str] = field(default_factory=list)
    events: list[Any] = field(default_factory=list)
    waiting: list[str] = field(default_factory=list)
    beliefs: list[dict] | None = None
    percepts: list[dict] | None = None
    world: Any = None
    solver: dict | None = None  # the problem solver's step this cycle (docs/solving.md), when it took one
    intentions: list[dict] | None = None  # operator intentions started, done or failed this cycle
    learning: list[dict] | None = None  # clauses learned, not learned, failed or dropped this cycle (docs/learning.md)

    def as_dict(self) -> dict:
        out: dict[str, Any] = {"type": "cycle", "cycle": self.cycle, "goals": self.goals, "actions": self.actions,
                               "paths": self.paths, "impasses": self.impasses, "waiting": self.waiting,
                               "events": self.events}
        if self.beliefs is not None:
            out["beliefs"] = self.beliefs
        if self.percepts is not None:
            out["percepts"] = self.percepts
        if self.solver is not None:
            out["solver"] = self.solver
        if self.intentions is not None:
            out["intentions"] = self.intentions
        if self.learning is not None:
            out["learning"] = self.learning
        if self.world is not None:
            out["world"] = self.world
        return out

    def to_json(self) -> str:
        from .trace import dumps
        return dumps(self.as_dict())

    def __getitem__(self, key: str) -> Any:
        return self.as_dict()[key]
