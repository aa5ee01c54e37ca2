"""What the CLI shows and keeps of learning (docs/learning.md): ``icarus run --learn FILE``.

Contract: :func:`check_target` exits 2 when FILE exists and ``--force`` was not given (before the
run, like the trace); :func:`narrate` gives the account lines for one cycle's learning events;
:func:`text` the learned file (a comment header, then a ``(create-skills ...)`` form with each
clause under a comment saying from which problem and cycle it came: ordinary ``.icr`` that
``icarus check FILE --with PROGRAM`` accepts and ``--with FILE`` loads); :func:`write` writes it;
:func:`summary` the ``learned`` object of ``--format json``; :func:`summary_line` the account's;
:func:`origins` reads a program file back (a learned one, or any) as its skill clauses, each with
its line and the origin its comment gives (None for a clause not learned), for ``icarus explain
FILE.icr[:LINE]``; :data:`ORIGIN` reads the parts of such a comment.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from ..lang.loader import LEARNED_ORIGIN as ORIGIN  # the comment text() writes above a clause, read back


def check_target(path: str | None, force: bool, command: str = "run") -> None:
    if path is not None and Path(path).exists() and not force:
        click.echo(f"icarus {command}: {path} exists; use --force to overwrite it", err=True)
        sys.exit(2)


def narrate(events: list[dict]) -> list[str]:
    lines = []
    for e in events:
        if e["event"] == "learned":
            lines.append(f"  * learned clause {e['index']} {e['head']} from {e['goal']} ({e['method']})")
        elif e["event"] in ("failed", "dropped"):
            lines.append(f"  * learned clause {e['index']} {e['event']} ({e['reason']})")
    return lines


def text(learner, program_path: str) -> str:
    from ..lang.printer import format_skills
    kept = [e for e in _own(learner) if not e.dropped]  # a learned file's clauses are in that file
    dropped = [e for e in _own(learner) if e.dropped]
    head = [f"; Skill clauses learned by `icarus run --learn` on {program_path} (docs/learning.md).",
            f"; Check or reuse them with the program: icarus check FILE --with {program_path};",
            f"; icarus run {program_path} --with FILE ..."]
    if dropped:
        head.append(f"; {len(dropped)} learned clause{'s' if len(dropped) != 1 else ''} failed and "
                    f"{'were' if len(dropped) != 1 else 'was'} dropped: not written here.")
    if not kept:
        return "\n".join(head + ["; Nothing was learned."]) + "\n"
    body = format_skills([e.clause for e in kept], [e.origin for e in kept])
    return "\n".join(head) + "\n\n" + body + ("" if body.endswith("\n") else "\n")


def write(path: str, learner, program_path: str) -> None:
    try:
        Path(path).write_text(text(learner, program_path))
    except OSError as error:
        click.echo(f"icarus run: cannot write {path}: {error.strerror or error}", err=True)
        sys.exit(2)


def _own(learner) -> list:
    """The learner's clauses but those a learned file gave (they are that file's)."""
    return [e for e in learner.learned if e.method != "file"]


def summary(learner) -> dict:
    own = _own(learner)
    return {"count": sum(1 for e in own if not e.dropped), "dropped": sum(1 for e in own if e.dropped),
            "clauses": [e.as_dict() for e in own]}


def summary_line(learner, path: str | None) -> str:
    own = _own(learner)
    dropped = sum(1 for e in own if e.dropped)
    kept = len(own) - dropped
    line = f"  learned {kept} clause{'s' if kept != 1 else ''}"
    if dropped:
        line += f" ({dropped} more dropped after failing)"
    return line + (f", written to {path}" if path else "")


def origins(path: str):
    """``(skills, diagnostics)``: the skill clauses of program file ``path`` (read and lowered, not
    checked: a learned file names its program's concepts) as ``(clause, line, end_line, origin)``,
    ``origin`` the text of the ``; learned at cycle ...`` comment right above the clause (None when
    there is none: a clause written by hand); ``skills`` is None when the file cannot be read."""
    from ..lang.loader import parse_source, read_source
    source, problems = read_source(path)
    if source is None:
        return None, problems
    program, problems = parse_source(source)
    if program is None:
        return None, problems
    from ..lang.loader import comment_above
    out = []
    for clause in program.skills:
        found = [c for c in comment_above(source, clause.span.line) if ORIGIN.match(c)]
        out.append((clause, clause.span.line, clause.span.end_line, found[-1] if found else None))
    return out, problems
