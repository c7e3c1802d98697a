"""Macro expansion: primitives only, arguments substituted, defaults applied; errors instead of hangs."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from program_strategies import STORE, strict_program

from skillcomposer.program.expand import ExpansionError, expand, fill_defaults
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore


def macro(name, params, body) -> FunctionSchema:
    return FunctionSchema(name, f"test macro {name}", tuple(params), kind="macro", macro=MacroDef(tuple(body)))


PICK_PLACE = macro("pick_place", [Param("obj", "string", required=True), Param("dest", "string", required=True),
                                  Param("h", "number", default=0.3)], [
    Call("move_to_object", {"name": ParamRef("obj")}),
    Call("grasp_object", {"name": ParamRef("obj"), "lift_height": ParamRef("h")}),
    Call("move_to_object", {"name": ParamRef("dest"), "offset_z": 0.2}),
    Call("release_object", {}),
])
TIDY = macro("tidy", [Param("a", "string", required=True), Param("b", "string", default="Plate")], [
    Call("pick_place", {"obj": ParamRef("a"), "dest": ParamRef("b")}),
    Call("get_info", {"name": ParamRef("a")}),
])


def store_with(*macros: FunctionSchema) -> SchemaStore:
    store = STORE.copy()
    for m in macros:
        store.add(m)
    return store


STORE_M = store_with(PICK_PLACE, TIDY)


def full(function: str, **args) -> Call:
    return fill_defaults(Call(function, args), STORE.get(function))


# The hand-inlined meaning of each macro, written out independently of expand().
def inline_pick_place(obj, dest, h=0.3):
    return [full("move_to_object", name=obj), full("grasp_object", name=obj, lift_height=h),
            full("move_to_object", name=dest, offset_z=0.2), full("release_object")]


def inline_tidy(a, b="Plate"):
    return inline_pick_place(a, b) + [full("get_info", name=a)]


def test_primitives_get_every_argument_in_schema_order():
    out = expand([Call("move_to_object", {"duration": 1.0, "name": "Cube1"})], STORE)
    assert out == [Call("move_to_object", {"name": "Cube1", "offset_x": 0.0, "offset_y": 0.0, "offset_z": 0.1,
                                           "duration": 1.0})]
    assert list(out[0].args) == ["name", "offset_x", "offset_y", "offset_z", "duration"]


def test_macro_arguments_and_macro_defaults():
    assert expand([Call("pick_place", {"obj": "Cube1", "dest": "Plate"})], STORE_M) == inline_pick_place("Cube1", "Plate")
    assert expand([Call("pick_place", {"obj": "A", "dest": "B", "h": 0.05})], STORE_M) == inline_pick_place("A", "B", 0.05)


def test_nested_macros():
    assert expand([Call("tidy", {"a": "Cube1"})], STORE_M) == inline_tidy("Cube1")


def test_param_refs_inside_nested_values_are_substituted():
    store = STORE.copy()
    store.add(FunctionSchema("f", "takes a list", (Param("v", "string", required=False, default=None),)))
    store.add(macro("m", [Param("x", "number", required=True)], [Call("f", {"v": [ParamRef("x"), {"k": ParamRef("x")}]})]))
    assert expand([Call("m", {"x": 2})], store) == [Call("f", {"v": [2, {"k": 2}]})]


@pytest.mark.parametrize("program, store, match", [
    ([Call("fly", {})], STORE, "call 1: unknown function 'fly'"),
    ([Call("pick_place", {"obj": "A"})], STORE_M, "missing required argument 'dest'"),
    ([Call("pick_place", {"obj": "A", "dest": "B", "speed": 1})], STORE_M, "unknown argument 'speed'"),
    ([Call("grasp_object", {"name": ParamRef("obj")})], STORE, "unfilled macro parameter"),
    ("not a program", STORE, "must be a list"),
])
def test_bad_programs(program, store, match):
    with pytest.raises(ExpansionError, match=match):
        expand(program, store)


def test_unknown_function_inside_a_macro_says_where():
    store = store_with(macro("m", [], [Call("get_info", {}), Call("teleport", {})]))
    with pytest.raises(ExpansionError, match=r"call 2 \(m step 2\): unknown function 'teleport' \(inside m\)"):
        expand([Call("get_info", {}), Call("m", {})], store)


def test_body_refers_to_undeclared_parameter():
    store = store_with(macro("m", [], [Call("grasp_object", {"name": ParamRef("ghost")})]))
    with pytest.raises(ExpansionError, match="parameter 'ghost'"):
        expand([Call("m", {})], store)


def test_cycles_are_errors():
    store = store_with(macro("a", [], [Call("b", {})]), macro("b", [], [Call("get_info", {}), Call("a", {})]))
    with pytest.raises(ExpansionError, match="macro cycle: a → b → a"):
        expand([Call("a", {})], store)
    selfish = store_with(macro("s", [], [Call("s", {})]))
    with pytest.raises(ExpansionError, match="macro cycle: s → s"):
        expand([Call("s", {})], selfish)


def test_exponential_macros_are_bounded():
    # m0 calls m1 twice, ..., m19 calls get_info: 2**20 calls if unbounded.
    macros = [macro(f"m{i}", [], [Call(f"m{i + 1}", {})] * 2) for i in range(20)]
    macros.append(macro("m20", [], [Call("get_info", {})]))
    with pytest.raises(ExpansionError, match="longer than|too many|deeper"):
        expand([Call("m0", {})], store_with(*macros))
    empty = [macro(f"e{i}", [], [Call(f"e{i + 1}", {})] * 2) for i in range(14)] + [macro("e14", [], [])]
    with pytest.raises(ExpansionError, match="too many"):
        expand([Call("e0", {})], store_with(*empty))


def test_depth_is_bounded():
    chain = [macro(f"c{i}", [], [Call(f"c{i + 1}", {})]) for i in range(30)] + [macro("c30", [], [Call("get_info", {})])]
    with pytest.raises(ExpansionError, match="deeper than"):
        expand([Call("c0", {})], store_with(*chain))


names = st.sampled_from(["Cube1", "Banana 1", "Plate", "é"])
heights = st.one_of(st.none(), st.floats(0, 1), st.integers(0, 1))
steps = st.one_of(
    st.tuples(st.just("pick_place"), names, names, heights),
    st.tuples(st.just("tidy"), names, st.one_of(st.none(), names)),
    st.tuples(st.just("grasp"), names, heights),
    st.tuples(st.just("info"), st.one_of(st.none(), names)),
)


@given(st.lists(steps, min_size=1, max_size=8))
@settings(max_examples=150, deadline=None)
def test_expansion_equals_the_hand_inlined_program(plan):
    program, inlined = [], []
    for step in plan:
        kind = step[0]
        if kind == "pick_place":
            _, obj, dest, h = step
            args = {"obj": obj, "dest": dest, **({} if h is None else {"h": h})}
            program.append(Call("pick_place", args))
            inlined += inline_pick_place(obj, dest, *([] if h is None else [h]))
        elif kind == "tidy":
            _, a, b = step
            program.append(Call("tidy", {"a": a, **({} if b is None else {"b": b})}))
            inlined += inline_tidy(a, *([] if b is None else [b]))
        elif kind == "grasp":
            _, obj, h = step
            args = {"name": obj, **({} if h is None else {"lift_height": h})}
            program.append(Call("grasp_object", args))
            inlined.append(full("grasp_object", **args))
        else:
            args = {} if step[1] is None else {"name": step[1]}
            program.append(Call("get_info", args))
            inlined.append(full("get_info", **args))
    out = expand(program, STORE_M)
    assert strict_program(out) == strict_program(inlined)
    assert all(STORE_M.get(c.function).kind == "primitive" for c in out)
    assert expand(out, STORE_M) == out  # idempotent on primitive programs
