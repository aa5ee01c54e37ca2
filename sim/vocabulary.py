"""The simulator's percept and action vocabulary, as data.

Contract: this module is the single source of truth for what the simulator perceives and accepts.
`PERCEPTS` maps each percept type to its attributes, in the order they appear in a percept's
attribute dict; `UNITS` documents each attribute; `ACTIONS` maps each action to its resources and
`ARITY` to its number of arguments. `docs/sim.md` mirrors these tables. Keep them stable: driving
programs are written against them.

Conventions: distances in metres, speeds in m/s, angles in degrees. Agent-relative angles are 0
straight ahead and positive to the LEFT, in (-180, 180]. `forward` is metres ahead of the agent's
centre (negative behind), `lateral` metres to its left (negative right). Symbols are lower-case
strings with hyphens; a missing value is None.
"""

from __future__ import annotations

PERCEPTS: dict[str, tuple[str, ...]] = {
    "self": (
        "speed", "heading", "steering", "throttle", "max-throttle", "brake",
        "segment", "street", "lane", "lanes", "lane-offset", "lane-angle", "lane-width",
        "in-intersection", "intersection", "next-intersection", "stop-distance",
        "speed-limit", "ped-hits", "collisions", "status", "level", "x", "y", "time", "waiting",
    ),
    "car": ("distance", "angle", "heading", "speed", "forward", "lateral", "lane", "crashed", "waiting"),
    "pedestrian": (
        "distance", "angle", "heading", "speed", "alive", "forward", "lateral", "in-road", "in-path",
    ),
    "street-segment": ("street", "distance", "angle", "on"),
    "intersection": (
        "street", "cross-street", "distance", "angle", "forward", "lateral", "control", "ahead",
    ),
    "signal": ("intersection", "color", "distance", "angle", "forward", "lateral"),
    "stop-sign": ("intersection", "distance", "angle", "forward", "lateral"),
    "lane-line": ("color", "kind", "distance", "angle", "lateral", "segment"),
    "building": ("address", "street", "number", "distance1", "angle1", "distance2", "angle2"),
}

UNITS: dict[str, dict[str, str]] = {
    "self": {
        "speed": "m/s, >= 0 (the car does not reverse)",
        "heading": "compass degrees [0, 360): 0 north (+y), 90 east (+x)",
        "steering": "steering-wheel angle, degrees, + left; road-wheel angle = steering / steering-ratio",
        "throttle": "gas pedal, percent 0..100 (spring-loaded)",
        "max-throttle": "percent; the most the gas pedal opens (scenario agent.max_throttle)",
        "brake": "brake pedal, percent 0..100 (spring-loaded)",
        "segment": "symbol: street segment the car is on, e.g. oak-street-2; None in an intersection or off road",
        "street": "symbol: street of that segment, e.g. oak-street; None when segment is None",
        "lane": "int: 1 = rightmost lane of the car's direction of travel (direction = the one closest to "
                "its heading); 0 or less = right of the edge line, > lanes = across the yellow centre line; "
                "None off a segment",
        "lanes": "int: lanes in the car's direction on this segment; None off a segment",
        "lane-offset": "m from the centre of the lane given by `lane`, + left; None off a segment",
        "lane-angle": "degrees of the car's heading relative to the lane's direction of travel, + left; None off a segment",
        "lane-width": "m",
        "in-intersection": "bool: the car's centre is inside an intersection box",
        "intersection": "symbol: the intersection the car is in, else None",
        "next-intersection": "symbol: the intersection the car's lane leads to, else None",
        "stop-distance": "m along the lane from the car's centre to that intersection's stop line "
                         "(negative once past it); None when there is no next intersection",
        "speed-limit": "m/s, the city's speed limit (drones' desired speed is near it)",
        "ped-hits": "int: pedestrians this car has hit",
        "collisions": "int: crashes this car has caused or been in (cars, buildings)",
        "status": "symbol: normal, or what scenario events set (e.g. emergency)",
        "level": "number: emergency level, set by scenario events (0 by default)",
        "x": "m, world east coordinate of the car's centre (for logs; programs should not need it)",
        "y": "m, world north coordinate",
        "time": "s of simulated time",
        "waiting": "s since the car came to a stop (under 0.3 m/s) within 6 m of the line of the all-way "
                   "stop or uncontrolled intersection ahead, on this segment; 0 otherwise (first come, first served: drones that "
                   "stopped later wait for it)",
    },
    "car": {
        "distance": "m, centre to centre",
        "angle": "degrees to the car's centre, + left",
        "heading": "degrees of its heading relative to the agent's, + left (180 = oncoming)",
        "speed": "m/s",
        "forward": "m ahead of the agent (negative behind)",
        "lateral": "m to the agent's left (negative right)",
        "lane": "int: its lane relative to the agent's lane across the road, + left (0 = same lane, +1 = one "
                "lane to the left, which may be an oncoming lane); None unless both are on the same segment",
        "crashed": "bool: crashed and waiting to be removed",
        "waiting": "s since it made its full stop at the stop line it is at or has just crossed; 0 otherwise",
    },
    "pedestrian": {
        "distance": "m", "angle": "degrees, + left",
        "heading": "degrees of its walking direction relative to the agent's heading, + left",
        "speed": "m/s (0 when dead or waiting)",
        "alive": "bool: False after being hit, until it respawns",
        "forward": "m ahead", "lateral": "m to the left",
        "in-road": "bool: on the roadway (crossing or jaywalking), not on a sidewalk",
        "in-path": "bool: in-road, ahead of the agent and within the agent's lane (+-1 m)",
    },
    "street-segment": {
        "street": "symbol",
        "distance": "m to the closest point of the segment's centre line",
        "angle": "degrees to that point, + left",
        "on": "bool: the agent is on this segment's pavement",
    },
    "intersection": {
        "street": "symbol: the agent's current street if the intersection is on it, else the east-west street",
        "cross-street": "symbol: the other street",
        "distance": "m to the intersection's centre", "angle": "degrees, + left",
        "forward": "m ahead", "lateral": "m to the left",
        "control": "symbol: signal, stop or none",
        "ahead": "bool: it is the agent's next-intersection",
    },
    "signal": {
        "intersection": "symbol",
        "color": "symbol: green, yellow or red, as shown to the agent's approach",
        "distance": "m along the lane to the stop line (same as self stop-distance)",
        "angle": "degrees to the centre of the stop line across the agent's lanes, + left",
        "forward": "m ahead", "lateral": "m to the left",
    },
    "stop-sign": {
        "intersection": "symbol",
        "distance": "m along the lane to the stop line",
        "angle": "degrees to the centre of the stop line, + left",
        "forward": "m ahead", "lateral": "m to the left",
    },
    "lane-line": {
        "color": "symbol: yellow (centre) or white (dividers and edge)",
        "kind": "symbol: centre, divider or edge",
        "distance": "m, perpendicular from the agent's centre to the line, >= 0",
        "angle": "degrees of the line's direction (taken along the agent's direction of travel) relative to the "
                 "agent's heading, + left (= -lane-angle)",
        "lateral": "m, signed perpendicular offset, + when the line is to the agent's left",
        "segment": "symbol",
    },
    "building": {
        "address": "symbol: number and street joined by hyphens, e.g. 120-oak-street (unique in the city)",
        "street": "symbol: the street it faces",
        "number": "int: street number (even on the right-hand side going east/north, odd on the left)",
        "distance1": "m to the closest corner", "angle1": "degrees to it, + left",
        "distance2": "m to the second closest corner", "angle2": "degrees to it, + left",
    },
}

ACTIONS: dict[str, tuple[str, ...]] = {
    "*gas": ("pedals",),
    "*brake": ("pedals",),
    "*cruise": ("pedals",),
    "*steer": ("steering",),
    "*straighten": ("steering",),
}

ARITY: dict[str, int] = {"*gas": 1, "*brake": 1, "*cruise": 0, "*steer": 1, "*straighten": 0}

ACTION_DOC: dict[str, str] = {
    "*gas": "(*gas percent): gas pedal to percent (clamped to 0..100), brake to 0, for this tick",
    "*brake": "(*brake percent): brake pedal to percent (clamped to 0..100), gas to 0, for this tick",
    "*cruise": "(*cruise): both pedals to 0 (coast)",
    "*steer": "(*steer angle): desired steering-wheel angle, degrees + left (clamped to +-max_wheel); "
              "the wheel turns towards it at most steer_rate deg/s and stays there",
    "*straighten": "(*straighten): desired steering-wheel angle 0",
}


def vocabulary() -> dict:
    """The runtime checker's view: percept types with attribute lists, actions with arities."""
    return {
        "percepts": {t: list(attrs) for t, attrs in PERCEPTS.items()},
        "actions": dict(ARITY),
    }
