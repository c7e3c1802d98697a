"""What the LLM roles show a model: function signatures, the scene, the conversation, programs; and the JSON
schema that constrains a coder's answer to calls of known functions."""

from __future__ import annotations

import json
from typing import Any

from ..program.model import Call, ParamRef
from ..program.schemas import FunctionSchema, SchemaStore
from .roles import Turn

MAX_PROGRAM_CALLS = 24  # bound on the constrained output so a looping small model stops


def signature(s: FunctionSchema) -> str:
    parts = []
    for p in s.params:
        t = p.type if not p.enum else "|".join(map(str, p.enum))
        parts.append(f"{p.name}: {t}" + (f" = {json.dumps(p.default)}" if p.has_default else ""))
    tag = " [skill]" if s.kind == "macro" else ""
    return f"- {s.name}({', '.join(parts)}){tag}: {s.description}"


def functions_text(store: SchemaStore) -> str:
    return "\n".join(signature(s) for s in store)


def scene_text(info: dict[str, Any]) -> str:
    """A compact line per object; small models have small contexts."""
    lines = []
    for o in info.get("objects", []):
        desc = " ".join(str(o[k]) for k in ("size_class", "color", "shape") if o.get(k))
        cats = ",".join(o.get("categories") or [])
        extra = []
        if o.get("resting_on"):
            extra.append(f"on {o['resting_on']}")
        if o.get("held"):
            extra.append("held")
        if o.get("graspable") is False:
            extra.append("not graspable")
        lines.append(f"- {o.get('name')}: {desc}{f' ({cats})' if cats else ''} at {_vec(o.get('position'))}"
                     f" size {_vec(o.get('size'))}{'; ' + ', '.join(extra) if extra else ''}")
    g = info.get("gripper") or {}
    if g:
        lines.append(f"Gripper at {_vec(g.get('position'))}, {'open' if g.get('open') else 'closed'}, "
                     f"holding {g.get('holding') or 'nothing'}")
    t = info.get("table") or {}
    if t:
        lines.append(f"Table top z={t.get('height')}, x in {t.get('x_range')}, y in {t.get('y_range')}")
    w = info.get("workspace") or {}
    if w.get("lo") is not None and w.get("hi") is not None:
        lines.append(f"The arm reaches absolute targets from {_vec(w['lo'])} to {_vec(w['hi'])}")
    for z in info.get("drop_zones") or []:
        lines.append(f"Floor drop zone {z.get('name')} (release there to put a thing on the floor): "
                     f"{_vec(z.get('lo'))} to {_vec(z.get('hi'))}")
    p = info.get("person") or {}
    if p.get("mouth") is not None:
        lines.append(f"The user's mouth (target name 'mouth') is at {_vec(p['mouth'])}")
    return "\n".join(lines) if lines else json.dumps(info)


def history_text(history: list[Turn], last: int = 4) -> str:
    if not history:
        return ""
    out = ["Conversation so far:"]
    for t in history[-last:]:
        prog = program_text(t.program) if t.program else "(nothing ran)"
        out.append(f"User: {t.prompt}\nProgram: {prog}\nResult: {t.summary}")
    return "\n".join(out) + "\n"


def program_text(program: list[Call]) -> str:
    return json.dumps([c.to_json() for c in program])


def readable_program(program: list[Call]) -> str:
    return "\n".join(f"{i + 1}. {c}" for i, c in enumerate(program))


def macro_body_text(body: tuple[Call, ...] | list[Call]) -> str:
    def val(v):
        return f"<{v.name}>" if isinstance(v, ParamRef) else json.dumps(v)
    return "\n".join(f"{c.function}({', '.join(f'{k}={val(v)}' for k, v in c.args.items())})" for c in body)


def scene_names(info: dict[str, Any]) -> tuple[list[str], list[str]]:
    """(object names, extra targets such as 'mouth') from get_info()."""
    objects = [o["name"] for o in info.get("objects", []) if isinstance(o, dict) and isinstance(o.get("name"), str)]
    targets = ["mouth"] if (info.get("person") or {}).get("mouth") is not None else []
    return objects, targets


def program_json_schema(store: SchemaStore, info: dict[str, Any] | None = None) -> dict[str, Any]:
    """{"program": [call, ...], "question": str}; each call is one of the known functions with its own args.

    With the scene, arguments that name an object are limited to the scene's names: a grammar-constrained small
    model then cannot invent objects (the validator would only send it round again)."""
    objects, targets = scene_names(info or {})
    variants = []
    for s in store:
        props = {}
        for p in s.params:
            ps: dict[str, Any] = {"type": [p.type, "null"] if p.nullable else p.type}
            refers = getattr(p, "refers_to", None)
            if p.enum:
                ps["enum"] = list(p.enum)
            elif objects and p.type == "string" and refers in ("object", "object_or_target"):
                ps = {"enum": objects + (targets if refers == "object_or_target" else [])}
            props[p.name] = ps
        variants.append({
            "type": "object",
            "properties": {
                "function": {"const": s.name},
                "args": {"type": "object", "properties": props, "required": [p.name for p in s.params if p.required],
                         "additionalProperties": False},
            },
            "required": ["function", "args"],
            "additionalProperties": False,
        })
    return {
        "type": "object",
        "properties": {
            "program": {"type": "array", "items": {"anyOf": variants}, "maxItems": MAX_PROGRAM_CALLS},
            "question": {"type": "string"},
        },
        "required": ["program"],
        "additionalProperties": False,
    }


def _vec(v: Any) -> str:
    if not isinstance(v, (list, tuple)):
        return str(v)
    return "[" + ", ".join(f"{x:.3f}" if isinstance(x, float) else str(x) for x in v) + "]"
