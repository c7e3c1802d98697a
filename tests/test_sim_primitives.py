"""The five primitives with real MuJoCo physics: placing, moving, serving, and failures as reasons."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim import predicates as P


def C(fn, **args):
    return Call(fn, args)


def settle(world, seconds=1.0):
    world.follow(None, None, hold=seconds)


def pos(world, name):
    return np.array(world.state()["objects"][name]["position"])


def test_red_cube_placed_on_blue_cube(world):
    run = world.run([C("grasp_object", name="Cube1"), C("move_to_object", name="Cube2", offset_z=0.12),
                     C("release_object")])
    assert run.ok, run.results[-1]
    settle(world)
    s = world.state()
    red, blue = pos(world, "Cube1"), pos(world, "Cube2")
    assert s["objects"]["Cube1"]["resting_on"] == "Cube2"
    assert np.linalg.norm(red[:2] - blue[:2]) < 0.015
    # Resting on top: centre heights differ by the two half sizes (3 cm + 2.25 cm).
    assert red[2] - blue[2] == pytest.approx(0.0525, abs=0.004)
    assert P.on(s, "Cube1", "Cube2")
    assert s["gripper"]["holding"] is None and s["gripper"]["open"] is True


def test_sphere_moved_half_a_metre_right(world):
    s0 = world.state()
    run = world.run([C("grasp_object", name="Sphere"), C("move_to_position", x=0.5, y=0.0, z=0.0, relative=True),
                     C("release_object")])
    assert run.ok, [str(r) for r in run.results]
    settle(world)
    s1 = world.state()
    d = np.subtract(s1["objects"]["Sphere"]["position"], s0["objects"]["Sphere"]["position"])
    assert d[0] == pytest.approx(0.5, abs=0.03) and abs(d[1]) < 0.03 and abs(d[2]) < 0.01
    assert s1["objects"]["Sphere"]["resting_on"] == "Table"
    assert P.moved_by(s0, s1, "Sphere", [0.5, 0.0])


def test_grasp_lifts_the_object_between_both_fingers(world):
    z0 = pos(world, "Banana2")[2]
    res = world.execute(C("grasp_object", name="Banana2", lift_height=0.1))
    assert res.ok, res
    assert pos(world, "Banana2")[2] - z0 == pytest.approx(0.1, abs=0.02)
    assert world.state()["gripper"]["holding"] == "Banana2"
    assert world.state()["objects"]["Banana2"]["held"] is True
    settle(world, 1.0)  # still held after a second of physics
    assert pos(world, "Banana2")[2] - z0 > 0.08


def test_move_to_object_stops_above_it(world):
    res = world.execute(C("move_to_object", name="Apple"))
    assert res.ok, res
    gripper = np.array(world.state()["gripper"]["position"])
    assert np.linalg.norm(gripper - (pos(world, "Apple") + [0, 0, 0.1])) < 0.005


def test_move_to_position_absolute_and_relative(world):
    res = world.execute(C("move_to_position", x=0.1, y=0.0, z=1.0))
    assert res.ok, res
    assert np.allclose(world.state()["gripper"]["position"], [0.1, 0.0, 1.0], atol=0.004)
    res = world.execute(C("move_to_position", x=0.0, y=-0.1, z=-0.1, relative=True, duration=1.0))
    assert res.ok, res
    assert np.allclose(world.state()["gripper"]["position"], [0.1, -0.1, 0.9], atol=0.004)


def test_release_with_lift_drops_the_object(world):
    assert world.execute(C("grasp_object", name="Cube3", lift_height=0.05)).ok
    res = world.execute(C("release_object", lift_before_release=True, lift_height=0.1))
    assert res.ok, res
    settle(world)
    s = world.state()
    assert s["gripper"]["holding"] is None and s["objects"]["Cube3"]["resting_on"] == "Table"


def test_get_info_as_a_primitive(world):
    res = world.execute(C("get_info", name="cube"))
    assert res.ok and [o["name"] for o in res.info["result"]["objects"]] == ["Cube1", "Cube2", "Cube3"]
    res = world.execute(C("get_info", name="banana 1"))
    assert [o["name"] for o in res.info["result"]["objects"]] == ["Banana1"]
    res = world.execute(C("get_info"))
    assert res.ok and len(res.info["result"]["objects"]) == 10
    json.dumps(res.info)


# ---- failures come back as reasons ---------------------------------------------------------------------
def test_unknown_object_suggests_names(world):
    before = world.state()
    res = world.execute(C("grasp_object", name="Cub1"))
    assert not res.ok and res.kind == "unknown_object"
    assert "Cub1" in res.reason and "Cube1" in res.reason
    res = world.execute(C("get_info", name="teapot"))
    assert not res.ok and res.kind == "unknown_object" and "teapot" in res.reason
    res = world.execute(C("move_to_object", name="mouth"))
    assert res.kind == "unknown_object" and "feeding" in res.reason
    assert world.state() == before


def test_release_with_nothing_held(world):
    res = world.execute(C("release_object"))
    assert not res.ok and res.kind == "nothing_held" and "not holding" in res.reason


def test_already_holding(world):
    assert world.execute(C("grasp_object", name="Cube3")).ok
    res = world.execute(C("grasp_object", name="Cube2"))
    assert not res.ok and res.kind == "already_holding" and "Cube3" in res.reason


def test_unreachable_position_fails_before_moving(world):
    before = world.state()
    res = world.execute(C("move_to_position", x=1.5, y=0.0, z=1.0))
    assert not res.ok and res.kind == "unreachable"
    assert "out of reach" in res.reason and res.info["distance_from_base"] > 1.0
    assert world.state()["gripper"] == before["gripper"]


def test_grasp_of_an_unreachable_object(world):
    # Push the orange to the table's far right corner in front, beyond the arm's reach.
    with world.lock:
        adr = world.model.jnt_qposadr[world.model.body("Orange").jntadr[0]]
        world.data.qpos[adr:adr + 2] = [0.58, -0.3]
        mujoco.mj_forward(world.model, world.data)
    settle(world, 0.3)
    res = world.execute(C("grasp_object", name="Orange"))
    assert not res.ok and res.kind == "unreachable" and "Orange" in res.reason
    assert res.info["distance_from_base"] > 0.8


def test_below_the_table_is_refused(world):
    res = world.execute(C("move_to_position", x=0.0, y=0.0, z=0.5))
    assert not res.ok and res.kind == "unreachable" and "table" in res.reason


def test_grasp_closing_on_nothing(world):
    """The cube is whisked away while the hand descends: the fingers close on air."""
    adr = world.model.jnt_qposadr[world.model.body("Cube2").jntadr[0]]

    def whisk():
        if world.tcp()[2] < 0.84 and world.data.qpos[adr] < 1.0:
            world.data.qpos[adr:adr + 3] = [1.2, 1.2, 0.05]

    res = world.execute(C("grasp_object", name="Cube2"), on_step=whisk)
    assert not res.ok and res.kind == "grasp_missed"
    assert "closed on nothing" in res.reason
    assert world.state()["gripper"]["holding"] is None


def test_bad_arguments(world):
    for call, words in [(C("move_to_position", x="left", y=0, z=1), "finite number"),
                        (C("move_to_position", x=0, y=0), "missing required argument 'z'"),
                        (C("grasp_object", name="Cube1", force=3), "unknown argument"),
                        (C("release_object", lift_before_release="yes"), "true or false"),
                        (C("move_to_object", name="Cube1", duration=-1), "duration"),
                        (C("fly", height=3), "unknown primitive")]:
        res = world.execute(call)
        assert not res.ok and res.kind == "bad_args" and words in res.reason, (call, res.reason)


def test_run_stops_at_the_first_failure(world):
    run = world.run([C("move_to_object", name="Cube3"), C("release_object"), C("grasp_object", name="Cube1")])
    assert not run.ok and run.failed_index == 1 and len(run.results) == 2
    assert run.results[1].kind == "nothing_held"
    assert world.state()["gripper"]["holding"] is None


def test_unstable_physics_is_restored_and_reported(world):
    before = world.snapshot()

    def explode():
        world.data.qvel[0] = np.nan

    res = world.execute(C("move_to_position", x=0.0, y=0.0, z=0.05, relative=True), on_step=explode)
    assert not res.ok and res.kind == "unstable" and "restored" in res.reason
    now = world.snapshot()
    assert np.array_equal(now.state, before.state)


# ---- feeding ---------------------------------------------------------------------------------------------
def test_hand_the_spoon_to_the_user(feeding):
    run = feeding.run([C("grasp_object", name="Spoon"), C("move_to_object", name="mouth")])
    assert run.ok, [str(r) for r in run.results]
    s = feeding.state()
    assert s["gripper"]["holding"] == "Spoon" and s["objects"]["Spoon"]["held"]
    mouth = np.array(s["person"]["mouth"])
    assert np.linalg.norm(pos(feeding, "Spoon") - mouth) < 0.09
    assert P.at_mouth(s, "Spoon")
    safety = run.results[-1].info["safety"]
    assert safety["person_contacts"] == 0 and safety["max_person_contact_force"] == 0.0
    assert 0 < safety["max_speed_near_head"] <= 1.1 * safety["speed_cap_near_head"]
    assert safety["min_head_distance"] > 0.03
    json.dumps(run.results[-1].info)


def test_driving_into_the_head_is_stopped(feeding):
    head = feeding.data.geom_xpos[feeding.rig.head_geom].copy()
    # 2 cm into the face from the robot's side (the head's centre is beyond the arm's reach).
    into_face = float(head[1]) - feeding.info.person.head_radius + 0.02
    res = feeding.execute(C("move_to_position", x=float(head[0]), y=into_face, z=float(head[2])))
    assert not res.ok and res.kind == "collision_person" and "person" in res.reason
    assert res.info["safety"]["person_contacts"] >= 1
    # It was moving at the capped speed when it touched.
    assert res.info["safety"]["max_speed_near_head"] <= 1.1 * res.info["safety"]["speed_cap_near_head"]


def test_napkin_uses_the_documented_weld_assist(feeding):
    spec = feeding.info.object("Napkin")
    assert spec.grasp_assist == "weld" and spec.grasp_assist_reason
    z0 = pos(feeding, "Napkin")[2]
    res = feeding.execute(C("grasp_object", name="Napkin", lift_height=0.1))
    assert res.ok, res
    assert res.info["assist"] == "weld"
    assert pos(feeding, "Napkin")[2] - z0 == pytest.approx(0.1, abs=0.02)
    assert feeding.execute(C("release_object")).ok
    settle(feeding)
    assert feeding.state()["objects"]["Napkin"]["resting_on"] == "Table"


def test_utensil_grasp_closes_both_fingers_before_the_grip_holds(feeding):
    assert feeding.info.object("Knife").grasp_assist is None
    eq = feeding.rig.grip_eq["Knife"]
    seen = []
    weld = feeding.grip

    def gripping(name):  # read as the weld comes on: once it holds, the hand contacts may be off (sim/grip.py)
        seen.append((name, all(observe.finger_contacts(feeding, name))))
        weld(name)

    feeding.grip = gripping
    try:
        res = feeding.execute(C("grasp_object", name="Knife", lift_height=0.1))
    finally:
        del feeding.grip
    assert res.ok, res
    assert "assist" not in res.info
    assert seen == [("Knife", True)], "the grip weld came on before both fingers touched"
    assert feeding.data.eq_active[eq] and feeding.data.eq_active.sum() == 1
    assert feeding.execute(C("release_object")).ok
    assert not feeding.data.eq_active.any()


# ---- what a release leaves where it was set ------------------------------------------------------------------
# A released object ends within this of where the fingers let it go (horizontally): a round berry rolls about a
# centimetre; before the fix a bread slice dropped 5 cm onto the plate slid 13-15 cm off it and a ham slice
# dropped onto the bread slid off it (replay prompts 34, 38).
STAYS = 0.02


def _set_down(world, name, target, lift):
    """Carry `name` 5 cm over `target` (the seed's programs' habit), release it (lift > 0: rise by `lift` and
    drop it, the seed's default), settle; how far it moved horizontally from where it was let go, what it rests
    on, and the grip problems seen while the fingers opened."""
    run = world.run([C("grasp_object", name=name, lift_height=0.25),
                     C("move_to_object", name=target, offset_z=0.05)])
    assert run.ok, run.results[-1]
    start = observe.center(world, name).copy()
    problems: list[str] = []
    run = world.run([C("release_object", lift_before_release=lift > 0, lift_height=lift)],
                    on_step=lambda: problems.extend(world.grip_problems()))
    assert run.ok, run.results[-1]
    settle(world)
    moved = float(np.linalg.norm((observe.center(world, name) - start)[:2]))
    return moved, world.state()["objects"][name]["resting_on"], problems


@pytest.mark.parametrize("lift", [0.0, 0.05, pytest.param(0.1, marks=pytest.mark.xfail(strict=True, reason=(
    "known, left: dropped from 15 cm the 4 mm ham slice falls 6.6 mm per 4 ms step and can pass through the "
    "bread below; MuJoCo's speculative contacts stop that but made a curved banana dropped from 36 cm spin "
    "and skid 4-5 cm (replay prompt 11, 4 runs lost), so they stay off")))])
def test_a_sandwich_stacked_on_the_plate_stays_where_each_layer_was_let_go(feeding, lift):
    for name, below in (("Bread2", "Plate"), ("Ham", "Bread2"), ("Bread1", "Ham")):
        moved, on, problems = _set_down(feeding, name, "Plate", lift)
        assert moved < STAYS, f"{name} moved {moved * 100:.1f} cm after its release from {lift} m"
        assert on == below
        assert problems == [], problems  # nothing counts as held once the weld has let go
    assert feeding.held is None and feeding.grip_problems() == []


@pytest.mark.parametrize("lift", [0.0, pytest.param(0.05, marks=pytest.mark.xfail(strict=True, reason=(
    "known, left: dropped from 10 cm the 4 mm ham slice and napkin pass through the 8 mm plate to the table "
    "(see the sandwich test; a solid plate down to the table did not stop it); every other object stays on "
    "the plate, a utensil skidding up to 8 cm across it")))])
def test_every_graspable_feeding_object_set_on_the_plate_stays_on_it(feeding, lift):
    """Set down (lift 0), each stays within STAYS of where it was let go. Dropped after the seed's default lift
    (5 cm here), each should still rest on the plate."""
    snap = feeding.snapshot()
    for o in feeding.info.objects:
        if not o.graspable:
            continue
        feeding.restore(snap)
        moved, on, _ = _set_down(feeding, o.name, "Plate", lift)
        assert on == "Plate" and (lift > 0 or moved < STAYS), (o.name, moved, on)


def test_three_berries_collected_on_the_plate_all_stay_on_it(feeding):
    for name in ("Strawberry1", "Strawberry2", "Strawberry3"):
        _set_down(feeding, name, "Plate", 0.05)
    s = feeding.state()
    assert all(P.on_plate(s, f"Strawberry{i}") for i in (1, 2, 3)), s["objects"]


def test_a_berry_set_down_beside_another_leaves_it_where_it_lies(feeding):
    """Replay prompt 31 run 5: berries set down 1 cm apart at the plate's centre. Opened wide at once, the
    fingers swept the first berry 5.5 cm, to the plate's edge; they now open just clear of what they let go."""
    for name, dx in (("Strawberry1", 0.0), ("Strawberry2", 0.01), ("Strawberry3", -0.01)):
        before = {f"Strawberry{i}": observe.center(feeding, f"Strawberry{i}").copy() for i in (1, 2, 3)}
        run = feeding.run([C("grasp_object", name=name, lift_height=0.25),
                           C("move_to_object", name="Plate", offset_x=dx, offset_z=0.05), C("release_object")])
        assert run.ok, run.results[-1]
        for other, p in before.items():
            if other != name and p[2] < 0.9:  # resting (on the plate or still on the table)
                assert np.linalg.norm((observe.center(feeding, other) - p)[:2]) < STAYS, (name, other)
        assert feeding.gripper_open and feeding.state()["gripper"]["holding"] is None
    s = feeding.state()
    assert all(P.on_plate(s, f"Strawberry{i}") for i in (1, 2, 3)), s["objects"]


def test_a_set_down_whose_lowering_is_out_of_reach_keeps_the_object_and_says_so(world):
    """Over the floor past the table's end the arm cannot lower a held cube 75 cm: opening there would drop it,
    which a gentle release did not ask for. The release fails with the reason and the cube stays in the hand;
    a drop, asked for, lets it fall to the floor."""
    run = world.run([C("grasp_object", name="Cube1", lift_height=0.15),
                     C("move_to_position", x=0.645, y=0.0, z=0.95)])
    assert run.ok, run.results[-1]
    res = world.execute(C("release_object"))
    assert not res.ok and res.kind == "unreachable"
    assert "Cube1 is still held" in res.reason and "lift_before_release=true" in res.reason
    assert world.held == "Cube1" and world.grip_problems() == []
    assert world.execute(C("release_object", lift_before_release=True, lift_height=0.0)).ok
    settle(world)
    assert pos(world, "Cube1")[2] < 0.1 and world.held is None  # on the floor
