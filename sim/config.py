"""Scenario configuration: defaults, loading, validation and resolution.

Contract: `load_config(source, **overrides)` takes a scenario name (a file in `sim/scenarios/`),
a path to a TOML file, or a dict, applies dotted-key overrides (`seed=3`, `traffic.cars=50`) and
returns a fully resolved plain dict (every key present, types normalised) that `dumps_toml` can
write back so that a run can be replayed exactly. Any problem raises `ScenarioError` whose message
names the dotted key and the allowed values or range; unknown keys get a did-you-mean.
"""

from __future__ import annotations

import copy
import difflib
import json
import math
import re
import reprlib
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any


class ScenarioError(ValueError):
    """A scenario file or override is invalid; the message names the key and what is allowed."""


# Each leaf: (default, kind, constraint). kind: int, float, str, bool. constraint: (lo, hi) or tuple
# of choices or None.
_F, _I, _S, _B = "float", "int", "str", "bool"

SCHEMA: dict[str, dict[str, tuple]] = {
    "sim": {
        "tick": (0.1, _F, (0.01, 1.0)),
        "realtime": (0.0, _F, (0.0, 1000.0)),
    },
    "city": {
        "h_streets": (4, _I, (2, 60)),
        "v_streets": (4, _I, (2, 60)),
        "block": (120.0, _F, (40.0, 3000.0)),
        "lanes": (2, _I, (1, 4)),
        "lane_width": (3.5, _F, (2.5, 5.0)),
        "sidewalk": (3.0, _F, (1.0, 6.0)),
        "crosswalk": (3.0, _F, (1.0, 6.0)),
        "speed_limit": (13.0, _F, (1.0, 40.0)),
        "signal": ("random", _S, ("signal", "stop", "none", "random")),
        "signal_share": (0.5, _F, (0.0, 1.0)),
        "stop_share": (0.3, _F, (0.0, 1.0)),
        "green": (20.0, _F, (2.0, 300.0)),
        "yellow": (3.0, _F, (0.5, 20.0)),
        "all_red": (1.0, _F, (0.0, 20.0)),
        "lot": (30.0, _F, (5.0, 500.0)),
    },
    "traffic": {
        "cars": (20, _I, (0, 20000)),
        "illegal": (0.02, _F, (0.0, 1.0)),
        "speed": (12.0, _F, (1.0, 40.0)),
        "speed_spread": (0.15, _F, (0.0, 0.9)),
        "accel": (1.5, _F, (0.1, 10.0)),
        "decel": (2.0, _F, (0.1, 10.0)),
        "time_gap": (1.5, _F, (0.1, 5.0)),
        "min_gap": (2.0, _F, (0.0, 20.0)),
        "delta": (4.0, _F, (1.0, 10.0)),
        "respawn": (10.0, _F, (0.0, 3600.0)),
        "lane_changes": (True, _B, None),
    },
    "pedestrians": {
        "count": (20, _I, (0, 20000)),
        "jaywalk": (0.05, _F, (0.0, 1.0)),
        "speed": (1.39, _F, (0.1, 5.0)),
        "respawn": (15.0, _F, (0.0, 3600.0)),
    },
    "agent": {
        "random": (False, _B, None),
        "street": ("", _S, None),
        "block": (1, _I, (1, 10000)),
        "direction": ("east", _S, ("east", "north", "west", "south")),
        "lane": (1, _I, (1, 4)),
        "offset": (20.0, _F, (0.0, 3000.0)),
        "speed": (0.0, _F, (0.0, 40.0)),
        "visibility": (150.0, _F, (1.0, 5000.0)),
        "max_throttle": (100.0, _F, (0.0, 100.0)),
        "steer_rate": (120.0, _F, (1.0, 3600.0)),
        "steering_ratio": (6.0, _F, (1.0, 30.0)),
        "max_wheel": (180.0, _F, (10.0, 900.0)),
        "wheelbase": (2.7, _F, (1.0, 6.0)),
        "max_accel": (3.0, _F, (0.1, 15.0)),
        "max_decel": (8.0, _F, (0.1, 15.0)),
        "tow": (30.0, _F, (0.0, 3600.0)),
        "status": ("normal", _S, None),
        "level": (0.0, _F, (-1e9, 1e9)),
    },
}

# Array-of-tables sections and the schema of one entry.
LISTS: dict[str, dict[str, tuple]] = {
    "traffic.place": {
        "street": ("", _S, None),
        "block": (1, _I, (1, 10000)),
        "direction": ("east", _S, ("east", "north", "west", "south")),
        "lane": (1, _I, (1, 4)),
        "offset": (0.0, _F, (0.0, 3000.0)),
        "speed": (0.0, _F, (0.0, 40.0)),
        "set_speed": (0.0, _F, (0.0, 40.0)),
        "turns": ("random", _S, ("random", "straight")),
        "lane_changes": (True, _B, None),
    },
    "pedestrians.place": {
        "block": ([0, 0], "pair", None),
        "position": (0.0, _F, (0.0, 1e6)),
        "direction": (1, _I, (-1, 1)),
    },
    "intersections": {
        "at": ("", _S, None),
        "control": ("signal", _S, ("signal", "stop", "none")),
        "offset": (0.0, _F, (0.0, 1e6)),
    },
    "events": {
        "at": (-1.0, _F, (-1.0, 1e9)),
        "near": ("", _S, None),
        "within": (50.0, _F, (0.0, 1e6)),
        "speed_below": (-1.0, _F, (-1.0, 100.0)),
        "delay": (0.0, _F, (0.0, 1e6)),
        "text": ("", _S, None),
        "set": ({}, "table", None),
        "signal": ({}, "table", None),
        "pedestrians": ({}, "table", None),
    },
}

EVENT_SET_KEYS = {"agent.level": _F, "agent.status": _S}
EVENT_SIGNAL = {"intersection": ("", _S, None), "red": (25.0, _F, (0.0, 3600.0))}
EVENT_PEDS = {
    "count": (3, _I, (1, 20)),
    "ahead": (45.0, _F, (5.0, 1000.0)),
    "speed": (0.7, _F, (0.1, 3.0)),
    "spacing": (1.5, _F, (0.3, 20.0)),
}

TOP = {"seed": (0, _I, (0, 2**63 - 1)), "name": ("custom", _S, None), "description": ("", _S, None)}


class _HugeInt:
    """An integer literal with more digits than Python converts (4300): kept as its digit count only,
    so that validation names its key instead of the parser failing without one."""

    def __init__(self, digits: int) -> None:
        self.digits = digits

    def __repr__(self) -> str:
        return f"an integer of {self.digits} digits"


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxstring, _REPR.maxother = 3, 60, 60


def _show(value) -> str:
    """A bounded repr for messages: never deeper than 3 levels nor longer than about 60 characters
    per item (a scenario value can be nested thousands deep or be a huge integer)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of {_digits(value)} digits"
    return _REPR.repr(value)


def _digits(value: int) -> int:
    """Decimal digits of a (huge) integer, without str(), which refuses more than 4300."""
    d = int(value.bit_length() * 0.30102999566398) + 1
    return d - 1 if abs(value) < 10 ** (d - 1) else d


def _suggest(key: str, options) -> str:
    near = difflib.get_close_matches(key, list(options), n=1)
    return f" (did you mean '{near[0]}'?)" if near else ""


def _check(path: str, value: Any, kind: str, cons) -> Any:
    if kind == _B:
        if not isinstance(value, bool):
            raise ScenarioError(f"{path} must be true or false, got {_show(value)}")
        return value
    if kind == _I:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ScenarioError(f"{path} must be an integer in {cons[0]}..{cons[1]}, got {_show(value)}")
        if not cons[0] <= value <= cons[1]:
            raise ScenarioError(f"{path} must be an integer in {cons[0]}..{cons[1]}, got {_show(value)}")
        return value
    if kind == _F:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                (isinstance(value, float) and not math.isfinite(value)):
            raise ScenarioError(f"{path} must be a number in {cons[0]}..{cons[1]}, got {_show(value)}")
        if not cons[0] <= value <= cons[1]:  # exact for integers beyond floats (isfinite would overflow)
            raise ScenarioError(f"{path} must be a number in {cons[0]}..{cons[1]}, got {_show(value)}")
        return float(value)
    if kind == _S:
        if not isinstance(value, str):
            raise ScenarioError(f"{path} must be a string, got {_show(value)}")
        if cons is not None and value not in cons:
            raise ScenarioError(f"{path} must be one of: {', '.join(cons)}; got {_show(value)}"
                                + _suggest(value, cons))
        return value
    if kind == "pair":
        if (not isinstance(value, list) or len(value) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
            raise ScenarioError(f"{path} must be a pair of integers [column, row], got {_show(value)}")
        return list(value)
    if kind == "table":
        if not isinstance(value, dict):
            raise ScenarioError(f"{path} must be a table, got {_show(value)}")
        return value
    raise AssertionError(kind)


def _resolve_table(path: str, given: dict, schema: dict) -> dict:
    if not isinstance(given, dict):
        raise ScenarioError(f"{path} must be a table")
    for k in given:
        if k not in schema:
            raise ScenarioError(f"unknown key {path}.{k}; allowed: {', '.join(schema)}" + _suggest(k, schema))
    out = {}
    for k, (default, kind, cons) in schema.items():
        out[k] = _check(f"{path}.{k}", given[k], kind, cons) if k in given else copy.deepcopy(default)
    return out


def resolve(raw: dict) -> dict:
    """Validate a raw scenario dict and return the fully resolved configuration."""
    if not isinstance(raw, dict):
        raise ScenarioError("a scenario must be a table")
    allowed = set(TOP) | set(SCHEMA) | {"intersections", "events"}
    for k in raw:
        if k not in allowed:
            raise ScenarioError(f"unknown key {k}; allowed: {', '.join(sorted(allowed))}" + _suggest(k, allowed))
    cfg: dict[str, Any] = {}
    for k, (default, kind, cons) in TOP.items():
        cfg[k] = _check(k, raw[k], kind, cons) if k in raw else default
    for section, schema in SCHEMA.items():
        given = dict(raw.get(section, {})) if isinstance(raw.get(section, {}), dict) else raw[section]
        places = None
        if isinstance(given, dict) and section in ("traffic", "pedestrians"):
            places = given.pop("place", [])
        cfg[section] = _resolve_table(section, given, schema)
        if places is not None:
            cfg[section]["place"] = _resolve_list(f"{section}.place", places)
    cfg["intersections"] = _resolve_list("intersections", raw.get("intersections", []))
    cfg["events"] = _resolve_list("events", raw.get("events", []))
    for i, ev in enumerate(cfg["events"]):
        p = f"events[{i}]"
        if ev["at"] < 0 and not ev["near"]:
            raise ScenarioError(f"{p} needs a trigger: 'at' (seconds >= 0) or 'near' (an intersection name)")
        for k, v in ev["set"].items():
            if k not in EVENT_SET_KEYS:
                raise ScenarioError(f"unknown key {p}.set.{k}; allowed: {', '.join(EVENT_SET_KEYS)}"
                                    + _suggest(k, EVENT_SET_KEYS))
            if EVENT_SET_KEYS[k] == _F:
                _check(f"{p}.set.{k}", v, _F, (-1e9, 1e9))
                ev["set"][k] = float(v)
            else:
                _check(f"{p}.set.{k}", v, _S, None)
        if ev["signal"]:
            ev["signal"] = _resolve_table(f"{p}.signal", ev["signal"], EVENT_SIGNAL)
        if ev["pedestrians"]:
            ev["pedestrians"] = _resolve_table(f"{p}.pedestrians", ev["pedestrians"], EVENT_PEDS)
    c = cfg["city"]
    if c["signal_share"] + c["stop_share"] > 1.0 + 1e-9:
        raise ScenarioError("city.signal_share + city.stop_share must be at most 1 (the rest have no control)")
    hw = c["lanes"] * c["lane_width"]
    min_block = 2 * (hw + c["sidewalk"]) + 10.0
    if c["block"] < min_block:
        raise ScenarioError(f"city.block must be at least {min_block:g} m for {c['lanes']} lanes of "
                            f"{c['lane_width']:g} m and {c['sidewalk']:g} m sidewalks")
    return cfg


def _resolve_list(path: str, items) -> list:
    if not isinstance(items, list):
        raise ScenarioError(f"{path} must be an array of tables ([[{path}]])")
    return [_resolve_table(f"{path}[{i}]", it, LISTS[path]) for i, it in enumerate(items)]


def _set_dotted(raw: dict, key: str, value: Any) -> None:
    parts = key.split(".")
    node = raw
    for p in parts[:-1]:
        node = node.setdefault(p, {})
        if not isinstance(node, dict):
            raise ScenarioError(f"override {key}: {p} is not a table")
    node[parts[-1]] = value


def parse_assignment(text: str) -> tuple[str, Any]:
    """One ``KEY=VALUE`` override as written on a command line (``pedestrians.jaywalk=0.1``).

    VALUE is read as a TOML value (numbers, booleans, quoted strings, arrays); anything TOML cannot
    read is taken as a bare string (``agent.street=oak-street``). The key is checked later, by
    `resolve`, with the same messages as a scenario file.
    """
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ScenarioError(f"override {text!r} must be KEY=VALUE with a dotted scenario key, "
                            f"e.g. pedestrians.jaywalk=0.1")
    value = value.strip()
    try:
        return key, parse_text(f"v = {value}", f"override {key}")["v"]
    except ScenarioError:
        return key, value


def scenario_names() -> list[str]:
    """Names of the scenarios shipped in sim/scenarios/."""
    d = resources.files("sim") / "scenarios"
    return sorted(p.name[:-5] for p in d.iterdir() if p.name.endswith(".toml"))


MAX_DEPTH = 50            # nesting a scenario never needs (its deepest value is events[i].set.key)
_LONG_INT = re.compile(r"(?<![\w.\"'])[+-]?[0-9][0-9_]{4300,}(?![\w.])")


def read_raw(source) -> dict:
    """The raw (unvalidated) dict of a scenario name, a path, or a dict.

    Files are UTF-8 (a leading byte order mark is accepted, as for programs); TOML unless the
    name ends in .json.  Text that is not UTF-8, not TOML/JSON, nested more than MAX_DEPTH deep,
    or holding an integer literal too long for Python to convert is a ScenarioError; such an
    integer is kept as a stand-in that validation reports under its key."""
    if isinstance(source, dict):
        try:
            return copy.deepcopy(source)
        except RecursionError:
            raise ScenarioError(f"the scenario is nested more than {MAX_DEPTH} levels deep (a scenario needs 5)") from None
    src = str(source)
    path = Path(src)
    if not path.suffix and not path.exists():
        f = resources.files("sim") / "scenarios" / f"{src}.toml"
        if not f.is_file():
            names = scenario_names()
            raise ScenarioError(f"unknown scenario {src!r}; shipped scenarios: {', '.join(names)}"
                                + _suggest(src, names))
        data = f.read_bytes()
    else:
        try:
            data = path.read_bytes()
        except OSError as e:
            raise ScenarioError(f"cannot read scenario file {src}: {e.strerror or e}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise ScenarioError(f"{src}: not UTF-8 text (line {line}, byte {e.start} is 0x{data[e.start]:02x}); "
                            "save the file as UTF-8") from None
    return parse_text(text, src, json_syntax=src.endswith(".json"))


def parse_text(text: str, name: str = "<scenario>", json_syntax: bool = False) -> dict:
    """Parse scenario text (TOML, or JSON when json_syntax) into a raw dict; see read_raw."""
    huge: dict = {}
    kind = "JSON" if json_syntax else "TOML"

    def parse_int(digits):
        return int(digits) if len(digits) <= 4300 else _HugeInt(len(digits.lstrip("+-")))

    def stand_in(m):
        token = f"__huge_integer_{len(huge)}__"
        huge[token] = _HugeInt(len(m.group().lstrip("+-").replace("_", "")))
        return f'"{token}"'

    try:
        try:
            raw = json.loads(text, parse_int=parse_int) if json_syntax else tomllib.loads(text)
        except (tomllib.TOMLDecodeError, json.JSONDecodeError):
            raise
        except ValueError:
            if json_syntax:
                raise
            # an integer literal too long to convert: tomllib has no hook for integers, so such
            # literals become unique strings before parsing and stand-ins after it
            raw = tomllib.loads(_LONG_INT.sub(stand_in, text))
    except RecursionError:
        raise ScenarioError(f"{name}: nested more than {MAX_DEPTH} levels deep (a scenario needs 5)") from None
    except ValueError as e:              # TOMLDecodeError, JSONDecodeError, or a conversion the pattern missed
        raise ScenarioError(f"{name}: not valid {kind}: {e}") from None
    _check_depth(raw, name, huge)
    return raw


def _check_depth(raw, name: str, huge: dict) -> None:
    """Reject nesting deeper than MAX_DEPTH and put the huge-integer stand-ins in place (iteratively:
    the value may be thousands of levels deep)."""
    stack = [(raw, 1)] if isinstance(raw, (dict, list)) else []
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ScenarioError(f"{name}: nested more than {MAX_DEPTH} levels deep (a scenario needs 5)")
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in list(items):
            if isinstance(v, (dict, list)):
                stack.append((v, depth + 1))
            elif huge and isinstance(v, str) and v in huge:
                node[k] = huge[v]


def load_config(source="default", **overrides) -> dict:
    """Resolve a scenario (name, path or dict) with dotted overrides, e.g. seed=3 or traffic__cars=5."""
    raw = read_raw(source)
    for k, v in overrides.items():
        _set_dotted(raw, k.replace("__", "."), v)
    return resolve(raw)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dumps_toml(cfg: dict) -> str:
    """Write a resolved configuration as TOML; `resolve(tomllib.loads(dumps_toml(c))) == c`."""
    lines = [f"{k} = {_toml_value(cfg[k])}" for k in TOP]
    for section in SCHEMA:
        lines.append(f"\n[{section}]")
        for k, v in cfg[section].items():
            if k != "place":
                lines.append(f"{k} = {_toml_value(v)}")
        for item in cfg[section].get("place", []):
            lines.append(f"\n[[{section}.place]]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in item.items()]
    for listname in ("intersections", "events"):
        for item in cfg[listname]:
            lines.append(f"\n[[{listname}]]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in item.items()]
    return "\n".join(lines) + "\n"
