"""Hypothesis strategies and helpers shared by the tests of `skillcomposer.program`."""

from __future__ import annotations

import math
from typing import Any

from hypothesis import strategies as st

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import FunctionSchema, Param, SchemaStore
from skillcomposer.program.validate import SceneFacts

STORE = SchemaStore()
FACTS = SceneFacts(("Cube1", "Banana 2", "Plate", "can_red"), (-0.6, -0.4, 0.70), (0.6, 0.4, 1.5),
                   extra_targets=("mouth",))

# Any text, including spaces, quotes, parens, '#', '$', '%', ':' and non-ASCII (but no lone surrogates, which
# JSON text written by a model cannot hold either).
any_text = st.text(st.characters(blacklist_categories=("Cs",)), max_size=20)
tricky_text = st.one_of(any_text, st.sampled_from(["Banana 1", "cube", "(x)", "#0", "$1", "s:x", "null", "%41",
                                                   "a\"b", "then", "END", "é 🍌", "", " ", "0.50"]))
finite_floats = st.floats(allow_nan=False, allow_infinity=False)
json_scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20), finite_floats, tricky_text)
json_values = st.recursive(json_scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(tricky_text, inner, max_size=4)), max_leaves=12)


def value_for(p: Param) -> st.SearchStrategy[Any]:
    """Any value of the parameter's type (not only sane ones): exercises exactness, not validity."""
    base = {"string": tricky_text, "number": st.one_of(finite_floats, st.integers(-10**6, 10**6)),
            "integer": st.integers(-10**9, 10**9), "boolean": st.booleans()}.get(p.type, json_values)
    return st.one_of(base, st.none()) if p.nullable else base


@st.composite
def calls(draw, store: SchemaStore = STORE, value=value_for, names: list[str] | None = None) -> Call:
    schema: FunctionSchema = draw(st.sampled_from(names or [s.name for s in store]))
    schema = store.get(schema) if isinstance(schema, str) else schema
    args = {}
    for p in schema.params:
        if p.required or draw(st.booleans()):
            args[p.name] = draw(value(p))
    return Call(schema.name, args)


def programs(store: SchemaStore = STORE, min_size: int = 1, max_size: int = 8, value=value_for,
             names: list[str] | None = None):
    return st.lists(calls(store, value, names), min_size=min_size, max_size=max_size)


def sane_value(p: Param, call_args: dict[str, Any] | None = None) -> st.SearchStrategy[Any]:
    """A value the validator must accept, in the scene FACTS."""
    if p.refers_to == "object":
        return st.sampled_from(FACTS.object_names)
    if p.refers_to == "object_or_target":
        return st.sampled_from(FACTS.object_names + FACTS.extra_targets)
    if p.refers_to == "object_query":
        return st.one_of(st.none(), st.sampled_from(["cube", "Banana", "plate", "can_red"]))
    if p.type == "boolean":
        return st.booleans()
    if p.type == "string":
        return tricky_text
    if p.type in ("number", "integer"):
        lo = p.minimum if p.minimum is not None else -1.0
        hi = p.maximum if p.maximum is not None else 1.0
        if p.exclusive_minimum is not None:
            lo = max(lo, p.exclusive_minimum + 1e-3)
        ints = st.integers(math.ceil(lo), math.floor(hi))
        return ints if p.type == "integer" else st.one_of(st.floats(lo, hi), ints)
    return st.none()


@st.composite
def sane_calls(draw) -> Call:
    schema = draw(st.sampled_from(STORE.primitives()))
    args = {}
    for p in schema.params:
        if p.required or draw(st.booleans()):
            args[p.name] = draw(sane_value(p))
    if schema.name == "move_to_position" and args.get("relative", False) is False:
        for k, axis in enumerate("xyz"):
            args[axis] = draw(st.floats(FACTS.workspace_lo[k], FACTS.workspace_hi[k]))
    return Call(schema.name, args)


def strict(v: Any) -> Any:
    """A form of a value where 1, 1.0, True, -0.0 and 0.0 all differ (Python's == conflates them)."""
    if isinstance(v, Call):
        return ("call", v.function, tuple(sorted((k, strict(x)) for k, x in v.args.items())))
    if isinstance(v, bool):
        return ("bool", v)
    if isinstance(v, int):
        return ("int", v)
    if isinstance(v, float):
        return ("float", repr(v))
    if isinstance(v, list):
        return ("list", tuple(strict(x) for x in v))
    if isinstance(v, dict):
        return ("dict", tuple((k, strict(x)) for k, x in v.items()))
    return (type(v).__name__, v)


def strict_program(program: list[Call]) -> list[Any]:
    return [strict(c) for c in program]
