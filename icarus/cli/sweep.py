"""``icarus sweep PROGRAM``: many runs over a grid of settings and seeds, as data (docs/experiments.md).

Output: a progress line on stderr (runs done, failures, time left), then the summary table
(each metric by the swept settings: n, mean, 95% interval, min, max) on stdout; the rows go to
``OUT/runs.parquet`` (and ``rows.jsonl``, the journal `--resume` completes; ``runs.csv`` with
``--csv``; ``plot-<key>.png`` with ``--plot``; ``summary.md`` always).

Exit codes: 0 every run done (some may have failed: their rows hold the error); 1 the program, a
setting or the scenario has errors, or the engine is unavailable; 2 usage or I/O problems (such
as an output directory that already holds a sweep, without ``--resume``).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import click

from . import cli
from .programs import load_or_exit, program_path, with_option


@cli.command()
@click.argument("program")
@with_option
@click.option("--scenario", default="default", show_default=True, metavar="NAME|FILE",
              help="A shipped scenario (default, cruiser, ambulance) or a scenario .toml/.json file.")
@click.option("--world", "world_spec", default=None, metavar="NAME[:ARGS]",
              help="Instead of the city, a classic world (`icarus worlds`); --set then sweeps its ARGS "
                   "(e.g. --world tower-of-hanoi --set disks=3,4,5) and each seed is the world's seed.")
@click.option("--env", "env_spec", default=None, metavar="MODULE:FACTORY[:ARGS]",
              help="Instead of the city, your own environment (docs/api.md); --set then sweeps factory "
                   "arguments, and each seed is its `seed` argument when it takes one.")
@click.option("--problem", "problem_texts", multiple=True, metavar="LITERALS",
              help="With --world or --env: a problem for the solver in every run, e.g. '((on a b) (on b c))' "
                   "(repeatable; as for `icarus run`).")
@click.option("--solve/--no-solve", default=None,
              help="With --world or --env: problem solving on or off (default as for `icarus run`: on there).")
@click.option("--seeds", "seeds_text", default="0:10", show_default=True, metavar="A:B|LIST",
              help="Seeds to run: A:B (A..B-1), N, or a comma-separated list of them.")
@click.option("--set", "settings_text", multiple=True, metavar="KEY=V1,V2,...",
              help="A scenario key and the values to sweep (repeatable; the grid is their product).")
@click.option("--cycles", type=click.IntRange(min=1, max=10**9), default=1000, show_default=True,
              help="Cycles per run.")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False), help="Directory for the results.")
@click.option("--engine", type=click.Choice(["local", "ray"]), default="local", show_default=True,
              help="local: a process pool on this machine; ray: a Ray cluster (pip install -e '.[ray]').")
@click.option("--jobs", type=click.IntRange(min=1, max=4096), default=None,
              help="Worker processes (local) or CPUs of a local Ray instance (default: the cores here).")
@click.option("--address", default=None, help="Join the Ray cluster at this address (with --engine ray).")
@click.option("--resume", is_flag=True, help="Complete the sweep in OUT: skip the runs whose rows are there.")
@click.option("--csv", "write_csv", is_flag=True, help="Also write OUT/runs.csv.")
@click.option("--plot", "draw", is_flag=True, help="Also draw each metric against each swept key (PNG).")
def sweep(program: str, with_files: tuple[str, ...], scenario: str, world_spec: str | None, env_spec: str | None, problem_texts: tuple[str, ...], solve: bool | None,
          seeds_text: str, settings_text: tuple[str, ...], cycles: int, out_dir: str,
          engine: str, jobs: int | None, address: str | None, resume: bool, write_csv: bool, draw: bool) -> None:
    """Run PROGRAM over a grid of scenario settings and seeds; rows to OUT/runs.parquet."""
    import sim

    from .. import experiments as ex

    if address and engine != "ray":
        click.echo("icarus sweep: --address is for --engine ray", err=True)
        sys.exit(2)
    if env_spec is not None and (world_spec is not None or scenario != "default"):
        click.echo("icarus sweep: --env replaces the city and the worlds: it excludes --world and --scenario", err=True)
        sys.exit(2)
    if world_spec is not None and scenario != "default":
        click.echo("icarus sweep: --world and --scenario exclude each other (a world replaces the city)", err=True)
        sys.exit(2)
    from ..userenv import EnvSpecError
    from ..worlds import WorldError

    if env_spec is not None:
        from .programs import user_world_or_exit
        _, vocabulary = user_world_or_exit("sweep", env_spec)
        load_or_exit("sweep", program, vocabulary, with_files)
    else:
        load_or_exit("sweep", program, with_files=with_files)   # diagnostics once, before any worker starts
    if (problem_texts or solve is not None) and world_spec is None and env_spec is None:
        click.echo("icarus sweep: --problem and --solve/--no-solve are for sweeps in a classic --world or an --env",
                   err=True)
        sys.exit(2)
    from .solving import read_problems
    read_problems(problem_texts, "sweep")     # a malformed problem is a usage error (exit 2), as for `icarus run`
    absolute = lambda name: str(Path(program_path(name)).resolve())   # workers may run elsewhere
    try:
        grid = ex.Grid(absolute(program), scenario, [ex.parse_setting(s) for s in settings_text],
                       ex.parse_seeds(seeds_text), cycles, world_spec, env_spec,
                       tuple(absolute(f) for f in with_files), problem_texts, solve)
        total = len(grid.runs())
    except (ex.GridError, sim.ScenarioError) as error:
        click.echo(f"icarus sweep: {error}", err=True)
        sys.exit(1)
    except WorldError as error:
        click.echo(f"icarus sweep: --world: {error}", err=True)
        sys.exit(2)
    except EnvSpecError as error:
        click.echo(f"icarus sweep: {error}", err=True)
        sys.exit(2)
    progress = _Progress(total, sys.stderr.isatty())
    try:
        outcome = ex.sweep(grid, out_dir, engine=engine, jobs=jobs, address=address, resume=resume,
                           csv=write_csv, plot=draw, on_row=progress.update)
    except ex.ResultsExist as error:
        click.echo(f"icarus sweep: {error}", err=True)
        sys.exit(2)
    except ex.EngineUnavailable as error:
        click.echo(f"icarus sweep: {error}", err=True)
        sys.exit(1)
    except OSError as error:
        click.echo(f"icarus sweep: cannot write to {out_dir}: {error.strerror or error}", err=True)
        sys.exit(2)
    progress.finish()
    keys = [k for k, _ in grid.settings]
    click.echo(ex.markdown(outcome.summary, keys), nl=False)
    skipped = f", {outcome.skipped} already in {out_dir}" if outcome.skipped else ""
    click.echo(f"{outcome.ran} runs done ({outcome.failed} failed){skipped}; rows in "
               f"{out_dir}/runs.parquet")
    for row in outcome.rows:
        if row["error"] is not None:
            click.echo(f"  run {row['index']} (seed {row['seed']}) failed: {row['error']}", err=True)


class _Progress:
    """``done/total runs, N failed, ~time left`` on stderr: redrawn in place on a terminal, else every 10%."""

    def __init__(self, total: int, tty: bool) -> None:
        self.total, self.tty = total, tty
        self.failed = 0
        self.t0 = time.monotonic()
        self._last_decile = -1

    def update(self, row: dict, done: int, todo: int) -> None:
        self.failed += row["error"] is not None
        elapsed = time.monotonic() - self.t0
        left = elapsed / done * (todo - done) if done else 0.0
        line = f"{done}/{todo} runs, {self.failed} failed, ~{_duration(left)} left"
        if self.tty:
            click.echo("\r" + line.ljust(60), nl=False, err=True)
        elif done * 10 // max(todo, 1) > self._last_decile:
            self._last_decile = done * 10 // max(todo, 1)
            click.echo(line, err=True)

    def finish(self) -> None:
        if self.tty:
            click.echo("", err=True)


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"
