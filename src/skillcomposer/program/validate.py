"""Static checks of a program against the schemas and (optionally) the current scene, before anything runs.

Every problem is one line a coder LLM can act on ("call 2 (grasp_object): no object named 'banana1' in the
scene; did you mean 'Banana1'?"). All problems come back at once, and `validate` never raises: whatever is
passed in, junk included, the answer is a list of problems. Macro calls are checked against the macro's own
schema and then, expanded, as the primitive calls they become (so a macro argument that lands out of range or a
constant object name the scene lacks is caught too).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .describe import kind_of
from .expand import ExpansionError, expand
from .model import Call, ParamRef
from .schemas import FunctionSchema, Param, SchemaStore

MAX_PROBLEMS = 40
# Absolute-target primitives: (coordinate argument names, name of the flag that makes them offsets).
WORKSPACE_TARGETS = {"move_to_position": (("x", "y", "z"), "relative")}
_TYPE_WORDS = {"string": "a string", "number": "a number", "integer": "a whole number (integer)",
               "boolean": "true or false"}


@dataclass(frozen=True)
class SceneFacts:
    """What the validator may know about the scene: object names, workspace box (metres), extra targets."""

    object_names: tuple[str, ...]
    workspace_lo: tuple[float, float, float] | None = None
    workspace_hi: tuple[float, float, float] | None = None
    extra_targets: tuple[str, ...] = ("mouth",)

    def __post_init__(self) -> None:
        object.__setattr__(self, "object_names", tuple(self.object_names))
        object.__setattr__(self, "extra_targets", tuple(self.extra_targets))
        for attr in ("workspace_lo", "workspace_hi"):
            v = getattr(self, attr)
            if v is not None:
                object.__setattr__(self, attr, tuple(float(x) for x in v))


@dataclass(frozen=True)
class Problem:
    """`index` is the 0-based call index (None for whole-program problems); `kind` is a stable tag for code."""

    index: int | None
    function: str | None
    message: str
    kind: str = ""

    def __str__(self) -> str:
        if self.index is None:
            return self.message
        fn = f" ({self.function})" if self.function else ""
        return f"call {self.index + 1}{fn}: {self.message}"


def validate(program: Any, store: SchemaStore, facts: SceneFacts | None = None,
             max_calls: int = 60) -> list[Problem]:
    problems: list[Problem] = []
    try:
        _validate(program, store, facts, max_calls, problems)
    except Exception as e:  # noqa: BLE001 -- a bug here must not take the loop down; report it as a problem
        problems.append(Problem(None, None, f"internal validator error ({type(e).__name__}: {e}); "
                                            "the program could not be fully checked", "internal"))
    if len(problems) > MAX_PROBLEMS:
        extra = len(problems) - MAX_PROBLEMS
        problems = problems[:MAX_PROBLEMS] + [Problem(None, None, f"... and {extra} more problems", "more")]
    return problems


def _validate(program: Any, store: SchemaStore, facts: SceneFacts | None, max_calls: int,
              problems: list[Problem]) -> None:
    if not isinstance(program, (list, tuple)):
        problems.append(Problem(None, None, f"a program must be a list of calls, got {kind_of(program)}",
                                "not_a_program"))
        return
    if not program:
        problems.append(Problem(None, None, "the program is empty: give at least one call", "empty"))
        return
    if len(program) > max_calls:
        problems.append(Problem(None, None, f"the program has {len(program)} calls; the limit is {max_calls}: "
                                            "use fewer calls (a macro can do a repeated part)", "too_long"))
    for index, call in enumerate(program[: max_calls * 2]):
        function = call.function if isinstance(call, Call) and isinstance(call.function, str) else None
        for kind, message in _check_call(call, store, facts, macro_ok=True):
            problems.append(Problem(index, function, message, kind))
            if len(problems) > MAX_PROBLEMS:
                return


def _check_call(call: Any, store: SchemaStore, facts: SceneFacts | None, macro_ok: bool) -> list[tuple[str, str]]:
    if not isinstance(call, Call):
        return [("not_a_call", (f"not a call ({kind_of(call)}); each call is "
                                '{"function": name, "args": {...}}'))]
    if not isinstance(call.function, str) or not call.function:
        return [("unknown_function", f"the function name must be a non-empty string, got {kind_of(call.function)}")]
    schema = store.get(call.function)
    if schema is None:
        return [("unknown_function", _unknown_function(call.function, store))]
    if not isinstance(call.args, dict):
        return [("bad_args", f"arguments must be an object of name: value, got {kind_of(call.args)}")]
    found: list[tuple[str, str]] = []
    for key in call.args:
        if not isinstance(key, str):
            found.append(("unknown_argument", f"argument names must be strings, got {kind_of(key)}"))
        elif schema.param(key) is None:
            found.append(("unknown_argument", _unknown_argument(key, schema)))
    for p in schema.params:
        if p.name not in call.args:
            if p.required:
                found.append(("missing_argument", f"missing required argument '{p.name}' ({p.type})"))
            continue
        found.extend(_check_value(p, call.args[p.name], facts))
    if not found:
        found.extend(_check_workspace(call, schema, facts))
    if not found and schema.kind == "macro" and macro_ok:
        found.extend(_check_expansion(call, store, facts))
    return found


def _check_expansion(call: Call, store: SchemaStore, facts: SceneFacts | None) -> list[tuple[str, str]]:
    try:
        steps = expand([call], store)
    except ExpansionError as e:
        return [("bad_macro", f"cannot expand this macro: {e}")]
    out = []
    for step, prim in enumerate(steps):
        for kind, message in _check_call(prim, store, facts, macro_ok=False):
            out.append((kind, f"inside the macro, step {step + 1} {prim.function}: {message}"))
    return out


# ---------------------------------------------------------------- single values


def _check_value(p: Param, v: Any, facts: SceneFacts | None) -> list[tuple[str, str]]:
    where = f"argument '{p.name}'"
    if isinstance(v, ParamRef):
        return [("wrong_type", f"{where} is an unfilled macro parameter <{v.name}>; give a value")]
    if v is None:
        if p.nullable:
            return []
        alt = f" or leave it out to use the default {_show(p.default)}" if p.has_default else ""
        return [("wrong_type", f"{where} is null; give {_TYPE_WORDS.get(p.type, p.type)}{alt}")]
    type_problem = _type_problem(p, v)
    if type_problem:
        return [("wrong_type", f"{where} must be {_TYPE_WORDS.get(p.type, p.type)}, got {type_problem}")]
    if p.enum is not None and not any(_same_value(v, e) for e in p.enum):
        return [("bad_enum", f"{where} must be one of {', '.join(_show(e) for e in p.enum)}, got {_show(v)}")]
    if isinstance(v, float) and not math.isfinite(v):
        return [("bad_number", f"{where} must be a finite number, got {v!r}")]
    if p.type in ("number", "integer"):
        range_problem = _range_problem(p, v)
        if range_problem:
            return [("bad_number", f"{where} = {_show(v)} is {range_problem}")]
    if p.type == "string" and p.refers_to:
        return _check_object_name(p, v, facts)
    return []


def _type_problem(p: Param, v: Any) -> str | None:
    """What is wrong with v's type for p (None when it fits)."""
    if p.type == "string":
        return None if isinstance(v, str) else kind_of(v)
    if p.type == "boolean":
        if isinstance(v, bool):
            return None
        if isinstance(v, str) and v.strip().lower() in ("true", "false"):
            return f"{kind_of(v)} (write {v.strip().lower()} without quotes)"
        return kind_of(v)
    if p.type in ("number", "integer"):
        if isinstance(v, bool):
            return kind_of(v)
        if isinstance(v, str):
            try:
                as_number = float(v)
            except ValueError:
                return kind_of(v)
            return f"{kind_of(v)} (write {as_number!r} without quotes)"
        if p.type == "number":
            return None if isinstance(v, (int, float)) else kind_of(v)
        if isinstance(v, int):
            return None
        if isinstance(v, float) and math.isfinite(v) and v.is_integer():
            return f"{v!r} (write {int(v)} without the decimal point)"
        return kind_of(v)
    return None  # an unknown schema type: nothing to check against


def _range_problem(p: Param, v: float) -> str | None:
    lo, hi = p.minimum, p.maximum
    xlo, xhi = p.exclusive_minimum, p.exclusive_maximum
    bad = ((lo is not None and v < lo) or (hi is not None and v > hi)
           or (xlo is not None and v <= xlo) or (xhi is not None and v >= xhi))
    if not bad:
        return None
    low = f"more than {_show(xlo)}" if xlo is not None else (f"at least {_show(lo)}" if lo is not None else "")
    high = f"less than {_show(xhi)}" if xhi is not None else (f"at most {_show(hi)}" if hi is not None else "")
    return f"out of range: it must be {' and '.join(x for x in (low, high) if x)}"


def _same_value(a: Any, b: Any) -> bool:
    # True == 1 in Python; an enum of numbers must not accept a boolean, nor vice versa.
    return type(a) is type(b) and a == b or (
        isinstance(a, (int, float)) and isinstance(b, (int, float))
        and not isinstance(a, bool) and not isinstance(b, bool) and a == b)


# ---------------------------------------------------------------- scene facts


def _check_object_name(p: Param, name: str, facts: SceneFacts | None) -> list[tuple[str, str]]:
    where = f"argument '{p.name}'"
    if not name.strip():
        return [("unknown_object", f"{where} is empty; give an object name as get_info reports it")]
    if facts is None:
        return []
    objects = list(facts.object_names)
    targets = list(facts.extra_targets)
    if p.refers_to == "object_query":
        low = name.lower()
        if any(low in o.lower() for o in objects + targets):
            return []
        pool = objects + targets
    elif p.refers_to == "object_or_target":
        if name in objects or name in targets:
            return []
        pool = objects + targets
    else:  # "object": something that can be picked up
        if name in objects:
            return []
        if name in targets:
            return [("unknown_object", (f"'{name}' is not an object that can be picked up; "
                                        f"objects: {_listing(objects)}"))]
        pool = objects
    return [("unknown_object", f"no object named {name!r} in the scene; {_suggest(name, pool)}")]


def _suggest(name: str, pool: Sequence[str]) -> str:
    low = name.lower()
    exact = [c for c in pool if c.lower() == low]
    if len(exact) == 1:  # only the case is wrong
        return f"did you mean {exact[0]!r}?"
    contains = [c for c in pool if low in c.lower() or (len(c) >= 3 and c.lower() in low)]
    lowered = {c.lower(): c for c in pool}
    close = [lowered[c] for c in difflib.get_close_matches(low, list(lowered), n=3, cutoff=0.6)]
    picks = list(dict.fromkeys(exact + contains + close))[:4]
    if len(picks) == 1:
        return f"did you mean {picks[0]!r}?"
    if picks:
        return f"did you mean one of {', '.join(map(repr, picks))}?"
    return f"objects in the scene: {_listing(pool)}"


def _check_workspace(call: Call, schema: FunctionSchema, facts: SceneFacts | None) -> list[tuple[str, str]]:
    spec = WORKSPACE_TARGETS.get(call.function)
    if spec is None or facts is None or facts.workspace_lo is None or facts.workspace_hi is None:
        return []
    axes, relative_flag = spec
    relative_param = schema.param(relative_flag)
    relative = call.args.get(relative_flag, relative_param.default if relative_param and
                             relative_param.has_default else False)
    if relative is not False:
        return []
    out = []
    for k, axis in enumerate(axes):
        v = call.args.get(axis)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            lo, hi = facts.workspace_lo[k], facts.workspace_hi[k]
            if not lo <= v <= hi:
                out.append(("out_of_workspace",
                            (f"absolute target {axis} = {_show(v)} is outside the workspace ({axis} from "
                             f"{_show(lo)} to {_show(hi)} m); give a point inside it, or relative=true for "
                             "an offset from the gripper")))
    return out


# ---------------------------------------------------------------- messages


def _unknown_function(name: str, store: SchemaStore) -> str:
    names = store.names
    low = {n.lower(): n for n in names}
    picks = [low[name.lower()]] if name.lower() in low else []
    picks += difflib.get_close_matches(name, names, n=3, cutoff=0.6)
    picks = list(dict.fromkeys(picks))
    hint = f"did you mean {' or '.join(map(repr, picks))}? " if picks else ""
    return f"unknown function {name[:60]!r}; {hint}available: {_listing(names)}"


def _unknown_argument(key: str, schema: FunctionSchema) -> str:
    names = schema.param_names
    low = key.lower()
    picks = [n for n in names if n.lower() == low or (len(low) >= 3 and (n.startswith(low) or low in n))]
    picks = list(dict.fromkeys(picks + difflib.get_close_matches(key, names, n=2, cutoff=0.6)))[:3]
    hint = f"did you mean {' or '.join(map(repr, picks))}? " if picks else ""
    valid = ", ".join(names) if names else "none (call it with no arguments)"
    return f"unknown argument {key[:60]!r}; {hint}valid arguments: {valid}"


def _listing(names: Sequence[str], limit: int = 20) -> str:
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names) - limit} more)" if len(names) > limit else "") if names else "none"


def _show(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return repr(v[:60])
    if isinstance(v, int):
        return str(v) if abs(v) < 10**30 else f"an integer of {v.bit_length()} bits"
    return kind_of(v)
