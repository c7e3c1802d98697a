"""Predicates over hand-made state dicts: for each one a state where it holds and one where it must not."""

from __future__ import annotations

import copy

import pytest

from skillcomposer.sim import predicates as P

TABLE_H = 0.75


def obj(x, y, z_bottom, size=(0.05, 0.05, 0.05), yaw=0.0, held=False, resting_on="Table"):
    """An object whose bottom is at z_bottom (position is the box centre)."""
    return {"position": [x, y, z_bottom + size[2] / 2], "size": list(size), "yaw_deg": yaw,
            "held": held, "resting_on": resting_on}


def state(**objects):
    return {
        "objects": objects,
        "gripper": {"position": [0.0, 0.3, 1.1], "open": True, "holding": None},
        "table": {"height": TABLE_H, "x_range": [-0.6, 0.6], "y_range": [-0.4, 0.4]},
    }


def feeding(**objects):
    s = state(**objects)
    s["person"] = {"mouth": [0.0, -0.55, 1.15]}
    return s


def cube_on_cube(dz=0.0, dx=0.0):
    big = obj(0.1, 0.0, TABLE_H, size=(0.06, 0.06, 0.06))
    small = obj(0.1 + dx, 0.0, TABLE_H + 0.06 + dz, size=(0.04, 0.04, 0.04), resting_on="Cube2")
    return state(Cube1=small, Cube2=big)


# ------------------------------------------------------------------- Check


def test_check_is_truthy_and_prints_reason():
    assert P.Check(True, "fine") and not P.Check(False, "no")
    assert str(P.Check(False, "Cube1 is far")) == "FAIL: Cube1 is far"


def test_all_of_reports_only_the_failures():
    c = P.all_of(P.Check(True, "a"), P.Check(False, "b"), P.Check(False, "c"))
    assert not c and c.why == "b; c"
    assert P.all_of(P.Check(True, "a"), P.Check(True, "b")).why == "a; b"
    assert not P.negate(P.Check(True, "x")) and P.negate(P.Check(False, "x"))


# ------------------------------------------------------------------- on / on_table / on_plate


def test_on_holds_for_a_settled_stack_with_slight_penetration():
    c = P.on(cube_on_cube(dz=-0.001), "Cube1", "Cube2")
    assert c, c.why


def test_on_fails_when_hovering_and_says_how_high():
    c = P.on(cube_on_cube(dz=0.041), "Cube1", "Cube2")
    assert not c
    assert "4.1 cm above Cube2's top" in c.why


def test_on_fails_when_centre_is_off_the_footprint():
    c = P.on(cube_on_cube(dx=0.05), "Cube1", "Cube2")
    assert not c and "footprint" in c.why and "along x" in c.why


def test_on_respects_the_supports_yaw():
    # A long thin support turned 90 degrees: an offset along world y lies along its length.
    s = state(Lid=obj(0.0, 0.12, TABLE_H + 0.02, size=(0.04, 0.04, 0.02)),
              Board=obj(0.0, 0.0, TABLE_H, size=(0.30, 0.04, 0.02), yaw=90.0))
    assert P.on(s, "Lid", "Board")
    s["objects"]["Lid"]["position"][0] = 0.06
    assert not P.on(s, "Lid", "Board")


def test_on_fails_for_the_object_underneath_and_beside():
    s = cube_on_cube()
    assert not P.on(s, "Cube2", "Cube1")
    s = state(A=obj(0.0, 0.0, TABLE_H), B=obj(0.2, 0.0, TABLE_H))
    assert not P.on(s, "A", "B")


def test_on_fails_when_held():
    s = cube_on_cube()
    s["objects"]["Cube1"]["held"] = True
    c = P.on(s, "Cube1", "Cube2")
    assert not c and "held" in c.why


def test_on_unknown_object_is_a_failed_check_naming_it():
    c = P.on(cube_on_cube(), "Cube9", "Cube2")
    assert not c and "Cube9" in c.why and "Cube1" in c.why


def test_on_plate_accepts_food_sitting_below_the_rim():
    plate = obj(0.0, -0.2, TABLE_H, size=(0.25, 0.25, 0.025))
    s = feeding(Plate=plate, Ham=obj(0.02, -0.19, TABLE_H + 0.004, size=(0.08, 0.08, 0.006), resting_on="Plate"))
    assert P.on_plate(s, "Ham"), P.on_plate(s, "Ham").why
    s["objects"]["Ham"] = obj(0.3, -0.19, TABLE_H, size=(0.08, 0.08, 0.006))
    assert not P.on_plate(s, "Ham")


def test_on_table():
    s = cube_on_cube()
    assert P.on_table(s, "Cube2")
    assert P.on(s, "Cube2", "Table")
    c = P.on_table(s, "Cube1")
    assert not c and "above the table" in c.why


def test_on_table_fails_outside_area_and_below():
    s = state(A=obj(0.9, 0.0, TABLE_H), B=obj(0.0, 0.0, 0.0))
    assert not P.on_table(s, "A")
    assert "below the table" in P.on_table(s, "B").why


# ------------------------------------------------------------------- stacked


def three_stack():
    return state(Cube1=obj(0, 0, TABLE_H + 0.09, size=(0.03, 0.03, 0.03)),
                 Cube2=obj(0, 0, TABLE_H + 0.05, size=(0.04, 0.04, 0.04)),
                 Cube3=obj(0, 0, TABLE_H, size=(0.05, 0.05, 0.05)))


def test_stacked_any_order_finds_the_order():
    c = P.stacked(three_stack(), ["Cube3", "Cube1", "Cube2"])
    assert c and "Cube1 on Cube2 on Cube3" in c.why


def test_stacked_in_given_order_is_top_first():
    assert P.stacked(three_stack(), ["Cube1", "Cube2", "Cube3"], ordered=True)
    c = P.stacked(three_stack(), ["Cube3", "Cube2", "Cube1"], ordered=True)
    assert not c and "Cube3" in c.why


def test_stacked_fails_when_one_is_beside():
    s = three_stack()
    s["objects"]["Cube1"] = obj(0.2, 0, TABLE_H, size=(0.03, 0.03, 0.03))
    assert not P.stacked(s, ["Cube1", "Cube2", "Cube3"])
    assert not P.stacked(s, ["Cube1"])
    assert not P.stacked(s, ["Cube2", "Cube2"])


# ------------------------------------------------------------------- relations in the user's view


def side_by_side(dx):
    return state(A=obj(0.0, 0.0, TABLE_H), B=obj(dx, 0.0, TABLE_H))


def test_left_and_right_of():
    s = side_by_side(0.15)
    assert P.left_of(s, "A", "B") and P.right_of(s, "B", "A")
    assert not P.right_of(s, "A", "B") and not P.left_of(s, "B", "A")


def test_left_of_needs_a_margin():
    c = P.left_of(side_by_side(0.005), "A", "B")
    assert not c and "needs at least 2.5 cm" in c.why
    assert P.left_of(side_by_side(0.005), "A", "B", margin=0.001)


def test_in_front_of_is_closer_to_the_user():
    s = state(A=obj(0.0, -0.2, TABLE_H), B=obj(0.0, 0.1, TABLE_H))
    assert P.in_front_of(s, "A", "B") and P.behind(s, "B", "A")
    assert not P.in_front_of(s, "B", "A") and not P.behind(s, "A", "B")


# ------------------------------------------------------------------- near, mouth, held


def test_near_point_and_object():
    s = side_by_side(0.10)
    assert P.near(s, "A", [0.01, 0.0, TABLE_H + 0.025])
    assert not P.near(s, "A", [0.3, 0.0, TABLE_H])
    # Box gap: 10 cm between centres but only 5 cm between faces.
    assert P.near(s, "A", "B", tol=0.051)
    assert not P.near(s, "A", "B", tol=0.04)


def test_at_mouth():
    spoon = obj(0.0, -0.50, 1.14, size=(0.04, 0.15, 0.02), held=True)
    s = feeding(Spoon=spoon)
    s["gripper"]["holding"] = "Spoon"
    assert P.at_mouth(s, "Spoon") and P.held(s, "Spoon")
    s["objects"]["Spoon"] = obj(0.0, 0.0, TABLE_H, size=(0.04, 0.15, 0.02))
    c = P.at_mouth(s, "Spoon")
    assert not c and "from the mouth" in c.why


def test_at_mouth_without_a_person_says_so():
    c = P.at_mouth(side_by_side(0.1), "A")
    assert not c and "no person" in c.why


def test_held_either_flag_and_not_held():
    s = cube_on_cube()
    assert not P.held(s, "Cube1")
    s["gripper"]["holding"] = "Cube2"
    c = P.held(s, "Cube1")
    assert not c and "holds Cube2" in c.why
    assert P.held(s, "Cube2")


def test_held_by_person_reads_either_hand_over_key():
    s = feeding(Cup=obj(0.0, -0.4, 1.0))
    assert not P.held_by_person(s, "Cup") and not P.held_by_person(state(Cup=obj(0, 0, TABLE_H)), "Cup")
    s["objects"]["Cup"]["held_by_person"] = True
    assert P.held_by_person(s, "Cup") and not P.held(s, "Cup")  # the person's hold is not the robot's
    s["objects"]["Cup"]["held_by_person"] = False
    s["person"]["holding"] = ["Cup"]
    assert P.held_by_person(s, "Cup")
    c = P.held_by_person(s, "Spoon")
    assert not c and "Spoon" in c.why


# ------------------------------------------------------------------- off_table


def test_off_table_outside_below_and_zone():
    s = state(A=obj(0.9, 0.0, 0.4), B=obj(0.0, 0.0, 0.0), C=obj(0.0, 0.0, TABLE_H), D=obj(0.5, 0.35, TABLE_H))
    assert P.off_table(s, "A") and P.off_table(s, "B")
    assert not P.off_table(s, "C")
    assert not P.off_table(s, "D")
    s["zones"] = {"bin": {"x_range": [0.45, 0.6], "y_range": [0.3, 0.4]}}
    c = P.off_table(s, "D")
    assert c and "bin" in c.why


# ------------------------------------------------------------------- moved_by


def test_moved_by_within_tolerance():
    s0 = state(Sphere=obj(-0.2, 0.0, TABLE_H))
    s1 = copy.deepcopy(s0)
    s1["objects"]["Sphere"]["position"][0] += 0.48
    assert P.moved_by(s0, s1, "Sphere", [0.5, 0.0, 0.0])
    assert P.moved_by(s0, s1, "Sphere", [0.5, 0.0])
    c = P.moved_by(s0, s1, "Sphere", [0.0, 0.5, 0.0])
    assert not c and "off by" in c.why


def test_moved_by_2d_ignores_height_and_rejects_bad_vector():
    s0 = state(A=obj(0.0, 0.0, TABLE_H))
    s1 = copy.deepcopy(s0)
    s1["objects"]["A"]["position"][2] += 0.2
    assert P.moved_by(s0, s1, "A", [0.0, 0.0])
    assert not P.moved_by(s0, s1, "A", [0.0, 0.0, 0.0])
    assert not P.moved_by(s0, s1, "A", [1.0])


# ------------------------------------------------------------------- helpers


def bananas():
    return state(Banana1=obj(-0.3, 0.0, TABLE_H), Banana2=obj(0.2, -0.1, TABLE_H), Banana3=obj(0.0, 0.3, TABLE_H),
                 Cube1=obj(0.5, 0.0, TABLE_H))


def test_selection_helpers():
    s = bananas()
    names = P.matching(s, "banana")
    assert names == ["Banana1", "Banana2", "Banana3"]
    assert P.leftmost(s, names) == "Banana1"
    assert P.rightmost(s, names) == "Banana2"
    assert P.frontmost(s, names) == "Banana2"
    assert P.backmost(s, names) == "Banana3"
    assert P.closest_to(s, names, "Cube1") == "Banana2"
    assert P.closest_to(s, names, [0.0, 0.35, TABLE_H]) == "Banana3"


def test_selection_helpers_reject_unknown_and_empty():
    with pytest.raises(P.UnknownName):
        P.leftmost(bananas(), ["Banana9"])
    with pytest.raises(ValueError):
        P.rightmost(bananas(), [])


def test_distance_and_gap():
    s = side_by_side(0.10)
    assert P.distance(s, "A", "B") == pytest.approx(0.10)
    assert P.gap(s, "A", "B") == pytest.approx(0.05)
    assert P.gap(s, "A", [0.0, 0.0, TABLE_H + 0.01]) == 0.0
    assert P.distance(s, "gripper", "A") > 0.3


# ------------------------------------------------------------------- against real physics


@pytest.fixture(scope="module")
def real_worlds():
    from skillcomposer.sim.world import World

    return {"objects": World("objects"), "feeding": World("feeding")}


def drop_onto(world, name: str, support: str, dz: float = 0.02, settle_s: float = 0.8) -> None:
    """Put `name` just above `support`'s top centre and let physics settle it (no robot involved)."""
    import mujoco

    with world.lock:
        m, d = world.model, world.data
        s = world.state()["objects"]
        top_z = s[support]["position"][2] + s[support]["size"][2] / 2
        centre = s[support]["position"]
        body = m.body(name)
        adr = int(m.jnt_qposadr[body.jntadr[0]])
        offset = d.qpos[adr + 2] - s[name]["position"][2]  # body origin vs box centre
        d.qpos[adr:adr + 3] = (centre[0], centre[1], top_z + s[name]["size"][2] / 2 + dz + offset)
        d.qvel[int(m.jnt_dofadr[body.jntadr[0]]):][:6] = 0
        mujoco.mj_forward(m, d)
        mujoco.mj_step(m, d, nstep=int(settle_s / m.opt.timestep))


def test_initial_scenes_agree_with_the_worlds_own_contacts(real_worlds):
    for w in real_worlds.values():
        s = w.state()
        for name, o in s["objects"].items():
            assert P.on(s, name, o["resting_on"]), (name, P.on(s, name, o["resting_on"]).why)
            assert not P.off_table(s, name) and not P.held(s, name)


def test_a_cube_settled_on_another_is_on_it(real_worlds):
    w = real_worlds["objects"]
    snap = w.snapshot()
    try:
        drop_onto(w, "Cube3", "Cube1")  # Cube1 is turned 45 degrees: the footprint test must follow its yaw
        s = w.state()
        assert s["objects"]["Cube3"]["resting_on"] == "Cube1"
        c = P.on(s, "Cube3", "Cube1")
        assert c, c.why
        assert not P.on_table(s, "Cube3") and P.stacked(s, ["Cube3", "Cube1"], ordered=True)
    finally:
        w.restore(snap)


def test_food_settled_on_the_plate_is_on_the_plate(real_worlds):
    w = real_worlds["feeding"]
    snap = w.snapshot()
    try:
        drop_onto(w, "Strawberry1", "Plate")
        s = w.state()
        assert s["objects"]["Strawberry1"]["resting_on"] == "Plate"
        c = P.on_plate(s, "Strawberry1")
        assert c, c.why
    finally:
        w.restore(snap)
