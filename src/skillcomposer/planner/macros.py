"""Use learned macros in a plan: replace runs of primitive calls that a macro's body reproduces by a macro call.

A run matches a body when each call has the same function and, with the primitives' defaults applied on both
sides, every body argument is either equal to the run's value or a ParamRef; the same ParamRef must bind the same
value everywhere. The macro call passes the bound values, leaving out those equal to the macro's own defaults, so
expanding it gives back exactly the run. Among all ways to cover the program, the fewest calls wins.
"""

from __future__ import annotations

from typing import Any

from ..program.model import Call, ParamRef
from ..program.schemas import FunctionSchema, SchemaStore

_TOL = 1e-6


def values_equal(a: Any, b: Any) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(float(a) - float(b)) <= _TOL
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(values_equal(x, y) for x, y in zip(a, b))
    return a == b


def effective_args(call: Call, store: SchemaStore) -> dict[str, Any] | None:
    """The call's arguments with the primitive's defaults filled in (None if the function is not a primitive)."""
    schema = store.get(call.function)
    if schema is None or schema.kind != "primitive":
        return None
    out = {p.name: p.default for p in schema.params if p.has_default}
    out.update(call.args)
    return out


def match_at(program: list[Call], i: int, macro: FunctionSchema, store: SchemaStore) -> Call | None:
    """The macro call that reproduces program[i : i + len(body)], or None if the body does not fit there."""
    assert macro.macro is not None
    body = macro.macro.body
    if not body or i + len(body) > len(program):
        return None
    binding: dict[str, Any] = {}
    for b, p in zip(body, program[i:i + len(body)]):
        if b.function != p.function:
            return None
        b_args = effective_args(b, store)
        p_args = effective_args(p, store)
        if b_args is None or p_args is None:
            return None
        for name in set(b_args) | set(p_args):
            bv = b_args.get(name, _MISSING)
            pv = p_args.get(name, _MISSING)
            if isinstance(bv, ParamRef):
                if pv is _MISSING:
                    return None
                if bv.name in binding and not values_equal(binding[bv.name], pv):
                    return None
                binding[bv.name] = pv
            elif bv is _MISSING or pv is _MISSING or not values_equal(bv, pv):
                return None
    args: dict[str, Any] = {}
    for param in macro.params:
        if param.name in binding:
            v = binding.pop(param.name)
            if param.has_default and values_equal(param.default, v):
                continue
            args[param.name] = v
        elif not param.has_default:
            return None
    if binding:  # a ParamRef the macro does not declare: not a macro we can call correctly
        return None
    return Call(macro.name, args)


_MISSING = object()


def apply_macros(program: list[Call], store: SchemaStore) -> list[Call]:
    """`program` with macro calls in place of the runs they reproduce (fewest calls overall; ties keep primitives)."""
    macros = [m for m in store.macros() if m.macro is not None and len(m.macro.body) >= 2]
    n = len(program)
    best: list[tuple[int, list[Call]]] = [(0, [])] * (n + 1)
    for i in range(n - 1, -1, -1):
        cost, tail = best[i + 1]
        choice = (cost + 1, [program[i]] + tail)
        for m in sorted(macros, key=lambda m: (-len(m.macro.body), m.name)):
            call = match_at(program, i, m, store)
            if call is None:
                continue
            c2, t2 = best[i + len(m.macro.body)]
            if c2 + 1 < choice[0]:
                choice = (c2 + 1, [call] + t2)
        best[i] = choice
    return best[0][1]
