"""One call from a decoded JSON value, spelt as models spell calls.

The name may be under function / name / tool; the arguments under args / arguments / parameters / params /
input (an object or a JSON string), or inline beside the name; OpenAI tool calls nest both under "function", and
{"grasp_object": {...}} names the function by its only key. A broken call raises `ParseFailure` naming it.
"""

from __future__ import annotations

import json
from typing import Any

from .describe import kind_of
from .errors import ParseFailure
from .jsonscan import MAX_DEPTH
from .model import Call

FUNCTION_KEYS = ("function", "name", "tool", "function_name", "tool_name")
ARG_KEYS = ("args", "arguments", "parameters", "params", "input", "kwargs")
WRAPPER_KEYS = ("steps", "program", "calls", "tool_calls", "actions", "plan", "commands", "functions", "code")
# Keys a model adds to a call that carry no argument; dropped when arguments are written inline.
META_KEYS = frozenset({"id", "type", "index", "comment", "comments", "description", "reason", "reasoning",
                       "thought", "note", "notes", "explanation", "step", "why", "call_id"})


def looks_like_single_call(value: Any) -> bool:
    if not isinstance(value, dict):
        return False
    fn = value.get("function")
    if isinstance(fn, str) or (isinstance(fn, dict) and isinstance(fn.get("name"), str)):
        return True
    for key in FUNCTION_KEYS[1:]:
        if isinstance(value.get(key), str):
            others = set(value) - {key} - META_KEYS
            # {"name": "Cup"} alone is an argument object, not a call (the seed's runs hold such lines)
            return others <= set(ARG_KEYS) and (bool(others) or key != "name")
    return _single_key_call(value) is not None


def _single_key_call(value: dict) -> tuple[str, Any] | None:
    """{"grasp_object": {"name": "Cube1"}}: the function name as the only key."""
    if len(value) != 1:
        return None
    (key, args), = value.items()
    reserved = (*WRAPPER_KEYS, *ARG_KEYS, *FUNCTION_KEYS)
    if isinstance(key, str) and key.isidentifier() and key not in reserved and isinstance(args, dict):
        return key, args
    return None


def call_from_value(value: Any, index: int) -> Call:
    label = f"call {index + 1}"
    if isinstance(value, Call):  # already a program (e.g. from the offline planner)
        value = {"function": value.function, "args": value.args}
    if is_tool_call_object(value):
        value = tool_call_to_dict(value)
    if not isinstance(value, dict):
        raise ParseFailure(f"{label} is {kind_of(value)}, not a call object like "
                           '{"function": "grasp_object", "args": {"name": "Cube1"}}')
    fn_value = value.get("function")
    if isinstance(fn_value, dict):  # OpenAI tool call: {"type": "function", "function": {"name", "arguments"}}
        inner = dict(fn_value)
        if "id" in value:
            inner.setdefault("id", value["id"])
        value = inner
    name_key = next((k for k in FUNCTION_KEYS if isinstance(value.get(k), str)), None)
    if name_key is None:
        single = _single_key_call(value)
        if single is not None:
            return Call(single[0], _json_args(single[1], label, single[0]))
        present = next((k for k in FUNCTION_KEYS if k in value), None)
        if present is not None:
            raise ParseFailure(f"{label}: '{present}' must be the function name as a string, got "
                        f"{kind_of(value[present])}")
        raise ParseFailure(f"{label} has no 'function' name (keys: {', '.join(map(str, list(value)[:6])) or 'none'})")
    function = value[name_key].strip()
    if not function:
        raise ParseFailure(f"{label} has an empty 'function' name")
    arg_key = next((k for k in ARG_KEYS if k in value), None)
    if arg_key is not None:
        args = value[arg_key]
        if isinstance(args, str):
            args = _decode_args_string(args, label, function)
    else:  # arguments written inline next to the name
        args = {k: v for k, v in value.items() if k != name_key and k not in META_KEYS}
    return Call(function, _json_args(args, label, function))


def _decode_args_string(text: str, label: str, function: str) -> Any:
    if not text.strip():
        return {}
    try:
        return json.loads(text)
    except ValueError as e:
        where = f"line {e.lineno} column {e.colno}: {e.msg}" if isinstance(e, json.JSONDecodeError) else str(e)
        raise ParseFailure(f"{label} ({function}): its arguments string is not valid JSON ({where})") from None


def _json_args(args: Any, label: str, function: str) -> dict[str, Any]:
    if args is None:
        return {}
    if isinstance(args, (list, tuple)) and not args:
        return {}
    if not isinstance(args, dict):
        raise ParseFailure(f"{label} ({function}): arguments must be an object of name: value, got {kind_of(args)}")
    out = {}
    for k, v in args.items():
        if not isinstance(k, str):
            raise ParseFailure(f"{label} ({function}): argument names must be strings, got {k!r:.40}")
        out[k] = _json_value(v, f"{label} ({function}) argument '{k}'", 0)
    return out


def _json_value(v: Any, label: str, depth: int) -> Any:
    """A copy of `v` as plain JSON data; rejects anything else (sets, objects, cycles via depth)."""
    if depth > MAX_DEPTH:
        raise ParseFailure(f"{label} is nested deeper than {MAX_DEPTH} levels")
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if isinstance(v, (list, tuple)):
        return [_json_value(x, label, depth + 1) for x in v]
    if isinstance(v, dict):
        if not all(isinstance(k, str) for k in v):
            raise ParseFailure(f"{label} has a non-string key")
        return {k: _json_value(x, label, depth + 1) for k, x in v.items()}
    raise ParseFailure(f"{label} is not a JSON value ({type(v).__name__})")


def is_tool_call_object(x: Any) -> bool:
    """An SDK object (or dict) with .function.name, as in ChatCompletionMessage.tool_calls."""
    if isinstance(x, dict):
        fn = x.get("function")
        return isinstance(fn, dict) and isinstance(fn.get("name"), str)
    if isinstance(x, (str, bytes, list, tuple, int, float, bool)) or x is None:
        return False
    fn = getattr(x, "function", None)
    return fn is not None and isinstance(getattr(fn, "name", None), str)


def tool_call_to_dict(x: Any) -> dict[str, Any]:
    if isinstance(x, dict):
        return x
    fn = x.function
    return {"id": getattr(x, "id", None), "function": {"name": fn.name, "arguments": getattr(fn, "arguments", None)}}
