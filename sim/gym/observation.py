"""The city's observation as a fixed-size vector (and as a dict of the same numbers by part).

Contract: `encode(percepts)` turns one tick's percepts (the list `World.percepts()` returns) into
a float32 vector of `SIZE` numbers laid out as `FEATURES` names them, and `split(vector)` gives the
same numbers as a dict of arrays by part (`PARTS`). Units are the simulator's (metres, m/s,
degrees, percent; see sim/vocabulary.py); flags are 0/1. A missing value (no signal ahead, no
lane off a segment, fewer cars than slots) is 0 with its `present`/`valid` flag 0, so every
number is always finite. Slots of cars and pedestrians hold the nearest ones by distance, ties
broken by name, so the vector does not depend on the order percepts are listed in.
"""

from __future__ import annotations

import numpy as np

N_CARS = 6
N_PEDESTRIANS = 6

SELF = ("speed", "steering", "throttle", "brake", "speed-limit", "on-segment", "lane", "lanes",
        "lane-offset", "lane-angle", "in-intersection", "stop-valid", "stop-distance", "emergency", "level")
SIGNAL = ("present", "distance", "green", "yellow", "red")
STOP_SIGN = ("present", "distance")
LINE = ("present", "lateral", "angle", "yellow")
CAR = ("present", "forward", "lateral", "speed", "heading", "same-lane", "crashed")
PEDESTRIAN = ("present", "forward", "lateral", "speed", "heading", "alive", "in-road", "in-path")

PARTS: dict[str, tuple[tuple[str, ...], int]] = {
    "self": (SELF, 1),
    "signal": (SIGNAL, 1),
    "stop-sign": (STOP_SIGN, 1),
    "line-left": (LINE, 1),
    "line-right": (LINE, 1),
    "cars": (CAR, N_CARS),
    "pedestrians": (PEDESTRIAN, N_PEDESTRIANS),
}

FEATURES: tuple[str, ...] = tuple(
    f"{part}.{name}" if count == 1 else f"{part}[{i}].{name}"
    for part, (names, count) in PARTS.items() for i in range(count) for name in names)
SIZE = len(FEATURES)


def _num(value) -> float:
    return 0.0 if value is None or isinstance(value, str) else float(value)


def _nearest(objects: list, k: int) -> list:
    return sorted(objects, key=lambda p: (p[2]["distance"], p[1]))[:k]


def _self_part(a: dict) -> list[float]:
    on_seg = a.get("segment") is not None
    stop = a.get("stop-distance")
    return [_num(a["speed"]), _num(a["steering"]), _num(a["throttle"]), _num(a["brake"]),
            _num(a["speed-limit"]), float(on_seg), _num(a["lane"]), _num(a["lanes"]),
            _num(a["lane-offset"]), _num(a["lane-angle"]), float(bool(a["in-intersection"])),
            float(stop is not None), _num(stop), float(a["status"] != "normal"), _num(a["level"])]


def _line_part(lines: list) -> list[float]:
    if not lines:
        return [0.0] * len(LINE)
    name, attrs = min(lines, key=lambda p: (abs(p[2]["lateral"]), p[1]))[1:]
    return [1.0, _num(attrs["lateral"]), _num(attrs["angle"]), float(attrs["color"] == "yellow")]


def encode(percepts) -> np.ndarray:
    """The observation vector of one tick's percepts (see FEATURES)."""
    by_type: dict[str, list] = {}
    for p in percepts:
        by_type.setdefault(p[0], []).append(p)
    me = by_type["self"][0][2]
    out = _self_part(me)
    signals = _nearest(by_type.get("signal", []), 1)
    if signals:
        s = signals[0][2]
        out += [1.0, _num(s["distance"])] + [float(s["color"] == c) for c in ("green", "yellow", "red")]
    else:
        out += [0.0] * len(SIGNAL)
    stops = _nearest(by_type.get("stop-sign", []), 1)
    out += [1.0, _num(stops[0][2]["distance"])] if stops else [0.0, 0.0]
    lines = by_type.get("lane-line", [])
    out += _line_part([p for p in lines if p[2]["lateral"] > 0])
    out += _line_part([p for p in lines if p[2]["lateral"] <= 0])
    cars = _nearest(by_type.get("car", []), N_CARS)
    for _, _, c in cars:
        out += [1.0, _num(c["forward"]), _num(c["lateral"]), _num(c["speed"]), _num(c["heading"]),
                float(c["lane"] == 0), float(bool(c["crashed"]))]
    out += [0.0] * (len(CAR) * (N_CARS - len(cars)))
    peds = _nearest(by_type.get("pedestrian", []), N_PEDESTRIANS)
    for _, _, q in peds:
        out += [1.0, _num(q["forward"]), _num(q["lateral"]), _num(q["speed"]), _num(q["heading"]),
                float(bool(q["alive"])), float(bool(q["in-road"])), float(bool(q["in-path"]))]
    out += [0.0] * (len(PEDESTRIAN) * (N_PEDESTRIANS - len(peds)))
    return np.asarray(out, dtype=np.float32)


def split(vector: np.ndarray) -> dict[str, np.ndarray]:
    """The vector's numbers by part: shape (len(names),) for single parts, (count, len(names)) for slots."""
    out, i = {}, 0
    for part, (names, count) in PARTS.items():
        n = len(names) * count
        block = vector[i:i + n]
        out[part] = block if count == 1 else block.reshape(count, len(names))
        i += n
    return out
