"""Small environments for runtime tests: a scripted world whose percepts change by cycle, and the
box program several path tests drive through it."""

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


# A box to get done by pushing it left or right, whichever side is open.
BOX_CONCEPTS = """
  ((done ?x) :percepts ((box ?x done t)))
  ((left-open ?x) :percepts ((box ?x left t)))
  ((right-open ?x) :percepts ((box ?x right t)))"""
BOX_SKILLS = """
(create-skills
  ((done ?x) :percepts ((box ?x)) :start ((left-open ?x)) :actions ((*push-left ?x)))
  ((done ?x) :percepts ((box ?x)) :start ((right-open ?x)) :actions ((*push-right ?x))))"""

# The goal nominated while the box is wanted (so it can be retracted and nominated again).
WANTED_BOX_PROGRAM = ("(create-concepts\n  ((wanted ?x) :percepts ((box ?x want t)))" + BOX_CONCEPTS + ")"
                      + BOX_SKILLS + "\n(goals ((done ?x) :nominate ((wanted ?x))))\n")
