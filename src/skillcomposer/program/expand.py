"""Macro expansion: rewrite a program that calls macros into primitive calls only.

Each macro call binds its parameters (given arguments, else the macro parameter's default), substitutes them for
the ParamRefs in the macro body, and expands the body again, since macros may call macros. Every primitive call
in the output carries all of its arguments, in schema order, defaults filled in: the simulator and the learner
then never need to know about defaults. Cycles, unknown names and bad arguments are `ExpansionError`s; depth and
output size are bounded, so a hostile store cannot make this hang.
"""

from __future__ import annotations

from typing import Any

from .errors import SkillComposerError
from .model import Call, ParamRef
from .schemas import FunctionSchema, SchemaStore

MAX_DEPTH = 16
MAX_OUTPUT_CALLS = 5_000


class ExpansionError(SkillComposerError, ValueError):
    pass


def expand(program: list[Call], store: SchemaStore, *, max_depth: int = MAX_DEPTH,
           max_calls: int = MAX_OUTPUT_CALLS) -> list[Call]:
    if not isinstance(program, (list, tuple)):
        raise ExpansionError(f"a program must be a list of calls, got {type(program).__name__}")
    out: list[Call] = []
    work = [4 * max_calls + len(program)]  # calls visited, including macro calls that expand to nothing
    for index, call in enumerate(program):
        _expand_call(call, store, (), out, max_depth, max_calls, f"call {index + 1}", work)
    return out


def fill_defaults(call: Call, schema: FunctionSchema) -> Call:
    """The call with every parameter present, in schema order; raises ExpansionError on bad arguments."""
    if not isinstance(call.args, dict):
        raise ExpansionError(f"{call.function}: arguments must be a mapping")
    unknown = [k for k in call.args if schema.param(k) is None]
    if unknown:
        raise ExpansionError(f"{call.function}: unknown argument{'s' if len(unknown) > 1 else ''} "
                             f"{', '.join(map(repr, unknown))} (valid: {', '.join(schema.param_names) or 'none'})")
    args: dict[str, Any] = {}
    for p in schema.params:
        if p.name in call.args:
            args[p.name] = call.args[p.name]
        elif p.has_default:
            args[p.name] = p.default
        elif p.required:
            raise ExpansionError(f"{call.function}: missing required argument {p.name!r}")
        # an optional parameter without a default (foreign schemas) stays absent
    return Call(call.function, args)


def _expand_call(call: Call, store: SchemaStore, stack: tuple[str, ...], out: list[Call],
                 max_depth: int, max_calls: int, where: str, work: list[int]) -> None:
    work[0] -= 1
    if work[0] < 0:
        raise ExpansionError(f"expansion visits too many calls (limit {4 * max_calls})")
    if not isinstance(call, Call) or not isinstance(call.function, str):
        raise ExpansionError(f"{where}: not a call: {call!r:.80}")
    schema = store.get(call.function)
    if schema is None:
        inside = f" (inside {' → '.join(stack)})" if stack else ""
        raise ExpansionError(f"{where}: unknown function {call.function!r}{inside}")
    _reject_holes(call, where)
    full = fill_defaults(call, schema)
    if schema.kind != "macro":
        if len(out) >= max_calls:
            raise ExpansionError(f"expansion is longer than {max_calls} primitive calls")
        out.append(full)
        return
    if schema.name in stack:
        raise ExpansionError(f"macro cycle: {' → '.join((*stack, schema.name))}")
    if len(stack) >= max_depth:
        raise ExpansionError(f"macros nested deeper than {max_depth} levels: {' → '.join(stack)}")
    if schema.macro is None:
        raise ExpansionError(f"macro {schema.name!r} has no body")
    for step, body_call in enumerate(schema.macro.body):
        bound = Call(body_call.function,
                     {k: _substitute(v, full.args, schema.name) for k, v in body_call.args.items()})
        _expand_call(bound, store, (*stack, schema.name), out, max_depth, max_calls,
                     f"{where} ({schema.name} step {step + 1})", work)


def _substitute(value: Any, bindings: dict[str, Any], macro: str) -> Any:
    if isinstance(value, ParamRef):
        if value.name not in bindings:
            raise ExpansionError(f"macro {macro!r}: its body uses parameter {value.name!r}, which it does not "
                                 f"declare or was not given")
        return bindings[value.name]
    if isinstance(value, list):
        return [_substitute(v, bindings, macro) for v in value]
    if isinstance(value, dict):
        return {k: _substitute(v, bindings, macro) for k, v in value.items()}
    return value


def _reject_holes(call: Call, where: str) -> None:
    """A ParamRef left in a program (outside a macro body) has nothing to fill it."""
    for k, v in call.args.items() if isinstance(call.args, dict) else ():
        if _has_hole(v, 0):
            raise ExpansionError(f"{where}: argument {k!r} of {call.function} is an unfilled macro parameter")


def _has_hole(v: Any, depth: int) -> bool:
    if isinstance(v, ParamRef):
        return True
    if depth > 32:
        return False
    if isinstance(v, list):
        return any(_has_hole(x, depth + 1) for x in v)
    if isinstance(v, dict):
        return any(_has_hole(x, depth + 1) for x in v.values())
    return False
