"""The JSON Schema of the trace's lines, generated from the classes that write them.

Contract: :func:`trace_schema` returns a JSON Schema (draft 2020-12) for one line of a
JSON-lines trace (docs/trace.md): a header, a cycle or a summary, told apart by ``type``. The
cycle object is built from :class:`~icarus.runtime.record.CycleRecord`'s fields: a field whose
default is None is optional, every other one is required, their JSON types follow the type
hints, and no other key is allowed -- so a field added to the record is in the schema at once.
A goal's keys come from :meth:`~icarus.runtime.goals.Goal.as_dict` the same way. Items whose
shape the runtime builds ad hoc (paths, actions, events, the world) are described by the keys
every writer gives them, and left open to more.
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Any

from .goals import Goal
from .record import CycleRecord

DRAFT = "https://json-schema.org/draft/2020-12/schema"
ACTION = {"type": "object", "required": ["action", "args"],
          "properties": {"action": {"type": "string"}, "args": {"type": "array"}, "goal": {"type": "string"}}}
PATH = {"type": "object", "required": ["goal", "skills", "clauses", "lines", "executed"],
        "properties": {"goal": {"type": "string"}, "skills": {"type": "array", "items": {"type": "string"}},
                       "clauses": {"type": "array", "items": {"type": "integer"}},
                       "lines": {"type": "array", "items": {"type": "integer"}},
                       "files": {"type": "array", "items": {"type": ["string", "null"]}},
                       "executed": {"type": "boolean"}}}
BELIEF = {"type": "object", "required": ["literal", "degree"],
          "properties": {"literal": {"type": "string"}, "degree": {"type": "number"}}}


def _json_type(hint: Any) -> dict:
    """A JSON Schema for a Python type hint (int, float, bool, str, list[...], dict, Any, X | None)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        options = [a for a in args if a is not type(None)]
        return _json_type(options[0]) if len(options) == 1 else {"anyOf": [_json_type(a) for a in options]}
    if hint is bool:
        return {"type": "boolean"}
    if hint is int:
        return {"type": "integer"}
    if hint is float:
        return {"type": "number"}
    if hint is str:
        return {"type": "string"}
    if hint is dict or origin is dict:
        return {"type": "object"}
    if hint is list or origin is list:
        return {"type": "array", "items": _json_type(args[0])} if args else {"type": "array"}
    if hint is tuple or origin is tuple:
        return {"type": "array"}
    return {}


def _goal_schema() -> dict:
    sample = Goal(("g",), False, 1.0, 1.0).as_dict()
    types = {"goal": {"type": "string"}}
    hints = typing.get_type_hints(Goal)
    for key, value in sample.items():
        if key not in types:
            types[key] = _json_type(hints[key]) if key in hints else _json_type(type(value))
    if "priority" in types:
        types["priority"] = {"type": ["number", "null"]}   # NaN and infinities are written as null
    if "degree" in types:
        types["degree"] = {"type": ["number", "null"]}
    return {"type": "object", "required": sorted(sample), "properties": types}


ITEMS = {"goals": _goal_schema, "actions": lambda: ACTION, "paths": lambda: PATH, "beliefs": lambda: BELIEF}


def cycle_schema() -> dict:
    hints = typing.get_type_hints(CycleRecord)
    properties: dict[str, Any] = {"type": {"const": "cycle"}}
    required = ["type"]
    for f in dataclasses.fields(CycleRecord):
        schema = _json_type(hints[f.name])
        if f.name in ITEMS and schema.get("type") == "array":
            schema = {"type": "array", "items": ITEMS[f.name]()}
        properties[f.name] = schema
        optional = f.default is None
        if not optional:
            required.append(f.name)
    return {"type": "object", "required": required, "properties": properties, "additionalProperties": False}


def trace_schema() -> dict:
    """The schema of one trace line (see the module docstring)."""
    header = {"type": "object", "required": ["type"], "properties": {
        "type": {"const": "header"}, "version": {"type": "integer"}, "program": {"type": "string"},
        "with": {"type": "array", "items": {"type": "string"}},
        "scenario": {"type": "string"}, "seed": {"type": "integer"}, "config": {"type": "object"},
        "map": {"type": "object"}}}
    summary = {"type": "object", "required": ["type"], "properties": {"type": {"const": "summary"}}}
    return {"$schema": DRAFT, "$id": "https://icarus.invalid/schemas/trace-line.schema.json",
            "title": "icarus trace line", "description": "One line of a JSON-lines trace (docs/trace.md).",
            "oneOf": [header, cycle_schema(), summary]}
