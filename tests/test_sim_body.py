"""The body owns its grip: what is held, its grip weld, the held object's contacts with the hand (off while the weld
holds) and the fingers agree after every call and state change (grasp, release, hand-over and taking back, an
injected slip, closing and opening the gripper by hand, fork, snapshot/restore). Real MuJoCo physics in the real
scenes."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from test_sim_grasp import tear_mid_move
from world_snapshots import restored

from skillcomposer.program.model import Call
from skillcomposer.sim import grip, observe
from skillcomposer.sim.scenes import feeding as feeding_scene
from skillcomposer.sim.scenes import objects as objects_scene
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.world import World


def C(fn, **args):
    return Call(fn, args)


def consistent(w: World) -> None:
    assert w.grip_problems() == []
    welded = [n for n in w.rig.grip_eq if grip.welded(w.data, w.rig, n)]
    assert welded == ([w.held] if w.held is not None else [])
    assert not (w.held is not None and w.gripper_open)
    assert grip.without_hand_contacts(w.model, w.rig) == (welded if w.info.hand_contacts_off_while_held else [])
    assert w.state()["gripper"]["holding"] == w.held


def cut_world(module, cut: bool = True) -> World:
    """The scene with a held object's hand contacts switched off while its weld holds (the scene option, on in the
    built-in scenes), or with `cut=False` kept on (the pads press on a held object as well)."""
    data = load_scene_data(module.DATA)
    data["grip"] = {"hand_contacts_off_while_held": cut}
    return World.of_scene(build_from_data(data))


@pytest.fixture(scope="module", params=["pads", "cut"])
def objects(request):
    return cut_world(objects_scene, cut=request.param == "cut")


@pytest.fixture(scope="module")
def cut_objects():
    return cut_world(objects_scene)


@pytest.fixture
def cut(cut_objects):
    yield from restored(cut_objects)


@pytest.fixture
def world(objects):
    yield from restored(objects)


def test_grasp_and_release_keep_held_weld_and_fingers_in_step(world):
    consistent(world)
    assert world.execute(C("grasp_object", name="Cube3", lift_height=0.1)).ok
    assert world.held == "Cube3" and not world.gripper_open
    consistent(world)
    assert world.execute(C("move_to_object", name="Cube1", offset_z=0.0)).ok
    consistent(world)
    assert world.execute(C("release_object")).ok
    assert world.held is None and world.gripper_open
    consistent(world)


def _collide(m, g1: int, g2: int) -> bool:
    """MuJoCo's bit-mask rule for whether two geoms may touch."""
    return bool(m.geom_contype[g1] & m.geom_conaffinity[g2] or m.geom_contype[g2] & m.geom_conaffinity[g1])


def _touching(w: World, bodies: set[int], name: str) -> bool:
    me = w.rig.object_bodies[name]
    pairs = [(w.model.geom_bodyid[c.geom1], w.model.geom_bodyid[c.geom2]) for c in w.data.contact[:w.data.ncon]]
    return any((a == me and b in bodies) or (b == me and a in bodies) for a, b in pairs)


def test_a_held_object_meets_everything_but_the_hand(cut):
    world = cut
    m, rig = world.model, world.rig
    gripping = {rig.hand_body, *rig.finger_bodies}
    assert world.execute(C("grasp_object", name="Cube3", lift_height=0.0)).ok
    cube = rig.object_geoms["Cube3"]
    collidable = [g for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]]
    for g in collidable:
        if g in cube:
            continue
        was = bool(m.geom_conaffinity[g] & 1 or m.geom_contype[g] & 1)  # as the cube's world bits met it
        assert _collide(m, cube[0], g) == (was and m.geom_bodyid[g] not in gripping), m.geom(g).name
    # In the physics: still resting on the table in the closed hand, no pad contact left (the contacts of the
    # state after the grip: the last step ran before it).
    mujoco.mj_forward(m, world.data)
    assert _touching(world, {rig.table_body}, "Cube3")
    assert not _touching(world, gripping, "Cube3")
    consistent(world)
    # The fingers stay where they closed on it through a carry: a squeeze with no pad contacts would close them
    # through the cube.
    gap = observe.gripper_opening(world)
    assert gap > 0.025
    assert world.execute(C("move_to_position", x=0.1, y=0.0, z=0.1, relative=True)).ok
    assert abs(observe.gripper_opening(world) - gap) < 0.001
    consistent(world)
    assert world.execute(C("release_object")).ok
    assert all(m.geom_contype[g] == 1 for g in cube)
    for g in collidable:
        if m.geom_bodyid[g] in gripping:
            assert _collide(m, cube[0], g)
    consistent(world)


def test_an_injected_slip_lets_go_of_the_object(world):
    res = tear_mid_move(world)
    assert res.kind == "dropped"
    assert world.held is None
    consistent(world)


def test_manual_close_and_open(world):
    assert world.execute(C("move_to_object", name="Cube2", offset_z=0.0)).ok
    res = world.set_gripper(False)
    assert res.ok and res.info["holding"] in (None, "Cube2") and not world.gripper_open
    consistent(world)
    assert world.set_gripper(True).ok and world.held is None and world.gripper_open
    consistent(world)


def test_fork_and_snapshot_restore_carry_the_grip_whole(world):
    empty = world.snapshot()
    assert world.execute(C("grasp_object", name="Cube3", lift_height=0.1)).ok
    holding = world.snapshot()
    fork = world.fork()
    assert fork.held == "Cube3" and np.array_equal(fork.held_offset, world.held_offset)
    assert grip.without_hand_contacts(fork.model, fork.rig) == (["Cube3"] if fork.info.hand_contacts_off_while_held
                                                                 else [])
    consistent(fork)
    assert fork.execute(C("release_object")).ok
    consistent(fork)
    consistent(world)  # the fork's release left the original holding
    assert world.held == "Cube3"
    world.restore(empty)
    consistent(world)
    world.restore(holding)
    assert world.held == "Cube3"
    consistent(world)
    world.restore(empty)
    assert grip.without_hand_contacts(world.model, world.rig) == []
    consistent(world)


def test_a_weld_the_body_did_not_make_is_reported(world):
    """The check can fail: a grip weld switched on behind the body's back is a disagreement."""
    world.data.eq_active[world.rig.grip_eq["Cube2"]] = 1
    assert any("Cube2" in p for p in world.grip_problems())


def test_without_the_option_a_held_object_keeps_its_pad_contacts(objects):
    if objects.info.hand_contacts_off_while_held:
        pytest.skip("the option is on in this parametrisation")
    snap = objects.snapshot()
    try:
        assert objects.execute(C("grasp_object", name="Cube3", lift_height=0.0)).ok
        mujoco.mj_forward(objects.model, objects.data)
        assert all(objects.model.geom_contype[g] == 1 for g in objects.rig.object_geoms["Cube3"])
        assert _touching(objects, set(objects.rig.finger_bodies), "Cube3")
    finally:
        objects.restore(snap)


def test_a_contact_filter_the_body_did_not_set_is_reported(world):
    world.model.geom_contype[world.rig.object_geoms["Cube1"][0]] = 8
    try:
        assert any("Cube1" in p for p in world.grip_problems())
    finally:
        world.model.geom_contype[world.rig.object_geoms["Cube1"][0]] = 1


@pytest.mark.parametrize("option", ["pads", "cut"])
def test_hand_over_and_taking_it_back(option):
    w = cut_world(feeding_scene, cut=option == "cut")
    for call in (C("grasp_object", name="Cup"), C("move_to_object", name="mouth")):
        assert w.execute(call).ok
        consistent(w)
    res = w.execute(C("release_object"))
    assert res.ok and res.info["handed_to_person"] is True
    assert w.held is None and w.person_holding() == ["Cup"]
    consistent(w)
    assert w.execute(C("grasp_object", name="Cup")).ok  # the person lets go when the robot takes it back
    assert w.held == "Cup" and w.person_holding() == []
    consistent(w)
