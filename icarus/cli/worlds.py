"""``--world NAME[:ARGS]`` and ``--state FILE`` for ``icarus run`` and ``icarus repl``, and ``icarus worlds``.

Contract: :func:`open_or_exit` builds the world a command asked for (:func:`icarus.worlds.open_world`)
or prints why not and exits: 2 for a spec that cannot be used (unknown world, argument or value;
``--state`` without ``--world``), 1 for a state file that cannot be read or does not suit the
world (the message names the entry and what is wrong). ``icarus worlds`` lists the worlds with
their arguments.
"""

from __future__ import annotations

import sys

import click

from . import cli


def open_or_exit(command: str, spec: str | None, state_path: str | None, seed: int | None):
    """``(world, state)``: a fresh world for ``spec`` (from ``state_path`` when given), and the state read."""
    from ..worlds import WorldError, load_state, open_world

    if spec is None:
        click.echo(f"icarus {command}: --state needs --world NAME: which world the percepts are of", err=True)
        sys.exit(2)
    state = None
    if state_path is not None:
        try:
            state = load_state(state_path)
        except WorldError as error:
            click.echo(f"icarus {command}: --state: {error}", err=True)
            sys.exit(1)
    try:
        return open_world(spec, state=state, seed=seed), state
    except WorldError as error:
        click.echo(f"icarus {command}: {'--state ' + state_path if state is not None else '--world'}: {error}", err=True)
        sys.exit(1 if state is not None else 2)


@cli.command()
def worlds() -> None:
    """List the classic worlds for --world NAME[:ARGS], with their arguments."""
    from ..worlds import listing

    click.echo(listing())


# ---------------------------------------------------------------------------- icarus run in a classic world


def trace_header(world) -> dict:
    """The trace header's fields for a run in a classic world: its name, arguments, start and goals."""
    from ..worlds import format_literal

    return {"world": world.NAME, "args": dict(world.args), "state": world.state(),
            "goals": [format_literal(g) for g in world.goals]}


def start_lines(program: str, world, cycles: int) -> list[str]:
    args = ",".join(f"{k}={v}" for k, v in world.given.items())
    lines = [f"icarus run {program}: world {world.NAME}{' (' + args + ')' if args else ''}, up to {cycles} cycles"]
    if world.goals:
        lines.append(f"  its problem: {world.problem_text()}")
    return lines


def summary_lines(figures: dict) -> list[str]:
    lines = ["summary:",
             f"  cycles             {figures['cycles']}",
             f"  actions            {figures['actions']} done, {figures['refused']} refused"]
    if "goals-hold" in figures:
        lines.append(f"  world's goals      {'hold' if figures['goals-hold'] else 'do not hold'}")
    lines.append(f"  cycles per second  {figures['cycles-per-second']:.0f}  (agent {figures['agent-seconds']:.2f} s, "
                 f"world {figures['sim-seconds']:.2f} s)")
    return lines
