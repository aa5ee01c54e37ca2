"""Colour on a terminal: diagnostics and the run's account, with click's styling.

Contract: the mode is ``auto`` (colour when the stream is a terminal and ``NO_COLOR`` is unset or
empty), ``always`` or ``never``; ``icarus --color MODE`` (or ``--color`` after ``check`` or
``run``) sets it with :func:`set_mode`. :func:`colour_wanted` answers for a stream and is what
``click.echo(..., color=...)`` is given, so "always" keeps the escapes even in a pipe.
:func:`paint_diagnostics` colours text-form diagnostics after they are rendered (the renderer
stays plain: headers by severity, the gutter, carets, help and note lines) and
:func:`paint_account` one line of ``icarus run``'s account. Both return the text unchanged when
colour is not wanted, so the plain output is byte for byte what it was.
"""

from __future__ import annotations

import os
import re
import sys

import click

MODES = ("auto", "always", "never")
_mode = "auto"


def set_mode(mode: str | None) -> None:
    global _mode
    if mode is not None:
        _mode = mode


def colour_wanted(stream=None) -> bool:
    if _mode == "always":
        return True
    if _mode == "never" or os.environ.get("NO_COLOR"):
        return False
    stream = stream or sys.stdout
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def color_option(function):
    """``--color auto|always|never`` on a subcommand (the same as ``icarus --color``)."""
    return click.option("--color", "color", type=click.Choice(MODES), default=None, expose_value=False,
                        callback=lambda ctx, param, value: set_mode(value), is_eager=True,
                        help="Colour the output: auto (on a terminal, unless NO_COLOR is set), always, never.")(function)


HEADER = re.compile(r"^(?P<where>\S.*?: )(?P<severity>error|warning)(?P<code>\[[EW]\d{4}\]): (?P<message>.*)$")
GUTTER = re.compile(r"^(?P<gutter>\s*\d*\s*\|)(?P<rest>.*)$")
NOTE = re.compile(r"^(?P<gutter>\s*= )(?P<kind>help|note)(?P<rest>:.*)$")
SEVERITY = {"error": "red", "warning": "yellow"}


def paint_diagnostics(text: str, stream=None) -> str:
    if not colour_wanted(stream):
        return text
    out, severity = [], "error"
    for line in text.split("\n"):
        if m := HEADER.match(line):
            severity = m["severity"]
            colour = SEVERITY[severity]
            line = (click.style(m["where"], bold=True) + click.style(m["severity"] + m["code"], fg=colour, bold=True)
                    + click.style(": " + m["message"], bold=True))
        elif m := NOTE.match(line):
            line = click.style(m["gutter"], fg="blue", bold=True) + click.style(m["kind"], bold=True) + m["rest"]
        elif m := GUTTER.match(line):
            rest = m["rest"]
            if rest.strip() and set(rest.strip()) == {"^"}:
                rest = click.style(rest, fg=SEVERITY[severity], bold=True)
            line = click.style(m["gutter"], fg="blue", bold=True) + rest
        elif line.startswith(("found ", "no problems found")):
            line = click.style(line, bold=True)
        out.append(line)
    return "\n".join(out)


ACCOUNT = {"+": "green", "-": "red", "~": "yellow", "!": "magenta"}


def paint_account(line: str, stream=None) -> str:
    """One line of the run's account: ``cycle N`` bold, ``+``/``-``/``~``/``!`` lines in colour."""
    if not colour_wanted(stream):
        return line
    if line.startswith("cycle "):
        return click.style(line, bold=True)
    mark = line[2:3] if line.startswith("  ") else ""
    if mark in ACCOUNT and line[3:4] == " ":
        return "  " + click.style(line[2:], fg=ACCOUNT[mark])
    if line.startswith("summary:"):
        return click.style(line, bold=True)
    return line
