"""Programs the planner writes for the seed's example prompts (and rephrasings), on get_info fixtures.

These check the plan's structure and geometry against the fixture; tests/test_planner_world.py runs the same
prompts in the simulator and judges them by the success predicates.
"""

from __future__ import annotations

import pytest
from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


def plan(planner, text, env="objects"):
    r = planner.interpret(text, scene(env))
    assert r.refusal is None, r.refusal
    return r.program, r


def fns(program):
    return [c.function for c in program]


@pytest.mark.parametrize("text", ["Grab a yellow fruit", "Pick up any yellow fruit",
                                  "Could you take one of the yellow fruits?"])
def test_grab_yellow_fruit(planner, text):
    program, _ = plan(planner, text)
    assert fns(program) == ["grasp_object"] and program[0].args["name"] in ("Banana1", "Banana2")


@pytest.mark.parametrize("text", ["Move rightmost banana to the left of the can",
                                  "Put the banana on the far right to the left of the can",
                                  "Place the rightmost banana left of the can"])
def test_rightmost_banana_left_of_can(planner, text):
    program, _ = plan(planner, text)
    info = {o["name"]: o for o in scene("objects")["objects"]}
    assert fns(program) == ["grasp_object", "move_to_object", "release_object"]
    assert program[0].args["name"] == "Banana1" and program[1].args["name"] == "Can"
    can, banana = info["Can"], info["Banana1"]
    target_x = can["position"][0] + program[1].args["offset_x"]
    # the banana's whole footprint ends left of the can's footprint
    assert target_x + banana["size"][0] / 2 <= can["position"][0] - can["size"][0] / 2 + 1e-6


@pytest.mark.parametrize("text", ["Pick up the sphere, move it to the right 50cm, then release it",
                                  "Grab the ball, then move it 50 cm to the right and let go of it",
                                  "Lift the sphere, shift it right by 0.5 m and then release it"])
def test_sphere_right_50(planner, text):
    program, _ = plan(planner, text)
    assert fns(program) == ["grasp_object", "move_to_position", "release_object"]
    assert program[0].args["name"] == "Sphere"
    m = program[1].args
    assert m["relative"] is True and (m["x"], m["y"], m["z"]) == (0.5, 0.0, 0.0)


@pytest.mark.parametrize("text", ["Stack all the cubes", "Pile up the blocks", "Please stack every cube"])
def test_stack_cubes(planner, text):
    program, r = plan(planner, text)
    assert fns(program) == ["grasp_object", "move_to_object", "release_object"] * 2
    # largest at the bottom, each on the one before
    assert [program[0].args["name"], program[1].args["name"]] == ["Cube2", "Cube1"]
    assert [program[3].args["name"], program[4].args["name"]] == ["Cube3", "Cube2"]
    assert any("largest at the bottom" in n for n in r.notes)


@pytest.mark.parametrize("text", ["Put the fork up to the user's mouth", "Bring the fork to the person's mouth",
                                  "Hold the fork up to the user's lips"])
def test_fork_to_mouth(planner, text):
    program, _ = plan(planner, text, "feeding")
    assert fns(program) == ["grasp_object", "move_to_object"]
    assert program[0].args["name"] == "Fork" and program[1].args["name"] == "mouth"


@pytest.mark.parametrize("text", ["Feed the peach first and then the banana to the user",
                                  "Give the user the peach, then the banana",
                                  "First feed the peach to the person, after that feed them the banana"])
def test_feed_peach_then_banana(planner, text):
    program, _r = plan(planner, text, "feeding")
    grasps = [c.args["name"] for c in program if c.function == "grasp_object"]
    mouths = [i for i, c in enumerate(program) if c.args.get("name") == "mouth"]
    assert grasps == ["Peach", "Banana"] and len(mouths) == 2
    # the peach is set down again before the banana is taken, and the program ends at the mouth
    assert "release_object" in fns(program[mouths[0]:])
    assert program[-1].args.get("name") == "mouth"


def test_placement_stays_on_the_table_and_clear_of_others(planner):
    info = scene("feeding")
    program, _ = plan(planner, "Put the knife next to the plate", "feeding")
    objs = {o["name"]: o for o in info["objects"]}
    mv = program[1]
    plate = objs[mv.args["name"]]
    x, y = plate["position"][0] + mv.args["offset_x"], plate["position"][1] + mv.args["offset_y"]
    lo, hi = info["table"]["x_range"]
    assert lo < x < hi
    for name, o in objs.items():
        if name != "Knife":
            far_x = abs(o["position"][0] - x) >= o["size"][0] / 2 + objs["Knife"]["size"][0] / 2
            far_y = abs(o["position"][1] - y) >= o["size"][1] / 2 + objs["Knife"]["size"][1] / 2
            assert far_x or far_y, name


def test_gripper_offsets(planner):
    program, _ = plan(planner, "Move the gripper down and to the right by 20cm, then up by 10 cm")
    assert [(c.args["x"], c.args["z"]) for c in program] == [(0.2, -0.2), (0.0, 0.1)]
    assert all(c.args["relative"] for c in program)


def test_move_20cm_above(planner):
    program, _ = plan(planner, "Move 20cm above the blue can")
    assert [(c.function, c.args) for c in program] == [("move_to_object", {"name": "Can", "offset_z": 0.2})]


def test_move_closer_to_me_is_minus_y(planner):
    program, _ = plan(planner, "Move leftmost fruit 15cm closer to me")
    assert program[0].args["name"] == "Orange" and program[1].args["y"] == -0.15


def test_lift_by(planner):
    program, _ = plan(planner, "Lift the red cube 10 cm")
    assert program[0].args == {"name": "Cube1", "lift_height": 0.1}


def test_swap_sets_one_aside(planner):
    program, _ = plan(planner, "Swap the fork with the knife", "feeding")
    assert [c.args["name"] for c in program if c.function == "grasp_object"] == ["Fork", "Knife", "Fork"]


def test_sandwich_layers(planner):
    program, _ = plan(planner, "Assemble a ham sandwich on the plate", "feeding")
    targets = [(program[i].args["name"], program[i + 1].args["name"]) for i in range(0, len(program), 3)]
    assert targets[0][1] == "Plate" and targets[1] == ("Ham", targets[0][0]) and targets[2][1] == "Ham"


@pytest.mark.parametrize("text,words", [
    ("Florp the banana", "I don't understand 'florp'"),
    ("Pick up the torch", "I don't know an object called 'torch'"),
    ("Move the orange 3 m to the left", "off the table"),
    ("Put the peach on the plate and use the knife to cut it", "I can't cut things"),
    ("Release it", "I'm not holding anything"),
    ("Move the gripper down by 60 cm", "into the table"),
    ("Stack the green cube", "nothing to stack it on"),
    ("Move the apple", "Where should I move Apple?"),
    ("Pick up the table", "names nothing I can pick up: 'the table' is not one of the objects"),
    ("Stack everything", "Sphere, Apple and Orange are round, and nothing stays on top of a ball"),
    ("Stack the apple on the sphere", "nothing stays on top of a ball"),
])
def test_refusals_name_the_problem(planner, text, words):
    r = planner.interpret(text, scene("objects" if "peach" not in text else "feeding"))
    assert r.program is None and words in r.refusal and "Nothing was run." in r.refusal


def test_refusal_reports_what_was_understood(planner):
    r = planner.interpret("Put the peach on the plate and use the knife to cut it", scene("feeding"))
    assert "I understood: put Peach on Plate" in r.refusal


def test_deterministic(planner):
    a = planner.interpret("Sort objects by shape", scene("objects")).program
    b = planner.interpret("Sort objects by shape", scene("objects")).program
    assert a == b and a


def test_stated_reach_limits_placement_and_refuses_off_table(planner):
    info = scene("objects")
    info["workspace"] = {"lo": [-0.4, -0.2, 0.75], "hi": [0.4, 0.2, 1.2]}
    r = planner.interpret("Clear the table", info)
    assert r.program is None and "beyond the arm's reach" in r.refusal
    program, _ = plan_with(planner, "Put the crackers on the other side of the table", info)
    assert -0.4 <= program[1].args["x"] <= 0.4 and -0.2 <= program[1].args["y"] <= 0.2


def test_without_stated_reach_spots_stay_where_objects_are(planner):
    info = scene("objects")
    xs = [o["position"][0] for o in info["objects"]]
    program, _ = plan(planner, "Put the crackers on the other side of the table")
    assert min(xs) - 0.031 <= program[1].args["x"] <= max(xs) + 0.031


def plan_with(planner, text, info):
    r = planner.interpret(text, info)
    assert r.refusal is None, r.refusal
    return r.program, r


# -- margins past a reading's threshold, and asking where the arm cannot do what was meant (real scenes' get_info)
@pytest.fixture(scope="module")
def real():
    from skillcomposer.sim.world import World
    return {s: World(s).get_info() for s in ("objects", "feeding")}


def _named(info):
    return {o["name"]: o for o in info["objects"]}


def test_a_carried_object_clears_what_stands_beside_its_straight_path(planner, real):
    # Cube3 goes in front of the Crackers; the straight line there passes the 12.6 cm box, not only its end point
    r = planner.interpret("put the small cube in front of the crackers", real["objects"])
    move = next(c for c in r.program if c.function == "move_to_object")
    objs = _named(real["objects"])
    crackers, cube = objs["Crackers"], objs["Cube3"]
    carried_bottom = crackers["position"][2] + move.args["offset_z"] - cube["size"][2] / 2
    assert carried_bottom > crackers["position"][2] + crackers["size"][2] / 2


def test_a_served_item_is_aimed_at_the_serve_point_not_the_edge_of_at_mouth(planner, real):
    from skillcomposer.planner.plan import load_params
    p = load_params()
    r = planner.interpret("give the user a strawberry", real["feeding"])
    serve = r.program[-1]
    assert serve.function == "move_to_object" and serve.args["name"] == "mouth"
    berry = _named(real["feeding"])[r.program[0].args["name"]]
    # where the gripper stops, horizontally from the mouth: get_info's serve point less the reach-on
    person = real["feeding"]["person"]
    dx = person["serve_point"][0] - person["mouth"][0] + serve.args.get("offset_x", 0.0)
    dy = person["serve_point"][1] - person["mouth"][1] + serve.args.get("offset_y", 0.0)
    near_edge = (dx * dx + dy * dy) ** 0.5 - max(berry["size"][:2]) / 2
    assert near_edge == pytest.approx(p["serve_gap"], abs=0.002)
    assert near_edge <= 0.05 - 0.015  # the give reading's at_mouth, with room for where it sits in the hand


def test_things_put_on_a_plate_lie_inside_its_rim(planner, real):
    from skillcomposer.planner.plan import load_params
    margin = load_params()["surface_margin"]
    r = planner.interpret("put the strawberries on the plate", real["feeding"])
    objs = _named(real["feeding"])
    plate_half = objs["Plate"]["size"][0] / 2
    moves = [c for c in r.program if c.function == "move_to_object"]
    assert len(moves) == 3
    for grasp, move in zip([c for c in r.program if c.function == "grasp_object"], moves):
        half = max(objs[grasp.args["name"]]["size"][:2]) / 2
        off = max(abs(move.args.get("offset_x", 0.0)), abs(move.args.get("offset_y", 0.0)))
        assert off + half + margin <= plate_half + 1e-3


def test_a_round_thing_is_set_down_where_it_is_dropped_and_a_square_one_dropped(planner, real):
    r = planner.interpret("pick up the sphere then move it 50 cm right and drop it", real["objects"])
    assert r.program[-1].function == "release_object" and not r.program[-1].args.get("lift_before_release")
    assert any("round" in n for n in r.notes)
    r = planner.interpret("pick up the red cube and drop it", real["objects"])
    assert r.program[-1].args.get("lift_before_release") is True


def test_letting_go_where_another_object_stands_asks_naming_it(planner, real):
    r = planner.interpret("grab the can, move it 10cm forward and release it", real["objects"])
    assert r.program is None and r.question and "Sphere" in r.question and "Can" in r.question


def test_closest_to_me_beside_a_person_asks_when_the_two_readings_differ(planner, real):
    r = planner.interpret("put the ham on the bread that is closest to me", real["feeding"])
    assert r.program is None and r.question and "Bread1" in r.question and "Bread2" in r.question
    for text in ("put the ham on the bread closest to her", "put the ham on the bread that is closest to the person"):
        r = planner.interpret(text, real["feeding"])
        assert r.program is not None and r.program[1].args["name"] == "Bread2", text
    r = planner.interpret("grab the banana closest to me", real["objects"])  # no person: one reading
    assert r.program is not None and r.program[0].args["name"] == "Banana2"


def test_nothing_is_put_on_top_of_a_ball(planner, real):
    r = planner.interpret("put the orange on the sphere", real["objects"])
    assert r.program is None and "round" in r.refusal and "Sphere" in r.refusal


@pytest.mark.parametrize("text", ["Put the small cube on the left side of the table",
                                  "Put the small cube on the table's left side",
                                  "Put the small cube on the left edge of the table",
                                  "Put the small cube to the left of the table"])
def test_a_side_of_the_table_is_that_side_not_the_table_or_the_nearest_side(planner, text):
    # the table is the frame here: "left of the table" means its left half, not "on the table" where the cube
    # already is, nor the side nearest the cube (the right one)
    program, r = plan(planner, text)
    move = next(c for c in program if c.function == "move_to_position")
    assert move.args["x"] < 0.0 and r.steps == ["put Cube3 on the left side of the table"]


def test_a_second_place_the_plan_would_drop_is_asked_about(planner):
    r = planner.interpret("put the green cube left next to the can", scene("objects"))
    assert r.program is None and r.question and "'left'" in r.question and "next to the can" in r.question


def test_a_shift_on_the_table_is_a_shift(planner):
    program, _ = plan(planner, "move the green cube left on the table")
    move = next(c for c in program if c.function == "move_to_position")
    assert move.args.get("relative") and move.args["x"] < 0 and move.args["y"] == 0


def test_picking_up_a_place_never_sets_the_held_object_down_there(planner):
    """"Pick up the table" while holding the orange was read as "put it on the table" and let the orange go."""
    info = scene("objects")
    info["gripper"]["holding"] = "Orange"
    next(o for o in info["objects"] if o["name"] == "Orange")["held"] = True
    r = planner.interpret("pick up the table", info, history_object="Orange")
    assert r.program is None and "names nothing I can pick up" in r.refusal


def test_a_request_that_names_no_object_asks_for_one_not_for_it(planner):
    r = planner.interpret("feed me", scene("feeding"))
    assert r.program is None and r.question is not None
    assert "Which object should I feed?" in r.question and "'it'" not in r.question


@pytest.mark.parametrize("text, pool", [
    ("Give me something red", {"Cube1", "Crackers", "Apple"}),
    ("Hand me anything yellow", {"Banana1", "Banana2"}),
])
def test_adjectives_after_something_belong_to_it(planner, text, pool):
    """"something red" is one red object; "red" read as a second phrase handed over two things, the first any."""
    program, _ = plan(planner, text)
    grasped = [c.args["name"] for c in program if c.function == "grasp_object"]
    assert len(grasped) == 1 and grasped[0] in pool, grasped


@pytest.mark.parametrize("text", ["Wipe his face with the napkin", "Hold the spoon in front of his face",
                                  "Give their cup to the person"])
def test_a_possessive_reads_like_the(planner, text):
    """"his face" was "I don't understand the word 'his'" unless the lexicon listed the phrase ("his mouth")."""
    program, _ = plan(planner, text, env="feeding")
    assert program


def test_the_middle_one_is_between_the_others_along_left_right(planner):
    """"the middle cube" was read as the table's centre, a second destination ("give me the middle banana"
    asked whether 'me' or 'middle' was meant)."""
    program, _ = plan(planner, "Move the middle cube 10 cm to the left")
    assert program[0].function == "grasp_object" and program[0].args["name"] == "Cube3"  # x: Cube1 < Cube3 < Cube2
    r = planner.interpret("Give me the middle banana", scene("objects"))  # two bananas: no middle one
    assert r.program is None and r.question is not None and "Banana1" in r.question and "Banana2" in r.question
