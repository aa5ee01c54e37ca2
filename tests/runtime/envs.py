"""Small environments for runtime tests: a scripted world whose percepts change by cycle."""

from __future__ import annotations


class ScriptedEnv:
    """Percepts come from ``script(cycle)``; executed actions are logged per cycle."""

    def __init__(self, script, resources: dict[str, tuple[str, ...]]) -> None:
        self.script = script
        self.resources = resources
        self.cycle = 0
        self.log: list[list[tuple[str, tuple]]] = [[]]

    def percepts(self):
        return self.script(self.cycle)

    def actions(self):
        return self.resources

    def execute(self, name, args):
        self.log[-1].append((name, tuple(args)))

    def advance(self):
        self.cycle += 1
        self.log.append([])

    def executed(self, cycle_index: int):
        return self.log[cycle_index]
