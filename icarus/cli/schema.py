"""``icarus schema trace|scenario``: print a JSON Schema generated from the code.

``trace`` is the schema of one line of ``icarus run --trace-json`` (:mod:`icarus.runtime.schema`);
``scenario`` is that of a scenario file (:mod:`sim.schema`), for editors that validate TOML or
JSON against a schema. Written to stdout (``-o FILE`` to write a file). Exit 0, 2 for usage.
"""

from __future__ import annotations

import json
import sys

import click

from . import cli


@cli.command()
@click.argument("which", type=click.Choice(["trace", "scenario"]))
@click.option("-o", "--output", type=click.Path(dir_okay=False), default=None, help="Write the schema to this file.")
def schema(which: str, output: str | None) -> None:
    """Print the JSON Schema of a trace line or of a scenario file (generated from the code)."""
    if which == "trace":
        from ..runtime.schema import trace_schema
        document = trace_schema()
    else:
        from sim.schema import scenario_schema
        document = scenario_schema()
    text = json.dumps(document, indent=2) + "\n"
    if output is None:
        click.echo(text, nl=False)
        return
    try:
        with open(output, "w", encoding="utf-8") as handle:
            handle.write(text)
    except OSError as error:
        click.echo(f"icarus schema: cannot write {output}: {error.strerror or error}", err=True)
        sys.exit(2)
    click.echo(f"wrote {output}")
