"""The goal-priority figure: one line per goal instance over cycles, optionally a belief's degree.

Contract: :func:`goal_figure` builds a matplotlib Figure (Agg, no display needed) from a
:class:`~icarus.inspect.goalseries.GoalSeries`; lines break where an instance is not nominated
(``None`` becomes NaN, which matplotlib leaves as a gap), nominations are marked with a dot and
retractions with a cross. With ``solver`` a panel shows the problem solver's stack depth and its
nodes and failures so far; with ``beliefs`` a panel shows those beliefs' degrees (0..1), one line
each; ``goals=False`` leaves the priorities out (a run that nominated no goal). :func:`save_figure` writes a figure at an exact pixel size in the format its file
name asks for (PNG, SVG or PDF; :data:`FORMATS`). Nothing here reads files or prints.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")  # headless: the CLI never needs a display
from matplotlib.figure import Figure  # noqa: E402

from .goalseries import GoalSeries, SolverSeries  # noqa: E402

DPI = 100


def goal_figure(series: GoalSeries, *, title: str = "", size: tuple[int, int] = (1000, 500),
                beliefs: Sequence[tuple[str, Sequence[float | None]]] = (), solver: SolverSeries | None = None,
                goals: bool = True) -> Figure:
    """A figure of goal priorities per cycle; ``size`` in pixels; ``beliefs`` = (label, degrees)
    pairs; ``solver`` adds a panel of the problem stack's depth and the solver's nodes and failures;
    ``goals=False`` leaves the priority panel out (a run with no goals, e.g. in a classic world)."""
    fig = Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    panels = (["goals"] if goals or (solver is None and not beliefs) else []) + (["solver"] if solver else []) \
        + (["beliefs"] if beliefs else [])
    ratios = {"goals": 3, "solver": 2, "beliefs": 1}
    grid = fig.add_gridspec(len(panels), 1, height_ratios=[ratios[p] for p in panels], hspace=0.3)
    axes: dict[str, object] = {}
    for k, panel in enumerate(panels):
        axes[panel] = fig.add_subplot(grid[k], **({"sharex": axes[panels[0]]} if k else {}))
    xs = series.cycles
    top = axes.get("goals")
    if top is not None:
        _goal_panel(top, series, title)
    if solver is not None:
        _solver_panel(axes["solver"], solver, title if top is None else "")
    if beliefs:
        bottom = axes["beliefs"]
        for label, degrees in beliefs:
            bottom.plot(xs, [math.nan if d is None else d for d in degrees], linewidth=1.4, label=label,
                        **({"color": "black"} if len(beliefs) == 1 else {}))
        bottom.set_ylim(-0.05, 1.05)
        bottom.set_ylabel("degree")
        if len(panels) == 1:
            bottom.set_title(title or "beliefs", fontsize=10)
        elif len(beliefs) == 1:
            bottom.set_title(f"belief {beliefs[0][0]}", fontsize=9, loc="left")
        else:
            bottom.set_title("beliefs", fontsize=9, loc="left")
        if len(beliefs) > 1:
            bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
        bottom.grid(True, alpha=0.3)
    for panel in panels[:-1]:
        axes[panel].tick_params(labelbottom=False)
    axes[panels[-1]].set_xlabel("cycle")
    axes[panels[-1]].xaxis.get_major_locator().set_params(integer=True)  # cycles are whole numbers
    fig.subplots_adjust(left=0.07, right=0.70, top=0.92, bottom=0.11)
    return fig


def _goal_panel(top, series: GoalSeries, title: str) -> None:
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


def _solver_panel(ax, solver: SolverSeries, title: str) -> None:
    """The stack's depth (steps, left axis) and the run's nodes and failures so far (right axis)."""
    xs = solver.cycles
    nan = lambda values: [math.nan if v is None else v for v in values]  # noqa: E731
    ax.step(xs, nan(solver.depth), where="post", color="black", linewidth=1.6, label="stack depth")
    ax.set_ylabel("stack depth")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.grid(True, alpha=0.3)
    right = ax.twinx()
    right.plot(xs, nan(solver.nodes), color="tab:blue", linewidth=1.2, label="nodes")
    right.plot(xs, nan(solver.failures), color="tab:red", linewidth=1.2, label="failures")
    right.set_ylabel("nodes, failures (run so far)")
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="upper left", bbox_to_anchor=(1.08, 1.0),
              fontsize=8, frameon=False)
    ax.set_title(title or "problem solver", fontsize=10 if title else 9, loc="center" if title else "left")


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
