"""The ``icarus`` command line. Only this package prints and exits.

Exit codes everywhere: 0 success (warnings allowed), 1 problems found in the user's input,
2 usage, I/O or internal error, 130 interrupted (Ctrl-C). A closed output pipe (``| head``) ends a
command quietly with click's code 1.
"""

from __future__ import annotations

import sys

import click

from .. import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="icarus")
@click.option("--debug", is_flag=True, help="Show full tracebacks for internal errors.")
@click.option("--color", type=click.Choice(("auto", "always", "never")), default=None,
              help="Colour diagnostics and the run's account: auto (on a terminal, unless NO_COLOR is set), "
                   "always, never.")
@click.pass_context
def cli(ctx: click.Context, debug: bool, color: str | None) -> None:
    """ICARUS: run, check and inspect agent programs."""
    from .style import set_mode
    set_mode(color)
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug


def main(argv: list[str] | None = None) -> None:
    """Console entry point: run the group, turning unexpected exceptions into exit code 2."""
    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    try:
        cli.main(args=args, prog_name="icarus", standalone_mode=False)
    except click.exceptions.Abort:     # click's form of Ctrl-C (KeyboardInterrupt) and of EOF at a prompt
        click.echo("interrupted", err=True)
        sys.exit(130)
    except click.exceptions.Exit as done:
        sys.exit(done.exit_code)
    except click.ClickException as error:
        error.show()
        sys.exit(2)
    except SystemExit:
        raise
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(130)
    except Exception:  # an internal error: never a traceback unless asked for
        if debug:
            raise
        click.echo("icarus: internal error (this is a bug in icarus, not in your program); "
                   "rerun with --debug for the traceback", err=True)
        sys.exit(2)


from . import commands  # noqa: E402,F401  (registers the subcommands)
