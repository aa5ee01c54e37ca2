"""The ICARUS cycle over any environment (semantics.md §6), and one-shot inference.

Contract: ``Agent(program, environment, combiner=None, tolerance=None, record_beliefs=False,
record_world=False, record_percepts=False)``; ``step()`` runs one cycle and returns its
:class:`~icarus.runtime.record.CycleRecord`: perceive -> infer -> nominate/retract goals ->
prioritise -> for each unsatisfied goal in priority order find (or keep) a skill path and, if the
resources its actions use are still free this cycle, execute it -> the environment advances ->
record. The environment protocol is in docs/api.md. ``agent.beliefs``, ``agent.goals``,
``agent.paths`` and ``agent.percepts`` describe the last cycle, before its actions took effect.
``agent.phase_seconds`` accumulates the seconds spent in each part of the cycle (perception,
inference, goals, skills, recording; the environment's own calls included where they happen).
"""

from __future__ import annotations

from time import perf_counter
from typing import Any, Callable, Iterable

from ..lang.ir import Literal, Negation, Program
from .errors import RuntimeProblem, location
from .goals import Goal, GoalMemory, GoalRecord, Nominator
from .inference import Belief, Inference, beliefs_of
from .record import CycleRecord
from .skills import Path, SkillRunner
from .store import Relation
from .values import bind_terms, format_literal, observe, sort_key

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


def _pred_order(program: Program) -> dict[str, int]:
    return {name: i for i, name in enumerate(program.concept_names())}


class Agent:
    """An ICARUS agent running ``program`` against ``environment``."""

    def __init__(self, program: Program, environment: Any, *, combiner: str | None = None,
                 tolerance: float | None = None, record_beliefs: bool = False, record_world: bool = False,
                 record_percepts: bool = False, solve: bool = False, problems: Iterable = (),
                 solver_options: dict | None = None) -> None:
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
        self.nominator = Nominator(program, ctx, self.inference.combine, self.inference.is_continuous)
        self.skills = SkillRunner(program, ctx, self.inference.is_continuous)
        self.memory = GoalMemory()
        self.cycle = 0
        self.relations: dict[str, Relation] = {}
        self.goals: list[Goal] = []
        self.paths: dict[tuple, Path] = {}
        self._observed: list = []
        self.last_record: CycleRecord | None = None
        self._order = _pred_order(program)
        self.phase_seconds = {"perception": 0.0, "inference": 0.0, "goals": 0.0, "skills": 0.0, "recording": 0.0}
        self.solver = None
        self._posed: set[tuple] = set()  # goals at an impasse already given to the solver
        if solve:
            from .solver import Solver
            self.solver = Solver(program, self.skills, operators=getattr(self, "operators", None),
                                 **(solver_options or {}))
            for problem in (*getattr(program, "problems", ()), *problems):
                self.solver.pose(getattr(problem, "goals", problem))

    # ---------------------------------------------------------------- the cycle

    def step(self) -> CycleRecord:
        """Run one cognitive cycle and return its record."""
        env = self.environment
        self.cycle += 1
        cycle = self.cycle
        phases = self.phase_seconds
        t0 = perf_counter()
        observed = observe(env.percepts())
        self._observed = observed
        t1 = perf_counter()
        self.relations = self.inference.run(observed)
        t2 = perf_counter()
        goals = self.nominator.nominate(self.relations)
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
        actions, paths, impasses, impasse_keys = [], [], [], []
        origins: list[Path | None] = []  # the skill path each action came from (None: the solver's)
        for goal in goals:
            if goal.satisfied:
                continue
            previous = previous_paths.get(goal.key)
            if previous is None:
                record = self.memory.history.get(goal.key)
                previous = record.path if record is not None else None
            path = self.skills.path_for(goal.key, previous.steps if previous is not None else None)
            if path is None:
                impasses.append(goal.text)
                impasse_keys.append(goal)
                continue
            needed: set[str] = set()
            for name, _args in path.actions:
                if name not in resources:
                    raise RuntimeProblem(f"the environment offers no action `{name}` (skill path for {goal.text}); "
                                         f"it offers {', '.join(sorted(resources)) or 'none'}",
                                         self._action_location(path, name))
                needed |= resources[name]
            executed = not (needed & used)
            description = {"goal": goal.text, **self.skills.describe(path), "executed": executed}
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
        if self.solver is not None:
            solver_step = self._solve(goals, impasse_keys, resources, used, actions)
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
        record = CycleRecord(cycle, [g.as_dict() for g in listed], actions, paths, impasses, self._events())
        record.solver = solver_step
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
        return [p.as_tuple() for p in self._observed]

    def run(self, max_cycles: int = 1000, until: Callable[["Agent"], bool] | None = None) -> list[CycleRecord]:
        """Step until ``until(agent)`` is true (checked after each cycle) or ``max_cycles`` have run."""
        records = []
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

    def _resources(self) -> dict[str, frozenset[str]]:
        declared = self.environment.actions() or {}
        out = {}
        for name, uses in declared.items():
            if isinstance(uses, str):
                uses = (uses,)
            out[str(name).lower()] = frozenset(str(u) for u in (uses or ()))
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
