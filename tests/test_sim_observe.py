"""Reading the scene (sim/observe.py) on the real scenes: the array-filtered readers agree with what a plain
reading of the world says."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim.scenes import feeding as feeding_scene
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.world import World


@pytest.fixture(scope="module")
def feeding():
    return World("feeding")


def test_all_corners_are_each_objects_corners(feeding):
    names = [o.name for o in feeding.info.objects]
    together = observe.all_corners(feeding, names)
    assert together.shape == (len(names), 8, 3)
    for n, c in zip(names, together):
        assert np.array_equal(c, observe.corners(feeding, n))


def test_resting_on_reads_the_support_below_and_nothing_for_a_held_object():
    w = World("objects")
    assert {observe.resting_on(w, o.name) for o in w.info.objects} == {"Table"}
    assert w.execute(Call("grasp_object", {"name": "Cube1"})).ok
    assert observe.resting_on(w, "Cube1") is None  # in the hand
    assert w.execute(Call("move_to_object", {"name": "Cube2", "offset_z": 0.12})).ok
    assert w.execute(Call("release_object", {})).ok
    assert observe.resting_on(w, "Cube1") == "Cube2"


def test_contacts_between_counts_only_the_two_sets():
    # Sleeping objects press on nothing (MuJoCo computes no force for them; the person watch reads only the
    # awake robot and what it holds): the forces between objects and the table are read with sleeping off.
    data = load_scene_data(feeding_scene.DATA)
    data["physics"] = {"sleep": False}
    feeding = World.of_scene(build_from_data(data))
    rig = feeding.rig
    objects = set(rig.object_bodies.values())
    assert observe.contacts_between(feeding, rig.robot_bodies, {rig.person_body}) == 0.0
    # objects rest on the table: force between objects and the table body, none between objects and the person
    assert observe.contacts_between(feeding, objects, {rig.table_body}) > 0.0
    assert observe.contacts_between(feeding, objects, {rig.person_body}) == 0.0


def test_get_info_states_the_serve_point_move_to_mouth_aims_at():
    """person.serve_point is where move_to_object("mouth") aims before its offsets (as an object's position is
    for move_to_object(name)): with offset_z 0.1 the tool ends 10 cm over it, level with the mouth."""
    w = World("feeding")
    person = w.get_info()["person"]
    assert w.get_info("mouth")["person"]["serve_point"] == person["serve_point"]
    assert w.execute(Call("move_to_object", {"name": "mouth", "offset_z": 0.1})).ok
    tcp = np.asarray(w.get_info()["gripper"]["position"])
    assert np.linalg.norm(tcp - (np.asarray(person["serve_point"]) + [0, 0, 0.1])) < 0.01
    assert "person" not in World("objects").get_info()


def _every_contact(w):
    """The world's contacts as the collision stage finds them with sleeping off: a sleeping object still rests
    on what it fell asleep on, though MuJoCo skips its contacts while it sleeps."""
    model = copy.deepcopy(w.model)
    model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    data = mujoco.MjData(model)
    mujoco.mj_copyData(data, model, w.data)
    mujoco.mj_collision(model, data)
    return data


def _plain_resting_on(w, name):
    """resting_on as a loop over every contact says it (the definition the array reading must keep)."""
    if w.held == name:
        return None
    me, best, best_z = w.rig.object_bodies[name], None, -np.inf
    data = _every_contact(w)
    for i in range(data.ncon):
        con = data.contact[i]
        b1, b2 = int(w.model.geom_bodyid[con.geom1]), int(w.model.geom_bodyid[con.geom2])
        if me not in (b1, b2) or con.dist > 0.002:
            continue
        other = b2 if b1 == me else b1
        nz = con.frame[2] if b2 == me else -con.frame[2]
        label = observe.body_label(w, other)
        if other in w.rig.robot_bodies or nz < 0.5 or label is None:
            continue
        if con.pos[2] > best_z:
            best, best_z = label, con.pos[2]
    return best


def test_supports_reads_every_object_as_a_loop_over_the_contacts_would():
    w = World("objects")
    names = [o.name for o in w.info.objects]

    def agree():
        on = observe.supports(w)
        plain = {n: _plain_resting_on(w, n) for n in names}
        assert {n: on.get(n) for n in names} == plain
        assert {n: observe.resting_on(w, n) for n in names} == plain
        assert all(observe.state(w)["objects"][n]["resting_on"] == plain[n] for n in names)
        return plain

    assert set(agree().values()) == {"Table"}
    assert w.execute(Call("grasp_object", {"name": "Cube1"})).ok
    assert agree()["Cube1"] is None and "Cube1" not in observe.supports(w)
    assert w.execute(Call("move_to_object", {"name": "Cube2", "offset_z": 0.12})).ok
    assert w.execute(Call("release_object", {})).ok
    assert agree()["Cube1"] == "Cube2"
