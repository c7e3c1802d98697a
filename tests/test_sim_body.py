"""The body owns its grip: what is held, its grip weld and the fingers agree after every call and state change
(grasp, release, hand-over and taking back, an injected slip, closing and opening the gripper by hand, fork,
snapshot/restore). Real MuJoCo physics in the real scenes."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim import grip
from skillcomposer.sim.world import World


def C(fn, **args):
    return Call(fn, args)


def consistent(w: World) -> None:
    assert w.grip_problems() == []
    welded = [n for n in w.rig.grip_eq if grip.welded(w.data, w.rig, n)]
    assert welded == ([w.held] if w.held is not None else [])
    assert not (w.held is not None and w.gripper_open)
    assert w.state()["gripper"]["holding"] == w.held


@pytest.fixture(scope="module")
def objects():
    return World("objects")


@pytest.fixture
def world(objects):
    snap = objects.snapshot()
    yield objects
    objects.restore(snap)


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


def test_an_injected_slip_lets_go_of_the_object(world):
    assert world.execute(C("grasp_object", name="Cube3")).ok
    adr = world.model.jnt_qposadr[world.model.body("Cube3").jntadr[0]]

    def tear():
        if world.held == "Cube3" and world.tcp()[0] > 0.05:
            world.data.qpos[adr:adr + 3] = [0.0, -0.2, 0.8]
            mujoco.mj_forward(world.model, world.data)

    res = world.execute(C("move_to_position", x=0.2, y=0.0, z=0.0, relative=True), on_step=tear)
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


def test_a_weld_the_body_did_not_make_is_reported(world):
    """The check can fail: a grip weld switched on behind the body's back is a disagreement."""
    world.data.eq_active[world.rig.grip_eq["Cube2"]] = 1
    assert any("Cube2" in p for p in world.grip_problems())


def test_hand_over_and_taking_it_back():
    w = World("feeding")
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
