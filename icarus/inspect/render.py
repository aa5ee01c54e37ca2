"""A top-down picture of the city at one moment (matplotlib, headless).

Contract: :func:`frame_figure` draws a static scene and a dynamic scene from
:mod:`icarus.inspect.scene` into a Figure of the given pixel size: roads, sidewalks, buildings,
lane lines, crosswalks, signal lights in their colours, stop signs (red octagons), drone cars (grey; crashed ones black),
pedestrians (blue; dead ones crossed out) and the agent's car (red). ``around`` = (x, y, radius)
zooms on a point, otherwise the whole city is shown. Nothing here reads files or prints.
"""

from __future__ import annotations

import math
from typing import Any

import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle, RegularPolygon  # noqa: E402

from .plot import DPI  # noqa: E402

CAR_LENGTH, CAR_WIDTH = 4.6, 1.9
COLOURS = {"ground": "#cfd8c4", "road": "#555a5f", "sidewalk": "#b9b6ad", "building": "#c9a77c",
           "crosswalk": "#e8e8e8", "white": "#f4f4f4", "yellow": "#f2c744", "agent": "#d62728",
           "car": "#9aa4b1", "crashed": "#222222", "pedestrian": "#1f5fbf",
           "green": "#2ca02c", "red": "#e03131", "yellow_light": "#f2b705", "stop": "#b00020"}
STOP_RADIUS = 1.4   # metres: a stop sign is drawn as a red octagon with a white rim


def car_outline(x: float, y: float, heading: float) -> list[tuple[float, float]]:
    """The four corners of a car centred at (x, y) facing compass ``heading`` degrees."""
    h = math.radians(heading)
    fx, fy = math.sin(h), math.cos(h)          # forward unit vector (0 = north, 90 = east)
    rx, ry = fy, -fx                           # to the car's right
    hl, hw = CAR_LENGTH / 2, CAR_WIDTH / 2
    return [(x + fx * a * hl + rx * b * hw, y + fy * a * hl + ry * b * hw)
            for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))]


def frame_figure(static: dict[str, Any], dynamic: dict[str, Any],
                 signal_at: dict[str, tuple[float, float]], *, size: tuple[int, int] = (900, 900),
                 title: str = "", around: tuple[float, float, float] | None = None) -> Figure:
    """Draw one frame (see module docstring)."""
    fig = Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    ax = fig.add_axes((0.02, 0.02, 0.96, 0.92 if title else 0.96))
    ax.set_facecolor(COLOURS["ground"])
    for x0, y0, x1, y1, width in static["sidewalks"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=COLOURS["sidewalk"], lw=0))
        ax.add_patch(Rectangle((x0 + width, y0 + width), x1 - x0 - 2 * width, y1 - y0 - 2 * width,
                               color=COLOURS["ground"], lw=0))
    for x0, y0, x1, y1 in static["buildings"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=COLOURS["building"], lw=0))
    for x0, y0, x1, y1 in static["roads"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=COLOURS["road"], lw=0))
    for x0, y0, x1, y1 in static["crosswalks"]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=COLOURS["crosswalk"], lw=0, alpha=0.55))
    for x0, y0, x1, y1, yellow in static["lines"]:
        ax.plot([x0, x1], [y0, y1], color=COLOURS["yellow" if yellow else "white"],
                linewidth=1.0 if yellow else 0.5, dashes=() if yellow else (4, 4))
    for x, y, _key in static.get("stops", []):
        ax.add_patch(RegularPolygon((x, y), 8, radius=STOP_RADIUS, orientation=math.pi / 8, zorder=4,
                                    facecolor=COLOURS["stop"], edgecolor=COLOURS["white"], lw=0.8))
    for key, colour in dynamic["signals"].items():
        if key in signal_at:
            ax.add_patch(Circle(signal_at[key], 1.1, color=COLOURS.get(colour + "_light", COLOURS.get(colour)),
                                zorder=4))
    for x, y, heading, crashed in dynamic["cars"]:
        ax.add_patch(Polygon(car_outline(x, y, heading), closed=True, zorder=5,
                             color=COLOURS["crashed" if crashed else "car"]))
    for x, y, alive in dynamic["pedestrians"]:
        ax.add_patch(Circle((x, y), 0.9, color=COLOURS["pedestrian"], zorder=5, alpha=1.0 if alive else 0.4))
        if not alive:
            ax.plot([x - 1, x + 1], [y - 1, y + 1], color="black", linewidth=0.8, zorder=6)
    if dynamic["agent"] is not None:
        x, y, heading = dynamic["agent"]
        ax.add_patch(Polygon(car_outline(x, y, heading), closed=True, zorder=7, color=COLOURS["agent"],
                             ec="black", lw=0.6))
    if around is not None:
        cx, cy, radius = around
        ax.set_xlim(cx - radius, cx + radius)
        ax.set_ylim(cy - radius, cy + radius)
    else:
        x0, y0, x1, y1 = static["bounds"]
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
