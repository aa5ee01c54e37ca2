"""``--env module:factory[:ARGS]``: your own environment for ``icarus run``, ``repl``, ``check`` and ``sweep``.

Contract (used by the commands' ``--env``, and by ``icarus sweep``'s runs): :func:`load_env` imports ``module`` (a dotted module name on ``sys.path`` -- the current
directory included -- or a path to a ``.py`` file), calls ``factory(**ARGS)`` and checks that the
object follows the environment protocol of docs/api.md (``percepts()``, ``actions()``,
``execute(name, args)``, ``advance()``). ARGS are ``key=value`` pairs separated by commas, each
value read as a TOML value (``size=4,name=left`` gives ``size=4, name="left"``). Every problem --
no such module, an import that fails, no such factory, a factory that raises, a missing protocol
method -- is an :class:`EnvSpecError` with a message naming it; commands print it and exit 2.
:class:`UserWorld` wraps the object for the commands' classic-world path (the narration and the
summary of ``icarus run``, the REPL's ``:run``): it counts the actions sent, passes everything
else through, and reports the environment's own ``metrics()`` when it has them.
:func:`vocabulary_of` is the environment's ``vocabulary()`` as the checker's `Vocabulary`, or None.

Loading an environment runs the user's own Python code, named on the command line by the user;
nothing in a *program* can do this (programs stay data). Nothing here prints or exits: the CLI
tells the user (``icarus.cli.programs.user_world_or_exit``).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path
from typing import Any

from .lang.analyze import Vocabulary

REQUIRED = ("percepts", "actions", "execute", "advance")


class EnvSpecError(ValueError):
    """An ``--env`` spec that cannot be loaded; the message says which part and why."""


def is_env_spec(text: str) -> bool:
    """Whether an ``--env`` value is ``module:factory[...]`` rather than a built-in environment name."""
    return ":" in text


def parse_spec(spec: str) -> tuple[str, str, dict[str, Any]]:
    module, sep, rest = spec.partition(":")
    factory, _, args_text = rest.partition(":")
    if not sep or not module or not factory:
        raise EnvSpecError(f"--env {spec!r}: expected module:factory[:key=value,...], "
                           "e.g. mypackage.worlds:make_robot:size=4")
    from sim.config import ScenarioError, parse_assignment

    args: dict[str, Any] = {}
    for item in filter(None, (a.strip() for a in args_text.split(","))):
        try:
            key, value = parse_assignment(item)
        except ScenarioError:
            raise EnvSpecError(f"--env {spec!r}: argument {item!r} must be key=value") from None
        if not key.isidentifier():
            raise EnvSpecError(f"--env {spec!r}: argument name {key!r} is not a Python identifier")
        args[key] = value
    return module, factory, args


def _import(module: str):
    if module.endswith(".py") or "/" in module or "\\" in module:
        path = Path(module)
        if not path.is_file():
            raise EnvSpecError(f"--env: no such file {module}")
        name = "_icarus_env_" + path.stem.replace("-", "_")
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:
            raise EnvSpecError(f"--env: cannot import {module} as a Python module")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    if "" not in sys.path and "." not in sys.path:
        sys.path.insert(0, "")          # the current directory, as `python -m` would have it
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as error:
        if error.name and (module == error.name or module.startswith(error.name + ".")):
            raise EnvSpecError(f"--env: no module named {module!r} (looked in the current directory and "
                               "the installed packages)") from None
        raise


def load_env(spec: str) -> Any:
    """The environment object an ``--env`` spec names (see the module docstring)."""
    module_name, factory_name, args = parse_spec(spec)
    try:
        module = _import(module_name)
    except EnvSpecError:
        raise
    except Exception as error:
        raise EnvSpecError(f"--env: importing {module_name} failed: {type(error).__name__}: {error}") from None
    factory = getattr(module, factory_name, None)
    if factory is None:
        public = sorted(n for n in vars(module) if not n.startswith("_") and callable(getattr(module, n)))
        raise EnvSpecError(f"--env: {module_name} has no {factory_name!r}"
                           + (f"; it defines {', '.join(public)}" if public else ""))
    if not callable(factory):
        raise EnvSpecError(f"--env: {module_name}.{factory_name} is not callable")
    try:
        env = factory(**args)
    except Exception as error:
        raise EnvSpecError(f"--env: {module_name}.{factory_name}({_call_args(args)}) raised "
                           f"{type(error).__name__}: {error}") from None
    missing = [m for m in REQUIRED if not callable(getattr(env, m, None))]
    if missing:
        raise EnvSpecError(f"--env: the object {module_name}.{factory_name}() returned ({type(env).__name__}) lacks "
                           f"{', '.join(m + '()' for m in missing)}; an environment needs percepts(), actions(), "
                           "execute(name, args) and advance() (docs/api.md)")
    return env


def takes_seed(spec: str) -> bool:
    """Whether the spec's factory accepts a ``seed`` keyword argument (how a sweep passes its seeds)."""
    import inspect

    module_name, factory_name, _ = parse_spec(spec)
    factory = getattr(_import(module_name), factory_name, None)
    if factory is None:
        return False
    try:
        params = inspect.signature(factory).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.name == "seed" or p.kind is inspect.Parameter.VAR_KEYWORD for p in params)


def format_spec(module: str, factory: str, args: dict[str, Any]) -> str:
    """``module:factory[:key=value,...]`` again (strings quoted as JSON, as ``parse_spec`` reads them)."""
    import json

    text = ",".join(f"{k}={json.dumps(v) if isinstance(v, str) else v}" for k, v in args.items())
    return f"{module}:{factory}" + (f":{text}" if text else "")


def seeded_spec(spec: str, seed: int | None) -> str:
    """``spec`` with ``seed=SEED`` among its arguments when a seed is given, the factory takes a
    ``seed`` argument and the spec gives none -- what ``--seed`` does for a generated world, and
    what a sweep passes each run -- else ``spec`` itself."""
    if seed is None:
        return spec
    module, factory, args = parse_spec(spec)
    if "seed" in args or not takes_seed(spec):
        return spec
    args["seed"] = seed
    return format_spec(module, factory, args)


def _call_args(args: dict) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in args.items())


def vocabulary_of(env: Any, name: str) -> Vocabulary | None:
    """The environment's ``vocabulary()`` for the checker, or None when it offers none."""
    offer = getattr(env, "vocabulary", None)
    if not callable(offer):
        return None
    data = offer()
    try:
        return Vocabulary.from_mapping(data, name)
    except (AttributeError, TypeError, ValueError, IndexError) as error:
        raise EnvSpecError(f"--env: {name}'s vocabulary() must be {{'percepts': {{type: [attr, ...]}}, "
                           f"'actions': {{name: arity}}}}; reading it failed: {error}") from None


class UserWorld:
    """An ``--env`` environment as the commands' classic-world path sees it."""

    def __init__(self, env: Any, spec: str) -> None:
        self.env = env
        self.NAME = spec
        _, _, self.given = parse_spec(spec)
        self.args = dict(self.given)
        self.goals: list = []
        self.actions_sent = 0

    def percepts(self):
        return self.env.percepts()

    def actions(self):
        return self.env.actions()

    def execute(self, name, args=()):
        self.actions_sent += 1
        return self.env.execute(name, args)

    def advance(self):
        return self.env.advance()

    def events(self):
        events = getattr(self.env, "events", None)
        return list(events() or []) if callable(events) else []

    def snapshot(self):
        snap = getattr(self.env, "snapshot", None)
        return snap() if callable(snap) else None

    def vocabulary(self):
        offer = getattr(self.env, "vocabulary", None)
        return offer() if callable(offer) else None

    def metrics(self) -> dict:
        own = getattr(self.env, "metrics", None)
        figures = dict(own() or {}) if callable(own) else {}
        figures.setdefault("actions", self.actions_sent)
        figures.setdefault("refused", 0)
        return figures

    def state(self):
        return self.snapshot()

    def finished(self) -> bool:
        done = getattr(self.env, "finished", None)
        return bool(done()) if callable(done) else False

    def describe(self) -> str:
        return "the environment says it is finished"

    def problem_text(self) -> str:
        return ""

