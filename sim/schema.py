"""The JSON Schema of scenario files, generated from the tables `sim.config` validates with.

Contract: :func:`scenario_schema` returns a JSON Schema (draft 2020-12) built from
``sim.config.TOP``, ``SCHEMA``, ``LISTS`` and the event tables, so every key, type, range and
choice the loader accepts is in it and nothing else (unknown keys are refused, as the loader
refuses them). Editors can validate a scenario .toml with it (``icarus schema scenario``). What
the schema cannot say (an event needs ``at`` or ``near``) the loader still checks.
"""

from __future__ import annotations

from typing import Any

from . import config

DRAFT = "https://json-schema.org/draft/2020-12/schema"


def _leaf(default: Any, kind: str, cons) -> dict:
    if kind == config._B:
        return {"type": "boolean", "default": default}
    if kind in (config._I, config._F):
        out: dict[str, Any] = {"type": "integer" if kind == config._I else "number", "default": default}
        if cons is not None:
            out["minimum"], out["maximum"] = cons
        return out
    if kind == config._S:
        out = {"type": "string", "default": default}
        if cons is not None:
            out["enum"] = list(cons)
        return out
    if kind == "pair":
        return {"type": "array", "items": {"type": "integer"}, "minItems": 2, "maxItems": 2, "default": default}
    if kind == "table":
        return {"type": "object", "default": default}
    raise AssertionError(kind)


def _table(schema: dict[str, tuple], extra: dict[str, Any] | None = None) -> dict:
    properties = {k: _leaf(*spec) for k, spec in schema.items()}
    properties.update(extra or {})
    return {"type": "object", "properties": properties, "additionalProperties": False}


def scenario_schema() -> dict:
    """The schema of one scenario file (see the module docstring)."""
    events = _table(config.LISTS["events"])
    events["properties"]["set"] = {"type": "object", "additionalProperties": False,
                                   "properties": {k: {"type": "number" if kind == config._F else "string"}
                                                  for k, kind in config.EVENT_SET_KEYS.items()}}
    events["properties"]["signal"] = _table(config.EVENT_SIGNAL)
    events["properties"]["pedestrians"] = _table(config.EVENT_PEDS)
    properties: dict[str, Any] = {k: _leaf(*spec) for k, spec in config.TOP.items()}
    for section, table in config.SCHEMA.items():
        place = config.LISTS.get(f"{section}.place")
        extra = {"place": {"type": "array", "items": _table(place)}} if place else None
        properties[section] = _table(table, extra)
    properties["intersections"] = {"type": "array", "items": _table(config.LISTS["intersections"])}
    properties["events"] = {"type": "array", "items": events}
    return {"$schema": DRAFT, "$id": "https://icarus.invalid/schemas/scenario.schema.json",
            "title": "icarus city scenario", "description": "A scenario file for the city simulator (docs/sim.md).",
            "type": "object", "properties": properties, "additionalProperties": False}
