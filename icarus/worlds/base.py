"""What every classic world shares: a state of Lisp-style percepts, queued actions, refusals and goals.

Contract: a :class:`World` holds its state as an ordered mapping from object name to
``(type, attrs)``, exactly the percepts the Lisp environment files keep in ``state*``
(``(block a xpos 0 ypos 2 width 2 height 2)`` is ``("block", "a", {"xpos": 0, ...})``). It
implements the environment protocol of docs/api.md: ``percepts()`` returns the state,
``actions()`` the action names with the world's one resource, ``execute(name, args)`` queues an
action, ``advance()`` applies the queue in order. An action whose arguments or preconditions are
wrong is *refused*: the state does not change and ``events()`` reports it for that cycle
(``{"kind": "refused", "action", "args", "reason", "text"}``); ``refusals`` keeps them all and
``history`` every applied action as ``(name, args)``.

Goals: ``goals`` is the problem that came with the world (a tuple of literals, empty when none), and
:meth:`holds` / :meth:`satisfied` check literals against the world's own state, through
:meth:`facts` -- the ground literals of the domain's goal predicates that are true now.
Literals are tuples, ``("on", "a", "b")``; an argument written ``"?x"`` is a variable (the literal
holds if some binding makes it a fact); ``("not", literal)`` holds when the literal does not.
Names are lower-case; the world reads every name and symbol case-insensitively.

Subclasses give ``NAME``, ``RESOURCE``, ``ACTIONS`` (name -> (fewest, most) arguments),
``SCHEMA`` (percept type -> attribute -> kind, for reading ``--state`` files), ``PREDICATES``
(the goal predicates :meth:`facts` produces, name -> arity), ``_act_<name>`` methods (one per
action, hyphens and ``*`` dropped: ``*grasp-and-lift`` is ``_act_grasp_and_lift``) that change the
state or raise :class:`Refused`, and :meth:`facts`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

Literal = tuple


class WorldError(ValueError):
    """A world name, argument, state or goal that cannot be used; the message says what is allowed."""


class Refused(Exception):
    """Raised by an action method: the action is invalid in the current state (the reason is the text)."""


# Attribute kinds for SCHEMA: what a value read from a state file must be.
INT, NUMBER, NAME, OPT_NAME, FLAG = "integer", "number", "name", "name or nil", "t or nil"


def normal(value: Any) -> Any:
    """A value as the world keeps it: strings lower-case, integral floats as ints, False as None (nil)."""
    if isinstance(value, str):
        return value.lower()
    if value is False:
        return None
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def lisp_list(type_: str, name: str, attrs: Mapping[str, Any]) -> list:
    """A percept as the JSON list of a state file: ``["block", "a", "xpos", 0, ...]``."""
    out: list = [type_, name]
    for key, value in attrs.items():
        out += [key, value]
    return out


class World:
    """The shared machinery of the classic worlds (see the module docstring)."""

    NAME = "world"
    RESOURCE = "hand"
    ACTIONS: dict[str, tuple[int, int]] = {}
    SCHEMA: dict[str, dict[str, str]] = {}
    PREDICATES: dict[str, int] = {}

    def __init__(self, percepts: Iterable, goals: Iterable[Literal] = (), args: Mapping[str, Any] | None = None) -> None:
        self.objects: dict[str, tuple[str, dict[str, Any]]] = {}
        for index, percept in enumerate(percepts):
            type_, name, attrs = percept
            name = normal(name)
            if name in self.objects:
                raise WorldError(f"entry {index + 1}: the name `{name}` is used twice")
            self.objects[name] = (normal(type_), {str(k).lower(): normal(v) for k, v in attrs.items()})
        self.goals: tuple[Literal, ...] = tuple(_literal(g) for g in goals)
        self.args: dict[str, Any] = dict(args or {})
        self.given: dict[str, Any] = {}   # the arguments the user gave (make_world fills it in)
        self.pending: list[tuple[str, tuple]] = []
        self.history: list[tuple[str, tuple]] = []
        self.refusals: list[dict] = []
        self._events: list[dict] = []
        self.validate()

    # ------------------------------------------------------------------ state helpers

    def of_type(self, type_: str) -> list[str]:
        """Names of the objects of one percept type, in state order."""
        return [n for n, (t, _) in self.objects.items() if t == type_]

    def attrs(self, name: str) -> dict[str, Any]:
        return self.objects[name][1]

    def get(self, name: str, attr: str) -> Any:
        return self.objects[name][1].get(attr)

    def set(self, name: str, attr: str, value: Any) -> None:
        self.objects[name][1][attr] = normal(value)

    def need(self, name: Any, type_: str, role: str = "") -> str:
        """The object ``name`` of type ``type_``, or refuse naming what was expected."""
        key = normal(name) if isinstance(name, str) else name
        if not isinstance(key, str) or key not in self.objects or self.objects[key][0] != type_:
            known = ", ".join(self.of_type(type_)) or "none"
            raise Refused(f"{role + ' ' if role else ''}`{_show(name)}` is not a {type_} (the {type_}s: {known})")
        return key

    @staticmethod
    def number(value: Any, role: str) -> int | float:
        if not is_number(value):
            raise Refused(f"{role} must be a number, not `{_show(value)}`")
        return normal(value)

    # ------------------------------------------------------------------ validation of a state

    def validate(self) -> None:
        """Check the state against ``SCHEMA`` and the world's own invariants (:meth:`check_state`)."""
        types = ", ".join(self.SCHEMA)
        for index, (name, (type_, attrs)) in enumerate(self.objects.items()):
            where = f"entry {index + 1} (`{type_} {name}`)"
            if type_ not in self.SCHEMA:
                raise WorldError(f"{where}: {self.NAME} has no percept type `{type_}`; its types are {types}")
            for attr, kind in self.SCHEMA[type_].items():
                if attr not in attrs:
                    raise WorldError(f"{where}: the attribute `{attr}` is missing ({type_} percepts have "
                                     f"{', '.join(self.SCHEMA[type_]) or 'no attributes'})")
                value = attrs[attr]
                if not _kind_ok(kind, value):
                    article = {INT: "an ", NUMBER: "a ", NAME: "a "}.get(kind, "")
                    raise WorldError(f"{where}: `{attr}` must be {article}{kind}, not `{_show(value)}`")
        problem = self.check_state()
        if problem:
            raise WorldError(problem)

    def check_state(self) -> str | None:
        """A world's own invariants beyond the schema; the message of the first broken one, or None."""
        return None

    # ------------------------------------------------------------------ the environment protocol

    def percepts(self) -> list[tuple[str, str, dict[str, Any]]]:
        return [(t, n, dict(a)) for n, (t, a) in self.objects.items()]

    def actions(self) -> dict[str, tuple[str, ...]]:
        return {name: (self.RESOURCE,) for name in self.ACTIONS}

    def execute(self, name: str, args=()) -> None:
        self.pending.append((str(name).lower(), tuple(args)))

    def advance(self) -> None:
        self._events = []
        pending, self.pending = self.pending, []
        for name, args in pending:
            reason = self.apply(name, args)
            if reason is not None:
                call = "(" + " ".join([name, *(_show(a) for a in args)]) + ")"
                event = {"kind": "refused", "action": name, "args": [normal(a) for a in args],
                         "reason": reason, "text": f"refused {call}: {reason}"}
                self._events.append(event)
                self.refusals.append(event)

    def apply(self, name: str, args: tuple) -> str | None:
        """Apply one action now; None when done, else why it was refused (the state is then unchanged)."""
        if name not in self.ACTIONS:
            return f"{self.NAME} has no action {name}; its actions are {', '.join(self.ACTIONS)}"
        fewest, most = self.ACTIONS[name]
        if not fewest <= len(args) <= most:
            wanted = str(fewest) if fewest == most else f"{fewest} to {most}"
            return f"{name} takes {wanted} argument{'s' if most != 1 else ''}, not {len(args)}"
        method = getattr(self, "_act_" + name.lstrip("*").replace("-", "_"))
        saved = {n: (t, dict(a)) for n, (t, a) in self.objects.items()}
        try:
            method(*args)
        except Refused as refused:
            self.objects = saved
            return str(refused)
        self.history.append((name, tuple(normal(a) for a in args)))
        return None

    def events(self) -> list[dict]:
        return list(self._events)

    def snapshot(self) -> dict:
        """The state as a state file would give it, plus the counts (JSON-able)."""
        return {"world": self.NAME, "state": self.state(), "actions": len(self.history), "refused": len(self.refusals)}

    def state(self) -> list[list]:
        """The state as the JSON lists of a ``--state`` file (reading it back gives the same world)."""
        return [lisp_list(t, n, a) for n, (t, a) in self.objects.items()]

    def vocabulary(self) -> dict:
        return {"percepts": {t: list(attrs) for t, attrs in self.SCHEMA.items()},
                "actions": {name: fewest if fewest == most else [fewest, most]
                            for name, (fewest, most) in self.ACTIONS.items()}}

    def metrics(self) -> dict:
        out = {"actions": len(self.history), "refused": len(self.refusals)}
        if self.goals:
            out["goals-hold"] = self.satisfied()
        return out

    # ------------------------------------------------------------------ goals

    def facts(self) -> set[Literal]:
        """The ground literals of ``PREDICATES`` that are true in the current state."""
        raise NotImplementedError

    def holds(self, literal) -> bool:
        """Whether ``literal`` (``("on", "a", "b")``, variables ``"?x"``, ``("not", lit)``) is true now."""
        literal = _literal(literal)
        if literal[0] == "not":
            return not self.holds(literal[1])
        pred, args = literal[0], literal[1:]
        if pred not in self.PREDICATES:
            raise WorldError(f"{self.NAME} cannot check `{pred}`; it knows the predicates "
                             f"{', '.join(sorted(self.PREDICATES))}")
        if len(args) != self.PREDICATES[pred]:
            raise WorldError(f"`{pred}` takes {self.PREDICATES[pred]} argument(s) in {self.NAME}, not {len(args)}")
        return any(_matches(args, fact[1:]) for fact in self.facts() if fact[0] == pred)

    def satisfied(self, goals: Iterable | None = None) -> bool:
        """Whether every literal of ``goals`` (default: the world's own ``goals``) holds."""
        return all(self.holds(g) for g in (self.goals if goals is None else goals))

    def finished(self) -> bool:
        """True once the world's own goals hold (never for a world without goals): the REPL's ``:run`` stops."""
        return bool(self.goals) and self.satisfied()

    def describe(self) -> str:
        return " ".join(format_literal(g) for g in self.goals) + " hold"

    def problem_text(self) -> str:
        """The world's goals as a problem, ``((on-peg disk1 pegc) ...)`` (empty string when none)."""
        return "(" + " ".join(format_literal(g) for g in self.goals) + ")" if self.goals else ""


class OneHand:
    """For worlds with one ``(hand H status S)`` percept whose status is ``empty`` or the block held."""

    def hand_problem(self) -> str | None:
        """Why the state has not exactly one hand, or None."""
        hands = self.of_type("hand")
        return None if len(hands) == 1 else f"{self.NAME} needs exactly one hand percept, not {len(hands)}"

    @property
    def hand(self) -> str:
        return self.of_type("hand")[0]

    @property
    def held(self) -> str | None:
        status = self.get(self.hand, "status")
        return None if status == "empty" else status


def format_literal(literal) -> str:
    literal = _literal(literal)
    if literal[0] == "not":
        return f"(not {format_literal(literal[1])})"
    return "(" + " ".join(_show(x) for x in literal) + ")"


def _literal(literal) -> tuple:
    if isinstance(literal, str) or not literal:
        raise WorldError(f"a goal literal must be a non-empty tuple like ('on', 'a', 'b'), not {literal!r}")
    head = str(literal[0]).lower()
    if head == "not":
        if len(literal) != 2:
            raise WorldError("a negated goal is ('not', literal)")
        return ("not", _literal(literal[1]))
    return (head, *(normal(a) for a in literal[1:]))


def _matches(pattern: tuple, fact: tuple) -> bool:
    bound: dict[str, Any] = {}
    for p, value in zip(pattern, fact):
        if isinstance(p, str) and p.startswith("?"):
            if p in bound and bound[p] != value:
                return False
            bound[p] = value
        elif p != value:
            return False
    return True


def _kind_ok(kind: str, value: Any) -> bool:
    if kind == INT:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == NUMBER:
        return is_number(value)
    if kind == NAME:
        return isinstance(value, str)
    if kind == OPT_NAME:
        return value is None or isinstance(value, str)
    if kind == FLAG:
        return value is None or value is True
    return True


def _show(value: Any) -> str:
    if value is None:
        return "nil"
    if value is True:
        return "t"
    if value is False:
        return "nil"
    return str(value)
