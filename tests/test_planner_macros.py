"""The macro matcher: program in, program out; expanding the result must give back the input."""

from __future__ import annotations

from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.planner.macros import apply_macros, match_at
from skillcomposer.program.expand import expand
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore


def macro(name, params, body):
    return FunctionSchema(name, f"{name} (test macro)", tuple(params), "macro", MacroDef(tuple(body)))


PLACE_ON = macro("place_object_on", [Param("obj", "string", required=True), Param("target", "string", required=True),
                                     Param("height", "number", default=0.1)], [
    Call("grasp_object", {"name": ParamRef("obj")}),
    Call("move_to_object", {"name": ParamRef("target"), "offset_z": ParamRef("height")}),
    Call("release_object", {}),
])
HAND_OVER = macro("hand_object_to_user", [Param("obj", "string", required=True)], [
    Call("grasp_object", {"name": ParamRef("obj")}),
    Call("move_to_object", {"name": "mouth"}),
])


def store(*macros):
    s = SchemaStore()
    for m in macros:
        s.add(m)
    return s


def test_run_is_replaced_and_defaults_are_left_out():
    prog = [Call("grasp_object", {"name": "Peach"}),
            Call("move_to_object", {"name": "Plate", "offset_z": 0.1}),
            Call("release_object", {"lift_before_release": False})]  # explicit default still matches
    out = apply_macros(prog, store(PLACE_ON))
    assert out == [Call("place_object_on", {"obj": "Peach", "target": "Plate"})]


def test_literal_in_the_body_must_match():
    s = store(HAND_OVER)
    assert match_at([Call("grasp_object", {"name": "Fork"}), Call("move_to_object", {"name": "Plate"})], 0,
                    HAND_OVER, s) is None
    assert match_at([Call("grasp_object", {"name": "Fork"}), Call("move_to_object", {"name": "mouth"})], 0,
                    HAND_OVER, s) == Call("hand_object_to_user", {"obj": "Fork"})


def test_arguments_the_body_leaves_at_default_must_be_default():
    prog = [Call("grasp_object", {"name": "Fork", "lift_height": 0.3}), Call("move_to_object", {"name": "mouth"})]
    assert apply_macros(prog, store(HAND_OVER)) == prog


def test_param_bound_twice_must_agree():
    twice = macro("regrasp", [Param("obj", "string", required=True)], [
        Call("grasp_object", {"name": ParamRef("obj")}), Call("release_object", {}),
        Call("grasp_object", {"name": ParamRef("obj")})])
    s = store(twice)
    same = [Call("grasp_object", {"name": "A"}), Call("release_object", {}), Call("grasp_object", {"name": "A"})]
    diff = [Call("grasp_object", {"name": "A"}), Call("release_object", {}), Call("grasp_object", {"name": "B"})]
    assert apply_macros(same, s) == [Call("regrasp", {"obj": "A"})]
    assert apply_macros(diff, s) == diff


def test_several_uses_and_primitives_between():
    prog = [Call("move_to_position", {"x": 0.0, "y": 0.0, "z": 0.1, "relative": True}),
            Call("grasp_object", {"name": "A"}), Call("move_to_object", {"name": "B", "offset_z": 0.2}),
            Call("release_object", {}),
            Call("grasp_object", {"name": "C"}), Call("move_to_object", {"name": "mouth"})]
    out = apply_macros(prog, store(PLACE_ON, HAND_OVER))
    assert [c.function for c in out] == ["move_to_position", "place_object_on", "hand_object_to_user"]
    assert out[1].args == {"obj": "A", "target": "B", "height": 0.2}


def test_fewest_calls_wins_over_greedy():
    pair = macro("grasp_move", [Param("obj", "string", required=True), Param("t", "string", required=True)], [
        Call("grasp_object", {"name": ParamRef("obj")}), Call("move_to_object", {"name": ParamRef("t")})])
    tail = macro("move_release", [Param("t", "string", required=True)], [
        Call("move_to_object", {"name": ParamRef("t")}), Call("release_object", {})])
    prog = [Call("grasp_object", {"name": "A"}), Call("move_to_object", {"name": "B"}), Call("release_object", {}),
            Call("move_to_object", {"name": "C"}), Call("release_object", {})]
    out = apply_macros(prog, store(pair, tail))
    assert len(out) == 3


def test_round_trip_through_expand():
    s = store(PLACE_ON, HAND_OVER)
    prog = OfflinePlanner().interpret("Put the peach and the banana on the plate, then feed the banana to the user",
                                      scene("feeding")).program
    out = apply_macros(prog, s)
    assert expand(out, s) == expand(prog, s)


def test_planner_uses_store_macros():
    # as a session would learn it from the planner's own programs (which carry things at one fixed duration)
    learned = macro("hand_object_to_user", [Param("obj", "string", required=True), Param("dx", "number", default=0.0),
                                            Param("dy", "number", default=0.0)], [
        Call("grasp_object", {"name": ParamRef("obj")}),
        Call("move_to_object", {"name": "mouth", "offset_x": ParamRef("dx"), "offset_y": ParamRef("dy"),
                                "duration": 4.0}),
    ])
    r = OfflinePlanner().interpret("Give a strawberry to the user", scene("feeding"), store(learned))
    assert [c.function for c in r.program] == ["hand_object_to_user"] and r.macros_used == ["hand_object_to_user"]
    assert [c.function for c in r.primitive_program] == ["grasp_object", "move_to_object"]


def test_no_macros_no_change():
    prog = [Call("grasp_object", {"name": "A"})]
    assert apply_macros(prog, SchemaStore()) == prog
