"""Binding a primitive call's arguments against program/primitives.json, the one source of their types, ranges
and defaults.

The validator tells the coder what primitives.json allows; the simulator binds with the same schemas here, so a
validated program can never fail the dry run on an argument range, and nobody re-declares a default.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

from .schemas import FunctionSchema, Param, load_primitives
from .validate import _range_problem


@lru_cache(maxsize=1)
def _schemas() -> dict[str, FunctionSchema]:
    return {s.name: s for s in load_primitives()}


def primitive_names() -> list[str]:
    return list(_schemas())


def param(function: str, name: str) -> Param:
    """The schema's parameter (KeyError if the primitive or the parameter does not exist)."""
    p = _schemas()[function].param(name)
    if p is None:
        raise KeyError(f"{function}.{name}")
    return p


def default(function: str, name: str) -> Any:
    p = param(function, name)
    if not p.has_default:
        raise KeyError(f"{function}.{name} has no default")
    return p.default


def maximum(function: str, name: str) -> float:
    p = param(function, name)
    hi = p.maximum if p.maximum is not None else p.exclusive_maximum
    if hi is None:
        raise KeyError(f"{function}.{name} has no maximum")
    return float(hi)


def bind(function: str, raw: dict[str, Any]) -> tuple[dict[str, Any], str | None]:
    """Every parameter of `function` with its value (defaults filled in), or a clear problem."""
    schema = _schemas().get(function)
    if schema is None:
        return {}, f"unknown primitive {function!r}; the primitives are {', '.join(_schemas())}"
    extra = set(raw) - set(schema.param_names)
    if extra:
        return {}, (f"{function}: unknown argument(s) {', '.join(sorted(extra))}; it takes "
                    f"{', '.join(schema.param_names) or 'none'}")
    out: dict[str, Any] = {}
    for p in schema.params:
        if p.name not in raw or (raw[p.name] is None and p.has_default):
            if not p.has_default:
                return {}, f"{function}: missing required argument {p.name!r}"
            out[p.name] = p.default
            continue
        value, problem = _one(function, p, raw[p.name])
        if problem:
            return {}, problem
        out[p.name] = value
    return out, None


def _one(function: str, p: Param, v: Any) -> tuple[Any, str | None]:
    if p.type in ("number", "integer"):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return None, f"{function}: {p.name} must be a finite number, got {v!r}"
        problem = _range_problem(p, v)
        if problem:
            return None, f"{function}: {p.name} = {v:g} is {problem}"
        return (int(v) if p.type == "integer" else float(v)), None
    if p.type == "boolean":
        if not isinstance(v, bool):
            return None, f"{function}: {p.name} must be true or false, got {v!r}"
        return v, None
    if not isinstance(v, str):
        return None, f"{function}: {p.name} must be a string, got {v!r}"
    return v, None
