"""``icarus view``, ``icarus plot`` and ``icarus render``: looking at runs without running them.

- ``view TRACE -o replay.html``: the self-contained replay page.
- ``plot TRACE -o goals.png|.svg|.pdf [--belief LITERAL]... [--solver/--no-solver]``: goal
  priorities over cycles (and beliefs' degrees, and the problem solver's stack depth, nodes and
  failures), in the format the output's suffix names. ``plot --curve METRIC [RESULTS...]
  [--series LABEL=FILE,...]... -o curve.png``: a learning curve, METRIC per problem over a
  sequence of runs (``icarus run --format json`` results or a sweep's rows), one line per series.
- ``render --scenario NAME --seed N --tick T -o frame.png``: the city at a moment (the agent's car
  coasting, no program), or ``render --trace TRACE --cycle C`` for a recorded moment.

None of them overwrites an existing file unless ``--force``. A trace that is not a city run (its
header has no map) still gives a replay page, of goals and actions only, and ``view`` says so;
``render`` has nothing to draw and fails. Exit codes: 0 written, 1 the trace or scenario is
invalid (or, for render, not a city run; for plot, a ``--belief`` that matches nothing, ``--solver``
on a run without solver steps, or nothing at all to plot), 2 usage or
I/O problems.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from . import cli
from ..inspect.tracefile import Trace, TraceError, read_trace


def _fail(message: str, code: int) -> None:
    click.echo(f"icarus: {message}", err=True)
    sys.exit(code)


def _output(path: str, force: bool) -> Path:
    out = Path(path)
    if out.exists() and not force:
        _fail(f"{out} exists; pass --force to overwrite it", 2)
    if not out.parent.exists():
        _fail(f"cannot write {out}: directory {out.parent} does not exist", 2)
    return out


def _image_output(path: str, force: bool) -> Path:
    """``_output`` for an image: its suffix must name a format we write (.png, .svg, .pdf)."""
    from ..inspect.plot import FORMATS, figure_format
    if figure_format(path) is None:
        _fail(f"cannot tell the image format of {path}: name it {', '.join('*' + s for s in FORMATS)}", 2)
    return _output(path, force)


def _trace(path: str) -> Trace:
    try:
        return read_trace(path)
    except TraceError as error:
        _fail(str(error), 2 if not Path(path).is_file() else 1)
        raise  # unreachable


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise click.BadParameter("expected WIDTHxHEIGHT in pixels, e.g. 1000x500") from None
    if not (100 <= width <= 8000 and 100 <= height <= 8000):
        raise click.BadParameter("width and height must be between 100 and 8000 pixels")
    return width, height


def _write_figure(fig, out: Path) -> None:
    from ..inspect.plot import save_figure
    try:
        save_figure(fig, out)
    except OSError as error:
        _fail(f"cannot write {out}: {error.strerror or error}", 2)


@cli.command()
@click.argument("trace", type=click.Path(dir_okay=False))
@click.option("-o", "--output", required=True, help="The HTML file to write.")
@click.option("--force", is_flag=True, help="Overwrite the output file if it exists.")
def view(trace: str, output: str, force: bool) -> None:
    """Write a self-contained HTML page that replays a recorded run (--trace-json)."""
    from ..inspect.replay import replay_html
    out = _output(output, force)
    recorded = _trace(trace)
    if not recorded.is_city:
        click.echo(f"icarus view: note: {trace} is not a run in the city (its header has no map); the page "
                   "shows its goals, actions, problem solver, world state and beliefs, with no map", err=True)
    page = replay_html(recorded)
    try:
        out.write_text(page, encoding="utf-8")
    except OSError as error:
        _fail(f"cannot write {out}: {error.strerror or error}", 2)
    click.echo(f"wrote {out} ({len(page.encode('utf-8')) // 1024} KiB)")


@cli.command()
@click.argument("sources", nargs=-1, metavar="TRACE | [--curve METRIC] [RESULTS...]")
@click.option("-o", "--output", required=True,
              help="The image to write: .png, .svg or .pdf (the suffix chooses the format).")
@click.option("--curve", "curve", metavar="METRIC", default=None,
              help="Instead of a trace: a learning curve of METRIC (nodes, cycles, failures, ...) per problem, from "
                   "`icarus run --format json` results or a sweep's rows (RESULTS and --series).")
@click.option("--series", "series_specs", metavar="LABEL=FILE[,FILE...]", multiple=True,
              help="With --curve: one line, LABEL, from these results in order (repeatable: one line each).")
@click.option("--order", "order", metavar="KEY", default=None,
              help="With --curve: order a sweep's rows by this column (default: the run index).")
@click.option("--by", "by", metavar="KEY", default=None,
              help="With --curve: one line per value of this column of a sweep's rows.")
@click.option("--belief", "beliefs", metavar="LITERAL", multiple=True,
              help="Also plot this belief's degree, e.g. '(emergency me)' (repeatable: one line each).")
@click.option("--solver/--no-solver", "show_solver", default=None,
              help="A panel of the problem solver's stack depth, nodes and failures per cycle (default: when the "
                   "trace has solver steps).")
@click.option("--size", default="1000x500", show_default=True, help="Image size WIDTHxHEIGHT in pixels.")
@click.option("--title", default="", help="Figure title.")
@click.option("--force", is_flag=True, help="Overwrite the output file if it exists.")
def plot(sources: tuple[str, ...], output: str, curve: str | None, series_specs: tuple[str, ...], order: str | None,
         by: str | None, beliefs: tuple[str, ...], show_solver: bool | None, size: str, title: str,
         force: bool) -> None:
    """Plot goal priorities over cycles (one line per goal instance), the problem solver, beliefs;
    or, with --curve, a learning curve over a sequence of runs."""
    from ..inspect.goalseries import belief_series, goal_series, has_beliefs, solver_series
    from ..inspect.plot import goal_figure
    if curve is None and (series_specs or order or by):
        raise click.UsageError("--series, --order and --by belong to --curve")
    if curve is not None:
        if beliefs or show_solver is not None:
            raise click.UsageError("--belief and --solver plot a trace; --curve plots results")
        _curve(curve, sources, series_specs, order, by, output, _size(size) if size != "1000x500" else (900, 500),
               title, force)
        return
    if len(sources) != 1:
        raise click.UsageError("give one TRACE (or --curve METRIC with results files)")
    trace = sources[0]
    pixels = _size(size)
    out = _image_output(output, force)
    recorded = _trace(trace)
    solver = solver_series(recorded.cycles) if show_solver is not False else None
    if show_solver and solver is None:
        _fail(f"{trace} has no problem solver steps (the solver never worked in this run): nothing for --solver", 1)
    extra = []
    if beliefs and not has_beliefs(recorded.cycles):
        _fail(f"{trace} has no beliefs recorded; rerun `icarus run` with --trace-beliefs to plot --belief", 1)
    for belief in beliefs:
        degrees = belief_series(recorded.cycles, belief)
        if all(d is None for d in degrees):
            _fail(f"--belief {belief}: no cycle of {trace} holds this belief (beliefs are matched by their "
                  "text, e.g. '(emergency me)'; `icarus repl` lists what a program believes)", 1)
        extra.append((belief, degrees))
    header = recorded.header
    series = goal_series(recorded.cycles)
    if not series.priorities and solver is None and not extra:
        solver_said = "--no-solver leaves the solver out" if show_solver is False else "the problem solver never worked"
        _fail(f"{trace} has nothing to plot: no goal was nominated and {solver_said} (--belief LITERAL plots a "
              "belief's degree, from a run with --trace-beliefs)", 1)
    if "world" in header and "scenario" not in header:
        title = title or f"{header.get('program', '')}  world {header.get('world', '')}"
    title = title or f"{header.get('program', '')}  scenario {header.get('scenario', '')}  seed {header.get('seed', '')}"
    fig = goal_figure(series, title=title, size=pixels, beliefs=extra, solver=solver, goals=bool(series.priorities))
    _write_figure(fig, out)
    click.echo(f"wrote {out}")


def _curve(metric: str, sources: tuple[str, ...], specs: tuple[str, ...], order: str | None, by: str | None,
           output: str, pixels: tuple[int, int], title: str, force: bool) -> None:
    """``icarus plot --curve METRIC``: one line per series (docs/experiments.md, "Learning curves")."""
    from ..experiments.curves import CurveError, read_points
    from ..experiments.plots import learning_curve
    named: list[tuple[str | None, list[str]]] = []
    for spec in specs:
        label, sep, files = spec.partition("=")
        if not sep or not label.strip() or not files.strip():
            raise click.BadParameter(f"expected LABEL=FILE[,FILE...], got {spec!r}", param_hint="--series")
        named.append((label.strip(), [f for f in files.split(",") if f.strip()]))
    if sources:
        named.append((None if len(sources) > 1 or by else Path(sources[0]).stem, list(sources)))
    if not named:
        raise click.UsageError("--curve needs results: RESULTS files or --series LABEL=FILE[,FILE...]")
    out = _image_output(output, force)
    series: dict[str, list] = {}
    try:
        for label, files in named:
            for path in files:
                for part, values in read_points(path, metric, order, by).items():
                    name = " ".join(p for p in (label, part) if p) or metric
                    series.setdefault(name, []).extend(values)
    except CurveError as error:
        _fail(str(error), 2 if "no such file" in str(error) else 1)
    if all(v is None for values in series.values() for v in values):
        _fail(f"no run has a value of {metric} to plot", 1)
    try:
        learning_curve(series, metric, out, title=title, size=pixels)
    except OSError as error:
        _fail(f"cannot write {out}: {error.strerror or error}", 2)
    click.echo(f"wrote {out}")


@cli.command()
@click.option("--scenario", default="default", show_default=True, help="Scenario name or .toml file.")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Random seed (default: the scenario's, as for `icarus run`).")
@click.option("--tick", type=click.IntRange(min=0), default=0, show_default=True,
              help="Ticks to advance (the agent coasting) before drawing.")
@click.option("--trace", "trace_path", type=click.Path(dir_okay=False),
              help="Draw a recorded moment from this trace instead of simulating.")
@click.option("--cycle", type=int, help="With --trace: the cycle to draw (default: the first).")
@click.option("--around", type=click.FloatRange(min=5), help="Zoom: metres around the agent.")
@click.option("--size", default="900x900", show_default=True, help="Image size WIDTHxHEIGHT in pixels.")
@click.option("-o", "--output", required=True,
              help="The image to write: .png, .svg or .pdf (the suffix chooses the format).")
@click.option("--force", is_flag=True, help="Overwrite the output file if it exists.")
def render(scenario: str, seed: int | None, tick: int, trace_path: str | None, cycle: int | None,
           around: float | None, size: str, output: str, force: bool) -> None:
    """Draw the city at one moment as a PNG."""
    from ..inspect.render import frame_figure
    from ..inspect.scene import dynamic_scene, signal_positions, static_scene
    pixels = _size(size)
    out = _image_output(output, force)
    if trace_path:
        recorded = _trace(trace_path)
        if not recorded.is_city:
            _fail(f"{trace_path} is not a run in the city (its header has no map): there is nothing to draw", 1)
        if not recorded.cycles:
            _fail(f"{trace_path} records no cycles", 1)
        chosen = next((c for c in recorded.cycles if cycle is None or c["cycle"] == cycle), None)
        if chosen is None:
            first, last = recorded.cycles[0]["cycle"], recorded.cycles[-1]["cycle"]
            _fail(f"{trace_path} has no cycle {cycle} (it records {first} to {last})", 1)
        map_data, snapshot = recorded.map, chosen.get("world")
        label = f"{recorded.header.get('scenario', '')} seed {recorded.header.get('seed', '')} cycle {chosen['cycle']}"
    else:
        map_data, snapshot, seed = _simulate(scenario, seed, tick)
        label = f"{scenario} seed {seed} tick {tick}"
    dynamic = dynamic_scene(snapshot)
    zoom = None
    if around is not None and dynamic["agent"] is not None:
        zoom = (dynamic["agent"][0], dynamic["agent"][1], around)
    fig = frame_figure(static_scene(map_data), dynamic, signal_positions(map_data), size=pixels,
                       title=label, around=zoom)
    _write_figure(fig, out)
    click.echo(f"wrote {out}")


def _simulate(scenario: str, seed: int | None, ticks: int) -> tuple[dict, dict, int]:
    """Run the simulator alone for ``ticks`` ticks and return (map_data, snapshot, the seed used)."""
    import sim
    load = getattr(sim, "load_scenario", None)
    if load is None:
        _fail("the simulator cannot load scenarios yet (sim.load_scenario is missing)", 2)
    try:
        world = load(scenario, **({} if seed is None else {"seed": seed}))
    except ValueError as error:                 # ScenarioError names the bad key
        _fail(f"scenario {scenario}: {error}", 1)
    except OSError as error:
        _fail(f"cannot read scenario {scenario}: {error.strerror or error}", 2)
    for _ in range(ticks):
        world.advance()
    return world.map_data(), world.snapshot(), world.config["seed"]
