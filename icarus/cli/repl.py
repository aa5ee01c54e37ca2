"""``icarus repl PROGRAM [--with FILE.icr ...] [--scenario NAME|FILE|none | --world NAME[:ARGS] [--state FILE]] [--seed N] [--problem ...]``.

The interpreter is :class:`icarus.inspect.session.Session`; this module only reads input and
prints answers. With a terminal it uses prompt_toolkit (line editing, history in the user's data
directory, completion of commands and concept names, continuation while parentheses are open);
when input is piped it reads plain lines, joining them until each s-expression is closed, and
prints only the answers, so sessions can be scripted. ``--world`` opens the session on one of the
classic worlds instead of the city (:mod:`icarus.worlds`), ``--state`` starts it from a JSON
state file; ``--problem``, ``--solve/--no-solve`` and ``--set`` mean what they mean for ``icarus run``
(the same solver options, so ``:stack`` shows the stack the run narrates). Exit code 0 at :quit or end of input, 1 when the scenario is invalid, 2 when the
program file cannot be read or the options are wrong (including a ``--world`` spec or ``--state``
file that cannot be read).
"""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

import click

from . import cli
from ..inspect.session import Balance, EmptyEnvironment, Factories, Session, needs_more
from .programs import with_option


def history_path() -> Path:
    """``$XDG_DATA_HOME/icarus/history`` (default ``~/.local/share/icarus/history``): never the repo."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local", "share")
    return Path(base) / "icarus" / "history"


def _factories(program: str, scenario: str, seed: int | None, world: str | None = None,
               state: list | None = None, env_spec: str | None = None, problems: list | None = None,
               solve: bool | None = None, overrides: dict | None = None, learn: bool = False,
               with_files: tuple[str, ...] = ()) -> Factories:
    from .programs import check_program

    def load():
        if env_spec is not None:
            from ..userenv import load_env, vocabulary_of
            return check_program(program, vocabulary_of(load_env(env_spec), env_spec), with_files)
        return check_program(program, with_files=with_files)

    def environment():
        if env_spec is not None:
            from ..userenv import load_env
            return load_env(env_spec)
        if world is not None:
            from ..worlds import open_world
            return open_world(world, state=state, seed=seed)
        if scenario.lower() == "none":
            return EmptyEnvironment()
        from ..drive import open_world
        return open_world(scenario, seed, overrides)

    def agent(prog, env):
        from .. import Agent
        from .solving import agent_options
        classic = world is not None or env_spec is not None
        options = agent_options(prog, env, list(problems or []), True if learn else solve, classic, seed)
        return Agent(prog, env, **options, learn=learn)

    return Factories(load, environment, agent)


@cli.command()
@click.argument("program", type=click.Path(dir_okay=False))
@with_option
@click.option("--scenario", default=None,
              help="City scenario name or .toml file (default: `default`); `none` for an environment "
                   "without percepts.")
@click.option("--world", default=None, metavar="NAME[:ARGS]",
              help="Instead of the city, a classic world, e.g. tower-of-hanoi:disks=4, gripper:balls=4,seed=2, "
                   "subtraction:805-237 (`icarus worlds` lists them; docs/worlds.md).")
@click.option("--state", "state_path", default=None, metavar="FILE", type=click.Path(dir_okay=False),
              help="Start the --world from this JSON list of percepts, e.g. [[\"block\", \"a\", \"xpos\", 0, ...], ...].")
@click.option("--env", "env_spec", default=None, metavar="MODULE:FACTORY[:ARGS]",
              help="Instead of the city, your own environment: factory(**ARGS) from module (docs/api.md).")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Random seed (default: the scenario's, as for `icarus run`; also a generated world's, "
                   "unless its ARGS give one, and the problem solver's).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE",
              help="Override a scenario key, e.g. --set pedestrians.jaywalk=0.1 (repeatable), as for `icarus run`.")
@click.option("--problem", "problem_texts", multiple=True, metavar="LITERALS",
              help="A problem for the solver, e.g. '((on a b) (on b c))' (repeatable; as for `icarus run`).")
@click.option("--solve/--no-solve", default=None,
              help="Means-ends problem solving on problems and impasses (default as for `icarus run`: on when "
                   "there is a problem -- the program's, a --problem, or a --world's goals -- off otherwise).")
@click.option("--learn", is_flag=True,
              help="Learn skill clauses from what the solver solves and use them at once (:learned lists them; "
                   "docs/learning.md). Turns solving on.")
def repl(program: str, with_files: tuple[str, ...], scenario: str | None, world: str | None, state_path: str | None, env_spec: str | None,
         seed: int | None, settings: tuple[str, ...], problem_texts: tuple[str, ...], solve: bool | None,
         learn: bool) -> None:
    """Explore a program interactively: query beliefs, step cycles, ask why (and why not)."""
    from .programs import not_found_hint, program_path
    from .solving import read_problems
    for name in (program, *with_files):
        if not Path(program_path(name)).is_file():
            click.echo(f"icarus repl: cannot read {name}: no such file{not_found_hint(name)}", err=True)
            sys.exit(2)
    problems = read_problems(problem_texts, "repl")   # a malformed problem is a usage error (exit 2)
    if learn and solve is False:
        click.echo("icarus repl: --learn learns from what the solver solves; it excludes --no-solve", err=True)
        sys.exit(2)
    state = None
    if env_spec is not None:
        from .programs import user_world_or_exit
        if world is not None or state_path is not None or scenario is not None:
            click.echo("icarus repl: --env replaces the city and the worlds: it excludes --world, --state and --scenario",
                       err=True)
            sys.exit(2)
        user_world_or_exit("repl", env_spec, seed)  # a bad spec is reported before the session opens
        from ..userenv import seeded_spec
        env_spec = seeded_spec(env_spec, seed)      # the environment of `icarus run ... --seed N`
        scenario = "none"
    elif world is not None or state_path is not None:
        from .worlds import open_or_exit
        if scenario is not None:
            click.echo("icarus repl: --world and --scenario exclude each other (a world replaces the city)", err=True)
            sys.exit(2)
        _, state = open_or_exit("repl", world, state_path, seed)   # bad input is reported before the session opens
    scenario = scenario or "default"
    overrides = None
    if settings and (world is not None or env_spec is not None or scenario.lower() == "none"):
        click.echo("icarus repl: --set overrides the city's scenario keys; a --world takes its ARGS instead", err=True)
        sys.exit(2)
    if world is None and scenario.lower() != "none":
        import sim
        try:
            overrides = dict(sim.config.parse_assignment(s) for s in settings)
            if "seed" in overrides and seed is not None:
                raise sim.ScenarioError("give the seed with --seed or --set seed=..., not both")
            checked = {**overrides, **({} if seed is None else {"seed": seed})}
            # a bad scenario or --set is reported before the session opens
            sim.load_config(scenario, **{k.replace(".", "__"): v for k, v in checked.items()})
        except sim.ScenarioError as error:
            click.echo(f"icarus repl: scenario error: {error}", err=True)
            sys.exit(1)
    session = Session(_factories(program, scenario, seed, world, state, env_spec, problems, solve, overrides, learn,
                                 with_files))
    interactive = sys.stdin is not None and sys.stdin.isatty() and sys.stdout.isatty()
    if interactive:
        _interactive(session)
    else:
        _piped(session)


def _answer(session: Session, text: str) -> str:
    """``session.handle(text)`` with Ctrl-C turned into a request to stop after the current cycle
    (a second Ctrl-C interrupts at once), so a long :run never leaves a half-done cycle."""
    def on_interrupt(signum, frame):
        if session.stop_requested:
            raise KeyboardInterrupt
        session.request_stop()

    try:
        previous = signal.signal(signal.SIGINT, on_interrupt)
    except ValueError:                      # not the main thread (e.g. under a test runner)
        return session.handle(text)
    try:
        return session.handle(text)
    finally:
        signal.signal(signal.SIGINT, previous)


def _show(text: str) -> None:
    if text:
        click.echo(text)


def _piped(session: Session) -> None:
    """Read stdin line by line; a query may span lines while its parentheses are open."""
    _show(session.greeting)
    if sys.stdin is None:                   # standard input closed (`<&-`): nothing to read
        return
    pending: list[str] = []
    balance = Balance()
    for line in sys.stdin:
        pending.append(line)
        if balance.feed(line).needs_more:
            continue
        _show(_answer(session, "".join(pending)))
        pending, balance = [], Balance()
        if session.done:
            return
    text = "".join(pending).strip()
    if text:
        _show(f"error: input ended inside an unclosed `(`: {text.splitlines()[0][:60]}")


def prompt_session(session: Session, history_file: Path | None = None, input=None, output=None):
    """The prompt_toolkit session of the terminal front end: line editing, history kept in
    ``history_file`` (default :func:`history_path`; in memory when it cannot be written),
    completion of the session's words (commands, concept names), and Enter that continues the
    input while parentheses are open. ``input``/``output`` are for tests (a pipe input and a
    dummy output); by default the terminal."""
    import re

    from prompt_toolkit import PromptSession
    from prompt_toolkit.completion import WordCompleter
    from prompt_toolkit.history import FileHistory, InMemoryHistory
    from prompt_toolkit.key_binding import KeyBindings

    path = history_file or history_path()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        history = FileHistory(str(path))
    except OSError:
        history = InMemoryHistory()
    keys = KeyBindings()

    @keys.add("enter")
    def _enter(event) -> None:
        buffer = event.current_buffer
        if needs_more(buffer.text):
            buffer.insert_text("\n")
        else:
            buffer.validate_and_handle()

    completer = WordCompleter(lambda: session.names(), sentence=False, pattern=re.compile(r"[:\w*?-]+"))
    return PromptSession(history=history, completer=completer, key_bindings=keys, multiline=True,
                         prompt_continuation=lambda width, line, wrap: "." * (width - 1) + " ",
                         input=input, output=output)


def _interactive(session: Session, prompt=None) -> None:
    """Prompt, answer, repeat until :quit or Ctrl-D; Ctrl-C at the prompt clears the line."""
    prompt = prompt or prompt_session(session)
    _show(session.greeting)
    while not session.done:
        try:
            text = prompt.prompt(session.prompt)
        except KeyboardInterrupt:
            continue
        except EOFError:
            break
        _show(_answer(session, text))
