"""Offline macro names and descriptions derived from the body."""

from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.naming import (
    derive_description,
    derive_name,
    is_snake_identifier,
    snake,
    unique_name,
)

P = ParamRef


def mto(name, z=0.1):
    return Call("move_to_object", {"name": name, "offset_x": 0.0, "offset_y": 0.0, "offset_z": z})


GRASP = Call("grasp_object", {"name": P("name")})
RELEASE = Call("release_object", {"lift_before_release": False})


def test_the_usual_patterns_get_the_usual_names():
    assert derive_name([mto(P("name")), GRASP, mto(P("name_2")), RELEASE]) == "pick_and_place_object"
    assert derive_name([mto(P("name")), GRASP, mto("Plate"), RELEASE]) == "place_object_on_plate"
    assert derive_name([mto(P("name")), GRASP, mto("mouth")]) == "hand_object_to_user"
    assert derive_name([GRASP, mto("mouth"), RELEASE]) == "hand_object_to_user"
    assert derive_name([mto(P("name")), Call("move_to_position", {"x": 0, "y": 0, "z": -0.05, "relative": True})]) \
        == "move_above_object_then_move_by_offset"
    assert derive_name([mto(P("name")), GRASP]) == "pick_up_object"


def test_repeats_collapse():
    pp = [mto(P("name")), GRASP, mto("Plate"), RELEASE]
    assert derive_name(pp + pp) == "place_object_on_plate_twice"
    cubes = []
    for c in ("Cube1", "Cube2", "Cube3"):
        cubes += [Call("grasp_object", {"name": c}), mto("Plate"), RELEASE]
    assert derive_name(cubes) == "place_3_objects_on_plate"
    assert "(x2)" in derive_description(pp + pp)


def test_names_are_unique_snake_case_and_bounded():
    assert unique_name("pick_up_object", {"pick_up_object", "pick_up_object_2"}) == "pick_up_object_3"
    assert snake("Move The Banana2!") == "move_the_banana2"
    assert snake("CubeOne") == "cube_one"
    assert snake("3cubes") == "skill_3cubes"
    long_body = [Call("get_info")] + [Call("move_to_position", {"x": i, "y": 0, "z": 0}) for i in range(3)] + \
        [mto(P("a")), Call("grasp_object", {"name": "X"}), Call("release_object", {}), mto("Y", z=0.0)]
    name = derive_name(long_body)
    assert is_snake_identifier(name) and len(name) <= 48
    assert not is_snake_identifier("Bad Name") and not is_snake_identifier("_x") and is_snake_identifier("ok_2")


def test_unknown_primitives_are_named_after_themselves():
    assert derive_name([Call("wave", {}), Call("beep", {})]) == "wave_then_beep"
    assert derive_description([Call("wave", {})]) == "Call wave."


def test_name_problem_says_which_rule_a_name_breaks():
    from skillcomposer.program.naming import name_problem

    assert name_problem("stack_cubes") is None
    assert "100 characters long; at most 64" in name_problem("a" * 100)
    assert "'ü'" in name_problem("stück") and "' '" in name_problem("stack them")
    assert "lower-case" in name_problem("StackThem")
    assert "start with a letter" in name_problem("_x") and "start with a letter" in name_problem("2x")
    assert name_problem("") == "the name is empty" and name_problem(None) == "the name is empty"
