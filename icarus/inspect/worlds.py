"""The classic programs' worlds for the REPL: ``--world blocks[:TOWERS]`` and
``--world subtraction[:TOP-BOTTOM]``.

Contract: :func:`open_world` turns such a spec into a fresh environment from
:mod:`icarus.runtime.worlds` (``BlocksWorld``, ``SubtractionWorld``), raising :class:`WorldError`
with a message saying what was expected when the spec cannot be read. TOWERS lists stacks
separated by ``/``, each bottom to top with ``,`` between blocks (``b,a/c``: a on b, and c alone);
the default ``a/b/c`` has every block on the table. TOP-BOTTOM is a subtraction problem (default
``805-237``). A subtraction world says it is finished once every column has its result, so a
bare ``:run`` stops at the answer.
"""

from __future__ import annotations

from ..runtime.worlds import BlocksWorld, SubtractionWorld

WORLD_NAMES = ("blocks", "subtraction")
DEFAULTS = {"blocks": "a/b/c", "subtraction": "805-237"}


class WorldError(ValueError):
    """A ``--world`` spec that names no known world or whose arguments cannot be read."""


class Subtraction(SubtractionWorld):
    """:class:`SubtractionWorld` that knows when it is done (for the REPL's ``:run``)."""

    def __init__(self, top: int, bottom: int) -> None:
        super().__init__(top, bottom)
        self.problem = (top, bottom)

    def finished(self) -> bool:
        return self.answer() is not None

    def describe(self) -> str:
        top, bottom = self.problem
        answer = self.answer()
        return f"{top} - {bottom} = {answer if answer is not None else '?'}"


def open_world(spec: str):
    """A fresh environment for ``NAME[:ARGS]`` (see module docstring)."""
    name, _, args = spec.partition(":")
    name = name.strip().lower()
    if name not in WORLD_NAMES:
        raise WorldError(f"unknown world `{name}`; the worlds are {', '.join(WORLD_NAMES)}")
    args = args.strip() or DEFAULTS[name]
    if name == "blocks":
        towers = [[b.strip() for b in tower.split(",")] for tower in args.split("/")]
        if any(not b for tower in towers for b in tower):
            raise WorldError(f"cannot read the towers `{args}`: expected stacks separated by `/`, "
                             "blocks bottom to top separated by `,`, e.g. blocks:b,a/c")
        blocks = [b for tower in towers for b in tower]
        if len(set(blocks)) != len(blocks):
            raise WorldError(f"the towers `{args}` name a block twice")
        return BlocksWorld(towers)
    top, dash, bottom = args.partition("-")
    if not (dash and top.strip().isdigit() and bottom.strip().isdigit()):
        raise WorldError(f"cannot read the problem `{args}`: expected TOP-BOTTOM, e.g. subtraction:805-237")
    try:
        return Subtraction(int(top), int(bottom))
    except ValueError as error:
        raise WorldError(f"subtraction:{args}: {error}") from None
