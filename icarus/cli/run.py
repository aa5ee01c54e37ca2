"""``icarus run PROGRAM``: run an agent in the city (or a classic world) and tell what happened, cycle by cycle.

Output: a readable account on stdout in the spirit of the paper's narratives -- goals as they are
nominated (``+``) and retracted (``-``) with their priorities, the actions executed and the goal
each served, notable world events -- then a summary (cycles, distance, collisions the agent caused
and all it was involved in, pedestrians hit, red lights run, cycles per second). ``--quiet`` prints only the summary (with a progress bar
on stderr when it is a terminal); ``-v`` prints every cycle's goals and actions.

``--world NAME[:ARGS]`` runs the agent in one of the classic worlds instead of the city
(:mod:`icarus.worlds`; ``--state FILE`` starts it from a JSON list of percepts): the account is
the same, the world's refused actions are its events, the run stops once the world's own goals
hold, and the summary gives cycles, actions, refusals and whether those goals hold.

``--trace-json FILE`` writes the JSON-lines trace (header, one line per cycle with the world
snapshot, summary); an existing file is never overwritten unless ``--force`` is given. The trace
holds no timings, so the same program, scenario and seed give byte-identical traces.

Exit codes: 0 done; 1 the program, the scenario or the ``--state`` file has errors (a clear
message, no traceback); 2 usage or I/O problems (such as an existing trace file without
``--force``, or a ``--world`` that cannot be read).
"""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import click

from . import cli
from ..runtime.heap import settled_heap
from ..runtime.trace import LineFile, TraceWriteError
from .programs import load_or_exit, with_option
from .style import color_option, colour_wanted, paint_account

DEFAULT_CYCLES = 1000
MAX_CYCLES = 10 ** 9  # about 3 years of simulated time; more is a typo (Ctrl-C stops any run cleanly)
TIMINGS = ("cycles-per-second", "agent-seconds", "sim-seconds")  # kept out of the trace: it must be reproducible


@cli.command()
@color_option
@click.argument("program", type=click.Path(dir_okay=False))
@with_option
@click.option("--scenario", default="default", show_default=True, metavar="NAME|FILE",
              help="A shipped scenario (default, cruiser, ambulance) or a scenario .toml file.")
@click.option("--world", "world_spec", default=None, metavar="NAME[:ARGS]",
              help="Instead of the city, a classic world, e.g. tower-of-hanoi:disks=4 or gripper:balls=4,seed=2 "
                   "(`icarus worlds` lists them; docs/worlds.md).")
@click.option("--env", "env_spec", default=None, metavar="MODULE:FACTORY[:ARGS]",
              help="Instead of the city, your own environment: factory(**ARGS) from module (docs/api.md), "
                   "e.g. mylab.robots:make_arm:joints=3.")
@click.option("--state", "state_path", default=None, metavar="FILE", type=click.Path(dir_okay=False),
              help="Start the --world from this JSON list of percepts.")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Random seed (default: the scenario's; also a generated world's unless its ARGS give one).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE",
              help="Override a scenario key, e.g. --set pedestrians.jaywalk=0.1 (repeatable).")
@click.option("--cycles", type=click.IntRange(min=1, max=MAX_CYCLES), default=DEFAULT_CYCLES, show_default=True,
              help="How many cycles (0.1 s ticks) to run.")
@click.option("--problem", "problem_texts", multiple=True, metavar="LITERALS",
              help="A problem for the solver, e.g. '((on a b) (on b c))' (repeatable; solved in order, after the "
                   "program's create-problems).")
@click.option("--solve/--no-solve", default=None,
              help="Means-ends problem solving on problems and impasses (default: on when there is a problem -- "
                   "the program's, a --problem, or a --world's goals -- off otherwise).")
@click.option("--learn", "learn_path", type=click.Path(dir_okay=False), default=None, metavar="FILE.icr",
              help="Learn skill clauses from what the solver solves, use them at once, and write them to FILE.icr "
                   "(commented .icr; docs/learning.md). Turns solving on.")
@click.option("--format", "output_format", type=click.Choice(["text", "json"]), default="text", show_default=True,
              help="json: no account; one JSON object at the end (solved, cycles, nodes, failures, actions, ...).")
@click.option("--trace-json", "trace_path", type=click.Path(dir_okay=False), default=None,
              help="Write the JSON-lines trace to this file (`-` for stdout, which silences the account).")
@click.option("--trace-beliefs", is_flag=True,
              help="Also record every cycle's beliefs with their degrees in the trace (for `icarus plot --belief`).")
@click.option("--force", is_flag=True, help="Overwrite an existing trace file or --learn file.")
@click.option("-q", "--quiet", is_flag=True, help="Only the summary (and a progress bar on a terminal).")
@click.option("-v", "--verbose", count=True,
              help="Every cycle's goals and actions (-vv: also the number of beliefs and each goal's skill path).")
def run(program: str, with_files: tuple[str, ...], scenario: str, world_spec: str | None, env_spec: str | None, state_path: str | None, seed: int | None, settings: tuple[str, ...],
        cycles: int, problem_texts: tuple[str, ...], solve: bool | None, learn_path: str | None, output_format: str,
        trace_path: str | None, trace_beliefs: bool, force: bool, quiet: bool, verbose: int) -> None:
    """Run PROGRAM in the city simulator (or a classic --world) and narrate the run."""
    import sim

    import icarus

    from .. import drive as driving
    from ..runtime.trace import TraceWriter

    if quiet and verbose:
        raise click.UsageError("-q/--quiet and -v/--verbose exclude each other")
    if env_spec is not None:
        from .programs import user_world_or_exit
        if world_spec is not None or state_path is not None or scenario != "default" or settings:
            click.echo("icarus run: --env replaces the city and the worlds: it excludes --world, --state, "
                       "--scenario and --set", err=True)
            sys.exit(2)
        world, vocabulary = user_world_or_exit("run", env_spec, seed)
        loaded = load_or_exit("run", program, vocabulary, with_files)
        classic = True
    else:
        loaded = load_or_exit("run", program, with_files=with_files)
        classic = world_spec is not None or state_path is not None
    if env_spec is not None:
        from .worlds import trace_header
    elif classic:
        from .worlds import open_or_exit, trace_header
        if scenario != "default":
            click.echo("icarus run: --world and --scenario exclude each other (a world replaces the city)", err=True)
            sys.exit(2)
        if settings:
            click.echo("icarus run: --set overrides the city's scenario keys; a --world takes its ARGS instead", err=True)
            sys.exit(2)
        world, _ = open_or_exit("run", world_spec, state_path, seed)
    else:
        try:
            world = driving.open_world(scenario, seed, dict(sim.config.parse_assignment(s) for s in settings))
        except sim.ScenarioError as error:
            click.echo(f"icarus run: scenario error: {error}", err=True)
            sys.exit(1)

    from . import learned as learning
    from . import solving
    if learn_path is not None:
        if solve is False:
            click.echo("icarus run: --learn learns from what the solver solves; it excludes --no-solve", err=True)
            sys.exit(2)
        learning.check_target(learn_path, force)
        solve = True
    options = solving.agent_options(loaded, world, solving.read_problems(problem_texts), solve, classic, seed)
    options["learn"] = learn_path is not None
    as_json = output_format == "json"
    if as_json and trace_path == "-":
        click.echo("icarus run: --format json and --trace-json - both want standard output", err=True)
        sys.exit(2)
    trace_file = _open_trace(trace_path, force)
    to_stdout = trace_path == "-" or as_json
    out = _Narrator(quiet=quiet or to_stdout, verbose=verbose, every_action=classic)
    session = driving.Drive(loaded, world, record_beliefs=trace_beliefs, agent_options=options)
    solver = session.agent.solver
    executed: list = []
    writer = TraceWriter(trace_file) if trace_file is not None else None
    ended = 0  # the exit code: 0 done, 130 interrupted, 2 the trace could not be written
    try:
        loaded_with = {"with": list(with_files)} if with_files else {}
        if writer is not None and classic:
            writer.header(program=str(program), **loaded_with, **trace_header(world))
        elif writer is not None:
            writer.header(program=str(program), **loaded_with, scenario=world.config["name"], seed=world.config["seed"],
                          config=world.config, map=world.map_data())
        out.start(program, world, cycles)
        with _progress(cycles, enabled=quiet and not to_stdout and sys.stderr.isatty()) as bar, \
                _Interrupts() as interrupts, settled_heap():
            for _ in range(cycles):
                if interrupts.requested:
                    raise KeyboardInterrupt
                outcome = session.cycle()
                if writer is not None:
                    writer.cycle(outcome.record)
                out.cycle(outcome, session)
                executed.extend(outcome.record.get("actions", []))
                bar.update(1)
                if solving.finished(session.agent, world, loaded, classic):
                    if classic and world.finished():
                        out.finished(world, outcome.cycle)
                    break  # the world's goals hold, or every problem is solved or given up
    except icarus.RuntimeProblem as problem:
        click.echo(f"icarus run: {problem}", err=True)
        _finish_trace(writer, trace_file, driving.summary(session))
        sys.exit(1)
    except BrokenPipeError:                 # the reader of the narration went away (`| head`)
        _finish_trace(writer, trace_file, driving.summary(session))
        raise                               # click exits quietly (code 1)
    except KeyboardInterrupt:
        click.echo(f"\nicarus run: interrupted after cycle {session.cycles}", err=True)
        ended = 130
    except TraceWriteError as error:
        _trace_failed(error, session.cycles)
        ended = 2
    figures = driving.summary(session)
    if ended != 2:
        try:
            _finish_trace(writer, trace_file, figures)
        except TraceWriteError as error:
            _trace_failed(error, session.cycles)
            ended = 2
    elif trace_file is not None:
        trace_file.close()
    learner = session.agent.learner
    if learner is not None:
        learning.write(learn_path, learner, str(program))
    if as_json:
        from ..runtime.trace import dumps
        outcome = solving.result(session.agent, executed, session.cycles, world if classic else None)
        if learner is not None:
            outcome["learned"] = learning.summary(learner)
        click.echo(dumps(outcome))
    else:
        out.summary(figures, stream_err=to_stdout)
        if solver is not None:
            for line in solving.summary_lines(solver):
                click.echo(line, err=to_stdout)
        if learner is not None:
            click.echo(learning.summary_line(learner, learn_path), err=to_stdout)
    if ended:
        sys.exit(ended)


class _Interrupts:
    """Ctrl-C during a run stops it after the cycle in progress (so the trace and the summary agree
    on where it stopped); a second Ctrl-C interrupts at once."""

    def __init__(self) -> None:
        self.requested = False
        self._previous = None

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __enter__(self) -> "_Interrupts":
        try:
            self._previous = signal.signal(signal.SIGINT, self._handle)
        except ValueError:                  # not the main thread (a test runner): Ctrl-C stays as it is
            self._previous = None
        return self

    def __exit__(self, *exc) -> bool:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        return False


def _finish_trace(writer, trace_file, figures: dict) -> None:
    """The trace's summary line, then close the file (whatever happens)."""
    if writer is None:
        return
    try:
        writer.summary(**{k: v for k, v in figures.items() if k not in TIMINGS})
    finally:
        trace_file.close()


def _trace_failed(error, cycles: int) -> None:
    """Say that the trace could not be written, and how far it and the run got."""
    if error.broken_pipe:                   # `--trace-json -` into a pipe that was closed: click exits quietly
        raise error
    name = "standard output" if error.name == "-" else error.name
    click.echo(f"icarus run: cannot write {name}: {error.strerror}", err=True)
    held = "nothing" if error.lines == 0 else "the header only" if error.lines == 1 else \
        f"the header and cycles 1 to {error.lines - 1}, each on a complete line"
    click.echo(f"icarus run: the run stopped after cycle {cycles}; the trace holds {held}", err=True)


# ---------------------------------------------------------------------------- trace file


def _open_trace(path: str | None, force: bool):
    if path is None:
        return None
    if path == "-":
        sys.stdout.flush()
        return LineFile(sys.stdout.fileno(), "-", owned=False)
    target = Path(path)
    if target.exists() and not force:
        click.echo(f"icarus run: {path} exists; use --force to overwrite it", err=True)
        sys.exit(2)
    try:
        return LineFile.create(path)
    except OSError as error:
        click.echo(f"icarus run: cannot write {path}: {error.strerror or error}", err=True)
        sys.exit(2)


class _NoBar:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def update(self, n: int) -> None:
        pass


def _progress(total: int, enabled: bool):
    if not enabled:
        return _NoBar()
    return click.progressbar(length=total, label="driving", file=sys.stderr)


# ---------------------------------------------------------------------------- narration


def _number(value) -> str:
    if isinstance(value, float):
        text = f"{value:.3g}" if abs(value) < 100 else f"{value:.0f}"
        return "0" if text == "-0" else text  # a tiny negative steer is no steer
    return str(value)


def _action_text(action) -> str:
    if isinstance(action, dict):
        name = action.get("action") or action.get("name", "?")
        args = action.get("args", [])
    else:
        name, args = action[0], action[1]
    return "(" + " ".join([str(name), *(_number(a) for a in args)]) + ")"


def _action_goal(action) -> str:
    return action.get("goal", "") if isinstance(action, dict) else ""


QUIET_EVENTS = {"light"}  # lights change everywhere all the time; -v shows them


class _Narrator:
    """Prints the account of a run."""

    def __init__(self, quiet: bool, verbose: int, every_action: bool = False) -> None:
        self.quiet = quiet
        self.verbose = verbose
        self.every_action = every_action  # a classic world's actions all matter; the city's repeat
        self._last_actions: list[str] = []
        self._last_stack: list = []  # the solver's problem stack, as last narrated

    def start(self, program: str, world, cycles: int) -> None:
        if self.quiet:
            return
        if not hasattr(world, "config"):
            from .worlds import start_lines
            for line in start_lines(program, world, cycles):
                click.echo(line)
            return
        c = world.config
        click.echo(f"icarus run {program}: scenario {c['name']} (seed {c['seed']}), {cycles} cycles of {c['sim']['tick']:g} s")
        if c.get("description"):
            click.echo(f"  {c['description']}")

    def cycle(self, outcome, session=None) -> None:
        if self.quiet:
            return
        record, changes = outcome.record, outcome.changes
        lines: list[str] = []
        for event in record.get("events", []):
            kind = event.get("kind", "") if isinstance(event, dict) else ""
            if kind in QUIET_EVENTS and not self.verbose:
                continue
            text = event.get("text", str(event)) if isinstance(event, dict) else str(event)
            lines.append(f"  ! {text}")
        for goal in changes.nominated:
            lines.append(f"  + nominated {goal['goal']} at priority {_number(goal['priority'])}")
        for name, before, after in changes.reprioritised:
            lines.append(f"  ~ {name}: priority {_number(before)} -> {_number(after)}")
        for name in changes.retracted:
            lines.append(f"  - retracted {name}")
        if record.get("solver"):
            from .solving import narrate
            more, self._last_stack = narrate(record["solver"], self._last_stack)
            lines.extend(more)
        if record.get("learning"):
            from .learned import narrate as learning_lines
            lines.extend(learning_lines(record["learning"]))
        actions = [f"{_action_text(a)} for {_action_goal(a)}" if _action_goal(a) else _action_text(a)
                   for a in record.get("actions", [])]
        names = actions if self.every_action else [a.split(" ")[0] for a in actions]
        if self.verbose:
            goals = ", ".join(f"{g['goal']} {_number(g['priority'])}{' (satisfied)' if g.get('satisfied') else ''}"
                              for g in record.get("goals", []))
            lines.append(f"  goals: {goals or 'none'}")
            lines.append(f"  actions: {'; '.join(actions) or 'none'}")
        elif names != self._last_actions and actions:
            lines.append(f"  does {'; '.join(actions)}")
        if self.verbose >= 2:
            if session is not None:
                lines.append(f"  beliefs: {len(session.agent.beliefs)}")
            for path in record.get("paths", []):
                files = path.get("files") or [None] * len(path.get("lines", []))
                steps = " > ".join(f"{skill} ({f'{file} ' if file else ''}line {line})"
                                   for skill, line, file in zip(path.get("skills", []), path.get("lines", []), files))
                lines.append(f"  path for {path.get('goal', '?')}: {steps or 'none'}")
        self._last_actions = names
        if lines:
            agent = record.get("world", {}).get("agent", {})
            speed = agent.get("speed")
            head = f"cycle {record['cycle']}" + (f"  (speed {speed:.1f} m/s)" if isinstance(speed, (int, float)) else "")
            colour = colour_wanted()
            click.echo(paint_account(head), color=colour)
            for line in lines:
                click.echo(paint_account(line), color=colour)

    def finished(self, world, cycle: int) -> None:
        if not self.quiet:
            click.echo(f"the world's goals hold after cycle {cycle}: {world.describe()}")

    def summary(self, figures: dict, stream_err: bool = False) -> None:
        if "distance" not in figures:
            from .worlds import summary_lines
            for line in summary_lines(figures):
                click.echo(line, err=stream_err)
            return
        lines = [
            "summary:",
            f"  cycles             {figures['cycles']}  ({figures['simulated-seconds']:.1f} s simulated)",
            f"  distance           {figures['distance']:.0f} m  (average speed {figures['average-speed']:.1f} m/s)",
            f"  collisions         {figures['collisions-caused']} caused by the agent, "
            f"{figures['collisions-involved']} involving it",
            f"  pedestrians hit    {figures['pedestrians-hit']}",
            f"  red lights run     {figures['red-lights-run']}",
            f"  stop signs rolled  {figures['stop-signs-run']}",
            *([f"  towed              {figures['tows']} time(s), back onto the road (agent.tow)"] if figures.get("tows") else []),
            f"  cycles per second  {figures['cycles-per-second']:.0f}  (agent {figures['agent-seconds']:.2f} s, "
            f"simulator {figures['sim-seconds']:.2f} s)",
        ]
        for line in lines:
            click.echo(line, err=stream_err)
