"""What the solver knows of a program before it starts: achievers, unchainables, argument types.

Contract: :class:`Knowledge` ``(program)`` is computed once per agent.

- ``achievers[(negated, pred)]``: the skill clauses that can achieve a literal of that polarity,
  each as ``(clause index, achieving pattern)``: a teleoreactive clause by its head or by one of
  its ``:effects``; an operator (``clause.dialect == "operator"``) by its effects only. Not the
  clauses in ``ignore`` (learned ones, docs/learning.md) nor a clause whose last subgoal is its own
  head (it hands its head to another clause): skill memory runs them before the solver chooses.
- ``conditions[i]``: the patterns that must hold before clause ``i`` runs (``:start`` and
  ``:requires``; the operator dialect lowers ``:conditions`` into ``:start``; for a
  teleoreactive clause with ``:subgoals``, those too, so that a subgoal no skill reaches becomes
  part of the subproblem instead of a dead end); ``effects[i]`` and
  ``must_bind[i]`` (variables of the head, positive conditions and positive effects: everything
  else either comes from ``:percepts`` when the clause runs or is a "no such belief" wildcard
  in a negation).
- ``unchainable(negated, pred)``: the literal can only be found true, never achieved: a
  primitive concept (or percept-only predicate) no skill mentions in that polarity, or a defined
  concept all of whose relations are unchainable (in the polarity that would help).
- ``types(pred, position)`` and ``var_types(i, var)``: percept types an argument names, from the
  concept definitions' ``:percepts`` (used to enumerate values for variables that nothing else
  binds, such as the peg a Hanoi disk moves to).
"""

from __future__ import annotations

from ...lang.ir import Negation, Program, SkillClause, Var, condition_vars, pattern_vars
from ..learning import is_self_delegating
from .match import Pattern, pattern_of


def dialect_of(clause: SkillClause) -> str:
    return getattr(clause, "dialect", "teleoreactive") or "teleoreactive"


class Knowledge:
    """The program's skills and concepts, indexed for means-ends analysis (see the module docstring)."""

    def __init__(self, program: Program, ignore: frozenset[int] | set[int] = frozenset()) -> None:
        self.program = program
        self.ignore = ignore
        self.achievers: dict[tuple[bool, str], list[tuple[int, Pattern]]] = {}
        self.conditions: list[list[Pattern]] = []
        self.effects: list[list[Pattern]] = []
        self.must_bind: list[set[str]] = []
        for i, clause in enumerate(program.skills):
            achieving = [pattern_of(e) for e in clause.effects]
            if dialect_of(clause) != "operator":
                achieving.insert(0, pattern_of(clause.head))
            if i in ignore or is_self_delegating(clause):
                achieving = []  # executed through skill memory only (learning.py), not a means-ends option
            seen = set()
            for pattern in achieving:
                key = (pattern[0], pattern[1])
                if (key, pattern) in seen:
                    continue
                seen.add((key, pattern))
                self.achievers.setdefault(key, []).append((i, pattern))
            conds = [pattern_of(c) for c in (*clause.start, *clause.requires)]
            if dialect_of(clause) != "operator" and not clause.is_primitive:
                conds += [pattern_of(c) for c in clause.subgoals]  # a subgoal with no path is solved first
            self.conditions.append(conds)
            self.effects.append([pattern_of(e) for e in clause.effects])
            names: set[str] = set()
            if dialect_of(clause) != "operator":
                names |= {v.name for v in condition_vars(clause.head)}
            else:
                names |= {a.name for a in getattr(clause.head, "args", ()) if isinstance(a, Var)}
            for cond in (*clause.start, *clause.requires, *clause.subgoals, *clause.effects):
                if not isinstance(cond, Negation):
                    names |= {v.name for v in condition_vars(cond)}
            self.must_bind.append(names)
        self.concepts: dict[str, list] = {}
        for clause in program.concepts:
            self.concepts.setdefault(clause.name, []).append(clause)
        self._achievable = self._chainable()
        self._types = self._arg_types()

    def head(self, index: int) -> Pattern:
        """Clause ``index``'s head as a pattern (an operator's head names the operator)."""
        return pattern_of(self.program.skills[index].head)

    # ---------------------------------------------------------------- unchainable conditions

    def _chainable(self) -> set[tuple[bool, str]]:
        ok = set(self.achievers)
        changed = True
        while changed:
            changed = False
            for pred, clauses in self.concepts.items():
                for negated in (False, True):
                    if (negated, pred) in ok:
                        continue
                    for clause in clauses:
                        rels = clause.relations
                        # achieve p: achieve some relation as written; falsify p: flip some relation
                        if any(((isinstance(r, Negation) != negated), r.pred) in ok for r in rels):
                            ok.add((negated, pred))
                            changed = True
                            break
        return ok

    def unchainable(self, negated: bool, pred: str) -> bool:
        return (negated, pred) not in self._achievable

    def is_defined(self, pred: str) -> bool:
        """A concept with relations: concept chaining can work on it."""
        return any(c.relations for c in self.concepts.get(pred, ()))

    # ---------------------------------------------------------------- argument types

    def _arg_types(self) -> dict[tuple[str, int], frozenset[str]]:
        types: dict[tuple[str, int], set[str]] = {}
        changed = True
        while changed:
            changed = False
            for pred, clauses in self.concepts.items():
                for clause in clauses:
                    for pos, term in enumerate(clause.head.args):
                        if not isinstance(term, Var):
                            continue
                        found = {p.type for p in clause.percepts if isinstance(p.name, Var) and p.name.name == term.name}
                        for rel in clause.relations:
                            if isinstance(rel, Negation):
                                continue
                            for rpos, rterm in enumerate(rel.args):
                                if isinstance(rterm, Var) and rterm.name == term.name:
                                    found |= types.get((rel.pred, rpos), set())
                        have = types.setdefault((pred, pos), set())
                        if not found <= have:
                            have |= found
                            changed = True
        return {k: frozenset(v) for k, v in types.items()}

    def types(self, pred: str, position: int) -> frozenset[str]:
        return self._types.get((pred, position), frozenset())

    def var_types(self, index: int, var: str) -> frozenset[str]:
        """Percept types variable ``var`` of skill clause ``index`` names (its percepts first, then literals)."""
        clause = self.program.skills[index]
        found = {p.type for p in clause.percepts if isinstance(p.name, Var) and p.name.name == var}
        if found:
            return frozenset(found)
        for pattern in (*self.conditions[index], *self.effects[index]):
            for pos, arg in enumerate(pattern[2]):
                if isinstance(arg, Var) and arg.name == var:
                    found |= self.types(pattern[1], pos)
        return frozenset(found)

    def percept_vars(self, index: int) -> set[str]:
        clause = self.program.skills[index]
        return {v.name for p in clause.percepts for v in pattern_vars(p)}
