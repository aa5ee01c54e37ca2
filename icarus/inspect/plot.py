"""The goal-priority figure: one line per goal instance over cycles, optionally a belief's degree.

Contract: :func:`goal_figure` builds a matplotlib Figure (Agg, no display needed) from a
:class:`~icarus.inspect.goalseries.GoalSeries`; lines break where an instance is not nominated
(``None`` becomes NaN, which matplotlib leaves as a gap), nominations are marked with a dot and
retractions with a cross. With ``belief`` a second panel shows that belief's degree (0..1).
:func:`save_png` writes a figure at an exact pixel size. Nothing here reads files or prints.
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
                belief: tuple[str, Sequence[float | None]] | None = None) -> Figure:
    """A figure of goal priorities per cycle; ``size`` in pixels; ``belief`` = (label, degrees)."""
    fig = Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    if belief is None:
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
    if belief is not None:
        label, degrees = belief
        bottom = axes[1]
        bottom.plot(xs, [math.nan if d is None else d for d in degrees], color="black", linewidth=1.4,
                    label=label)
        bottom.set_ylim(-0.05, 1.05)
        bottom.set_ylabel("degree")
        bottom.set_title(f"belief {label}", fontsize=9, loc="left")
        bottom.grid(True, alpha=0.3)
        top.tick_params(labelbottom=False)
    axes[-1].set_xlabel("cycle")
    fig.subplots_adjust(left=0.07, right=0.70, top=0.92, bottom=0.11)
    return fig


def goal_lines(fig: Figure) -> list[str]:
    """The labels of the goal lines in ``fig``'s priority panel (one per goal instance)."""
    return [line.get_label() for line in fig.axes[0].get_lines()]


def save_png(fig: Figure, path: str | Path) -> None:
    """Write ``fig`` as a PNG of exactly its figure size in pixels (no tight bounding box)."""
    fig.savefig(path, format="png", dpi=DPI)
