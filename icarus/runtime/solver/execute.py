"""Executing the skill the solver chose: an *intention*, advanced one cycle at a time.

Contract: :class:`Intention` ``(skills, knowledge, option)``; ``advance(relations)`` returns
``("done", [])`` when the focus and what the skill achieves (an operator's ``:effects``, a
teleoreactive clause's head) hold, ``("failed", reason)`` when it cannot go on, else
``("running", actions)`` with this cycle's actions. The actions come from the ordinary skill
runner (:meth:`~icarus.runtime.skills.SkillRunner.path_for`, the path kept from cycle to
cycle, percepts re-read) for a teleoreactive clause, and from the runtime's operator intentions
(:class:`icarus.runtime.intentions.Operators`, primitives and macros) for an operator, so a
chosen skill runs exactly as it would for a nominated goal. An
operator's conditions are re-checked every cycle (a primitive aborts when they fail); a
teleoreactive clause's when it is entered. A primitive repeats its action until its effects hold
(durative skills); one whose actions leave the belief state unchanged for ``stall`` cycles fails.
"""

from __future__ import annotations

from ...lang.ir import Var
from .knowledge import Knowledge, dialect_of
from .match import goal_key, holds, state_key, substitute

STALL_CYCLES = 3


class Intention:
    """One chosen skill instance being executed (see the module docstring)."""

    def __init__(self, skills, knowledge: Knowledge, option, stall: int = STALL_CYCLES, operators=None) -> None:
        self.skills = skills
        self.operators = operators
        self.running = None  # the operator intention (icarus.runtime.intentions), once started
        self.knowledge = knowledge
        self.option = option
        self.clause = knowledge.program.skills[option.clause]
        self.operator = dialect_of(self.clause) == "operator"
        head = self.knowledge.head(option.clause)
        self.goal = goal_key(substitute(head, option.bindings))
        self.stall = stall
        from ..skills import PathStep
        self.previous = [PathStep(self.goal, option.clause, dict(option.bindings))]
        self.cycles = 0
        self._last_state = None
        self._still = 0

    def _achieved(self, relations) -> bool:
        b = self.option.bindings
        if not holds(relations, self.option.focus, b):
            return False
        targets = self.knowledge.effects[self.option.clause] if self.operator else [self.knowledge.head(self.option.clause)]
        return all(holds(relations, substitute(p, b), b) for p in targets)

    def advance(self, relations):
        if self._achieved(relations):
            return "done", []
        b = self.option.bindings
        if self.operator or self.cycles == 0:
            failed = [c for c in self.knowledge.conditions[self.option.clause] if not holds(relations, substitute(c, b))]
            if failed:
                from .match import text
                return "failed", f"condition {text(substitute(failed[0], b))} no longer holds"
        state = state_key(relations)
        if self.cycles and state == self._last_state:
            self._still += 1
            if self._still >= self.stall:
                return "failed", f"the world did not change in {self.stall} cycles"
        else:
            self._still = 0
        self._last_state = state
        if self.operator and self.operators is not None:
            return self._operate()
        path = self.skills.path_for(self.goal, self.previous)
        if path is None or path.steps[0].clause != self.option.clause:
            return "failed", "no executable path"
        self.previous = path.steps
        self.cycles += 1
        return "running", list(path.actions)

    def _operate(self):
        """An operator runs as the runtime's intention (primitives and macros alike)."""
        if self.running is None:
            self.running = self.operators.start(self.option.clause, dict(self.option.bindings))
        step = self.operators.step(self.running)
        if step.status == "running":
            self.cycles += 1
            return "running", list(step.actions)
        if step.status == "failed":
            return "failed", step.reason
        return "running", []  # done by its own account; the focus is checked next cycle


class Known:
    """Achieving a focus through skill memory, before means-ends analysis chooses (docs/learning.md).

    ``advance(relations)`` is ``("done", [])`` once the focus holds; ``("failed", reason)`` when
    skill memory has no executable path for it any more, when a belief state comes back (the
    skills go round in a circle) or when the world does not change for ``stall`` cycles; else
    ``("running", actions)`` with the actions of this cycle's path (kept from cycle to cycle, as
    for a nominated goal), preferring a path whose primitive clause undoes none of ``protect``
    (patterns that held when it started and still hold: the goals already achieved) when there
    is one. ``clauses`` is every skill clause its paths used.
    """

    def __init__(self, skills, option, stall: int = STALL_CYCLES, protect=()) -> None:
        self.skills = skills
        self.protect = list(protect)
        self.option = option
        self.goal = goal_key(option.focus)
        self.stall = stall
        self.previous = None
        self.path = None  # this cycle's path
        self.clauses: set[int] = set()
        self.cycles = 0
        self._seen: set = set()
        self._last_state = None
        self._still = 0

    def advance(self, relations):
        if holds(relations, self.option.focus):
            return "done", []
        state = state_key(relations)
        if state == self._last_state:
            self._still += 1
            if self._still >= self.stall:
                return "failed", f"the world did not change in {self.stall} cycles"
        else:
            self._still = 0
            if state in self._seen:
                return "failed", "its skills led back to a belief state already seen"
            self._seen.add(state)
        self._last_state = state
        kept = [p for p in self.protect if holds(relations, p)]
        path = self.skills.path_for(self.goal, self.previous, avoid=self.clobbers(self.skills, kept))
        if path is None:
            return "failed", "no executable path"
        self.previous = path.steps
        self.path = path
        self.clauses.update(step.clause for step in path.steps)
        self.cycles += 1
        return "running", list(path.actions)

    @staticmethod
    def clobbers(skills, kept):
        """``avoid`` for :meth:`~icarus.runtime.skills.SkillRunner.path_for`: whether a primitive
        clause, so bound, would undo (by its head or effects) one of ``kept`` or a subgoal, holding
        now, of a clause on its own path (moving a disk onto the peg the disk above it must go to)."""
        from .match import pattern_of, substitute
        program_skills = skills.program.skills

        def undoes(clause, bindings, steps=()) -> bool:
            guarded = list(kept)
            relations = skills.ctx.relations
            for step in steps[:-1]:
                for sub in program_skills[step.clause].subgoals:
                    p = substitute(pattern_of(sub), step.bindings)
                    if holds(relations, p):
                        guarded.append(p)
            if not guarded:
                return False
            for cond in (clause.head, *clause.effects):
                e = substitute(pattern_of(cond), bindings)
                for g in guarded:
                    if e[0] != g[0] and e[1] == g[1] and len(e[2]) == len(g[2]) and all(
                            isinstance(x, Var) or isinstance(y, Var) or x == y for x, y in zip(e[2], g[2])):
                        return True
            return False
        return undoes
