"""The REPL's command interpreter: one line (or one balanced s-expression) in, text out.

Contract: a :class:`Session` holds a loaded program, its environment and an agent built from them
without running a cycle. :meth:`Session.handle` takes one complete input and returns the text to
show; it never raises for anything the user typed and never prints, so the interpreter can be
driven by tests and by piped input exactly as by a terminal. :func:`needs_more` says whether an
input still has open parentheses (the terminal front end then continues the line).

Inputs: a bare s-expression is a query against the current beliefs; ``:command args`` runs a
command (see :data:`HELP`). A program with errors still gives a session: the diagnostics are shown,
every command but ``:reload``, ``:help`` and ``:quit`` says that no agent exists, and ``:reload``
tries again. The session knows nothing of the simulator: the CLI hands it factories.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from ..lang.loader import CheckResult
from ..lang.render import render_text
from ..lang.source import Source
from ..runtime.heap import settled_heap
from . import present

COMMANDS = (":step", ":run", ":goals", ":beliefs", ":percepts", ":path", ":why", ":whynot",
            ":stack", ":rejected", ":learned", ":trace", ":reload", ":help", ":quit")
RUN_LIMIT = 10_000  # :run without a count stops here at the latest (or at Ctrl-C)
MAX_COUNT = 10 ** 9  # the most cycles one :step or :run may ask for (as `icarus run --cycles`)

HELP = """\
(pred arg ...)      query the current beliefs: each binding with its degree; (not ...) works too
:step [n]           run n cycles (default 1)
:run [n]            run n cycles (default: until Ctrl-C or %d cycles); Ctrl-C stops cleanly
:run until LITERAL  run until a belief or a goal matching LITERAL appears, e.g. :run until (clear me ?car)
:goals              short-term goals: priority, degree, satisfied, since which cycle
:beliefs [pattern]  all beliefs, those of one predicate (a name), or those matching (pred ...)
:percepts [type]    this cycle's percepts, optionally of one type
:path               the skill paths chosen last cycle and their actions
:why LITERAL        how a belief or goal was derived: clause, percepts, sub-beliefs, degrees
:whynot LITERAL     which condition failed first, and by how much for a graded test
:stack              the problem solver's stack this cycle: problems, focus, chosen option and its bindings
:rejected [ID]      the last choice for problem ID (default: the latest): candidates in order, and why
                    each one not chosen was rejected
:learned            the skill clauses learned so far (with --learn), each with where it came from
:trace on|off       print goals and actions after every cycle
:reload             reload the program file and rebuild the agent and its environment
:help               this text
:quit               leave (Ctrl-D too)""" % RUN_LIMIT


class Balance:
    """Parentheses still open in text fed piece by piece, outside strings and ``;`` comments.

    Incremental, so that piped input with an unclosed ``(`` costs linear time (rescanning the
    whole pending input at every line took 44 s for 20,000 lines).
    """

    __slots__ = ("depth", "in_string", "escaped", "comment")

    def __init__(self) -> None:
        self.depth, self.in_string, self.escaped, self.comment = 0, False, False, False

    def feed(self, text: str) -> "Balance":
        depth, in_string, escaped, comment = self.depth, self.in_string, self.escaped, self.comment
        for ch in text:
            if comment:
                comment = ch != "\n"
            elif in_string:
                if escaped:
                    escaped = False
                elif ch == "\\":
                    escaped = True
                elif ch == '"':
                    in_string = False
            elif ch == '"':
                in_string = True
            elif ch == ";":
                comment = True
            elif ch == "(":
                depth += 1
            elif ch == ")":
                depth -= 1
        self.depth, self.in_string, self.escaped, self.comment = depth, in_string, escaped, comment
        return self

    @property
    def needs_more(self) -> bool:
        return self.depth > 0 or self.in_string


def needs_more(text: str) -> bool:
    """True while ``text`` has more ``(`` than ``)`` outside strings and ``;`` comments."""
    return Balance().feed(text).needs_more


@dataclass
class Factories:
    """How a session (re)builds its parts: load the program, make a fresh environment, make an agent."""

    load: Callable[[], CheckResult]
    environment: Callable[[], Any]
    agent: Callable[[Any, Any], Any]


class Session:
    """A REPL session over one program file (see module docstring)."""

    def __init__(self, factories: Factories) -> None:
        self.factories = factories
        self.agent: Any = None
        self.program: Any = None
        self.tracing = False
        self.done = False
        self.cycles_run = 0
        self.stop_requested = False
        self.choices: dict[int, tuple[int, dict]] = {}  # problem id -> (cycle, the solver's last choice for it)
        self.last_choice: int | None = None  # the problem of the latest choice
        self.greeting = self._build()

    # ------------------------------------------------------------------ building
    def _build(self) -> str:
        """Load the program and build environment and agent; return what to tell the user."""
        self.agent, self.cycles_run = None, 0
        self.choices, self.last_choice = {}, None
        result = self.factories.load()
        shown = [render_text(d, result.source_named(d.path)) for d in result.diagnostics]
        if not result.ok:
            self.program = result.program
            shown.append("the program has errors: no agent; fix the file and :reload")
            return "\n\n".join(shown)
        self.program = result.program
        try:
            environment = self.factories.environment()
            self.agent = self.factories.agent(result.program, environment)
        except Exception as error:     # a scenario or agent that cannot be built: say so, stay open
            shown.append(f"error: cannot build the agent: {_message(error)}")
            return "\n\n".join(shown)
        concepts = len({c.head.pred for c in result.program.concepts})
        beside = "".join(f" with {s.name}" for s in result.sources[1:])
        shown.append(f"loaded {result.program.path}{beside}: {concepts} concepts, {len(result.program.skills)} skill "
                     f"clauses, {len(result.program.goals)} goals; no cycle run yet (:step, :help)")
        return "\n\n".join(shown)

    @property
    def prompt(self) -> str:
        return f"icarus[{self.cycle}]> " if self.agent is not None else "icarus[no agent]> "

    @property
    def cycle(self) -> int:
        value = getattr(self.agent, "cycle", None)
        return value if isinstance(value, int) else self.cycles_run

    def names(self) -> list[str]:
        """Words worth completing: commands, concept and goal predicates, percept types."""
        words = set(COMMANDS)
        if self.program is not None:
            words |= {c.head.pred for c in self.program.concepts}
            words |= {getattr(g.head, "pred", "") for g in self.program.goals} - {""}
        if self.agent is not None:
            words |= {present.percept_type(p) for p in self.agent.percepts}
        return sorted(words)

    # ------------------------------------------------------------------ dispatch
    def handle(self, text: str) -> str:
        """Answer one complete input (see module docstring); never raises."""
        text = text.strip()
        if not text or text.startswith(";"):
            return ""
        try:
            if text.startswith("("):
                return self._query(text)
            if text.startswith(":"):
                name, _, rest = text.partition(" ")
                return self._command(name.lower(), rest.strip())
            return f"error: `{text.split()[0]}` is neither a query nor a command (queries start with `(`, " \
                   "commands with `:`; :help lists them)"
        except KeyboardInterrupt:
            return "interrupted"
        except Exception as error:  # an error never ends the session
            return _error_text(error, text)

    def _command(self, name: str, rest: str) -> str:
        handlers = {":help": lambda: HELP, ":quit": self._quit, ":exit": self._quit, ":reload": self._build,
                    ":step": lambda: self._step(rest), ":run": lambda: self._run(rest),
                    ":goals": self._goals, ":beliefs": lambda: self._beliefs(rest),
                    ":percepts": lambda: self._percepts(rest), ":path": self._path,
                    ":paths": self._path, ":why": lambda: self._why(rest), ":whynot": lambda: self._whynot(rest),
                    ":stack": self._stack, ":rejected": lambda: self._rejected(rest), ":learned": self._learned,
                    ":why-not-chosen": lambda: self._rejected(rest), ":trace": lambda: self._trace(rest)}
        handler = handlers.get(name)
        if handler is None:
            from ..lang.diagnostics import did_you_mean
            hint = did_you_mean(name, COMMANDS, "a command")
            return f"error: unknown command `{name}`" + (f"; {hint}" if hint else "; :help lists the commands")
        if self.agent is None and name not in (":help", ":quit", ":exit", ":reload"):
            return "error: no agent (the program has errors); fix the file and :reload"
        return handler()

    def _quit(self) -> str:
        self.done = True
        return ""

    # ------------------------------------------------------------------ running
    def _count(self, rest: str, default: int | None) -> int | None:
        if not rest:
            return default
        if not rest.isascii() or not rest.isdigit() or int(rest) < 1:
            raise UsageError(f"expected a positive number of cycles, got `{rest[:40]}`")
        if len(rest) > 12 or int(rest) > MAX_COUNT:
            raise UsageError(f"at most {MAX_COUNT:,} cycles at a time, got `{rest[:40]}`")
        return int(rest)

    def _step(self, rest: str) -> str:
        return self._advance(self._count(rest, 1))

    def _run(self, rest: str) -> str:
        if rest.split(None, 1)[:1] == ["until"]:
            return self._run_until(rest.split(None, 1)[1] if len(rest.split(None, 1)) > 1 else "")
        return self._advance(self._count(rest, None))

    def _run_until(self, literal: str) -> str:
        """Run cycles until a belief or a short-term goal matches ``literal`` (at most RUN_LIMIT)."""
        if not literal.strip():
            raise UsageError(":run until takes a literal, e.g. :run until (clear me ?car)")
        unreadable = syntax_errors(literal)
        if unreadable:
            return unreadable
        if self.agent is None:
            return "error: no agent (the program has errors); fix the file and :reload"
        wanted = _literal_tokens(literal)
        self.stop_requested = False
        with settled_heap():  # as `icarus run` runs its cycles
            for done in range(1, RUN_LIMIT + 1):
                if self.stop_requested:
                    return f"stopped by Ctrl-C after {done - 1} cycles; now at cycle {self.cycle}"
                self._one_cycle()
                goals = [g.text for g in self.agent.goals if _tokens_match(wanted, _literal_tokens(g.text))]
                if goals:
                    return (f"cycle {self.cycle} (after {done} cycle{'s' if done != 1 else ''}): the goal "
                            f"{goals[0]} is nominated")
                answers = list(self.agent.query(literal))
                if answers:
                    return (f"cycle {self.cycle} (after {done} cycle{'s' if done != 1 else ''}): believed\n"
                            + present.answers_text(literal, answers))
                if _finished(self.agent):
                    return f"the world is finished at cycle {self.cycle}, and nothing matches {literal.strip()}"
        return f"nothing matches {literal.strip()} after {RUN_LIMIT} cycles; now at cycle {self.cycle}"

    def _one_cycle(self) -> None:
        """Run one cycle, keeping what the commands that look back need (the solver's choices)."""
        record = self.agent.step()
        self.cycles_run += 1
        step = getattr(record, "solver", None)
        choice = step.get("choice") if isinstance(step, dict) else None
        if isinstance(choice, dict) and choice.get("problem") is not None:
            self.choices[choice["problem"]] = (self.cycle, choice)
            self.last_choice = choice["problem"]

    def request_stop(self) -> None:
        """Ask a running :step/:run to stop after the cycle in progress (the CLI's Ctrl-C handler)."""
        self.stop_requested = True

    def _advance(self, count: int | None) -> str:
        limit = RUN_LIMIT if count is None else count
        lines: list[str] = []
        done = 0
        self.stop_requested = False
        already = _finished(self.agent)
        if already and count is None:
            return "the world is already finished; :step [n] runs cycles anyway"
        solver = getattr(self.agent, "solver", None)
        solving = solver is not None and solver.active and not getattr(self.program, "goals", ())
        if count is None and solver is not None and solver.results and not solver.active \
                and not getattr(self.program, "goals", ()):
            return "the problem solver is done and the program has no goals; :step [n] runs cycles anyway"
        try:
            with settled_heap():  # as `icarus run` runs its cycles
                while done < limit:
                    if self.stop_requested:
                        raise KeyboardInterrupt
                    self._one_cycle()
                    done += 1
                    if self.tracing:
                        lines.append(self._cycle_line())
                    if not already and _finished(self.agent):
                        describe = getattr(getattr(self.agent, "environment", None), "describe", None)
                        lines.append(f"the world is finished: {describe()} (:step once more to perceive it)" if callable(describe) else "the scenario has ended")
                        break
                    if solving and not solver.active:   # as `icarus run`: every problem solved or given up, no goal
                        outcomes = "; ".join(f"({' '.join(r.goals)}) {'solved' if r.solved else 'not solved: ' + r.reason}"
                                             for r in solver.results)
                        lines.append(f"the problem solver is done: {outcomes} (:stack shows the last step)")
                        break
        except KeyboardInterrupt:
            lines.append(f"stopped by Ctrl-C after {done} cycle{'s' if done != 1 else ''}")
        if not self.tracing or not lines:
            lines.append(f"ran {done} cycle{'s' if done != 1 else ''}; now at cycle {self.cycle}")
        return "\n".join(lines)

    def _cycle_line(self) -> str:
        goals = [f"{present.literal_text(g)} {present.number(present.field_of(g, 'priority'))}"
                 for g in self.agent.goals]
        record = getattr(self.agent, "last_record", None)
        actions = [present.action_text(a) for a in (record.actions if record is not None else [])]
        line = f"cycle {self.cycle}: goals {'; '.join(goals) or 'none'} | actions {' '.join(actions) or 'none'}"
        step = getattr(record, "solver", None) if record is not None else None
        if isinstance(step, dict):   # the problem solver's step, as the run narrates it
            line += f" | solver depth {len(step.get('stack') or ())}: " + "; ".join(step.get("events") or ["no change"])
        return line

    def _trace(self, rest: str) -> str:
        if rest.lower() not in ("on", "off"):
            raise UsageError(":trace takes on or off")
        self.tracing = rest.lower() == "on"
        return f"trace {'on' if self.tracing else 'off'}"

    # ------------------------------------------------------------------ looking
    def _query(self, text: str) -> str:
        if self.agent is None:
            return "error: no agent (the program has errors); fix the file and :reload"
        unreadable = syntax_errors(text)
        if unreadable:
            return unreadable
        answers = list(self.agent.query(text))
        shown = present.answers_text(text, answers)
        pred = _query_predicate(text)
        if not answers and self.cycles_run == 0:
            shown += "\n  (no cycle has run yet, so there are no beliefs: :step perceives and infers)"
        elif not answers and self.program is not None and pred not in self.program.concept_names():
            types = {present.percept_type(p) for p in self.agent.percepts}
            hint = f"; it is a percept type: :percepts {pred}" if pred in types else ""
            shown += f"\n  (`{pred}` is not a concept of this program{hint})"
        return shown

    def _goals(self) -> str:
        return present.goals_text(self.agent.goals)

    def _beliefs(self, pattern: str) -> str:
        if pattern.startswith("("):
            answers = list(self.agent.query(pattern))
            if not answers:
                return f"nothing matches {pattern}"
            return present.answers_text(pattern, answers)
        beliefs = list(self.agent.beliefs)
        if pattern:
            wanted = pattern.lower()
            beliefs = [b for b in beliefs if _predicate(b) == wanted]
            if not beliefs:
                return f"no beliefs of `{wanted}`"
        return present.beliefs_text(beliefs)

    def _percepts(self, kind: str) -> str:
        percepts = list(self.agent.percepts)
        if not percepts and self.cycles_run == 0:
            return "no percepts yet: the agent perceives when it runs a cycle (:step)"
        if kind:
            percepts = [p for p in percepts if present.percept_type(p) == kind.lower()]
            if not percepts:
                return f"no percepts of type `{kind}`"
        return "\n".join(present.percept_text(p) for p in percepts) or "no percepts"

    def _path(self) -> str:
        record = getattr(self.agent, "last_record", None)
        if record is None:
            return "no cycle run yet (:step)"
        return present.paths_text(record.paths, record.actions, getattr(self.program, "path", ""))

    def _solver_or_why_not(self) -> tuple[Any, str]:
        solver = getattr(self.agent, "solver", None)
        if solver is None:
            return None, ("the problem solver is off in this session: open it with --problem '(...)' or --solve "
                          "(it is on by default with a --world or a program's create-problems)")
        return solver, ""

    def _stack(self) -> str:
        solver, off = self._solver_or_why_not()
        if solver is None:
            return off
        record = getattr(self.agent, "last_record", None)
        step = getattr(record, "solver", None) if record is not None else None
        return present.stack_text(step, self.cycle, [r.as_dict() for r in solver.results],
                                  [[str(c) for c in goals] for goals, _ in solver.queue],
                                  {k: v[1] for k, v in self.choices.items()})

    def _rejected(self, rest: str) -> str:
        solver, off = self._solver_or_why_not()
        if solver is None:
            return off
        if rest and not (rest.isascii() and rest.isdigit()):
            raise UsageError(f":rejected takes a problem's number as :stack shows it ([2]), got `{rest[:40]}`")
        wanted = int(rest) if rest else self.last_choice
        if wanted is None:
            return "the solver has made no choice yet in this session (:step until :stack shows a problem)"
        if wanted not in self.choices:
            known = ", ".join(f"[{k}]" for k in sorted(self.choices)) or "none"
            return f"no choice recorded for problem [{wanted}]; problems with a choice: {known}"
        cycle, choice = self.choices[wanted]
        return present.choice_text(choice, cycle)

    def _why(self, literal: str) -> str:
        if not literal:
            raise UsageError(":why takes a literal, e.g. :why (emergency me)")
        unreadable = syntax_errors(literal)
        if unreadable:
            return unreadable
        text = present.explanation_text(self.agent.explain(literal))
        learned = self._learned_for(literal)
        return text + ("\n" + learned if learned else "")

    def _learned(self) -> str:
        learner = getattr(self.agent, "learner", None)
        if learner is None:
            return "learning is off in this session: open it with --learn"
        if not learner.learned:
            return "nothing learned yet (the solver learns from each subproblem it solves: :step on)"
        return present.learned_text(learner.learned)

    def _learned_for(self, literal: str) -> str:
        """The learned clauses whose head matches ``literal`` (same predicate and polarity), with their origin."""
        learner = getattr(self.agent, "learner", None)
        if learner is None or not learner.learned:
            return ""
        from ..runtime.query import parse_literal
        try:
            wanted = parse_literal(literal)
        except ValueError:
            return ""
        same = [e for e in learner.learned
                if type(e.clause.head) is type(wanted) and e.clause.head.pred == wanted.pred]
        if not same:
            return ""
        return "learned skill clauses for it:\n" + present.learned_text(same)

    def _whynot(self, literal: str) -> str:
        if not literal:
            raise UsageError(":whynot takes a literal, e.g. :whynot (okay-to-go me ?signal)")
        unreadable = syntax_errors(literal)
        if unreadable:
            return unreadable
        return present.why_not_text(self.agent.why_not(literal))


def _literal_tokens(text: str) -> list[str]:
    """A printed literal as lower-case tokens, parentheses included: ``(on ?x b)`` -> ``( on ?x b )``."""
    return text.lower().replace("(", " ( ").replace(")", " ) ").split()


def _tokens_match(pattern: list[str], tokens: list[str]) -> bool:
    """Whether a flat printed literal matches a pattern whose ``?variables`` match any one token
    (the same variable the same token each time)."""
    if len(pattern) != len(tokens):
        return False
    bound: dict[str, str] = {}
    for want, have in zip(pattern, tokens):
        if want.startswith("?") and len(want) > 1 and want not in ("(", ")"):
            if bound.setdefault(want, have) != have or have in ("(", ")"):
                return False
        elif want != have:
            return False
    return True


class EmptyEnvironment:
    """An environment with no percepts and no actions (``--scenario none``): for programs that
    are not about driving, whose beliefs come from their own concepts alone."""

    def percepts(self) -> list:
        return []

    def actions(self) -> dict:
        return {}

    def execute(self, name: str, args: tuple) -> None:
        raise ValueError(f"the empty environment has no action {name}")

    def advance(self) -> None:
        return None


class UsageError(ValueError):
    """A command was given arguments it cannot take."""


def syntax_errors(text: str) -> str:
    """The front end's diagnostics for typed input that is not one readable literal (rendered as
    ``<input>:line:col: error[CODE]: ...`` with the caret), else ''."""
    from ..lang.loader import parse_condition
    condition, diagnostics = parse_condition(text, "<input>")
    if condition is not None:
        return ""
    source = Source("<input>", text)
    return "\n\n".join(render_text(d, source) for d in diagnostics if d.is_error) or f"error: cannot read {text.strip()!r}"


def _query_predicate(text: str) -> str:
    """The concept a (readable) typed literal or negation names."""
    from ..lang.loader import parse_condition
    condition, _ = parse_condition(text, "<input>")
    return condition.pred if condition is not None else ""


def _predicate(belief: Any) -> str:
    text = present.literal_text(belief)
    return text.strip("() ").split(" ", 1)[0].lower()


def _finished(agent: Any) -> bool:
    """Whether the agent, or its environment, says the run is over (``finished`` attribute or method)."""
    for owner in (agent, getattr(agent, "environment", None)):
        done = getattr(owner, "finished", None)
        if done is not None and (done() if callable(done) else done):
            return True
    return False


def _message(error: BaseException) -> str:
    return str(error) or type(error).__name__


def _error_text(error: Exception, text: str) -> str:
    """An error in the usual diagnostic form when it carries diagnostics, else one line."""
    diagnostics = getattr(error, "diagnostics", None)
    if diagnostics:
        source = Source("<input>", text)
        return "\n\n".join(render_text(d, source if d.path in ("<input>", "<query>", "<string>") else None)
                           for d in diagnostics)
    if isinstance(error, UsageError):
        return f"error: {error}"
    where = getattr(error, "where", "")
    kind = "error" if isinstance(error, (ValueError, LookupError, TypeError)) or where else "internal error"
    return f"{kind}: {_message(error)}"
