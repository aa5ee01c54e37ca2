"""Means-ends problem solving interleaved with execution (docs/solving.md).

Contract: :class:`Solver` ``(program, skills, **options)``. ``pose(goals, source)`` queues a
problem (a conjunction of IR conditions or patterns); ``step(relations, percepts, cycle)`` takes
one solver step against this cycle's beliefs and returns ``(actions, record)``: the actions of
the skill it is executing (to be executed this cycle) and a JSON-able account of the step (None
when there was nothing to solve). ``results`` lists each finished problem (solved or not, with
its cycles, nodes, failures, backtracks and the reason it stopped); ``solutions`` the record of
how each subproblem was solved, for learning (see :class:`~icarus.runtime.solver.problems.Choice`).

One step makes at most one choice -- push a subproblem, start executing a skill, give a
problem up -- after the bookkeeping the fresh beliefs call for (an executing skill finished, a
subproblem now satisfied). Every choice is ordered (docs/solving.md); ``seed`` only breaks ties
among equally scored candidates at random.
"""

from __future__ import annotations

import itertools
import random
from typing import Any, Iterable

from ...lang.ir import Program, Var
from ..values import sort_key
from .execute import STALL_CYCLES, Intention, Known
from .knowledge import Knowledge, dialect_of
from .match import (Pattern, goal_key, holds, instances, is_ground, partial_match, pattern_of, state_key, substitute,
                    text)
from .problems import Choice, Option, Problem, RootResult

MAX_NODES = 5000
MAX_CYCLES = 5000
MAX_EXPANSIONS = 200  # candidate instances one skill may give for one focus (variables bound by type)
MAX_TRANSITIONS = 200  # bookkeeping transitions within one step (a safety net)


def _unify(pattern: Pattern, focus: Pattern) -> dict[str, Any] | None:
    """Bindings of ``pattern``'s variables that make it equal ``focus`` (the focus's variables bind nothing)."""
    if pattern[0] != focus[0] or pattern[1] != focus[1] or len(pattern[2]) != len(focus[2]):
        return None
    out: dict[str, Any] = {}
    for a, v in zip(pattern[2], focus[2]):
        if isinstance(v, Var):
            continue
        if isinstance(a, Var):
            if out.setdefault(a.name, v) != v:
                return None
        elif a != v:
            return None
    return out


def _matches(a: Pattern, b: Pattern) -> bool:
    """Whether two patterns of the same polarity could denote the same literal."""
    if a[1] != b[1] or len(a[2]) != len(b[2]):
        return False
    return all(isinstance(x, Var) or isinstance(y, Var) or x == y for x, y in zip(a[2], b[2]))


class Solver:
    """The problem stack and its search (see the module docstring)."""

    def __init__(self, program: Program, skills, *, operators=None, seed: int | None = None, sampling: bool = False,
                 max_nodes: int = MAX_NODES, max_cycles: int = MAX_CYCLES, stall: int = STALL_CYCLES) -> None:
        self.program = program
        self.skills = skills
        self.operators = operators
        self.knowledge = Knowledge(program)
        self.known_failures: list[dict] = []  # executions through skill memory that failed (for learning.py)
        self.constraints = [c for c in getattr(program, "constraints", ()) if c.type == "bindings-constraint"]
        self.rng = random.Random(seed) if seed is not None else None
        self.sampling = sampling
        self.max_nodes = max_nodes
        self.max_cycles = max_cycles
        self.stall = stall
        self.queue: list[tuple[list[Pattern], str]] = []
        self.stack: list[Problem] = []
        self.results: list[RootResult] = []
        self.solutions: list[dict] = []
        self.current: RootResult | None = None
        self._ids = itertools.count(1)
        self._memory: dict[tuple, set] = {}  # failure memory by problem signature (kept across restarts)
        self._rel: dict = {}
        self._state: frozenset = frozenset()
        self._names: dict[str, list] = {}
        self._type_of: dict = {}
        self._all_names: list = []
        self._log: list[str] = []
        self._considered: dict | None = None
        self._shown: dict[int, int] = {}  # id of an option listed as a candidate -> its position there
        self.limit = 0  # alternatives allowed on a path from the root in this round
        self._pruned = False  # an alternative was left out for the limit in this round

    def update_program(self, program: Program, ignore=frozenset()) -> None:
        """Skill memory changed (a clause learned or dropped): index ``program``'s skills afresh,
        leaving the clauses in ``ignore`` out of the means-ends options."""
        self.program = program
        self.knowledge = Knowledge(program, ignore)

    # ---------------------------------------------------------------- posing problems

    def pose(self, goals: Iterable, source: str = "problem") -> None:
        """Queue a problem: IR conditions (or patterns), solved after those already queued."""
        patterns = [g if isinstance(g, tuple) else pattern_of(g) for g in goals]
        self.queue.append((patterns, source))

    @property
    def active(self) -> bool:
        return bool(self.stack or self.queue)

    def abandon(self, source: str) -> None:
        """Drop the current root problem if it came from ``source`` (its goal was retracted)."""
        if self.current is not None and self.current.source == source:
            self._finish(False, "abandoned: the goal is no longer nominated", self.current.last_cycle)

    # ---------------------------------------------------------------- one step

    def step(self, relations: dict, percepts: list, cycle: int) -> tuple[list, dict | None]:
        self._rel = relations
        self._state = state_key(relations)
        self._index_names(percepts)
        self._log = []
        self._considered = None
        if not self.stack:
            if not self.queue:
                return [], None
            goals, source = self.queue.pop(0)
            self.current = RootResult(text_goals(goals), source, cycle)
            self.limit, self._pruned = 0, False
            self._memory.clear()
            self._push(goals, "all", None, None, cycle)
            self._log.append(f"new problem {_goals_text(goals)}")
        root = self.current
        root.last_cycle = cycle
        root.cycles = cycle - root.first_cycle + 1
        actions: list = []
        if root.cycles > self.max_cycles:
            self._finish(False, f"cycle budget exceeded ({self.max_cycles} cycles)", cycle)
        else:
            actions = self._advance(cycle)
        return actions, self._record(cycle)

    def _advance(self, cycle: int) -> list:
        for _ in range(MAX_TRANSITIONS):
            if not self.stack:
                return []
            top = self.stack[-1]
            if top.intention is not None:
                status, value = top.intention.advance(self._rel)
                if status == "running":
                    return value
                option = top.choice
                running = top.intention
                top.intention = None
                if option.method == "known":
                    self._known_ended(top, running, status, value, cycle)
                    continue
                if status == "done":
                    self._log.append(f"executed {option.label} for {text(option.focus)}")
                    top.choice = option
                    if not self._loop(top):
                        self._solved_choice(top, cycle)
                else:
                    self._log.append(f"{option.label} failed: {value}")
                    self._fail_choice(top, value)
                continue
            if self._satisfied(top):
                self._pop_solved(top, cycle)
                if not self.stack:
                    return []
                parent = self.stack[-1]
                if self._loop(parent):
                    continue
                if parent.choice is not None and parent.choice.method == "skill":
                    unmet = self._unmet(parent.choice)
                    if not unmet:
                        actions = self._start(parent, cycle)
                        if actions is None:
                            continue
                        return actions
                    # a condition achieved earlier was undone: solve what is unmet now
                    if self._push_for(parent, parent.choice, unmet, cycle):
                        return []
                    continue
                if parent.choice is not None:  # concept chaining: its relations hold now
                    self._solved_choice(parent, cycle)
                continue
            top.note_achieved(self._rel)
            known = self._known(top)
            if known is not None:
                actions = self._start_known(top, known, cycle)
                if actions is None:
                    continue
                return actions
            option = self._choose(top)
            if option is None:
                self._fail_problem(top, cycle)
                return []
            self.current.nodes += 1
            if self.current.nodes > self.max_nodes:
                self._finish(False, f"node budget exceeded ({self.max_nodes} nodes)", cycle)
                return []
            top.choice = option
            option.started = cycle
            option.state = self._state
            if option.method == "skill" and not option.unmet:
                actions = self._start(top, cycle)
                if actions is None:
                    continue
                return actions
            self._push(option.unmet, option.kind, top, option, cycle)
            self._log.append(f"{text(option.focus)}: {option.label}; subproblem {_goals_text(option.unmet, option.kind)}")
            return []
        return []

    # ---------------------------------------------------------------- problems

    def _push(self, goals: list[Pattern], kind: str, parent: Problem | None, option: Option | None, cycle: int) -> None:
        signature = (kind, tuple(text(g) for g in goals))
        if self.sampling:
            memory = self._memory.setdefault(signature, set())
        else:
            memory = set()
        problem = Problem(next(self._ids), list(goals), kind, parent, option, cycle, memory)
        if parent is not None:
            problem.alternatives = parent.alternatives + (option.score[0] if option is not None else 0)
        problem.seen.add(self._state)
        problem.held_at_start = [text(g) for g in goals if holds(self._rel, g)]
        self.stack.append(problem)
        if option is not None:
            option.children.append(problem.id)

    def _push_for(self, problem: Problem, option: Option, unmet: list[Pattern], cycle: int) -> bool:
        if self._repeats_ancestor(problem, unmet):
            self._fail_choice(problem, "its unmet conditions repeat an ancestor's goals")
            return False
        option.unmet = unmet
        self.current.nodes += 1
        self._push(unmet, "all", problem, option, cycle)
        self._log.append(f"{option.label}: conditions undone; subproblem {_goals_text(unmet)}")
        return True

    def _satisfied(self, problem: Problem) -> bool:
        if problem.kind == "any":
            return any(holds(self._rel, g) for g in problem.goals)
        match = partial_match(self._rel, problem.goals, required=self._required(problem.goals))
        return match is not None and not match[1]

    def _required(self, patterns: list[Pattern]) -> list[int]:
        k = self.knowledge
        return [i for i, p in enumerate(patterns) if k.unchainable(p[0], p[1])]

    def _pop_solved(self, problem: Problem, cycle: int) -> None:
        self.stack.pop()
        problem.status = "solved"
        problem.note_achieved(self._rel)
        self._log.append(f"solved {_goals_text(problem.goals, problem.kind)}")
        if problem.parent is None:
            self._finish(True, "solved", cycle)
        elif problem.via is not None:
            problem.via.achieved.extend(g for g in problem.achieved if g not in problem.via.achieved)

    def _fail_problem(self, problem: Problem, cycle: int) -> None:
        self.stack.pop()
        problem.status = "failed"
        self._log.append(f"no way to solve {_goals_text(problem.goals, problem.kind)}")
        if problem.parent is None:
            if self._pruned:  # a new round, one more alternative allowed, from the state the world is in now
                self.limit += 1
                self._pruned = False
                self._memory.clear()
                self.current.rounds += 1
                self._log.append(f"no way with at most {self.limit - 1} alternatives: round {self.current.rounds} "
                                 f"allows {self.limit}")
                self._push(problem.goals, problem.kind, None, None, cycle)
                return
            self._finish(False, "no candidate left (every choice failed)", cycle)
            return
        self.current.backtracks += 1
        if self.sampling:  # iterative sampling: start again from the root, keeping failure memories
            self._fail_choice(problem.parent, "its subproblem failed")
            while len(self.stack) > 1:
                self.stack.pop()
            self.stack[0].choice = None
            self.stack[0].intention = None
            self.current.restarts += 1
            self._log.append("restart from the root")
            return
        self._fail_choice(problem.parent, "its subproblem failed")
        problem.parent.seen.add(self._state)

    def _fail_choice(self, problem: Problem, reason: str) -> None:
        option = problem.choice
        problem.choice = None
        problem.intention = None
        if option is None:
            return
        problem.memory.add((option.state, text(option.focus), option.key))
        self.current.failures += 1
        option.outcome = f"failed: {reason}"

    def _solved_choice(self, problem: Problem, cycle: int) -> None:
        option = problem.choice
        problem.choice = None
        option.outcome = "achieved"
        option.finished = cycle
        problem.memory.add((option.state, text(option.focus), option.key))  # tried: not repeated in that state
        self.solutions.append(Choice.of(option, self.knowledge, problem).as_dict())

    def _loop(self, problem: Problem) -> bool:
        """Belief-state loop check when control returns to ``problem``; True when its choice failed for it."""
        key = self._state
        if key in problem.seen:
            if problem.choice is not None:
                self._log.append(f"loop: {_goals_text(problem.goals, problem.kind)} has seen this belief state")
                self._fail_choice(problem, "it led back to a belief state already seen")
                return True
            return False
        problem.seen.add(key)
        return False

    def _finish(self, solved: bool, reason: str, cycle: int) -> None:
        result = self.current
        result.solved = solved
        result.reason = reason
        result.last_cycle = cycle
        result.cycles = cycle - result.first_cycle + 1
        self.results.append(result)
        self._log.append(f"problem {'solved' if solved else 'not solved'}: {reason}")
        self.stack.clear()
        self.current = None

    # ---------------------------------------------------------------- executing

    def _start(self, problem: Problem, cycle: int) -> list | None:
        """Start executing ``problem``'s chosen skill; its first actions, or None when it ended at once."""
        problem.intention = Intention(self.skills, self.knowledge, problem.choice, self.stall, self.operators)
        self._log.append(f"execute {problem.choice.label} for {text(problem.choice.focus)}")
        status, value = problem.intention.advance(self._rel)
        if status == "running":
            return value
        option = problem.choice
        problem.intention = None
        if status == "done":
            problem.choice = option
            if not self._loop(problem):
                self._solved_choice(problem, cycle)
        else:
            self._log.append(f"{option.label} failed: {value}")
            self._fail_choice(problem, value)
        return None

    # ---------------------------------------------------------------- skill memory first

    def _known(self, problem: Problem) -> Option | None:
        """Before choosing: the first focus (in the order :meth:`_choose` takes them) for which
        skill memory has an executable path through more than one primitive clause (or through a
        learned clause), as an option that costs no node; None when there is none (an impasse) or
        when each one has already failed in this belief state. A path of one primitive clause is
        left to the choice, which weighs it against the other options by its heuristics."""
        if problem.kind == "any":
            foci, context = list(problem.goals), {}
        else:
            match = partial_match(self._rel, problem.goals, required=self._required(problem.goals))
            if match is None:
                return None
            context = match[0]
            foci = [substitute(problem.goals[i], context) for i in match[1]]
        self._known_protect = None
        for focus in foci:
            for ground in self._instances(focus):
                key = (self._state, text(ground), ("known",))
                if key in problem.memory:
                    continue
                if self._known_protect is None:
                    self._known_protect = self._protected(problem, context)
                path = self.skills.path_for(goal_key(ground), avoid=Known.clobbers(self.skills, self._known_protect),
                                             strict=True)
                if path is None or not path.actions:
                    continue
                if len(path.steps) == 1 and path.steps[0].clause not in self.knowledge.ignore:
                    continue  # one primitive clause: a means-ends option like any other, chosen by its heuristics
                step = path.steps[0]
                return Option(ground, "known", step.clause, dict(step.bindings), [], [], (0,), "all", ("known",),
                              f"known skills for {text(ground)}")
        return None

    def _start_known(self, problem: Problem, option: Option, cycle: int) -> list | None:
        problem.choice = option
        option.started = cycle
        option.state = self._state
        problem.intention = Known(self.skills, option, self.stall, self._known_protect or ())
        self._log.append(f"execute {option.label}")
        running = problem.intention
        status, value = running.advance(self._rel)
        if status == "running":
            return value
        problem.intention = None
        self._known_ended(problem, running, status, value, cycle)
        return None

    def _known_ended(self, problem: Problem, running: Known, status: str, value, cycle: int) -> None:
        option = problem.choice
        if status == "done":
            self._log.append(f"executed {option.label}")
            problem.choice = None
            option.outcome = "achieved"
            option.finished = cycle
            problem.memory.add((option.state, text(option.focus), option.key))
            self._loop(problem)
            return
        self._log.append(f"{option.label} failed: {value}")
        self.known_failures.append({"cycle": cycle, "focus": text(option.focus), "reason": value,
                                    "clauses": sorted(running.clauses)})
        problem.choice = None
        problem.intention = None
        problem.memory.add((option.state, text(option.focus), option.key))
        self.current.failures += 1
        option.outcome = f"failed: {value}"

    # ---------------------------------------------------------------- choosing

    def _choose(self, problem: Problem) -> Option | None:
        considered = {"problem": problem.id, "focus": None, "candidates": [], "rejected": []}
        self._considered = considered
        self._shown = {}
        if problem.kind == "any":
            foci = [g for g in problem.goals]
            context = {}
        else:
            match = partial_match(self._rel, problem.goals, required=self._required(problem.goals))
            if match is None:
                considered["rejected"].append({"skill": None, "reason": "an unchainable goal does not hold"})
                return None
            context, unsat = match
            foci = [substitute(problem.goals[i], context) for i in unsat]
        satisfied = self._protected(problem, context)
        unsatisfied = list(foci)
        grounds = [ground for focus in foci for ground in self._instances(focus)]
        computed: dict[int, list[Option]] = {}
        # two passes: first, for every focus in turn, the options whose variables keep the values the
        # partial match gives them; only then those that give such a variable another value of its type
        for alternative in (0, 1):
            for n, ground in enumerate(grounds):
                if n not in computed:
                    computed[n] = (self._skill_options(ground, problem, unsatisfied, satisfied, considered)
                                   + self._concept_options(ground, considered))
                for option in computed[n]:
                    if option.score[0] != alternative:
                        continue
                    reason = None
                    if option.score[0] and problem.alternatives + option.score[0] > self.limit:
                        reason = f"an alternative binding: at most {self.limit} on a path in this round"
                        self._pruned = True
                    elif (self._state, text(ground), option.key) in problem.memory:
                        reason = "failed before in this problem" if option.method == "skill" else "tried before"
                    elif option.unmet and self._repeats_ancestor(problem, option.unmet):
                        reason = "loop: its subproblem repeats an ancestor's goals"
                        problem.memory.add((self._state, text(ground), option.key))
                    elif option.unmet and (violated := self._violates(option.unmet)) is not None:
                        reason = f"constraint {violated} rejects its subproblem"
                        problem.memory.add((self._state, text(ground), option.key))
                    if reason is not None:
                        considered["rejected"].append({"skill": option.label, "focus": text(ground), "reason": reason,
                                                       **self._listed(option)})
                        continue
                    considered["focus"] = text(ground)
                    considered["chosen"] = option.label
                    considered.update(self._listed(option))
                    return option
        return None

    def _list(self, option: Option, considered: dict) -> None:
        """Note where ``option`` is listed among this choice's candidates (labels may repeat)."""
        if considered is self._considered:
            self._shown[id(option)] = len(considered["candidates"])

    def _listed(self, option: Option) -> dict:
        """``{"candidate": n}``: the option's position among the candidates listed, when it is listed."""
        n = self._shown.get(id(option))
        return {} if n is None else {"candidate": n}

    def _instances(self, focus: Pattern) -> list[Pattern]:
        """A negated focus with variables stands for each belief it denies: one ground focus per belief."""
        if not focus[0] or is_ground(focus):
            return [focus]
        return [substitute(focus, b) for b in instances(self._rel, focus)]

    def _protected(self, problem: Problem, context: dict) -> list[Pattern]:
        """What holds now and should stay true: the goals of this problem and its ancestors, the
        conditions of the skills they chose, and one level down, for a defined concept, its
        relations (for a negated one, the chainable relations flipped: making one true might make
        the concept hold). An effect that would undo one of them is a *clobber*."""
        found: list[Pattern] = []
        p = problem
        while p is not None:
            goals = [substitute(g, context) if p is problem else g for g in p.goals]
            if p.choice is not None and p.choice.method == "skill":
                goals += [substitute(c, p.choice.bindings) for c in self.knowledge.conditions[p.choice.clause]]
            found.extend(goals)
            p = p.parent
        out = []
        for g in found:
            if not holds(self._rel, g):
                continue
            out.append(g)
            if self.knowledge.is_defined(g[1]):
                for clause in self.knowledge.concepts[g[1]]:
                    b = _unify((g[0], *pattern_of(clause.head)[1:]), g)
                    if b is None:
                        continue
                    for r in clause.relations:
                        r = substitute(pattern_of(r), b)
                        if not g[0]:
                            out.append(r)  # it holds through each relation
                        elif not self.knowledge.unchainable(not r[0], r[1]):
                            out.append((not r[0], r[1], r[2]))  # making a relation true might make it hold
        return out

    def _repeats_ancestor(self, problem: Problem, goals: list[Pattern]) -> bool:
        texts = {text(g) for g in goals}
        p = problem
        while p is not None:
            if {text(g) for g in p.goals} <= texts:
                return True
            p = p.parent
        return False

    def _violates(self, goals: list[Pattern]) -> str | None:
        """The name of the first bindings constraint that rejects these goals, or None.

        A ``bindings-constraint`` rejects them when its goal conditions all match goals of theirs
        (same polarity) and, under the same binding, its belief conditions hold.
        """
        for constraint in self.constraints:
            conds = [pattern_of(c) for c in constraint.goal_conditions]
            beliefs = [pattern_of(c) for c in constraint.belief_conditions]
            if self._constraint_matches(conds, 0, {}, goals, beliefs):
                return constraint.name
        return None

    def _constraint_matches(self, conds, k, bindings, goals, beliefs) -> bool:
        if k == len(conds):
            return partial_match(self._rel, beliefs, bindings, range(len(beliefs))) is not None
        cond = conds[k]
        for goal in goals:
            if goal[0] != cond[0]:
                continue
            b = _unify((False, cond[1], tuple(bindings.get(a.name, a) if isinstance(a, Var) else a for a in cond[2])),
                       (False, goal[1], goal[2]))
            if b is None:
                continue
            merged = {**bindings, **b}
            if self._constraint_matches(conds, k + 1, merged, goals, beliefs):
                return True
        return False

    def _mistyped(self, pattern: Pattern) -> bool:
        """A positive goal naming an object whose percept type its concept's argument cannot have."""
        if pattern[0]:
            return False
        for i, a in enumerate(pattern[2]):
            if isinstance(a, Var) or a not in self._type_of:
                continue
            allowed = self.knowledge.types(pattern[1], i)
            if allowed and not (allowed & self._type_of[a]):
                return True
        return False

    def _index_names(self, percepts: list) -> None:
        names: dict[str, set] = {}
        type_of: dict = {}
        for type_, name, _attrs in percepts:
            if name is not None:
                names.setdefault(type_, set()).add(name)
                type_of.setdefault(name, set()).add(type_)
        self._type_of = type_of
        self._names = {t: sorted(v, key=sort_key) for t, v in names.items()}
        self._all_names = sorted({n for v in names.values() for n in v}, key=sort_key)

    def _domain(self, clause: int, var: str) -> list:
        types = self.knowledge.var_types(clause, var)
        if not types:
            return self._all_names
        values = set()
        for t in types:
            values.update(self._names.get(t, ()))
        return sorted(values, key=sort_key)

    def _lookahead(self, unmet: list[Pattern], problem: Problem, satisfied: list[Pattern]) -> int:
        """For a binding chosen among a type's values: the clobbers its unmet conditions would cost,
        each by the first skill for it in candidate order (one level, no further look-ahead)."""
        total = 0
        for u in unmet:
            options = self._skill_options(u, problem, [], satisfied, {"candidates": [], "rejected": []}, False)
            if options:
                total += options[0].score[2]
        return total

    def _skill_options(self, focus: Pattern, problem: Problem, unsatisfied: list[Pattern],
                       satisfied: list[Pattern], considered: dict, lookahead: bool = True) -> list[Option]:
        k = self.knowledge
        found: list[Option] = []
        for index, achieving in k.achievers.get((focus[0], focus[1]), ()):
            bindings = _unify(achieving, focus)
            if bindings is None:
                continue
            conds = k.conditions[index]
            required = self._required(conds)
            label_base = _skill_label(self.program, index)
            match = partial_match(self._rel, conds, bindings, required)
            if match is None:
                considered["rejected"].append({"skill": _label(label_base, k.head(index), bindings), "focus": text(focus),
                                               "reason": "an unchainable condition does not hold"})
                continue
            partial = dict(match[0])
            # variables the goal does not bind: every value of their type, the one the best partial
            # match gives first; a variable no concept types takes the partial match's value
            # (the partial match knows no types: a value of the wrong type is no value for the variable)
            missing = sorted(v for v in k.must_bind[index] if v not in bindings)
            domains = []
            for v in missing:
                if not k.var_types(index, v):
                    domains.append([partial[v]] if v in partial else self._all_names)
                    continue
                domain = self._domain(index, v)
                if v in partial and partial[v] in domain:
                    domains.append([partial[v], *(x for x in domain if x != partial[v])])
                else:
                    partial.pop(v, None)
                    domains.append(domain)
            free = any(v not in partial for v in missing)
            for values in itertools.islice(itertools.product(*domains), MAX_EXPANSIONS):
                full = dict(bindings)
                full.update(zip(missing, values))
                chosen = [v for v in missing if v not in partial or full[v] != partial[v]]
                if any(list(full.values()).count(full[v]) > 1 for v in chosen):
                    continue  # a value the partial match did not give differs from every other variable's
                label = _label(label_base, k.head(index), full)
                unmet_i = [j for j, c in enumerate(conds) if not holds(self._rel, c, full)]
                bad = [j for j in unmet_i if j in required]
                if bad:
                    considered["rejected"].append({"skill": label, "focus": text(focus), "reason":
                                                   f"unchainable condition {text(substitute(conds[bad[0]], full))} does not hold"})
                    continue
                wrong = next((substitute(conds[j], full) for j in unmet_i if self._mistyped(substitute(conds[j], full))), None)
                if wrong is not None:
                    considered["rejected"].append({"skill": label, "focus": text(focus), "reason":
                                                   f"condition {text(wrong)} names an object of the wrong type"})
                    continue
                effects = [substitute(e, full) for e in k.effects[index]]
                if dialect_of(self.program.skills[index]) != "operator":
                    effects.append(substitute(k.head(index), full))
                if any(a[0] != b[0] and a[1:] == b[1:] for a in effects for b in effects):
                    considered["rejected"].append({"skill": label, "focus": text(focus),
                                                   "reason": "its effects contradict each other"})
                    continue
                covered = sum(1 for g in unsatisfied if any(e[0] == g[0] and _matches(e, g) for e in effects))
                clobbers = sum(1 for g in satisfied if any(e[0] != g[0] and _matches(e, g) for e in effects))
                unmet = [substitute(conds[j], full) for j in unmet_i]
                if free and lookahead:
                    clobbers += self._lookahead(unmet, problem, satisfied)
                held = [substitute(conds[j], full) for j in range(len(conds)) if j not in unmet_i]
                key = (index, tuple(sorted(((n, v) for n, v in full.items() if n in k.must_bind[index]),
                                           key=sort_key)))
                tie = self.rng.random() if self.rng is not None else 0.0
                # an *alternative*: a variable the partial match bound takes another value (tried after the others)
                alternative = int(any(full[v] != partial[v] for v in missing if v in partial))
                score = (alternative, -covered, clobbers, len(unmet), tie, index, sort_key(key[1]))
                found.append(Option(focus, "skill", index, full, unmet, held, score, "all", key, label))
        found.sort(key=lambda o: o.score)
        for option in found[:12]:
            self._list(option, considered)
            considered["candidates"].append({"skill": option.label, "focus": text(focus), "covers": -option.score[1],
                                             "clobbers": option.score[2], "unmet": [text(u) for u in option.unmet]})
        return found

    def _concept_options(self, focus: Pattern, considered: dict) -> list[Option]:
        k = self.knowledge
        negated, pred, args = focus
        if not k.is_defined(pred):
            return []
        out = []
        for ci, clause in enumerate(k.concepts[pred]):
            head = pattern_of(clause.head)
            bindings = _unify((negated, *head[1:]), focus)
            if bindings is None or not clause.relations:
                continue
            rels = [pattern_of(r) for r in clause.relations]
            label = f"concept {text(substitute(head, bindings))} (clause {ci + 1})"
            if not negated:
                match = partial_match(self._rel, rels, bindings, self._required(rels))
                if match is None:
                    considered["rejected"].append({"skill": label, "focus": text(focus),
                                                   "reason": "an unchainable relation does not hold"})
                    continue
                full, unsat = match
                if not unsat:
                    continue
                unmet = [substitute(rels[j], full) for j in unsat]
                wrong = next((u for u in unmet if self._mistyped(u)), None)
                if wrong is not None:
                    considered["rejected"].append({"skill": label, "focus": text(focus), "reason":
                                                   f"relation {text(wrong)} names an object of the wrong type"})
                    continue
                held = [substitute(rels[j], full) for j in range(len(rels)) if j not in unsat]
                kind = "all"
            else:  # falsify the belief: undo any one relation of a derivation of it
                match = partial_match(self._rel, rels, bindings, range(len(rels)))
                if match is None:
                    continue
                full, _ = match
                unmet = []
                for r in rels:
                    flipped = (not r[0], r[1], substitute(r, full)[2])
                    if not k.unchainable(flipped[0], flipped[1]) and not self._mistyped(flipped):
                        unmet.append(flipped)
                if not unmet:
                    considered["rejected"].append({"skill": label, "focus": text(focus),
                                                   "reason": "none of its relations can be undone"})
                    continue
                held = [substitute(r, full) for r in rels]
                kind = "any"
            key = ("concept", pred, ci, tuple(sorted(full.items(), key=sort_key)))
            out.append(Option(focus, "concept", ci, full, unmet, held, (0,), kind, key, label))
            self._list(out[-1], considered)
            considered["candidates"].append({"skill": label, "focus": text(focus), "unmet": [text(u) for u in unmet],
                                             "kind": kind})
        return out

    def _unmet(self, option: Option) -> list[Pattern]:
        conds = self.knowledge.conditions[option.clause]
        return [substitute(c, option.bindings) for c in conds if not holds(self._rel, c, option.bindings)]

    # ---------------------------------------------------------------- the record

    def _record(self, cycle: int) -> dict:
        stack = []
        for p in self.stack:
            entry = {"id": p.id, "goals": [text(g) for g in p.goals], "kind": p.kind}
            if p.choice is not None:
                entry["focus"] = text(p.choice.focus)
                entry["skill"] = p.choice.label
                entry["bindings"] = {n: p.choice.bindings[n] for n in sorted(p.choice.bindings)}
                entry["executing"] = p.intention is not None
                if isinstance(p.intention, Known) and p.intention.path is not None:
                    shown = self.skills.describe(p.intention.path)
                    entry["path"] = {"skills": shown["skills"], "clauses": shown["clauses"],
                                     "learned": [c for c in shown["clauses"] if c in self.knowledge.ignore]}
            stack.append(entry)
        result = self.current or (self.results[-1] if self.results else None)
        out: dict[str, Any] = {"stack": stack, "events": list(self._log)}
        if self._considered is not None:
            out["choice"] = self._considered
        if result is not None:
            out.update({"problem": result.goals, "nodes": result.nodes, "failures": result.failures,
                        "backtracks": result.backtracks})
            if result.solved is not None and self.current is None:
                out["outcome"] = "solved" if result.solved else f"not solved: {result.reason}"
        return out


def text_goals(goals: list[Pattern]) -> list[str]:
    return [text(g) for g in goals]


def _goals_text(goals: list[Pattern], kind: str = "all") -> str:
    if kind == "any":
        return "one of " + " ".join(text(g) for g in goals)
    return "(" + " ".join(text(g) for g in goals) + ")"


def _skill_label(program: Program, index: int) -> str:
    return "operator" if dialect_of(program.skills[index]) == "operator" else "skill"


def _label(kind: str, head: Pattern, bindings: dict) -> str:
    return f"{kind} {text(substitute(head, bindings))}"
