"""Hand-built traces for the viewer tests (no simulator or runtime needed).

The map is one east-west street (y = 0) with two segments meeting at a signalled intersection
i-1-0 at x = 100; the agent drives east along y = -1.75. The goals imitate the paper's Ambulance
run: `(cruising me)` at priority 1 throughout; `(okay-to-go me sig-1-0-eastbound)` nominated from
cycle 3 to cycle 8 with priority 2 x (1 - level/10), the level being 8 at cycles 3..5 (0.4) and
3 at cycles 6..8 (1.4); `(stopped me)` nominated at cycles 0..1 and again at 9 (a re-nomination).
"""

from __future__ import annotations

import json
from pathlib import Path

HALF = 7.0
MAP = {
    "block": 100.0, "lanes": 2, "lane_width": 3.5, "half_width": HALF,
    "segments": [{"name": "oak-street-1", "street": "oak-street", "from": [7.0, 0.0], "to": [93.0, 0.0]},
                 {"name": "oak-street-2", "street": "oak-street", "from": [107.0, 0.0], "to": [193.0, 0.0]}],
    "lane_lines": [{"segment": "oak-street-1", "kind": "centre", "color": "yellow", "line": [7.0, 0.0, 93.0, 0.0]},
                   {"segment": "oak-street-1", "kind": "divider", "color": "white", "line": [7.0, -3.5, 93.0, -3.5]}],
    "intersections": [{"name": "i-0-0", "x": 0.0, "y": 0.0, "control": "none"},
                      {"name": "i-1-0", "x": 100.0, "y": 0.0, "control": "signal"},
                      {"name": "i-2-0", "x": 200.0, "y": 0.0, "control": "stop"}],
    "crosswalks": [{"intersection": "i-1-0", "rect": [90.0, -7.0, 93.0, 7.0]}],
    "sidewalks": [{"block": [0, 0], "outer": [7.0, 7.0, 93.0, 93.0], "width": 3.0}],
    "buildings": [{"address": "10-oak-street", "street": "oak-street", "rect": [20.0, 12.0, 40.0, 30.0]}],
}

CRUISE, GO, STOP = "(cruising me)", "(okay-to-go me sig-1-0-eastbound)", "(stopped me)"
CYCLES = 10


def level(cycle: int) -> int:
    return 8 if cycle <= 5 else 3


def cycles() -> list[dict]:
    out = []
    for c in range(CYCLES):
        goals = [{"goal": CRUISE, "priority": 1.0, "degree": 1.0, "satisfied": False, "status": "active", "since": 0}]
        if 3 <= c <= 8:
            goals.append({"goal": GO, "priority": round(2 * (1 - level(c) / 10), 6), "degree": 1 - level(c) / 10,
                          "satisfied": False, "status": "active", "since": 3})
        if c <= 1 or c == 9:
            goals.append({"goal": STOP, "priority": 0.5, "degree": 1.0, "satisfied": c == 9,
                          "status": "satisfied" if c == 9 else "active", "since": 0 if c <= 1 else 9})
        goals.sort(key=lambda g: -g["priority"])
        world = {"tick": c, "time": c * 0.1,
                 "agent": {"x": 50.0 + 5 * c, "y": -1.75, "heading": 90.0, "speed": 5.0},
                 "cars": [{"name": "car0", "x": 150.0 - 3 * c, "y": 1.75, "heading": 270.0, "crashed": False}],
                 "pedestrians": [{"name": "ped0", "x": 95.0, "y": 9.0, "alive": True}],
                 "signals": [{"name": "sig-1-0-eastbound", "color": "red" if c < 6 else "green"}]}
        out.append({"type": "cycle", "cycle": c, "goals": goals,
                    "actions": [{"action": "*gas", "args": [30], "goal": CRUISE}],
                    "paths": [], "events": ([{"type": "level", "level": level(c)}] if c in (3, 6) else []),
                    "beliefs": [{"belief": "(emergency me)", "degree": level(c) / 10}],
                    "world": world})
    return out


def trace_lines() -> list[dict]:
    header = {"type": "header", "version": 1, "program": "ambulance.icr", "scenario": "ambulance", "seed": 1,
              "config": {}, "map": MAP}
    return [header, *cycles(), {"type": "summary", "cycles": CYCLES}]


def write_trace(path: Path) -> Path:
    path.write_text("".join(json.dumps(line) + "\n" for line in trace_lines()), encoding="utf-8")
    return path
