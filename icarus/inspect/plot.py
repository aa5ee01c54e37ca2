"""The goal-priority figure: one line per goal instance over cycles, optionally a belief's degree.

Contract: :func:`goal_figure` builds a matplotlib Figure (Agg, no display needed) from a
:class:`~icarus.inspect.goalseries.GoalSeries`; lines break where an instance is not nominated
(``None`` becomes NaN, which matplotlib leaves as a gap), nominations are marked with a dot and
retractions with a cross. With ``beliefs`` a second panel shows those beliefs' degrees (0..1),
one line each. :func:`save_figure` writes a figure at an exact pixel size in the format its file
name asks for (PNG, SVG or PDF; :data:`FORMATS`). Nothing here reads files or prints.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")  # headless: the CLI never needs a display
from matplotlib.figure import Figure  # noqa: E402

from .goalseries import GoalSeries  # noqa: E402

DPI = 100


def goal_figure(series: GoalSeries, *, title: str = "", size: tuple[int, int] = (1000, 500),
                beliefs: Sequence[tuple[str, Sequence[float | None]]] = ()) -> Figure:
    """A figure of goal priorities per cycle; ``size`` in pixels; ``beliefs`` = (label, degrees) pairs."""
    fig = Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    if not beliefs:
        axes = [fig.add_subplot(1, 1, 1)]
    else:
        grid = fig.add_gridspec(2, 1, height_ratios=(3, 1), hspace=0.3)
        axes = [fig.add_subplot(grid[0])]
        axes.append(fig.add_subplot(grid[1], sharex=axes[0]))
    top = axes[0]
    xs = series.cycles
    for goal, values in series.priorities.items():
        ys = [math.nan if v is None else v for v in values]
        (line,) = top.plot(xs, ys, label=goal, linewidth=1.6)
        colour = line.get_color()
        nominated = [(xs[i], values[i]) for i in range(len(xs))
                     if values[i] is not None and (i == 0 or values[i - 1] is None)]
        retracted = [(xs[i], values[i - 1]) for i in range(1, len(xs))
                     if values[i] is None and values[i - 1] is not None]
        if nominated:
            top.scatter(*zip(*nominated), s=18, color=colour, zorder=3)
        if retracted:
            top.scatter(*zip(*retracted), s=22, color=colour, marker="x", zorder=3)
    top.set_ylabel("priority")
    top.grid(True, alpha=0.3)
    if series.priorities:
        top.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    top.set_title(title or "goal priorities (dot: nominated, x: retracted)", fontsize=10)
    if beliefs:
        bottom = axes[1]
        for label, degrees in beliefs:
            bottom.plot(xs, [math.nan if d is None else d for d in degrees], linewidth=1.4, label=label,
                        **({"color": "black"} if len(beliefs) == 1 else {}))
        bottom.set_ylim(-0.05, 1.05)
        bottom.set_ylabel("degree")
        if len(beliefs) == 1:
            bottom.set_title(f"belief {beliefs[0][0]}", fontsize=9, loc="left")
        else:
            bottom.set_title("beliefs", fontsize=9, loc="left")
            bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
        bottom.grid(True, alpha=0.3)
        top.tick_params(labelbottom=False)
    axes[-1].set_xlabel("cycle")
    fig.subplots_adjust(left=0.07, right=0.70, top=0.92, bottom=0.11)
    return fig


def goal_lines(fig: Figure) -> list[str]:
    """The labels of the goal lines in ``fig``'s priority panel (one per goal instance)."""
    return [line.get_label() for line in fig.axes[0].get_lines()]


FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def figure_format(path: str | Path) -> str | None:
    """The format a file name asks for (``png``, ``svg``, ``pdf``), or None for another suffix."""
    return FORMATS.get(Path(path).suffix.lower())


def save_figure(fig: Figure, path: str | Path) -> None:
    """Write ``fig`` in the format its suffix names (:data:`FORMATS`), at exactly its figure size
    (pixels for PNG; the same size in points at 100 per inch for SVG and PDF; no tight bounding box)."""
    fig.savefig(path, format=figure_format(path) or "png", dpi=DPI)


def save_png(fig: Figure, path: str | Path) -> None:
    """Write ``fig`` as a PNG of exactly its figure size in pixels (no tight bounding box)."""
    fig.savefig(path, format="png", dpi=DPI)
