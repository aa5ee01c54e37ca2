"""The self-contained HTML replay page of a recorded run.

Contract: :func:`replay_data` packs a :class:`~icarus.inspect.tracefile.Trace` compactly (the static
map once; per cycle short arrays with rounded floats; goal literals, signal keys, beliefs and text
lines as tables referenced by index; for any run the problem solver's stack, as the REPL's
``:stack`` prints it; for a run outside the city no map, but the world's state and the beliefs)
and :func:`replay_html` inlines that data, the stylesheet and the script from ``assets/`` into
one HTML file that needs no server and no network. The page's behaviour lives in
``assets/replay.js``; this module only decides what the page is given.
"""

from __future__ import annotations

import json
import math
from html import escape
from importlib import resources
from typing import Any

from .goalseries import goal_series
from .scene import _rows, dynamic_scene, signal_positions, static_scene
from .tracefile import Trace

SIGNAL_CODE = {"green": "g", "yellow": "y", "red": "r"}


class _Table:
    """Strings stored once, referenced by index (the page's tables of beliefs and state lines)."""

    def __init__(self) -> None:
        self.items: list[str] = []
        self._index: dict[str, int] = {}

    def __call__(self, text: str) -> int:
        index = self._index.get(text)
        if index is None:
            index = self._index[text] = len(self.items)
            self.items.append(text)
        return index


def replay_data(trace: Trace) -> dict[str, Any]:
    """The page's data (see module docstring); JSON-able."""
    header = trace.header
    series = goal_series(trace.cycles)
    goals = list(series.priorities)
    goal_index = {g: i for i, g in enumerate(goals)}
    signal_at = signal_positions(trace.map)
    signal_keys = sorted(signal_at)
    city = trace.is_city
    lines, beliefs = _Table(), _Table()
    frames = []
    for cycle in trace.cycles:
        scene = dynamic_scene(cycle.get("world"))
        frame = _mind(cycle, city, lines, beliefs)
        frames.append({
            "c": cycle["cycle"],
            "a": scene["agent"],
            "s": _agent_state(cycle.get("world")),
            "cars": scene["cars"],
            "peds": scene["pedestrians"],
            "sig": "".join(SIGNAL_CODE.get(scene["signals"].get(k, ""), "-") for k in signal_keys),
            "g": [[goal_index[str(g["goal"])], _num(g.get("priority")), _num(g.get("degree")),
                   1 if g.get("satisfied") else 0, str(g.get("status", "")), _int(g.get("since"))]
                  for g in cycle.get("goals", [])],
            "act": [[_action_text(a), goal_index.get(str(a.get("goal")), -1) if isinstance(a, dict) else -1]
                    for a in cycle.get("actions", [])],
            "ev": [_event_text(e) for e in cycle.get("events", []) or []],
            "lab": goal_labels(cycle, signal_at),
            **frame,
        })
    return {
        "meta": {"program": str(header.get("program", "")), "scenario": str(header.get("scenario", "")),
                 "seed": _int(header.get("seed")), "world": str(header.get("world", "") or "")},
        "city": city,
        "map": static_scene(trace.map),
        "signals": [[*signal_at[k], k] for k in signal_keys],
        "goals": goals,
        "lines": lines.items,
        "beliefs": beliefs.items,
        "frames": frames,
    }


def _mind(cycle: dict[str, Any], city: bool, lines: _Table, beliefs: _Table) -> dict[str, Any]:
    """The parts of a frame beyond the map: the solver's stack as the REPL's ``:stack`` prints it
    (``sv``, lines by index; ``d`` its depth), impasses and waiting goals (``imp``, ``wait``), and
    for a run outside the city the world's state (``w``: its percepts, lines by index) and the
    beliefs with their degrees (``b``: [[belief, degree]], when the trace recorded them)."""
    out: dict[str, Any] = {}
    step = cycle.get("solver")
    if isinstance(step, dict):
        from .present import stack_text
        out["sv"] = [lines(line) for line in stack_text(step, cycle["cycle"]).splitlines()]
        out["d"] = len(step.get("stack") or ())
    if cycle.get("impasses"):
        out["imp"] = [str(g) for g in cycle["impasses"]]
    if cycle.get("waiting"):
        out["wait"] = [str(g) for g in cycle["waiting"]]
    if city:
        return out
    world = cycle.get("world")
    state = world.get("state") if isinstance(world, dict) else None
    if isinstance(state, list):
        out["w"] = [lines(_percept_line(p)) for p in state]
    if isinstance(cycle.get("beliefs"), list):
        from .goalseries import _belief_item
        found = [_belief_item(b) for b in cycle["beliefs"]]
        out["b"] = [[beliefs(text), _num(degree)] for text, degree in found if text is not None]
    return out


def _percept_line(percept: Any) -> str:
    """A state entry ``["block", "a", "xpos", 0, ...]`` as ``(block a xpos 0 ...)``."""
    if isinstance(percept, list):
        return "(" + " ".join("nil" if v is None else _atom(v) for v in percept) + ")"
    return str(percept)


def replay_html(trace: Trace, title: str | None = None) -> str:
    """One self-contained HTML document replaying ``trace``."""
    data = replay_data(trace)
    meta = data["meta"]
    if data["city"]:
        title = title or f"icarus replay: {meta['program']} on {meta['scenario']} (seed {meta['seed']})"
    else:
        title = title or f"icarus replay: {meta['program']} in {meta['world'] or 'its environment'}"
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    # Inside a <script> element, `</script`, `<!--` and `<script` change how the HTML parser reads
    # the rest (a trace string holding `<!--<script>` stopped the page's script). `<` only occurs
    # inside JSON strings, where the escape \u003c means the same character to JSON and to JS.
    payload = payload.replace("<", "\\u003c")
    assets = resources.files(__package__) / "assets"
    page = (assets / "replay.html").read_text(encoding="utf-8")
    page = page.replace("__TITLE__", escape(title))
    page = page.replace("/*__STYLE__*/", (assets / "replay.css").read_text(encoding="utf-8"))
    page = page.replace("/*__SCRIPT__*/", (assets / "replay.js").read_text(encoding="utf-8"))
    return page.replace("__DATA__", payload)


def goal_labels(cycle: dict[str, Any], signal_at: dict[str, tuple[float, float]]) -> list[list]:
    """``[x, y, name]`` of each object of the cycle's world that a current goal names (see the module
    docstring), in the order cars, pedestrians, signals."""
    words = {w for g in cycle.get("goals", []) if g.get("status") != "retracted"
             for w in str(g.get("goal", "")).replace("(", " ").replace(")", " ").split()}
    if not words:
        return []
    world = cycle.get("world") if isinstance(cycle.get("world"), dict) else {}
    out = []
    for key, prefix in (("cars", "car"), ("pedestrians", "ped")):
        for i, row in enumerate(_rows(world.get(key))):
            name = str(row.get("name", f"{prefix}{i + 1}"))
            if name in words and isinstance(row.get("x"), (int, float)) and isinstance(row.get("y"), (int, float)):
                out.append([round(float(row["x"]), 1), round(float(row["y"]), 1), name])
    for word in sorted(words):
        if word.startswith("sig-") and word.endswith("bound"):
            position = signal_at.get("i-" + word[4:-5].rsplit("-", 1)[0] + "/" + word[4:-5].rsplit("-", 1)[1])
            if position is not None:
                out.append([round(position[0], 1), round(position[1], 1), word])
    return out


def _num(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return round(float(value), 3)


def _int(value: Any) -> int | None:
    """An integer field of the trace (a cycle, a seed), or None when it is anything else."""
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _agent_state(snapshot: Any) -> list:
    """[speed m/s, status, emergency level] of the agent's car, when the snapshot has them."""
    agent = snapshot.get("agent") if isinstance(snapshot, dict) else None
    if not isinstance(agent, dict):
        return [None, "", None]
    return [_num(agent.get("speed")), str(agent.get("status", "") or ""), _num(agent.get("level"))]


def _action_text(action: Any) -> str:
    if not isinstance(action, dict):
        return str(action)
    args = " ".join(_atom(a) for a in action.get("args", []) or [])
    name = str(action.get("action", "?"))
    return f"({name}{' ' + args if args else ''})"


def _atom(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _event_text(event: Any) -> str:
    if isinstance(event, dict) and isinstance(event.get("text"), str):
        return event["text"]
    if isinstance(event, dict):
        kind = event.get("type", event.get("event", "event"))
        rest = " ".join(f"{k}={_atom(v)}" for k, v in event.items() if k not in ("type", "event"))
        return f"{kind} {rest}".strip()
    return str(event)
