"""What to draw for a city at one moment, as plain lists: shared by the PNG render and the replay.

Contract: :func:`static_scene` turns the simulator's ``map_data()`` dict into drawing primitives
(road rectangles, lane lines, crosswalks, sidewalks, buildings, intersections, stop signs) and
:func:`dynamic_scene` turns one ``snapshot()`` dict into the moving things (the agent, cars,
pedestrians, signal colours), all in world metres (x east, y north) with compass headings in
degrees (0 north, 90 east). Both are tolerant of the shape of their input (a list of objects or a
dict of columns; the agent under ``agent``, ``self`` or ``me``) so the viewers keep working while
the simulator's snapshot grows; what they cannot find they leave out rather than guess.
Coordinates are rounded to 0.1 m (headings to 1 degree) to keep the replay file small.
"""

from __future__ import annotations

import math
from typing import Any

DIRECTIONS = {"east": (1.0, 0.0), "north": (0.0, 1.0), "west": (-1.0, 0.0), "south": (0.0, -1.0)}
SIGNAL_COLOURS = ("green", "yellow", "red")
AXES = {"east-west": ("east", "west"), "north-south": ("north", "south")}


def _r(value: Any, digits: int = 1) -> float:
    number = float(value)
    return round(number, digits) if math.isfinite(number) else 0.0


def static_scene(map_data: dict[str, Any] | None) -> dict[str, Any]:
    """Drawing primitives for the static city (see module docstring); empty lists without a map."""
    m = map_data or {}
    hw = float(m.get("half_width", float(m.get("lanes", 2)) * float(m.get("lane_width", 3.5))))
    roads = []
    for seg in m.get("segments", []):
        (x0, y0), (x1, y1) = seg["from"], seg["to"]
        lo_x, hi_x, lo_y, hi_y = min(x0, x1), max(x0, x1), min(y0, y1), max(y0, y1)
        if abs(y1 - y0) < abs(x1 - x0):
            roads.append([lo_x, lo_y - hw, hi_x, hi_y + hw])
        else:
            roads.append([lo_x - hw, lo_y, hi_x + hw, hi_y])
    intersections = []
    for node in m.get("intersections", []):
        x, y = float(node["x"]), float(node["y"])
        roads.append([x - hw, y - hw, x + hw, y + hw])
        intersections.append({"name": str(node.get("name", "")), "x": x, "y": y,
                              "control": str(node.get("control", "none"))})
    lines = [[*(_r(v) for v in ln["line"]), 1 if ln.get("color") == "yellow" else 0]
             for ln in m.get("lane_lines", []) if ln.get("kind") != "edge"]
    sidewalks = []
    for walk in m.get("sidewalks", []):
        x0, y0, x1, y1 = walk["outer"]
        sidewalks.append([_r(x0), _r(y0), _r(x1), _r(y1), _r(walk.get("width", 3.0))])
    return {
        "half_width": _r(hw),
        "roads": [[_r(v) for v in rect] for rect in roads],
        "lines": lines,
        "crosswalks": [[_r(v) for v in cw["rect"]] for cw in m.get("crosswalks", [])],
        "sidewalks": sidewalks,
        "buildings": [[_r(v) for v in b["rect"]] for b in m.get("buildings", [])],
        "intersections": intersections,
        "stops": stop_sign_positions(m),
        "bounds": _bounds(roads),
    }


def _bounds(rects: list[list[float]]) -> list[float]:
    if not rects:
        return [-50.0, -50.0, 50.0, 50.0]
    return [min(r[0] for r in rects) - 20, min(r[1] for r in rects) - 20,
            max(r[2] for r in rects) + 20, max(r[3] for r in rects) + 20]


def signal_positions(map_data: dict[str, Any] | None) -> dict[str, tuple[float, float]]:
    """Where to draw each approach's signal: ``"<intersection>/<direction>"`` -> (x, y).

    A light for traffic heading in direction d stands before the intersection, on that traffic's
    right-hand side (right-hand traffic), just outside the box.
    """
    m = map_data or {}
    hw = float(m.get("half_width", 7.0))
    out = {}
    for node in m.get("intersections", []):
        if node.get("control") != "signal":
            continue
        x, y = float(node["x"]), float(node["y"])
        for direction, (dx, dy) in DIRECTIONS.items():
            right = (dy, -dx)
            out[f"{node['name']}/{direction}"] = (_r(x - dx * (hw + 2) + right[0] * hw * 0.6),
                                                  _r(y - dy * (hw + 2) + right[1] * hw * 0.6))
    return out


def stop_sign_positions(map_data: dict[str, Any] | None) -> list[list]:
    """Where to draw the stop signs: ``[x, y, "<intersection>/<direction>"]`` for every approach of
    an all-way-stop intersection (``control`` ``stop``) that a road segment arrives on, standing on
    the sidewalk at the approaching traffic's right, 4 m before the intersection box."""
    m = map_data or {}
    hw = float(m.get("half_width", 7.0))
    ends = [tuple(float(v) for v in point) for seg in m.get("segments", []) for point in (seg["from"], seg["to"])]
    out = []
    for node in m.get("intersections", []):
        if node.get("control") != "stop":
            continue
        x, y = float(node["x"]), float(node["y"])
        for direction, (dx, dy) in DIRECTIONS.items():
            arrival = (x - dx * hw, y - dy * hw)       # where traffic heading `direction` enters the box
            if not any(abs(ex - arrival[0]) < 1.0 and abs(ey - arrival[1]) < 1.0 for ex, ey in ends):
                continue
            right = (dy, -dx)
            back, side = hw + 4.0, hw + 1.5            # past the crosswalk, on the sidewalk
            out.append([_r(x - dx * back + right[0] * side), _r(y - dy * back + right[1] * side),
                        f"{node['name']}/{direction}"])
    return out


def dynamic_scene(snapshot: dict[str, Any] | None) -> dict[str, Any]:
    """The moving things in one snapshot: agent [x, y, heading], cars [[x, y, heading, crashed]],
    pedestrians [[x, y, alive]], signals {"<intersection>/<direction>": colour}."""
    s = snapshot or {}
    agent = None
    for key in ("agent", "self", "me"):
        if isinstance(s.get(key), dict):
            a = s[key]
            if "x" in a and "y" in a:
                agent = [_r(a["x"]), _r(a["y"]), _r(a.get("heading", 90), 0)]
            break
    cars = [[_r(c["x"]), _r(c["y"]), _r(c.get("heading", 0), 0), 1 if c.get("crashed") else 0]
            for c in _rows(s.get("cars")) if "x" in c and "y" in c]
    peds = [[_r(p["x"]), _r(p["y"]), 0 if p.get("alive") is False else 1]
            for p in _rows(s.get("pedestrians", s.get("peds")))
            if "x" in p and "y" in p and p.get("visible") is not False]
    return {"agent": agent, "cars": cars, "pedestrians": peds, "signals": _signals(s.get("signals"))}


def _rows(value: Any) -> list[dict[str, Any]]:
    """Objects from a list of dicts, or from a dict of equal-length columns."""
    if isinstance(value, list):
        return [v for v in value if isinstance(v, dict)]
    if isinstance(value, dict) and value and all(isinstance(v, list) for v in value.values()):
        n = min(len(v) for v in value.values())
        return [{k: col[i] for k, col in value.items()} for i in range(n)]
    return []


def _signals(value: Any) -> dict[str, str]:
    """Signal colours keyed ``"<intersection>/<direction>"``, from a dict of intersections with a
    colour per axis (the simulator's snapshot), a list of objects, or a dict keyed by signal name
    (``sig-1-2-eastbound``)."""
    out: dict[str, str] = {}
    if isinstance(value, dict) and all(isinstance(v, dict) and AXES.keys() & v.keys() for v in value.values()):
        for inter, by_axis in value.items():            # {"i-1-2": {"east-west": "red", ...}}
            for axis, directions in AXES.items():
                if by_axis.get(axis) in SIGNAL_COLOURS:
                    out.update({f"{inter}/{d}": by_axis[axis] for d in directions})
        return out
    if isinstance(value, dict):
        items = [{"name": k, "color": v} if not isinstance(v, dict) else {"name": k, **v}
                 for k, v in value.items()]
    else:
        items = _rows(value)
    for item in items:
        colour = str(item.get("color", item.get("colour", "")))
        if colour not in SIGNAL_COLOURS:
            continue
        inter, direction = item.get("intersection"), item.get("direction", item.get("approach"))
        name = str(item.get("name", ""))
        if (inter is None or direction is None) and name.startswith("sig-"):
            parts = name[4:].rsplit("-", 1)
            if len(parts) == 2:
                inter, direction = "i-" + parts[0], parts[1]
        if inter is None or direction is None:
            continue
        direction = str(direction).removesuffix("bound")
        out[f"{inter}/{direction}"] = colour
    return out
