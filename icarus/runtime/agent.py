"""The ICARUS cycle over any environment (docs/architecture.md, "The cycle"), and one-shot inference.

Contract: ``Agent(program, environment, combiner=None, tolerance=None, record_beliefs=False,
record_world=False, record_percepts=False, max_path_depth=None)``; ``step()`` runs one cycle and
returns its :class:`~icarus.runtime.record.CycleRecord`: perceive -> infer -> nominate/retract
goals -> prioritise -> for each unsatisfied goal in priority order find (or keep) a skill path
and, if the resources its actions use are still free this cycle, execute it -> the environment
advances -> record. Last cycle's executed path is kept (its ``:start`` not checked again); a goal
with none (it returns after a retraction, or its path was blocked by resources, or it was
satisfied) prefers its record's path, entered with ``:start`` checked. A goal whose path ends in
``:actions ()`` is waiting (nothing to do now). A goal with no teleoreactive path is given to an
operator whose effects achieve it and whose conditions hold (skill retrieval; the intention is
kept until done or failed, see :mod:`icarus.runtime.intentions`); so is the first unsatisfied
problem of ``(create-problems ...)``, one literal at a time. The environment protocol is in
docs/api.md. ``agent.beliefs``, ``agent.goals``, ``agent.paths`` and ``agent.percepts`` describe
the last cycle, before its actions took effect.
With ``learn=True`` (solving on), clauses composed from the solver's solutions enter skill
memory at once (``agent.learner``, ``agent.program`` grows; ``learned=`` starts with clauses
learned before; docs/learning.md); the cycle's record lists the learning events.
``agent.phase_seconds`` accumulates the seconds spent in each part of the cycle (perception,
inference, goals, skills, recording; the environment's own calls included where they happen).
"""

from __future__ import annotations

from time import perf_counter
from typing import Any, Callable, Iterable

from ..lang.ir import Literal, Negation, Program, Var
from .budget import Budgets, Meter
from .errors import RuntimeProblem, location
from .goals import Goal, GoalMemory, GoalRecord, Nominator
from .heap import settled_heap
from .inference import Belief, Inference, beliefs_of
from .intentions import Intention, Operators
from .plan import Body, compile_plan
from .record import CycleRecord
from .skills import Path, PathStep, SkillRunner
from .store import Relation
from .values import bind_terms, const_value, format_literal, observe, observe_deferred, sort_key

REQUIRED = ("percepts", "actions", "execute", "advance")


def _term(value):
    """A goal argument as an IR term (a goal's unbound ``"?x"`` stays a variable)."""
    from ..lang.ir import Const, Var
    return Var(value) if isinstance(value, str) and value.startswith("?") else Const(value)


def infer(program: Program, percepts: Iterable, combiner: str | None = None,
          tolerance: float | None = None) -> list[Belief]:
    """Beliefs for one set of percepts, sorted by predicate (program order) then arguments."""
    key = (id(program), combiner, tolerance)
    cached = _ENGINES.get(key)
    if cached is None or cached[0] is not program:
        if len(_ENGINES) >= 16:
            _ENGINES.pop(next(iter(_ENGINES)))
        cached = _ENGINES[key] = (program, Inference(program, combiner, tolerance), _pred_order(program))
    _, engine, order = cached
    return beliefs_of(engine.run(observe(percepts)), order)


# Compiled programs ``infer`` reuses (the last 16, by identity; a program is immutable), with
# the program itself kept so that a recycled id is never mistaken for it.
_ENGINES: dict[tuple, tuple] = {}


def goal_key(condition) -> tuple:
    """An IR literal or negation as a goal key ``(negated, (pred, *args))``, variables as ``"?x"``."""
    negated = isinstance(condition, Negation)
    literal = condition.literal if negated else condition
    return negated, (literal.pred, *(t.name if isinstance(t, Var) else const_value(t) for t in literal.args))


def _percept_types(program: Program) -> frozenset[str]:
    """The percept types the program's concept and skill clauses (operators too) match."""
    return frozenset(p.type for clause in (*program.concepts, *program.skills) for p in clause.percepts)


def _pred_order(program: Program) -> dict[str, int]:
    return {name: i for i, name in enumerate(program.concept_names())}


class Agent:
    """An ICARUS agent running ``program`` against ``environment``."""

    def __init__(self, program: Program, environment: Any, *, combiner: str | None = None,
                 tolerance: float | None = None, record_beliefs: bool = False, record_world: bool = False,
                 record_percepts: bool = False, solve: bool = False, problems: Iterable = (),
                 solver_options: dict | None = None, max_path_depth: int | None = None,
                 budgets: Budgets | None = None, learn: bool = False, learned: Iterable = ()) -> None:
        missing = [m for m in REQUIRED if not callable(getattr(environment, m, None))]
        if missing:
            raise TypeError("an environment needs the methods percepts(), actions(), execute(name, args) and "
                            f"advance(); this one lacks {', '.join(m + '()' for m in missing)}")
        self.program = program
        self.environment = environment
        self.record_beliefs = record_beliefs
        self.record_world = record_world
        self.record_percepts = record_percepts
        self.inference = Inference(program, combiner, tolerance)
        ctx = self.inference.ctx
        if budgets is not None:                 # else the program's (options :max-...) or the defaults
            ctx.meter = Meter(budgets)
        self.nominator = Nominator(program, ctx, self.inference.combine, self.inference.is_continuous)
        self.skills = SkillRunner(program, ctx, self.inference.is_continuous, max_path_depth, self.inference)
        self.operators = Operators(program, self.skills)
        self.intentions: dict[tuple, Intention] = {}  # running intentions by goal key (or problem key)
        self._problem_plans = [self._problem_plan(p) for p in program.problems]
        self.memory = GoalMemory()
        self.cycle = 0
        self.relations: dict[str, Relation] = {}
        self.goals: list[Goal] = []
        self.paths: dict[tuple, Path] = {}
        self._observed: list = []
        self._deferred: list = []
        self._percept_types = _percept_types(program)
        self._resources_seen: tuple | None = None  # (declared actions, resources) of the last cycle
        self.last_record: CycleRecord | None = None
        self._order = _pred_order(program)
        self.phase_seconds = {"perception": 0.0, "inference": 0.0, "goals": 0.0, "skills": 0.0, "recording": 0.0}
        self.solver = None
        self._posed: set[tuple] = set()  # goals at an impasse already given to the solver
        self.learner = None
        if learn:  # learning composes clauses from the solver's solutions: it needs the solver
            from .learning import Learner
            self.learner = Learner(program)
            solve = True
        self._solutions_seen = 0
        self._learned_indexes: set[int] = set()  # skill clauses the learner added (not means-ends options)
        self._failures_seen = 0
        if solve:
            from .solver import Solver
            self.solver = Solver(program, self.skills, operators=getattr(self, "operators", None),
                                 **(solver_options or {}))
            for problem in (*getattr(program, "problems", ()), *problems):
                self.solver.pose(getattr(problem, "goals", problem))
        # clauses a learned file gave the program (program.learned): learned ones, as those
        # learned=... gives -- tried through skill memory, not means-ends options (docs/learning.md)
        in_program = dict(getattr(program, "learned", ()))
        self._learned_indexes.update(in_program)
        if self.learner is not None:
            self.learner.register(program, in_program)
            self.learner.preload(learned, self._add_skill)
        if self.solver is not None and self._learned_indexes:
            self._skills_changed()

    # ---------------------------------------------------------------- the cycle

    def step(self) -> CycleRecord:
        """Run one cognitive cycle and return its record."""
        env = self.environment
        self.cycle += 1
        cycle = self.cycle
        phases = self.phase_seconds
        t0 = perf_counter()
        deferred: list = []  # percepts of types no clause reads: canonicalised when asked for
        observed = observe(env.percepts(), self._percept_types, deferred)
        self._observed, self._deferred = observed, deferred
        t1 = perf_counter()
        self.relations = self.inference.run(observed)
        t2 = perf_counter()
        goals = self.nominator.nominate(self.relations, self.inference.dirty)
        listed = self.memory.update(goals, cycle)
        self.goals = goals
        t3 = perf_counter()
        phases["perception"] += t1 - t0
        phases["inference"] += t2 - t1
        phases["goals"] += t3 - t2
        resources = self._resources()
        used: set[str] = set()
        previous_paths = self.paths
        self.paths = {}
        actions, paths, impasses, impasse_keys, waiting = [], [], [], [], []
        origins: list[Path | None] = []  # the skill path each action came from (None: the solver's)
        intentions, self.intentions = self.intentions, {}
        events: list[dict] = []
        for goal in goals:
            if goal.satisfied:
                continue
            running = intentions.get(goal.key)
            if running is not None and self._operate(goal.key, goal.key, goal.text, running, events, resources, used,
                                                     actions, paths):
                origins += [self._origin(goal.key)] * (len(actions) - len(origins))
                continue
            previous = previous_paths.get(goal.key)
            keep = previous is not None
            if not keep:  # a record's path is a preference, its clauses entered with :start checked
                record = self.memory.history.get(goal.key)
                previous = record.path if record is not None else None
            path = self.skills.path_for(goal.key, previous.steps if previous is not None else None, keep)
            if path is None:
                if running is None and self._operate(goal.key, goal.key, goal.text, None, events, resources, used,
                                                     actions, paths):
                    origins += [self._origin(goal.key)] * (len(actions) - len(origins))
                    continue
                impasses.append(goal.text)
                impasse_keys.append(goal)
                continue
            if not path.actions:
                waiting.append(goal.text)
            needed: set[str] = set()
            for name, _args in path.actions:
                if name not in resources:
                    raise RuntimeProblem(f"the environment offers no action `{name}` (skill path for {goal.text}); "
                                         f"it offers {', '.join(sorted(resources)) or 'none'}",
                                         self._action_location(path, name))
                needed |= resources[name]
            executed = not (needed & used)
            description = self.skills.describe(path, {"goal": goal.text})
            description["executed"] = executed
            description["waiting"] = not path.actions
            paths.append(description)
            if not executed:
                continue  # a blocked path was never entered: it is not kept for next cycle
            self.paths[goal.key] = path
            self.memory.history[goal.key].path = path
            used |= needed
            for name, args in path.actions:
                actions.append({"action": name, "args": list(args), "goal": goal.text})
                origins.append(path)
        solver_step = None
        if self.solver is None and self.program.problems:  # with the solver on, it works on the problems
            self._problems(intentions, events, resources, used, actions, paths)
            origins += [self._origin(k) for k in self.intentions if k[0] == "problem"] * (len(actions) - len(origins))
        if self.solver is not None:
            solver_step = self._solve(goals, impasse_keys, resources, used, actions)
        learning = self._learn() if self.learner is not None else None
        origins += [None] * (len(actions) - len(origins))
        for act, path in zip(actions, origins):
            try:
                env.execute(act["action"], tuple(act["args"]))
            except (ValueError, TypeError, OverflowError) as error:  # the environment refuses the action
                raise self._rejected(act, path, error) from None
        t4 = perf_counter()
        phases["skills"] += t4 - t3
        env.advance()
        t5 = perf_counter()
        record = CycleRecord(cycle, [g.as_dict() for g in listed], actions, paths, impasses, self._events(), waiting)
        record.solver = solver_step
        if learning:
            record.learning = learning
        if events:
            record.intentions = events
        if self.record_beliefs:
            record.beliefs = [{"literal": format_literal(b.literal), "degree": b.degree} for b in self.beliefs]
        if self.record_percepts:
            record.percepts = [{"type": t, "name": n, "attrs": a} for t, n, a in self.percepts]
        if self.record_world and callable(getattr(env, "snapshot", None)):
            record.world = env.snapshot()
        self.last_record = record
        phases["recording"] += perf_counter() - t5
        return record

    @property
    def percepts(self) -> list[tuple]:
        """Last cycle's percepts as ``(type, name, {attribute: value})`` in canonical form."""
        if self._deferred:
            self._observed, self._deferred = observe_deferred(self._observed, self._deferred), []
        return [p.as_tuple() for p in self._observed]

    def run(self, max_cycles: int = 1000, until: Callable[["Agent"], bool] | None = None) -> list[CycleRecord]:
        """Step until ``until(agent)`` is true (checked after each cycle) or ``max_cycles`` have run, with
        the objects that exist before the first step kept out of the garbage collector's passes
        (:func:`icarus.runtime.heap.settled_heap`)."""
        records = []
        with settled_heap():
            for _ in range(max_cycles):
                records.append(self.step())
                if until is not None and until(self):
                    break
        return records

    def _solve(self, goals: list[Goal], impasse_keys: list[Goal], resources: dict, used: set, actions: list):
        """One problem-solving step: pose a goal at a (real) impasse, then let the solver act.

        The solver's actions are executed after the goals' own, when their resources are free.
        """
        solver = self.solver
        if solver.current is not None and solver.current.source.startswith("goal "):
            if not any(f"goal {g.text}" == solver.current.source and not g.satisfied for g in goals):
                solver.abandon(solver.current.source)
        for goal in impasse_keys:
            if goal.key not in self._posed:
                self._posed.add(goal.key)
                literal = Literal(goal.literal[0], tuple(_term(v) for v in goal.literal[1:]))
                solver.pose([Negation(literal) if goal.negated else literal], source=f"goal {goal.text}")
        if not solver.active:
            return None
        chosen, step = solver.step(self.relations, self.percepts, self.cycle)
        needed: set[str] = set()
        for name, _args in chosen:
            if name not in resources:
                raise RuntimeProblem(f"the environment offers no action `{name}` (chosen by the problem solver); "
                                     f"it offers {', '.join(sorted(resources)) or 'none'}")
            needed |= resources[name]
        if needed & used:
            step["events"].append("its actions wait: their resources are in use this cycle")
            return step
        used |= needed
        focus = (step.get("choice") or {}).get("focus") or (step["stack"][-1].get("focus") if step["stack"] else None)
        for name, args in chosen:
            actions.append({"action": name, "args": list(args), "goal": f"solver: {focus}" if focus else "solver"})
        return step

    # ---------------------------------------------------------------- learning

    def _learn(self) -> list[dict]:
        """Compose clauses from the solutions the solver recorded this cycle and add them to skill
        memory at once; count failed executions through skill memory against the learned clauses
        they used (docs/learning.md). Returns this cycle's learning events for the trace."""
        solver, learner = self.solver, self.learner
        events: list[dict] = []
        new = solver.solutions[self._solutions_seen:]
        self._solutions_seen = len(solver.solutions)
        if new:
            root = solver.current or (solver.results[-1] if solver.results else None)
            objects: dict = {}
            for type_, name, _attrs in sorted(self.percepts, key=lambda p: sort_key((p[0], p[1]))):
                if name is not None:
                    objects.setdefault(name, type_)
            _, more = learner.learn(new, self.cycle, root.goals if root else [], objects,
                                    lambda: self.skills.program, self._add_skill)
            events += more
        failures = solver.known_failures[self._failures_seen:]
        self._failures_seen = len(solver.known_failures)
        for failure in failures:
            events += learner.failed(failure["clauses"], self.cycle, failure["reason"], self._drop_skill)
        return events

    def _skills_changed(self) -> None:
        self.program = self.skills.program
        self._percept_types = _percept_types(self.program)
        self.operators.program = self.program
        self.solver.update_program(self.program, frozenset(self._learned_indexes))

    def _add_skill(self, clause) -> int:
        index = self.skills.add(clause)
        self._learned_indexes.add(index)
        self._skills_changed()
        return index

    def _drop_skill(self, index: int) -> None:
        self.skills.drop(index)
        self._skills_changed()

    # ---------------------------------------------------------------- operators

    def _operate(self, key: tuple, goal: tuple, text: str, intention: Intention | None, events: list,
                 resources: dict, used: set, actions: list, paths: list, **extra) -> bool:
        """Step ``intention`` (or retrieve one for ``goal``); True when it acts or waits on resources.

        An intention that fails is reported and, once, a fresh one is retrieved in the same cycle;
        one that is done is reported and dropped. An intention whose resources are taken is kept.
        ``events`` collects what the trace records under ``intentions`` (started, done, failed).
        """
        ops = self.operators
        retrieved = False
        while True:
            if intention is None:
                if retrieved or not ops.by_effect:
                    return False
                retrieved = True
                intention = ops.retrieve(goal)
                if intention is None:
                    return False
                events.append({"goal": text, **extra, "status": "started", **ops.describe(intention)})
            described = ops.describe(intention)
            result = ops.step(intention)
            if result.status == "running":
                break
            events.append({"goal": text, **extra, "status": result.status, "reason": result.reason, **described})
            if result.status == "done":
                return False
            intention = None
        needed: set[str] = set()
        for name, _args in result.actions:
            if name not in resources:
                clause = self.program.skills[intention.frames[-1].clause]
                raise RuntimeProblem(f"the environment offers no action `{name}` (operator for {text}); "
                                     f"it offers {', '.join(sorted(resources)) or 'none'}",
                                     location(self.program.path, clause.actions[0].span))
            needed |= resources[name]
        executed = not (needed & used)
        paths.append({"goal": text, **extra, **ops.describe(intention), "executed": executed, "dialect": "operator"})
        intention.goal = (goal, text)
        self.intentions[key] = intention
        if not executed:
            intention.not_executed()
            return True
        used |= needed
        for name, args in result.actions:
            actions.append({"action": name, "args": list(args), "goal": text})
        return True

    def _origin(self, key: tuple) -> Path | None:
        """The acting frame of the intention for ``key`` as a one-step path (for error messages)."""
        intention = self.intentions.get(key)
        if intention is None or not intention.frames:
            return None
        frame = intention.frames[-1]
        return Path([PathStep(intention.goal[0], frame.clause, frame.bindings)], [])

    def _problem_plan(self, problem):
        found: list = []
        plan = compile_plan(Body(relations=problem.goals), (), self.inference.ctx, lambda _plan: found.append,
                            self.inference.is_continuous)
        return plan, found

    def problem_satisfied(self, index: int) -> bool:
        """Whether problem ``index`` of the program holds now: one binding satisfies all its goals."""
        plan, found = self._problem_plans[index]
        found.clear()
        plan.run()
        return bool(found)

    def _problems(self, intentions: dict, events: list, resources: dict, used: set, actions: list,
                  paths: list) -> None:
        """Skill retrieval for the first unsatisfied problem (as v3.1 works on one problem at a time):
        its running intention continues; otherwise its first unsatisfied goal an operator can
        achieve from here gets one. What the operators cannot reach is the problem solver's."""
        for index, problem in enumerate(self.program.problems):
            if self.problem_satisfied(index):
                continue
            key = ("problem", index)
            running = intentions.get(key)
            if running is not None and self._operate(key, *running.goal, running, events, resources, used, actions,
                                                     paths, problem=str(problem)):
                return
            for condition in problem.goals:
                goal = goal_key(condition)
                if self._holds(goal):
                    continue
                if self._operate(key, goal, format_literal(goal[1], goal[0]), None, events, resources, used, actions,
                                 paths, problem=str(problem)):
                    return
            return

    def _holds(self, goal: tuple) -> bool:
        from .goals import is_satisfied
        negated, literal = goal
        return is_satisfied(self.relations, literal[0], literal[1:], negated)

    def _resources(self) -> dict[str, frozenset[str]]:
        """The environment's actions and the resources each uses; last cycle's answer when the
        environment declares the same actions with the same strings (callers only read it)."""
        declared = self.environment.actions() or {}
        snapshot = tuple(declared.items())
        seen = self._resources_seen
        if seen is not None and seen[0] == snapshot:
            return seen[1]
        out = {}
        for name, uses in declared.items():
            if isinstance(uses, str):
                uses = (uses,)
            out[str(name).lower()] = frozenset(str(u) for u in (uses or ()))
        if all(type(k) is str and (v is None or type(v) is str or
                                   (type(v) in (tuple, frozenset) and all(type(u) is str for u in v)))
               for k, v in snapshot):  # only values that cannot change under us are remembered
            self._resources_seen = (snapshot, out)
        return out

    def _events(self) -> list:
        events = getattr(self.environment, "events", None)
        return list(events() or []) if callable(events) else []

    def _rejected(self, act: dict, path: Path | None, error: Exception) -> RuntimeProblem:
        """The problem of an action the environment refused (e.g. ``(*gas nan)``), naming its skill."""
        shown = "(" + " ".join([act["action"], *(_value_text(a) for a in act["args"])]) + ")"
        reason = _value_text(str(error), 300)
        if path is None:
            return RuntimeProblem(f"the environment rejected the action {shown} of the problem solver "
                                  f"({act['goal']}): {reason}", self.program.path)
        clause = self.program.skills[path.steps[-1].clause]
        return RuntimeProblem(f"the environment rejected the action {shown} of skill `{clause.head}` "
                              f"(for goal {act['goal']}): {reason}", self._action_location(path, act["action"]))

    def _action_location(self, path: Path, name: str) -> str:
        """Where the program writes the action ``name`` of ``path`` (its primitive clause), for errors."""
        for step in reversed(path.steps):
            for action in self.program.skills[step.clause].actions:
                if action.name == name:
                    return location(self.program.path, action.span)
        return self.program.path

    # ---------------------------------------------------------------- inspection

    @property
    def beliefs(self) -> list[Belief]:
        """Last cycle's beliefs, sorted by predicate (program order) then arguments."""
        return beliefs_of(self.relations, self._order)

    @property
    def goal_history(self) -> dict[str, GoalRecord]:
        """The retained record of every goal instance ever nominated, by printed literal."""
        return {format_literal(k[1], k[0]): r for k, r in self.memory.history.items()}

    def query(self, text: str | Literal) -> list[tuple[dict[str, Any], float]]:
        """Bindings (variable -> value) and degree of each belief matching a literal such as ``(on ?x ?y)``.

        A negated query ``(not (on a ?y))`` gives ``[({}, 1.0)]`` when nothing matches, else ``[]``.
        """
        from .query import parse_literal
        literal = parse_literal(text) if isinstance(text, str) else text
        negated = isinstance(literal, Negation)
        inner = literal.literal if negated else literal
        relation = self.relations.get(inner.pred)
        found = []
        if relation is not None:
            for args in sorted(relation.facts, key=sort_key):
                bindings = bind_terms(inner.args, args)
                if bindings is not None:
                    found.append((bindings, relation.facts[args]))
        if negated:
            return [] if found else [({}, 1.0)]
        return found

    def explain(self, text: str) -> dict:
        """A structured derivation of a belief or goal (see :mod:`icarus.runtime.explain`)."""
        from .explain import explain
        return explain(self, text)

    def why_not(self, text: str) -> dict:
        """Which condition failed first for a literal that is not believed (see :mod:`icarus.runtime.explain`)."""
        from .explain import why_not
        return why_not(self, text)


def _value_text(value: Any, limit: int = 60) -> str:
    """A value as a message shows it: cut to ``limit`` characters, a huge integer by its size only
    (Python refuses to print integers of more than 4300 digits)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"<an integer of about {int(value.bit_length() * 0.30103) + 1:,} digits>"
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


__all__ = ["Agent", "infer"]
