"""Lowering s-expressions into the IR, checking the shape of every form and field.

Each clause is lowered on its own: a malformed clause is reported and skipped, and lowering goes
on with the next, so one pass reports every shape problem. Meaning (names, arities, variables)
is the analyzer's job (:mod:`icarus.lang.analyze`).
"""

from __future__ import annotations

from typing import Sequence

from .diagnostics import DiagnosticSink, did_you_mean
from .ir import (BINDINGS_CONSTRAINT, COMBINERS, CONSTRAINT_TYPES, GOAL_CONSTRAINT, OPERATOR, Action, Call, Condition,
                 ConceptClause, Const, Constraint, Expr, GoalDef, Literal, Negation, Options, PerceptPattern, Problem,
                 Program, SkillClause, Term, Var)
from .sexpr import Number, Quote, SExpr, SList, String, Symbol, Variable, to_text

CONCEPT_FIELDS = (":percepts", ":relations", ":tests", ":pivot", ":tolerance", ":threshold")
SKILL_FIELDS = (":percepts", ":start", ":requires", ":tests", ":subgoals", ":actions", ":effects")
OPERATOR_FIELDS = (":percepts", ":conditions", ":tests", ":effects", ":subskills", ":action")
TELEOREACTIVE_ONLY = (":start", ":requires", ":subgoals", ":actions")
OPERATOR_ONLY = (":conditions", ":subskills", ":action")
OPERATOR_SPELLING = {":start": ":conditions", ":requires": ":conditions", ":subgoals": ":subskills", ":actions": ":action"}
CONSTRAINT_FIELDS = (":type", ":goal-conditions", ":belief-conditions", ":delete", ":add")
GOAL_FIELDS = (":nominate", ":priority")
OPTION_FIELDS = (":tolerance", ":combiner", ":threshold", ":environment", ":max-path-depth")
# The run-time budgets (icarus/runtime/budget.py): option -> (Options.budgets key, whole number?)
BUDGET_FIELDS = {":max-cycle-seconds": ("cycle_seconds", False), ":max-join-candidates": ("join_candidates", True),
                 ":max-beliefs": ("beliefs", True), ":max-search-nodes": ("search_nodes", True)}

CONCEPT_BLOCKS = ("create-concepts", "concepts")
SKILL_BLOCKS = ("create-skills", "skills")
GOAL_BLOCKS = ("create-goals", "goals")
OPTION_BLOCKS = ("options",)
PROBLEM_BLOCKS = ("create-problems", "problems")
CONSTRAINT_BLOCKS = ("create-constraints", "constraints")
TOP_LEVEL = CONCEPT_BLOCKS + SKILL_BLOCKS + GOAL_BLOCKS + OPTION_BLOCKS + PROBLEM_BLOCKS + CONSTRAINT_BLOCKS


class _Skip(Exception):
    """Raised inside one clause after its problem is reported, to skip just that clause."""


def lower(forms: list[SExpr], sink: DiagnosticSink) -> Program:
    """Lower every top-level form into one :class:`Program`; problems go to ``sink``."""
    return lower_files([(forms, sink)])


def lower_files(parts: Sequence[tuple[list[SExpr], DiagnosticSink]]) -> Program:
    """Lower the forms of several files into one :class:`Program`, as if they were one file read in
    order: clauses, goals and problems in file order, and each ``(options ...)`` form setting the
    fields it gives over those set before. Each file's problems go to its own sink; the program's
    ``path`` is the first file's."""
    lowerer = _Lowerer(parts[0][1])
    for forms, sink in parts:
        lowerer.sink = sink
        for form in forms:
            lowerer.top_level(form)
    return lowerer.build(parts[0][1].path)


def lower_condition(expr: SExpr, sink: DiagnosticSink) -> Condition | None:
    """Lower one literal or ``(not literal)`` on its own (a query typed by a user)."""
    try:
        return _Lowerer(sink).condition(expr)
    except _Skip:
        return None


def describe(expr: SExpr) -> str:
    """A short printed form of an s-expression for messages."""
    text = to_text(expr)
    return text if len(text) <= 40 else text[:37] + "..."


def _is_literal(expr: SExpr) -> bool:
    return isinstance(expr, SList) and bool(expr.items) and isinstance(expr.items[0], Symbol)


def is_nil(expr: SExpr) -> bool:
    return isinstance(expr, Symbol) and expr.name == "nil"


class _Lowerer:
    def __init__(self, sink: DiagnosticSink) -> None:
        self.sink = sink
        self.concepts: list[ConceptClause] = []
        self.malformed_concepts: list[Literal] = []
        self.skills: list[SkillClause] = []
        self.goals: list[GoalDef] = []
        self.problems: list[Problem] = []
        self.constraints: list[Constraint] = []
        self.malformed_operators: list[Literal] = []
        self.options = Options()

    # ----------------------------------------------------------------- top level

    def build(self, path: str) -> Program:
        return Program(tuple(self.concepts), tuple(self.skills), tuple(self.goals), self.options, path,
                       tuple(self.malformed_concepts), tuple(self.problems), tuple(self.constraints),
                       tuple(self.malformed_operators))

    def top_level(self, form: SExpr) -> None:
        if not (isinstance(form, SList) and form.items and isinstance(form.items[0], Symbol)):
            self.sink.error("E0201", f"expected a top-level form such as `(create-concepts ...)`, found `{describe(form)}`",
                            form.span, "a program is made of (create-concepts ...), (create-skills ...), (create-goals ...) and (options ...) forms")
            return
        name = form.items[0].name
        body = form.items[1:]
        if name in CONCEPT_BLOCKS:
            self.each(body, self.concept, self.concepts)
        elif name in SKILL_BLOCKS:
            self.each(body, self.skill, self.skills)
        elif name in GOAL_BLOCKS:
            self.each(body, self.goal, self.goals)
        elif name in OPTION_BLOCKS:
            self.program_options(form)
        elif name in PROBLEM_BLOCKS:
            self.each(body, self.problem, self.problems)
        elif name in CONSTRAINT_BLOCKS:
            self.each(body, self.constraint, self.constraints)
        else:
            self.sink.error("E0201", f"unknown top-level form `{name}`", form.items[0].span,
                            did_you_mean(name, TOP_LEVEL, "a form"),
                            "the top-level forms are " + ", ".join(f"`{n}`" for n in TOP_LEVEL))

    def each(self, items, lower_one, into: list) -> None:
        for item in items:
            try:
                into.append(lower_one(item))
            except _Skip:
                pass

    def fail(self, code: str, message: str, expr: SExpr, *helps: str, notes=()):
        self.sink.error(code, message, expr.span, *helps, notes=notes)
        raise _Skip

    # ----------------------------------------------------------------- clauses

    def fields(self, clause: SList, allowed: tuple[str, ...], kind: str) -> dict[str, SExpr]:
        """The keyword/value pairs after a clause's head; unknown or repeated keywords are errors."""
        found: dict[str, SExpr] = {}
        items = clause.items[1:]
        i = 0
        ok = True
        while i < len(items):
            key = items[i]
            if not (isinstance(key, Symbol) and key.is_keyword):
                self.sink.error("E0204", f"expected a keyword such as `{allowed[0]}`, found `{describe(key)}`", key.span,
                                "each field of a clause is a keyword followed by its value")
                ok = False
                i += 1
                continue
            if key.name not in allowed:
                self.sink.error("E0203", f"unknown keyword `{key.name}` in a {kind}", key.span,
                                did_you_mean(key.name, allowed, "a keyword"),
                                f"a {kind} takes " + ", ".join(f"`{k}`" for k in allowed))
                ok = False
                i += 2
                continue
            if i + 1 >= len(items) or (isinstance(items[i + 1], Symbol) and items[i + 1].is_keyword):
                self.sink.error("E0206", f"keyword `{key.name}` has no value", key.span)
                ok = False
                i += 1
                continue
            if key.name in found:
                self.sink.error("E0205", f"field `{key.name}` is given twice in this {kind}", key.span,
                                "merge the two lists into one field")
                ok = False
            found[key.name] = items[i + 1]
            i += 2
        if not ok:
            raise _Skip
        return found

    def clause_parts(self, item: SExpr, kind: str) -> SList:
        if not (isinstance(item, SList) and item.items and isinstance(item.items[0], SList)):
            self.fail("E0202", f"expected a {kind} clause `((head ?args...) :keyword value ...)`, found `{describe(item)}`", item,
                      f"a {kind} starts with its head in parentheses, such as `((on ?x ?y) ...)`")
        return item

    def concept(self, item: SExpr) -> ConceptClause:
        clause = self.clause_parts(item, "concept")
        head = self.head(clause.items[0])
        self.malformed_concepts.append(head)  # until the whole clause has lowered
        f = self.fields(clause, CONCEPT_FIELDS, "concept")
        lowered = ConceptClause(
            head=head,
            percepts=self.list_of(f.get(":percepts"), self.percept, "percept patterns"),
            relations=self.list_of(f.get(":relations"), self.condition, "concept references"),
            tests=self.list_of(f.get(":tests"), self.test, "tests"),
            pivot=self.list_of(f.get(":pivot"), self.pivot_var, "variables"),
            tolerance=self.number(f.get(":tolerance"), positive=True),
            threshold=self.number(f.get(":threshold"), unit=True),
            span=clause.span,
        )
        self.malformed_concepts.pop()
        return lowered

    def skill(self, item: SExpr) -> SkillClause:
        clause = self.clause_parts(item, "skill")
        keywords = [k for k in clause.items[1:] if isinstance(k, Symbol) and k.is_keyword]
        if any(k.name in OPERATOR_ONLY for k in keywords):
            return self.operator(clause, keywords)
        head = self.condition(clause.items[0])
        f = self.fields(clause, SKILL_FIELDS, "skill")
        has_sub, has_act = ":subgoals" in f, ":actions" in f
        if has_sub == has_act:
            self.fail("E0207", "a skill needs exactly one of `:subgoals` and `:actions`" if has_sub else
                      "this skill has neither `:subgoals` nor `:actions`", clause.items[0],
                      "a primitive skill lists `:actions`; a non-primitive one lists `:subgoals`")
        return SkillClause(
            head=head,
            percepts=self.list_of(f.get(":percepts"), self.percept, "percept patterns"),
            start=self.list_of(f.get(":start"), self.condition, "concept references"),
            requires=self.list_of(f.get(":requires"), self.condition, "concept references"),
            tests=self.list_of(f.get(":tests"), self.test, "tests"),
            subgoals=self.list_of(f.get(":subgoals"), self.condition, "subgoals"),
            actions=self.list_of(f.get(":actions"), self.action, "actions"),
            effects=self.list_of(f.get(":effects"), self.condition, "concept references"),
            span=clause.span,
            primitive=has_act and not has_sub,
        )

    def operator(self, clause: SList, keywords: list[Symbol]) -> SkillClause:
        """A v3.1 operator: its head is its call in the operator namespace (docs/language.md, "Operators")."""
        head = self.head(clause.items[0], "an operator head", "(unstack ?block ?from)")
        self.malformed_operators.append(head)  # until the whole clause has lowered
        marker = next(k for k in keywords if k.name in OPERATOR_ONLY)
        for key in keywords:
            if key.name in TELEOREACTIVE_ONLY:
                self.fail("E0213", f"`{key.name}` is a teleoreactive field, but this clause is an operator "
                          f"(it has `{marker.name}`)", key,
                          f"an operator writes `{OPERATOR_SPELLING[key.name]}` where a teleoreactive skill writes `{key.name}`",
                          "write each clause in one dialect: `:start :requires :subgoals :actions` (teleoreactive) or "
                          "`:conditions :subskills :action` (operator)")
        f = self.fields(clause, OPERATOR_FIELDS, "operator")
        has_sub, has_act = ":subskills" in f, ":action" in f
        if has_sub == has_act:
            self.fail("E0212", "an operator needs exactly one of `:subskills` and `:action`" if has_sub else
                      "this operator has neither `:subskills` nor `:action`", clause.items[0],
                      "a primitive operator has one `:action`; a macro lists its `:subskills` (`()` for none)")
        action = ()
        if has_act:
            value = f[":action"]
            if isinstance(value, SList) and value.items and isinstance(value.items[0], SList):
                self.fail("E0208", "an operator's `:action` is one action form, found a list of them", value,
                          "write a single action such as `(*grasp ?block)`; to run several in order, "
                          "make a macro whose `:subskills` call one primitive operator each")
            action = (self.action(value),)
        lowered = SkillClause(
            head=head,
            percepts=self.list_of(f.get(":percepts"), self.percept, "percept patterns"),
            start=self.list_of(f.get(":conditions"), self.condition, "concept references"),
            tests=self.list_of(f.get(":tests"), self.test, "tests"),
            actions=action,
            effects=self.list_of(f.get(":effects"), self.condition, "concept references"),
            span=clause.span,
            dialect=OPERATOR,
            subskills=self.list_of(f.get(":subskills"), self.call, "operator calls"),
        )
        self.malformed_operators.pop()
        return lowered

    def call(self, expr: SExpr) -> Literal:
        """One operator call in a `:subskills` script, ``(name arg ...)``."""
        if isinstance(expr, SList) and expr.items and isinstance(expr.items[0], Symbol) and expr.items[0].name == "not":
            self.fail("E0204", "a subskill is an operator call such as `(unstack ?block ?from)`, not a negation", expr,
                      "`:subskills` runs operators in order; what they achieve belongs in `:effects`")
        if not (isinstance(expr, SList) and expr.items and isinstance(expr.items[0], Symbol)):
            self.fail("E0204", f"expected an operator call such as `(unstack ?block ?from)`, found `{describe(expr)}`", expr)
        return self.literal(expr, "an operator")

    def problem(self, item: SExpr) -> Problem:
        """One argument of `(create-problems ...)`: a list of literals, one conjunctive problem."""
        if isinstance(item, SList) and item.items and isinstance(item.items[0], Symbol):
            self.fail("E0204", f"a problem is a list of literals, found the single literal `{describe(item)}`", item,
                      f"wrap it in parentheses: `({describe(item)})`; each argument of (create-problems ...) is one problem")
        if not isinstance(item, SList) or not item.items:
            self.fail("E0204", f"a problem is a non-empty list of literals such as `((on a b) (on b c))`, found `{describe(item)}`",
                      item)
        return Problem(tuple(self.condition(goal) for goal in item.items), item.span)

    def constraint(self, item: SExpr) -> Constraint:
        """One `(create-constraints ...)` clause: `((name) :type T :goal-conditions G :belief-conditions B)`."""
        if not (isinstance(item, SList) and item.items):
            self.fail("E0202", f"expected a constraint clause `((name) :type bindings-constraint ...)`, found `{describe(item)}`", item)
        head = item.items[0]
        if isinstance(head, SList) and len(head.items) == 1 and isinstance(head.items[0], Symbol):
            head = head.items[0]
        if not isinstance(head, Symbol) or head.is_keyword:
            self.fail("E0202", f"a constraint's head is its name in parentheses, such as `(city-reachable)`, found "
                      f"`{describe(item.items[0])}`", item.items[0])
        f = self.fields(item, CONSTRAINT_FIELDS, "constraint")
        value = f.get(":type")
        if value is None:
            self.fail("E0204", f"constraint `{head.name}` has no `:type`", head,
                      "give `:type bindings-constraint` (v3.1 also parses `goal-constraint`, which nothing uses)")
        if isinstance(value, Quote):
            value = value.datum
        kind = value.name if isinstance(value, Symbol) and not value.is_keyword else None
        if kind not in CONSTRAINT_TYPES:
            self.fail("E0204", f"`:type` must be `bindings-constraint` or `goal-constraint`, found `{describe(value)}`", value,
                      did_you_mean(str(kind), CONSTRAINT_TYPES, "a constraint type") if kind else "")
        if kind == BINDINGS_CONSTRAINT:
            for key in (":delete", ":add"):
                if key in f:
                    self.fail("E0204", f"`{key}` belongs to a goal constraint, not a bindings constraint", f[key],
                              "a bindings constraint has `:goal-conditions` and `:belief-conditions`")
        if ":goal-conditions" not in f:
            self.fail("E0204", f"constraint `{head.name}` has no `:goal-conditions`", head,
                      "a constraint applies to the goals its `:goal-conditions` match")
        conditions = lambda key: self.list_of(f.get(key), self.condition, "concept references")
        constraint = Constraint(head.name, kind, conditions(":goal-conditions"), conditions(":belief-conditions"),
                                conditions(":delete"), conditions(":add"), item.span)
        if kind == GOAL_CONSTRAINT:
            self.sink.warning("W0406", f"goal constraint `{head.name}` is accepted but has no effect", value.span,
                              "Lisp ICARUS v3.1 parsed goal constraints but never used them; neither does this ICARUS",
                              "only `bindings-constraint` constraints reject bindings of a problem")
        return constraint

    def goal(self, item: SExpr) -> GoalDef:
        if isinstance(item, SList) and item.items and isinstance(item.items[0], Symbol):
            return GoalDef(head=self.condition(item), classic=True, span=item.span)
        clause = self.clause_parts(item, "goal")
        head = self.condition(clause.items[0])
        f = self.fields(clause, GOAL_FIELDS, "goal")
        priority_expr = f.get(":priority")
        priority = self.number(priority_expr)
        return GoalDef(head=head, nominate=self.list_of(f.get(":nominate"), self.condition, "concept references"),
                       priority=1 if priority is None else priority, span=clause.span,
                       priority_span=priority_expr.span if priority_expr is not None else None)

    def program_options(self, form: SList) -> None:
        try:
            f = self.fields(form, OPTION_FIELDS + tuple(BUDGET_FIELDS), "options form")
        except _Skip:
            return
        options = self.options
        try:
            if ":tolerance" in f:
                options = _replace(options, tolerance=self.number(f[":tolerance"], positive=True))
            if ":threshold" in f:
                options = _replace(options, threshold=self.number(f[":threshold"], unit=True))
            if ":combiner" in f:
                value = f[":combiner"]
                name = value.datum.name if isinstance(value, Quote) and isinstance(value.datum, Symbol) else getattr(value, "name", None)
                if not isinstance(value, (Symbol, Quote)) or name not in COMBINERS:
                    self.fail("E0209", f"`:combiner` must be one of {', '.join(COMBINERS)}, found `{describe(value)}`", value,
                              did_you_mean(str(name), COMBINERS, "a combiner") if name else "")
                options = _replace(options, combiner=name)
            if ":max-path-depth" in f:
                value = f[":max-path-depth"]
                depth = self.number(value, positive=True)
                if depth != int(depth):
                    self.fail("E0209", f"`:max-path-depth` must be a whole number of levels, found `{describe(value)}`", value)
                options = _replace(options, max_path_depth=int(depth))
            if ":environment" in f:
                value = f[":environment"]
                if isinstance(value, Quote):
                    value = value.datum
                if not isinstance(value, Symbol) or value.is_keyword:
                    self.fail("E0209", f"`:environment` names an environment, such as `city`; found `{describe(value)}`", value)
                options = _replace(options, environment=value.name, environment_span=value.span)
            budgets = dict(options.budgets)
            for option, (key, whole) in BUDGET_FIELDS.items():
                if option in f:
                    value = self.number(f[option], positive=True)
                    if whole and value != int(value):
                        self.fail("E0209", f"`{option}` must be a whole number, found `{describe(f[option])}`", f[option])
                    budgets[key] = int(value) if whole else float(value)
            options = _replace(options, budgets=tuple(sorted(budgets.items())))
        except _Skip:
            return
        self.options = options

    # ----------------------------------------------------------------- pieces

    def list_of(self, value: SExpr | None, lower_one, what: str) -> tuple:
        if value is None or is_nil(value):
            return ()
        if not isinstance(value, SList):
            self.fail("E0204", f"expected a list of {what}, found `{describe(value)}`", value,
                      f"write the field's value in parentheses, e.g. `(...)`")
        return tuple(lower_one(item) for item in value.items)

    def head(self, expr: SExpr, what: str = "a clause head", example: str = "(on ?x ?y)") -> Literal:
        if not isinstance(expr, SList) or not expr.items or not isinstance(expr.items[0], Symbol) or expr.items[0].name == "not":
            self.fail("E0202", f"{what} must be a literal such as `{example}`, found `{describe(expr)}`", expr)
        return self.literal(expr, "an operator" if what == "an operator head" else "a concept")

    def literal(self, expr: SList, names: str = "a concept") -> Literal:
        pred = expr.items[0]
        if pred.is_keyword or pred.name in ("nil", "t"):
            self.fail("E0204", f"`{pred.name}` cannot name {names}", pred)
        return Literal(pred.name, tuple(self.term(arg, "an argument") for arg in expr.items[1:]), expr.span)

    def condition(self, expr: SExpr) -> Condition:
        if not (isinstance(expr, SList) and expr.items and isinstance(expr.items[0], Symbol)):
            self.fail("E0204", f"expected a literal such as `(on ?x ?y)` or `(not (on ?x ?y))`, found `{describe(expr)}`", expr)
        if expr.items[0].name == "not":
            inner = expr.items[1:]
            if len(inner) > 1 and all(_is_literal(i) for i in inner):
                # `(not (on a b) (not (on c d)))`: a `)` closed too late; point at what follows the literal
                fixed = " ".join([f"(not {to_text(inner[0])})", *map(to_text, inner[1:])])
                self.fail("E0204", f"`not` takes exactly one literal, but is given {len(inner)}: is a `)` misplaced?",
                          inner[1], f"did you mean `{fixed}`?" if len(fixed) <= 120 else
                          "close the `(not ...)` right after its literal",
                          notes=[f"this `not` starts at line {expr.span.line}, column {expr.span.col}"])
            if len(inner) != 1 or not _is_literal(inner[0]) or inner[0].items[0].name == "not":
                self.fail("E0204", "`not` takes exactly one literal, as in `(not (on ?x ?y))`", expr)
            return Negation(self.literal(inner[0]), expr.span)
        return self.literal(expr)

    def term(self, expr: SExpr, what: str) -> Term:
        if isinstance(expr, Variable):
            return Var(expr.name, expr.span)
        if isinstance(expr, Quote):
            if isinstance(expr.datum, Symbol):
                return self.symbol_const(expr.datum)
            self.fail("E0204", f"{what} cannot be a quoted list", expr)
        if isinstance(expr, Symbol):
            if expr.is_keyword:
                self.fail("E0204", f"{what} cannot be the keyword `{expr.name}`", expr, "is a `)` missing before it?")
            return self.symbol_const(expr)
        if isinstance(expr, Number):
            return Const(expr.value, span=expr.span)
        if isinstance(expr, String):
            return Const(expr.value, is_string=True, span=expr.span)
        self.fail("E0204", f"{what} must be a variable or a constant, found the list `{describe(expr)}`", expr)

    @staticmethod
    def symbol_const(symbol: Symbol) -> Const:
        if symbol.name == "nil":
            return Const(None, span=symbol.span)
        if symbol.name == "t":
            return Const(True, span=symbol.span)
        return Const(symbol.name, span=symbol.span)

    def percept(self, expr: SExpr) -> PerceptPattern:
        if not (isinstance(expr, SList) and expr.items and isinstance(expr.items[0], Symbol) and not expr.items[0].is_keyword):
            self.fail("E0204", f"expected a percept pattern such as `(block ?b xpos ?x)`, found `{describe(expr)}`", expr)
        type_ = expr.items[0].name
        rest = expr.items[1:]
        name = self.term(rest[0], "a percept's name") if rest else None
        pairs = rest[1:]
        if len(pairs) % 2:
            self.fail("E0204", f"attribute `{describe(pairs[-1])}` has no value in this percept pattern", pairs[-1],
                      "a percept pattern is `(type name attribute value ...)`")
        attrs = []
        for attr, value in zip(pairs[::2], pairs[1::2]):
            if not isinstance(attr, Symbol) or attr.is_keyword:
                self.fail("E0204", f"expected an attribute name, found `{describe(attr)}`", attr,
                          "a percept pattern is `(type name attribute value ...)`")
            attrs.append((attr.name, self.term(value, "an attribute value")))
        return PerceptPattern(type_, name, tuple(attrs), expr.span)

    def test(self, expr: SExpr) -> Expr:
        if isinstance(expr, SList):
            if not expr.items or not isinstance(expr.items[0], Symbol):
                self.fail("E0204", f"expected a function call such as `(> ?x 3)`, found `{describe(expr)}`", expr)
            return Call(expr.items[0].name, tuple(self.test(arg) for arg in expr.items[1:]), expr.span)
        return self.term(expr, "a test argument")

    def pivot_var(self, expr: SExpr) -> Var:
        if not isinstance(expr, Variable):
            self.fail("E0204", f"`:pivot` lists variables, found `{describe(expr)}`", expr)
        return Var(expr.name, expr.span)

    def action(self, expr: SExpr) -> Action:
        if not (isinstance(expr, SList) and expr.items and isinstance(expr.items[0], Symbol)):
            self.fail("E0208", f"expected an action such as `(*gas 20)`, found `{describe(expr)}`", expr)
        name = expr.items[0]
        if not name.name.startswith("*") or len(name.name) < 2:
            self.fail("E0208", f"action names start with `*`, found `{name.name}`", name, f"did you mean `*{name.name}`?")
        return Action(name.name, tuple(self.test(arg) for arg in expr.items[1:]), expr.span)

    def number(self, expr: SExpr | None, positive: bool = False, unit: bool = False) -> float | None:
        if expr is None:
            return None
        if not isinstance(expr, Number):
            self.fail("E0210", f"expected a number, found `{describe(expr)}`", expr)
        value = expr.value
        if isinstance(value, int) and abs(value) > 1e308:
            self.fail("E0210", f"expected a number within the range of floats (about 1.8e308), "
                      f"found an integer of {len(str(abs(value))):,} digits", expr)
        if positive and value <= 0:
            self.fail("E0210", f"expected a positive number, found {value}", expr)
        if unit and not 0 <= value < 1:
            self.fail("E0210", f"a threshold is a degree from 0 up to (not including) 1, found {value}", expr)
        return value


def _replace(options: Options, **changes) -> Options:
    from dataclasses import replace
    return replace(options, **changes)
