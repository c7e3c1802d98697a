"""The static validator: specific, actionable problems; all at once; never an exception."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from program_strategies import FACTS, STORE, json_values, sane_calls

from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore
from skillcomposer.program.validate import MAX_PROBLEMS, Problem, SceneFacts, validate

OK_PROGRAM = [
    Call("get_info", {}),
    Call("move_to_object", {"name": "Cube1", "offset_z": 0.1}),
    Call("grasp_object", {"name": "Cube1", "lift_height": 0.15}),
    Call("move_to_object", {"name": "mouth"}),
    Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 1.0}),
    Call("move_to_position", {"x": 2.5, "y": 0.0, "z": -0.2, "relative": True}),
    Call("release_object", {"lift_before_release": True, "lift_height": 0.1}),
]


def messages(program, store=STORE, facts=FACTS, **kw) -> list[str]:
    return [str(p) for p in validate(program, store, facts, **kw)]


def one(program, store=STORE, facts=FACTS, **kw) -> str:
    found = messages(program, store, facts, **kw)
    assert len(found) == 1, found
    return found[0]


def test_valid_program_has_no_problems():
    assert validate(OK_PROGRAM, STORE, FACTS) == []
    assert validate(OK_PROGRAM, STORE) == []


def test_unknown_function_suggests_close_names():
    assert one([Call("grab_object", {"name": "Cube1"})]).startswith(
        "call 1 (grab_object): unknown function 'grab_object'; did you mean 'grasp_object'")
    assert "did you mean 'get_info'" in one([Call("Get_Info", {})])


def test_unknown_argument_suggests_close_names():
    msg = one([Call("grasp_object", {"name": "Cube1", "lift": 0.2})])
    assert msg == ("call 1 (grasp_object): unknown argument 'lift'; did you mean 'lift_height'? "
                   "valid arguments: name, lift_height")


def test_missing_required_argument():
    assert one([Call("move_to_position", {"x": 0.1, "y": 0.0})]) == \
        "call 1 (move_to_position): missing required argument 'z' (number)"


@pytest.mark.parametrize("args, expected", [
    ({"x": "0.1"}, "argument 'x' must be a number, got the string '0.1' (write 0.1 without quotes)"),
    ({"x": True}, "argument 'x' must be a number, got the boolean true"),
    ({"x": [0.1]}, "argument 'x' must be a number, got a list of 1 item"),
    ({"x": None}, "argument 'x' is null; give a number"),
    ({"relative": "true"}, "argument 'relative' must be true or false, got the string 'true' (write true without"),
    ({"relative": 1}, "argument 'relative' must be true or false, got the number 1"),
])
def test_wrong_types(args, expected):
    call = Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 1.0, **args})
    assert expected in one([call])


def test_ints_are_numbers():
    assert validate([Call("move_to_position", {"x": 0, "y": 0, "z": 1})], STORE, FACTS) == []


def _store_with(*params: Param) -> SchemaStore:
    store = STORE.copy()
    store.add(FunctionSchema("f", "test function", tuple(params)))
    return store


def test_integers_refuse_floats_and_bools():
    store = _store_with(Param("n", "integer", required=True))
    assert validate([Call("f", {"n": 3})], store) == []
    assert "must be a whole number (integer), got 3.0 (write 3 without the decimal point)" in one(
        [Call("f", {"n": 3.0})], store)
    assert "got the number 2.5" in one([Call("f", {"n": 2.5})], store)
    assert "got the boolean true" in one([Call("f", {"n": True})], store)


def test_enums_are_type_strict():
    store = _store_with(Param("mode", "string", required=True, enum=("fast", "slow")),
                        Param("k", "integer", default=1, enum=(1, 2)))
    assert validate([Call("f", {"mode": "fast", "k": 2})], store) == []
    assert "argument 'mode' must be one of 'fast', 'slow', got 'FAST'" in one([Call("f", {"mode": "FAST"})], store)
    assert "must be a whole number" in one([Call("f", {"mode": "fast", "k": True})], store)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_numbers(value):
    msg = one([Call("grasp_object", {"name": "Cube1", "lift_height": value})])
    assert "argument 'lift_height' must be a finite number" in msg


@pytest.mark.parametrize("call, expected", [
    (Call("grasp_object", {"name": "Cube1", "lift_height": 5.0}), "'lift_height' = 5.0 is out of range"),
    (Call("grasp_object", {"name": "Cube1", "lift_height": -0.1}), "at least 0.0 and at most 0.5"),
    (Call("move_to_object", {"name": "Cube1", "duration": 0}), ("'duration' = 0 is out of range: it must be more "
                                                                 "than 0.0 and at most 60.0")),
    (Call("move_to_object", {"name": "Cube1", "duration": 3600.0}), "'duration' = 3600.0"),
    (Call("move_to_object", {"name": "Cube1", "offset_x": -40}), "'offset_x' = -40"),
    (Call("move_to_position", {"x": 10**400, "y": 0, "z": 0, "relative": True}), "an integer of 1329 bits"),
])
def test_absurd_numbers(call, expected):
    assert expected in one([call])


def test_absolute_target_outside_workspace():
    msg = one([Call("move_to_position", {"x": 0.1, "y": 0.9, "z": 1.0})])
    assert msg.startswith("call 1 (move_to_position): absolute target y = 0.9 is outside the workspace "
                          "(y from -0.4 to 0.4 m)")
    # offsets are not positions; without facts there is no workspace to check against
    assert validate([Call("move_to_position", {"x": 0.1, "y": 0.9, "z": 0.2, "relative": True})], STORE, FACTS) == []
    assert validate([Call("move_to_position", {"x": 0.1, "y": 0.9, "z": 1.0})], STORE) == []


def test_unknown_object_names_get_the_nearest_real_names():
    assert one([Call("grasp_object", {"name": "cube1"})]).endswith(
        "no object named 'cube1' in the scene; did you mean 'Cube1'?")
    assert "did you mean 'Banana 2'?" in one([Call("grasp_object", {"name": "Banana2"})])
    two = SceneFacts(("Banana1", "Banana2"), extra_targets=())
    assert one([Call("grasp_object", {"name": "banana1"})], facts=two).endswith("did you mean 'Banana1'?")
    assert one([Call("grasp_object", {"name": "banana"})], facts=two).endswith(
        "did you mean one of 'Banana1', 'Banana2'?")
    assert "objects in the scene: Cube1, Banana 2, Plate, can_red" in one([Call("grasp_object", {"name": "Xylophone"})])
    assert "'mouth' is not an object that can be picked up" in one([Call("grasp_object", {"name": "mouth"})])
    assert "is empty" in one([Call("grasp_object", {"name": " "})])


def test_extra_targets_depend_on_the_scene():
    no_person = SceneFacts(FACTS.object_names, FACTS.workspace_lo, FACTS.workspace_hi, extra_targets=())
    assert "no object named 'mouth'" in one([Call("move_to_object", {"name": "mouth"})], facts=no_person)


def test_get_info_takes_partial_names():
    assert validate([Call("get_info", {"name": "banana"}), Call("get_info", {"name": None})], STORE, FACTS) == []
    assert "no object named 'apple'" in one([Call("get_info", {"name": "apple"})])


def test_empty_and_too_long_programs():
    assert messages([]) == ["the program is empty: give at least one call"]
    msg = messages([Call("get_info", {})] * 61)
    assert msg == ["the program has 61 calls; the limit is 60: use fewer calls (a macro can do a repeated part)"]
    assert validate([Call("get_info", {})] * 5, STORE, max_calls=4)[0].kind == "too_long"


def test_all_problems_at_once_with_indices():
    program = [Call("get_info", {}), Call("grab", {}), Call("grasp_object", {"name": "x", "lift_height": "hi"})]
    found = validate(program, STORE, FACTS)
    assert [(p.index, p.kind) for p in found] == [(1, "unknown_function"), (2, "unknown_object"), (2, "wrong_type")]


def test_problem_count_is_capped():
    found = validate([Call("nope", {})] * 60, STORE, FACTS)
    assert len(found) == MAX_PROBLEMS + 1 and found[-1].message.startswith("... and ")


# ------------------------------------------------------------------ macros

PICK = FunctionSchema(
    "pick", "move to an object and grasp it",
    (Param("obj", "string", required=True, refers_to="object"), Param("h", "number", default=0.2)),
    kind="macro",
    macro=MacroDef((Call("move_to_object", {"name": ParamRef("obj")}),
                    Call("grasp_object", {"name": ParamRef("obj"), "lift_height": ParamRef("h")}))))
PICK_PLATE = FunctionSchema("pick_plate", "grasp the plate", (), kind="macro",
                            macro=MacroDef((Call("grasp_object", {"name": "Plate2"}),)))


def macro_store() -> SchemaStore:
    store = STORE.copy()
    store.add(PICK)
    store.add(PICK_PLATE)
    return store


def test_macro_calls_are_checked_against_the_macro_schema():
    store = macro_store()
    assert validate([Call("pick", {"obj": "Cube1"})], store, FACTS) == []
    assert "unknown argument 'name'" in one([Call("pick", {"name": "Cube1", "obj": "Cube1"})], store)
    assert "missing required argument 'obj'" in one([Call("pick", {})], store)
    assert "did you mean 'Cube1'" in one([Call("pick", {"obj": "cube1"})], store)


def test_macro_expansion_is_checked_too():
    store = macro_store()
    msg = one([Call("pick", {"obj": "Cube1", "h": 7.0})], store)
    assert msg == ("call 1 (pick): inside the macro, step 2 grasp_object: argument 'lift_height' = 7.0 is out of "
                   "range: it must be at least 0.0 and at most 0.5")
    assert "inside the macro, step 1 grasp_object: no object named 'Plate2'" in one([Call("pick_plate", {})], store)


def test_broken_macro_is_a_problem_not_an_exception():
    store = STORE.copy()
    store.add(FunctionSchema("loop", "calls itself", (), kind="macro", macro=MacroDef((Call("loop", {}),))))
    assert "cannot expand this macro: " in one([Call("loop", {})], store)


def test_unfilled_parameter_in_a_program():
    assert "unfilled macro parameter <obj>" in one([Call("grasp_object", {"name": ParamRef("obj")})])


# ------------------------------------------------------------------ junk and properties

junk = st.one_of(json_values, st.builds(object), st.just(math.nan), st.sets(st.integers(), max_size=3),
                 st.binary(max_size=8), st.builds(ParamRef, st.text(max_size=5)))
junk_calls = st.one_of(junk, st.builds(Call, st.one_of(st.sampled_from(STORE.names), junk),
                                       st.one_of(st.dictionaries(st.one_of(st.text(max_size=12),
                                                                           st.sampled_from(["name", "x", "lift_height",
                                                                                            "relative", "duration"]),
                                                                           st.integers()), junk, max_size=5), junk)))


@given(st.one_of(junk, st.lists(junk_calls, max_size=6)), st.one_of(st.none(), st.just(FACTS)))
@settings(max_examples=250, deadline=None)
def test_never_raises_on_junk(program, facts):
    found = validate(program, STORE, facts)
    assert isinstance(found, list) and all(isinstance(p, Problem) for p in found)
    assert not any(p.kind == "internal" for p in found), found
    assert all("\n" not in str(p) for p in found)


# Each planter turns a valid call into one with a single known fault; returns (call, kind, text the message names).
def _plant_unknown_function(call):
    return Call(call.function + "_x", call.args), "unknown_function", call.function + "_x"


def _plant_unknown_argument(call):
    return Call(call.function, {**call.args, "speed": 1.0}), "unknown_argument", "'speed'"


def _plant_missing(call):
    return Call("grasp_object", {"lift_height": 0.1}), "missing_argument", "'name'"


def _plant_wrong_type(call):
    return Call("move_to_object", {"name": "Plate", "offset_x": "left"}), "wrong_type", "'offset_x'"


def _plant_bool_for_number(call):
    return Call("grasp_object", {"name": "Cube1", "lift_height": False}), "wrong_type", "'lift_height'"


def _plant_non_finite(call):
    return Call("move_to_object", {"name": "Cube1", "offset_y": math.inf}), "bad_number", "'offset_y'"


def _plant_absurd(call):
    return Call("move_to_object", {"name": "Cube1", "duration": 1e6}), "bad_number", "'duration'"


def _plant_outside_workspace(call):
    return Call("move_to_position", {"x": 0.0, "y": 0.0, "z": 2.0}), "out_of_workspace", "z = 2.0"


def _plant_unknown_object(call):
    return Call("grasp_object", {"name": "Banana 3"}), "unknown_object", "'Banana 3'"


PLANTERS = [_plant_unknown_function, _plant_unknown_argument, _plant_missing, _plant_wrong_type,
            _plant_bool_for_number, _plant_non_finite, _plant_absurd, _plant_outside_workspace,
            _plant_unknown_object]


@given(st.lists(sane_calls(), min_size=1, max_size=8), st.data())
@settings(max_examples=150, deadline=None)
def test_flags_every_planted_fault(program, data):
    assert validate(program, STORE, FACTS) == [], "the generated program itself must be valid"
    at = data.draw(st.integers(0, len(program) - 1))
    for plant in PLANTERS:
        bad, kind, named = plant(program[at])
        faulty = program[:at] + [bad] + program[at + 1:]
        found = validate(faulty, STORE, FACTS)
        assert any(p.index == at and p.kind == kind and named in str(p) for p in found), (plant.__name__, found)
        assert all(p.index == at for p in found), found  # and nothing else is blamed
