"""What the LLM roles show a model: function signatures, the scene, the conversation, programs; and the JSON
schema that constrains a coder's answer to calls of known functions."""

from __future__ import annotations

import json
from functools import lru_cache
from typing import Any

from ..core.roles import Turn
from ..program.model import Call, ParamRef
from ..program.schemas import FunctionSchema, SchemaStore
from ..prompts import load_data

MAX_PROGRAM_CALLS = 24  # bound on the constrained output so a looping small model stops


def signature(s: FunctionSchema) -> str:
    """"- grasp_object(name, lift_height=0.15): pick the object up ..." — types only where no default shows them."""
    parts = []
    for p in s.params:
        if p.has_default:
            parts.append(f"{p.name}={json.dumps(p.default)}")
        elif p.enum:
            parts.append(f"{p.name}: {'|'.join(map(str, p.enum))}")
        else:
            parts.append(p.name if p.type == "string" else f"{p.name}: {p.type}")
    return f"- {s.name}({', '.join(parts)}): {_short_description(s)}"


def functions_text(store: SchemaStore, kind: str | None = None, only: set[str] | None = None) -> str:
    """One line per function (of `kind`, primitive or macro, if given), in the store's order, minus the hidden."""
    hidden = set(_functions_data().get("hidden") or ())
    return "\n".join(signature(s) for s in store if (kind is None or s.kind == kind) and s.name not in hidden
                     and (only is None or s.name in only))


def _short_description(s: FunctionSchema) -> str:
    """A primitive's line from functions.yaml (else its first sentence); a macro's own one-line description."""
    short = (_functions_data().get("primitives") or {}).get(s.name) if s.kind != "macro" else None
    if short:
        return str(short).strip()
    text = " ".join(s.description.split())
    cut = text.find(". ") if s.kind != "macro" else -1
    return text[:cut + 1] if cut > 0 else text


@lru_cache(maxsize=1)
def _functions_data() -> dict[str, Any]:
    return load_data("functions") or {}


def scene_text(info: dict[str, Any], *, sizes: bool = True, reach: bool = True) -> str:
    """A short line per object (centre and size in metres, to the centimetre); small models have small contexts
    and every digit is a token. The evaluator gets it without sizes and reach: the checks settle those."""
    lines = ["Objects (on the table unless said):"]
    for o in info.get("objects", []):
        desc = " ".join(str(o[k]) for k in ("size_class", "color", "shape") if o.get(k))
        cats = ",".join(o.get("categories") or [])
        extra = []
        if o.get("resting_on") and o["resting_on"] != "Table":
            extra.append(f"on {o['resting_on']}")
        if o.get("held"):
            extra.append("held")
        if o.get("graspable") is False:
            extra.append("not graspable")
        size = f" size {_size(o.get('size'))}" if sizes and o.get("size") is not None else ""
        lines.append(f"- {o.get('name')}: {desc}{f' ({cats})' if cats else ''} at {_vec(o.get('position'))}"
                     f"{size}{'; ' + ', '.join(extra) if extra else ''}")
    if len(lines) == 1:
        lines = []
    g = info.get("gripper") or {}
    if g:
        lines.append(f"Gripper at {_vec(g.get('position'))}, {'open' if g.get('open') else 'closed'}, "
                     f"holding {g.get('holding') or 'nothing'}")
    t = info.get("table") or {}
    if t.get("height") is not None:
        lines.append(f"Table top z={_num(t['height'])}")
    w = info.get("workspace") or {}
    if reach and w.get("lo") is not None and w.get("hi") is not None:
        lo, hi = w["lo"], w["hi"]
        lines.append("The arm reaches " + ", ".join(f"{a} {_num(lo[i])}..{_num(hi[i])}"
                                                  for i, a in enumerate("xyz")))
    zones = [z for z in info.get("drop_zones") or [] if z.get("lo") is not None and z.get("hi") is not None]
    if zones:  # one line for all of them: every token here is paid on every call
        lines.append("Drop (lift_before_release=true) over a floor zone to put a thing on the floor: " + "; ".join(
            f"x {_num(z['lo'][0])}..{_num(z['hi'][0])} y {_num(z['lo'][1])}..{_num(z['hi'][1])}" for z in zones))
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
        fed = _fed_kinds(s, store)
        for p in s.params:
            ps: dict[str, Any] = {"type": [p.type, "null"] if p.nullable else p.type}
            refers = getattr(p, "refers_to", None) or fed.get(p.name)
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


def _fed_kinds(s: FunctionSchema, store: SchemaStore, depth: int = 0) -> dict[str, str]:
    """{macro parameter: what it names} for the parameters a macro passes straight to an argument that names an
    object (grasp_object's name, ...), so a skill's object arguments are held to the scene's names too."""
    if s.macro is None or depth > 8:
        return {}
    kinds: dict[str, str] = {}
    for call in s.macro.body:
        callee = store.get(call.function)
        if callee is None:
            continue
        inner = _fed_kinds(callee, store, depth + 1)
        for arg, value in call.args.items():
            target = callee.param(arg)
            refers = (getattr(target, "refers_to", None) or inner.get(arg)) if target is not None else None
            if isinstance(value, ParamRef) and refers in ("object", "object_or_target"):
                # a parameter feeding both kinds can only be an object
                kinds[value.name] = "object" if kinds.get(value.name, refers) != refers else refers
    return kinds


def _num(x: Any) -> str:
    """Metres to the centimetre, no trailing zeros: 0.765 -> "0.77", 0.1 -> "0.1", -0.001 -> "0"."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    text = f"{round(float(x), 2):.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _vec(v: Any) -> str:
    if not isinstance(v, (list, tuple)):
        return str(v)
    return ",".join(_num(x) for x in v)


def _size(v: Any) -> str:
    """One number for a cube-like size, else XxYxZ."""
    if not isinstance(v, (list, tuple)) or not v:
        return str(v)
    parts = [_num(x) for x in v]
    return parts[0] if len(set(parts)) == 1 else "x".join(parts)
