"""Programs in the readable form users see: grasp_object(name='Cube1', lift_height=0.15)."""

from __future__ import annotations

from typing import Any

from .model import Call, ParamRef


def describe_value(v: Any) -> str:
    if isinstance(v, ParamRef):
        return f"<{v.name}>"
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, list):
        return "[" + ", ".join(describe_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {describe_value(x)}" for k, x in v.items()) + "}"
    return repr(v)  # strings quoted, floats exact (0.15, 1e-05)


def kind_of(v: Any) -> str:
    """What a value is, in words for an error message ("got the number 42", "got a list of 2 items"): the
    parser's and the validator's messages about a wrong value say it the same way."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return f"the boolean {'true' if v else 'false'}"
    if isinstance(v, int) and abs(v) >= 10**30:  # a hostile number is not printed whole
        return f"an integer of {v.bit_length()} bits"
    if isinstance(v, (int, float)):
        return f"the number {v!r}"
    if isinstance(v, str):
        return f"the string {v[:40]!r}"
    if isinstance(v, (list, tuple)):
        return f"a list of {len(v)} item{'s' if len(v) != 1 else ''}"
    if isinstance(v, dict):
        keys = ", ".join(repr(k)[:40] for k in list(v)[:5])
        return f"an object with keys {keys}" if keys else "an empty object"
    return f"a {type(v).__name__}"


def describe_call(call: Call) -> str:
    inner = ", ".join(f"{k}={describe_value(v)}" for k, v in call.args.items())
    return f"{call.function}({inner})"


def describe_program(program: list[Call], numbered: bool = True) -> str:
    lines = [describe_call(c) for c in program]
    if numbered:
        lines = [f"{i + 1}. {line}" for i, line in enumerate(lines)]
    return "\n".join(lines) if lines else "(empty program)"
