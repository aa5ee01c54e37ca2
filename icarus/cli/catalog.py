"""``icarus programs [NAME]``: the programs shipped with icarus, runnable by name from anywhere.

Without NAME: one line per shipped program -- its name (what ``icarus run``, ``check`` and
``repl`` accept in place of a path), then the first line of its opening comment -- and where they
are. With NAME: the program's path alone (``cp "$(icarus programs driving)" mine.icr`` starts a
program of your own). Exit 0, or 2 for an unknown NAME.
"""

from __future__ import annotations

import sys

import click

from . import cli
from ..shipped import programs_dir, shipped_programs


@cli.command()
@click.argument("name", required=False)
def programs(name: str | None) -> None:
    """List the shipped programs (or print the path of one), e.g. `icarus run driving`."""
    shipped = shipped_programs()
    if name is not None:
        wanted = name[:-4] if name.endswith(".icr") else name
        found = next((p.path for p in shipped if p.name == wanted), None)
        if found is None:
            from ..lang.diagnostics import did_you_mean
            hint = did_you_mean(name, [p.name for p in shipped], "a program")
            click.echo(f"icarus programs: no shipped program `{name}`" + (f" ({hint})" if hint else ""), err=True)
            sys.exit(2)
        click.echo(str(found))
        return
    width = max((len(p.name) for p in shipped), default=0)
    for program in shipped:
        click.echo(f"{program.name:<{width}}  {program.summary}".rstrip())
    click.echo(f"({len(shipped)} programs in {programs_dir()}; run one with `icarus run NAME`)")
