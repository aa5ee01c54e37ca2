"""The program IR: frozen dataclasses the analyzer checks and the runtime compiles.

Every node keeps the span it came from. Names are lower-case strings; variables keep their
leading ``?``. Constants carry Python values: a symbol is a lower-case ``str`` (``is_string``
False), a double-quoted string keeps its case (``is_string`` True), numbers are ``int`` or
``float``, ``nil`` is ``None`` and ``t`` is ``True``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator, Union

from .source import Span, UNKNOWN_SPAN


@dataclass(frozen=True, slots=True)
class Var:
    """A pattern variable, e.g. ``?car``."""

    name: str
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Const:
    """A constant: symbol, string, number, ``nil`` (None) or ``t`` (True)."""

    value: str | int | float | bool | None
    is_string: bool = False
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        return format_value(self.value, self.is_string)


Term = Union[Var, Const]


@dataclass(frozen=True, slots=True)
class Call:
    """A function application in a test or action argument, e.g. ``(+ ?y2 ?h)``."""

    fn: str
    args: tuple["Expr", ...]
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        # Printed forms key the runtime's caches of subexpressions, so the same call is printed
        # many times while plans are built: its text is remembered (the node beside it, so that
        # its id is not reused meanwhile; a full memo starts again).
        known = _CALL_TEXTS.get(id(self))
        if known is not None and known[0] is self:
            return known[1]
        text = "(" + " ".join([self.fn, *map(str, self.args)]) + ")"
        if len(_CALL_TEXTS) >= 65536:
            _CALL_TEXTS.clear()
        _CALL_TEXTS[id(self)] = (self, text)
        return text


_CALL_TEXTS: dict[int, tuple] = {}  # id(call) -> (call, its printed form)

Expr = Union[Var, Const, Call]


@dataclass(frozen=True, slots=True)
class Literal:
    """A reference to a concept, ``(on ?x ?y)``."""

    pred: str
    args: tuple[Term, ...]
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    @property
    def arity(self) -> int:
        return len(self.args)

    def __str__(self) -> str:
        return "(" + " ".join([self.pred, *map(str, self.args)]) + ")"


@dataclass(frozen=True, slots=True)
class Negation:
    """``(not (literal))``: holds when no belief matches the literal."""

    literal: Literal
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    @property
    def pred(self) -> str:
        return self.literal.pred

    def __str__(self) -> str:
        return f"(not {self.literal})"


Condition = Union[Literal, Negation]


@dataclass(frozen=True, slots=True)
class PerceptPattern:
    """``(type name attr value ...)``: matches one percept of ``type``.

    ``name`` is None when the pattern names no object (``(self)``).
    """

    type: str
    name: Term | None
    attrs: tuple[tuple[str, Term], ...]
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        parts = [self.type] + ([str(self.name)] if self.name is not None else [])
        for attr, value in self.attrs:
            parts += [attr, str(value)]
        return "(" + " ".join(parts) + ")"


@dataclass(frozen=True, slots=True)
class ConceptClause:
    """One definition of a concept; several clauses with one name form a disjunction."""

    head: Literal
    percepts: tuple[PerceptPattern, ...] = ()
    relations: tuple[Condition, ...] = ()
    tests: tuple[Expr, ...] = ()
    pivot: tuple[Var, ...] = ()
    tolerance: float | None = None
    threshold: float | None = None
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    @property
    def name(self) -> str:
        return self.head.pred


@dataclass(frozen=True, slots=True)
class Action:
    """A primitive action ``(*name arg ...)``; arguments are expressions evaluated when it runs."""

    name: str
    args: tuple[Expr, ...]
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        return "(" + " ".join([self.name, *map(str, self.args)]) + ")"


TELEOREACTIVE = "teleoreactive"
OPERATOR = "operator"
DIALECTS = (TELEOREACTIVE, OPERATOR)


@dataclass(frozen=True, slots=True)
class SkillClause:
    """A skill clause of either dialect (docs/language.md, "Skills" and "Operators").

    A *teleoreactive* clause (``dialect == "teleoreactive"``) achieves the concept in its head,
    by ordered ``subgoals`` (re-examined every cycle) or by primitive ``actions``.

    An *operator* (``dialect == "operator"``, the Lisp ICARUS v3.1 form) has a head that is its
    call ``(name ?a ...)`` in the operator namespace, not a concept. Its ``:conditions`` lower
    into ``start``, ``:effects`` into ``effects``, its single ``:action`` into ``actions`` (one
    :class:`Action`; none for a macro), ``:subskills`` into ``subskills`` (the ordered script of
    operator calls; ``()`` for a primitive, or for a macro whose script is empty), and
    ``:percepts``/``:tests`` as for teleoreactive clauses. ``requires`` and ``subgoals`` are
    always empty.
    """

    head: Condition
    percepts: tuple[PerceptPattern, ...] = ()
    start: tuple[Condition, ...] = ()
    requires: tuple[Condition, ...] = ()
    tests: tuple[Expr, ...] = ()
    subgoals: tuple[Condition, ...] = ()
    actions: tuple[Action, ...] = ()
    effects: tuple[Condition, ...] = ()
    span: Span = field(default=UNKNOWN_SPAN, compare=False)
    dialect: str = TELEOREACTIVE
    subskills: tuple[Literal, ...] = ()
    primitive: bool = False  # it has an :actions field, perhaps empty: `:actions ()` waits

    @property
    def name(self) -> str:
        return self.head.pred

    @property
    def is_primitive(self) -> bool:
        """An ``:actions`` clause; with ``:actions ()`` it ends a path with nothing to do now."""
        return self.primitive or bool(self.actions)

    @property
    def is_operator(self) -> bool:
        return self.dialect == OPERATOR

    @property
    def is_macro(self) -> bool:
        """An operator that runs a script of subskills (possibly empty) instead of an action."""
        return self.dialect == OPERATOR and not self.actions

    @property
    def conditions(self) -> tuple[Condition, ...]:
        """An operator's ``:conditions`` (the same tuple as ``start``)."""
        return self.start


@dataclass(frozen=True, slots=True)
class GoalDef:
    """A long-term goal: nominated for each binding of ``nominate`` at ``priority`` x degree.

    A classic ``create-goals`` literal is a goal with no conditions, priority 1 (``classic``).
    """

    head: Condition
    nominate: tuple[Condition, ...] = ()
    priority: float = 1
    classic: bool = False
    span: Span = field(default=UNKNOWN_SPAN, compare=False)
    priority_span: Span | None = field(default=None, compare=False)

    @property
    def name(self) -> str:
        return self.head.pred


@dataclass(frozen=True, slots=True)
class Problem:
    """One problem from ``(create-problems ...)``: a conjunction of goals that may share variables.

    It is satisfied when one consistent binding satisfies every positive goal and no belief
    matches any negated one (under that binding); ``((not (on ?any a)))`` asks that nothing be on
    ``a``.
    """

    goals: tuple[Condition, ...]
    span: Span = field(default=UNKNOWN_SPAN, compare=False)

    def __str__(self) -> str:
        return "(" + " ".join(map(str, self.goals)) + ")"


BINDINGS_CONSTRAINT = "bindings-constraint"
GOAL_CONSTRAINT = "goal-constraint"
CONSTRAINT_TYPES = (BINDINGS_CONSTRAINT, GOAL_CONSTRAINT)


@dataclass(frozen=True, slots=True)
class Constraint:
    """One clause of ``(create-constraints ...)``.

    A ``bindings-constraint`` rejects a binding of a problem when ``goal_conditions`` match its
    instantiated goals and ``belief_conditions`` match beliefs (under one consistent binding).
    A ``goal-constraint`` (parsed by v3.1 but never used) keeps its ``:delete`` and ``:add``
    lists; nothing acts on it (the analyzer warns, W0406).
    """

    name: str
    type: str
    goal_conditions: tuple[Condition, ...] = ()
    belief_conditions: tuple[Condition, ...] = ()
    delete: tuple[Condition, ...] = ()
    add: tuple[Condition, ...] = ()
    span: Span = field(default=UNKNOWN_SPAN, compare=False)


COMBINERS = ("l2", "mean", "min", "product")


MAX_PATH_DEPTH = 100_000
"""The default limit on a skill path's depth, ``(options :max-path-depth N)``."""


@dataclass(frozen=True, slots=True)
class Options:
    """Program-wide settings from an ``(options ...)`` form."""

    tolerance: float = 1.0
    combiner: str = "l2"
    threshold: float = 0.0
    environment: str | None = None  # the environment the program is written for (`city`), if it says
    environment_span: Span | None = field(default=None, compare=False)
    max_path_depth: int = MAX_PATH_DEPTH  # deeper skill paths are a runtime error
    budgets: tuple[tuple[str, float], ...] = ()  # (name, limit) from :max-cycle-seconds etc. (runtime/budget.py)


@dataclass(frozen=True, slots=True)
class Program:
    """A whole program: concept, skill and goal memories in source order, and its options."""

    concepts: tuple[ConceptClause, ...] = ()
    skills: tuple[SkillClause, ...] = ()
    goals: tuple[GoalDef, ...] = ()
    options: Options = Options()
    path: str = "<string>"
    malformed_concepts: tuple[Literal, ...] = ()
    """Heads of concept clauses that could not be lowered (already reported): the analyzer
    counts them as definitions, so one malformed clause does not make its name undefined."""
    problems: tuple[Problem, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    malformed_operators: tuple[Literal, ...] = ()
    """Heads of operator clauses that could not be lowered (already reported), for the same reason."""
    learned: tuple[tuple[int, str], ...] = ()
    """``(index in skills, origin)`` of the skill clauses a learned file gives: those under a
    ``; learned at cycle ...`` comment, as ``icarus run --learn`` writes them (docs/learning.md);
    the origin is that comment's text. The runtime treats them as learned clauses."""

    def concept_names(self) -> list[str]:
        """Defined concept names in first-definition order."""
        return list(dict.fromkeys(c.name for c in self.concepts))

    @property
    def operators(self) -> tuple[SkillClause, ...]:
        """The operator-dialect clauses, in source order."""
        return tuple(s for s in self.skills if s.is_operator)

    def operator_names(self) -> list[str]:
        """Defined operator names in first-definition order (their own namespace)."""
        return list(dict.fromkeys(s.name for s in self.skills if s.is_operator))


def shuffle_conditions(program: Program, rng) -> Program:
    """The program with the conditions of every clause in another order (``rng.shuffle``):
    percepts, relations and tests of concepts; percepts, start, requires and tests of skills;
    the conditions of goals. For checking that nothing depends on the order they are written in."""
    from dataclasses import replace

    def shuffled(items: tuple) -> tuple:
        out = list(items)
        rng.shuffle(out)
        return tuple(out)
    concepts = tuple(replace(c, percepts=shuffled(c.percepts), relations=shuffled(c.relations),
                             tests=shuffled(c.tests)) for c in program.concepts)
    skills = tuple(replace(s, percepts=shuffled(s.percepts), start=shuffled(s.start), requires=shuffled(s.requires),
                           tests=shuffled(s.tests)) for s in program.skills)
    goals = tuple(replace(g, nominate=shuffled(g.nominate)) for g in program.goals)
    return replace(program, concepts=concepts, skills=skills, goals=goals)


def format_value(value, is_string: bool = False) -> str:
    """Print a constant the way a program would write it."""
    if value is None:
        return "nil"
    if value is True:
        return "t"
    if value is False:
        return "nil"
    if is_string:
        return '"' + str(value).replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return repr(value)
    return str(value)


def expr_vars(expr: Expr) -> Iterator[Var]:
    """Every variable occurrence in an expression, left to right."""
    if isinstance(expr, Var):
        yield expr
    elif isinstance(expr, Call):
        for arg in expr.args:
            yield from expr_vars(arg)


def condition_vars(condition: Condition) -> Iterator[Var]:
    """Every variable occurrence in a literal or negation."""
    literal = condition.literal if isinstance(condition, Negation) else condition
    for arg in literal.args:
        if isinstance(arg, Var):
            yield arg


def pattern_vars(pattern: PerceptPattern) -> Iterator[Var]:
    """Every variable occurrence in a percept pattern (name first, then attribute values)."""
    if isinstance(pattern.name, Var):
        yield pattern.name
    for _, value in pattern.attrs:
        if isinstance(value, Var):
            yield value
