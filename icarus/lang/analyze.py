"""Cross-reference analysis of a lowered program: names, arities, variables, strata and lints.

Contract: ``analyze(program, vocabulary=None)`` returns every meaning problem (E03xx) and warning
(W04xx) it finds, in one pass; it never raises for a user's mistake and never stops at the first
problem. A :class:`Vocabulary` (what an environment perceives and accepts) adds the checks of
percept types, attributes and actions (E0310-E0313); without one those checks are skipped, since
the front end knows nothing of any environment. Variable binding rules live in
:mod:`icarus.lang.bindings`, warnings about unused definitions in :mod:`icarus.lang.lints`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Iterator, Mapping

from . import bindings, lints
from .deps import strata
from .diagnostics import Diagnostic, DiagnosticSink, did_you_mean, line_of
from .functions import FUNCTIONS
from .ir import Action, Call, Condition, ConceptClause, Expr, Literal, Negation, PerceptPattern, Program


@dataclass(frozen=True)
class Vocabulary:
    """What an environment offers: percept types with their attributes, and action arities.

    ``name`` is the environment's name for messages (``city``). An arity is a number, or
    ``(fewest, most)`` for an action with optional arguments (``*grasp-and-lift block [y]``).
    """

    percepts: dict[str, frozenset[str]] = field(default_factory=dict)
    actions: dict[str, int | tuple[int, int]] = field(default_factory=dict)
    name: str = "the environment"

    @classmethod
    def from_mapping(cls, data: Mapping, name: str = "the environment") -> "Vocabulary":
        """Build from ``{"percepts": {type: [attr...]}, "actions": {name: arity}}`` (as ``sim.vocabulary.vocabulary()``);
        an arity is a number or ``[fewest, most]``."""
        percepts = {str(t).lower(): frozenset(str(a).lower() for a in attrs) for t, attrs in data.get("percepts", {}).items()}
        actions = {str(a).lower(): (int(n) if isinstance(n, int) else (int(n[0]), int(n[1])))
                   for a, n in data.get("actions", {}).items()}
        return cls(percepts, actions, name)


def analyze(program: Program, vocabulary: Vocabulary | None = None) -> list[Diagnostic]:
    """Every meaning problem and warning in ``program`` (unsorted; the loader sorts)."""
    sink = DiagnosticSink(program.path)
    _Analyzer(program, vocabulary, sink).run()
    return sink.items


class _Analyzer:
    """Checks names and arities of every reference; delegates variables and lints."""

    def __init__(self, program: Program, vocabulary: Vocabulary | None, sink: DiagnosticSink) -> None:
        self.program = program
        self.vocabulary = vocabulary
        self.sink = sink
        self.definition: dict[str, Literal] = {}  # each concept's first head (malformed clauses count)
        for head in (*(c.head for c in program.concepts), *program.malformed_concepts):
            self.definition.setdefault(head.pred, head)
        self.arity = {name: head.arity for name, head in self.definition.items()}
        self.operator: dict[str, Literal] = {}  # each operator's first head: its own namespace
        for head in (*(s.head for s in program.skills if s.is_operator), *program.malformed_operators):
            self.operator.setdefault(head.pred, head)
        self.percept_types = {p.type for p in _all_patterns(program)}
        if vocabulary is not None:
            self.percept_types |= set(vocabulary.percepts)

    def run(self) -> None:
        self.check_definitions()
        self.check_references()
        self.check_negation_cycles()
        self.check_tests()
        if self.vocabulary is not None:
            self.check_vocabulary(self.vocabulary)
        bindings.check(self.program, self.sink)
        lints.check(self.program, self.sink)

    # ---------------------------------------------------------------- definitions

    def check_definitions(self) -> None:
        """E0303: every clause of a concept (or of an operator) has the arity of its first clause."""
        first: dict[str, ConceptClause] = {}
        for clause in self.program.concepts:
            original = first.setdefault(clause.name, clause)
            if clause.head.arity != original.head.arity:
                self.sink.error("E0303", f"concept `{clause.name}` is defined here with {_args(clause.head.arity)}, "
                                f"but its first clause has {_args(original.head.arity)}", clause.head.span,
                                "clauses with one name are alternatives of one concept and must take the same arguments",
                                notes=[f"the first clause is at {line_of(original.head.span, clause.head.span)}: `{original.head}`"])
        for skill in self.program.operators:
            original = self.operator[skill.name]
            if skill.head.arity != original.arity:
                self.sink.error("E0303", f"operator `{skill.name}` is defined here with {_args(skill.head.arity)}, "
                                f"but its first clause has {_args(original.arity)}", skill.head.span,
                                "clauses with one name are alternatives of one operator and must take the same arguments",
                                notes=[f"the first clause is at {line_of(original.span, skill.head.span)}: `{original}`"])

    # ---------------------------------------------------------------- references

    def check_references(self) -> None:
        """E0301/E0302/E0305: every referenced concept exists and gets its number of arguments."""
        for clause in self.program.concepts:
            for rel in clause.relations:
                self.reference(rel, "relation")
        for skill in self.program.skills:
            if skill.is_operator:
                for field_name, conditions in (("condition", skill.start), ("effect", skill.effects)):
                    for condition in conditions:
                        self.reference(condition, field_name)
                for call in skill.subskills:
                    self.operator_call(call)
                continue
            self.skill_head(skill.head)
            for field_name, conditions in (("start condition", skill.start), ("requirement", skill.requires),
                                           ("subgoal", skill.subgoals), ("effect", skill.effects)):
                for condition in conditions:
                    self.reference(condition, field_name)
        for goal in self.program.goals:
            self.reference(goal.head, "goal")
            for condition in goal.nominate:
                self.reference(condition, "nomination condition")
        for problem in self.program.problems:
            for condition in problem.goals:
                self.reference(condition, "problem")
        for constraint in self.program.constraints:
            for field_name, conditions in (("goal condition", constraint.goal_conditions),
                                           ("belief condition", constraint.belief_conditions),
                                           ("constraint's `:delete`", constraint.delete),
                                           ("constraint's `:add`", constraint.add)):
                for condition in conditions:
                    self.reference(condition, field_name)

    def operator_call(self, call: Literal) -> None:
        """E0314/E0302: a subskill calls a defined operator with its number of arguments."""
        head = self.operator.get(call.pred)
        if head is None:
            helps = [did_you_mean(call.pred, self.operator, "an operator")]
            if call.pred in self.arity:
                helps.append(f"`{call.pred}` is a concept, not an operator: `:subskills` calls operators by name; "
                             "to achieve a concept, call an operator whose `:effects` include it")
            self.sink.error("E0314", f"undefined operator `{call.pred}` in a subskill", call.span, *helps,
                            "the operators are the heads of the program's `:conditions`/`:action`/`:subskills` clauses")
            return
        if call.arity != head.arity:
            self.sink.error("E0302", f"operator `{call.pred}` takes {_args(head.arity)}, but is given {call.arity}",
                            call.span, notes=[f"`{head}` is defined at {line_of(head.span, call.span)}"])

    def reference(self, condition: Condition, role: str) -> None:
        literal = _literal(condition)
        if literal.pred not in self.arity:
            self.sink.error("E0301", f"undefined concept `{literal.pred}` in {_a(role)}", literal.span,
                            *self.name_helps(literal.pred))
            return
        self.check_arity(literal)

    def skill_head(self, head: Condition) -> None:
        literal = _literal(head)
        if literal.pred not in self.arity:
            self.sink.error("E0305", f"skill head `{literal.pred}` is not a concept", literal.span,
                            *self.name_helps(literal.pred),
                            "a skill's head names the concept it achieves; define that concept in (create-concepts ...)")
            return
        self.check_arity(literal)

    def check_arity(self, literal: Literal) -> None:
        expected = self.arity[literal.pred]
        if literal.arity != expected:
            head = self.definition[literal.pred]
            self.sink.error("E0302", f"concept `{literal.pred}` takes {_args(expected)}, but is given {literal.arity}",
                            literal.span, notes=[f"`{head}` is defined at {line_of(head.span, literal.span)}"])

    def name_helps(self, name: str) -> list[str]:
        helps = [did_you_mean(name, self.arity, "a concept")]
        if name in self.operator:
            helps.append(f"`{name}` is an operator, not a concept: conditions, effects and goals name concepts")
        if name in self.percept_types:
            helps.append(f"`{name}` is a percept type; did you mean to put `({name} ?x)` in :percepts?")
        return helps

    # ---------------------------------------------------------------- negation

    def check_negation_cycles(self) -> None:
        """E0304: a concept may not depend on itself through a `not` (it could not be stratified)."""
        for cycle in strata(self.program).negative_cycles:
            source, target = cycle[0], cycle[1]
            span = next((rel.span for c in self.program.concepts if c.name == source for rel in c.relations
                         if isinstance(rel, Negation) and rel.pred == target), None)
            path = " -> ".join(cycle)
            self.sink.error("E0304", f"concept `{source}` depends on itself through `not`: {path}", span,
                            "a concept cannot be evaluated before the concepts it negates; break the cycle by "
                            "defining the negated condition from percepts or other concepts")

    # ---------------------------------------------------------------- test functions

    def check_tests(self) -> None:
        """E0308/E0309: tests and action arguments call only known functions, with their arity."""
        for expr in _all_exprs(self.program):
            for call in _calls(expr):
                spec = FUNCTIONS.get(call.fn)
                if spec is None:
                    helps = [did_you_mean(call.fn, FUNCTIONS, "a function")]
                    if call.fn in self.arity:
                        helps.append(f"`{call.fn}` is a concept; concepts belong in :relations (concepts) or :start (skills)")
                    helps.append("the test functions are listed in docs/language.md (`icarus explain E0308`)")
                    self.sink.error("E0308", f"unknown test function `{call.fn}`", call.span, *helps)
                elif len(call.args) < spec.min_args or (spec.max_args is not None and len(call.args) > spec.max_args):
                    self.sink.error("E0309", f"`{call.fn}` takes {_range(spec.min_args, spec.max_args)}, "
                                    f"but is given {len(call.args)}", call.span, f"`{call.fn}`: {spec.doc}")

    # ---------------------------------------------------------------- environment

    def check_vocabulary(self, vocabulary: Vocabulary) -> None:
        """E0310-E0313: percept types, attributes and actions exist in the environment."""
        env = vocabulary.name
        for pattern in _all_patterns(self.program):
            attrs = vocabulary.percepts.get(pattern.type)
            if attrs is None:
                helps = [did_you_mean(pattern.type, vocabulary.percepts, "a percept type")]
                if pattern.type in self.arity:
                    helps.append(f"`{pattern.type}` is a concept; concepts belong in :relations, percepts in :percepts")
                helps.append(f"the {env} environment perceives " + ", ".join(f"`{t}`" for t in sorted(vocabulary.percepts)))
                self.sink.error("E0310", f"unknown percept type `{pattern.type}` in the {env} environment", pattern.span, *helps)
                continue
            for attr, value in pattern.attrs:
                if attr not in attrs:
                    self.sink.error("E0311", f"percept type `{pattern.type}` has no attribute `{attr}` in the {env} environment",
                                    pattern.span, did_you_mean(attr, attrs, "an attribute"),
                                    f"`{pattern.type}` has " + ", ".join(f"`{a}`" for a in sorted(attrs)))
        for skill in self.program.skills:
            for action in skill.actions:
                self.check_action(action, vocabulary)

    def check_action(self, action: Action, vocabulary: Vocabulary) -> None:
        env = vocabulary.name
        arity = vocabulary.actions.get(action.name)
        if arity is None:
            self.sink.error("E0312", f"unknown action `{action.name}` in the {env} environment", action.span,
                            did_you_mean(action.name, vocabulary.actions, "an action"),
                            f"the {env} environment accepts " + ", ".join(f"`{a}`" for a in sorted(vocabulary.actions)))
        else:
            low, high = (arity, arity) if isinstance(arity, int) else arity
            if not low <= len(action.args) <= high:
                self.sink.error("E0313", f"action `{action.name}` takes {_range(low, high)}, but is given {len(action.args)}",
                                action.span)


# -------------------------------------------------------------------- helpers


def _literal(condition: Condition) -> Literal:
    return condition.literal if isinstance(condition, Negation) else condition


def _a(noun: str) -> str:
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


def _args(n: int) -> str:
    return "1 argument" if n == 1 else f"{n} arguments"


def _range(low: int, high: int | None) -> str:
    if high is None:
        return f"at least {_args(low)}"
    if low == high:
        return _args(low)
    return f"{low} to {high} arguments"


def _all_patterns(program: Program) -> Iterator[PerceptPattern]:
    for clause in program.concepts:
        yield from clause.percepts
    for skill in program.skills:
        yield from skill.percepts


def _all_exprs(program: Program) -> Iterator[Expr]:
    for clause in program.concepts:
        yield from clause.tests
    for skill in program.skills:
        yield from skill.tests
        for action in skill.actions:
            yield from action.args


def _calls(expr: Expr) -> Iterable[Call]:
    """Every function call inside ``expr``, outermost first."""
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, Call):
            yield node
            stack.extend(reversed(node.args))
