"""Sleeping bodies (sim/sleep.py, scene data `physics: {sleep: ...}`): on in the scenes from their data; a
snapshot, a restore and a fork carry the sleep state so the physics goes on bit for bit; objects wake when the
arm or another object disturbs them and fall when their support is pushed away; a released object comes to rest
on its support before it sleeps; what rests on what reads sleeping objects too."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim.modelcopy import ModelCopies
from skillcomposer.sim.scenes import build_scene
from skillcomposer.sim.scenes import objects as objects_scene
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.world import World

SLEEP = int(mujoco.mjtEnableBit.mjENBL_SLEEP)
STACK = [Call("grasp_object", {"name": "Cube1"}), Call("move_to_object", {"name": "Cube2", "offset_z": 0.12}),
         Call("release_object", {})]
MORE = [Call("grasp_object", {"name": "Apple"}), Call("move_to_object", {"name": "Cube1", "offset_z": 0.2}),
        Call("release_object", {})]


def island(w: World, name: str) -> set[int]:
    """The trees sleeping in one island with `name`'s (empty while it is awake)."""
    trees, t = set(), int(w.model.body_treeid[w.rig.object_bodies[name]])
    while w.data.tree_asleep[t] >= 0 and t not in trees:
        trees.add(t)
        t = int(w.data.tree_asleep[t])
    return trees


def tree(w: World, name: str) -> int:
    return int(w.model.body_treeid[w.rig.object_bodies[name]])


def everything(w: World) -> tuple:
    snap = w.snapshot()
    return snap.state.tolist(), [a.tolist() for a in snap.sleep.arrays], snap.sleep.counts, w.state()


@pytest.mark.parametrize("scene", ["objects", "feeding", "bananas"])
def test_the_scenes_sleep_as_their_data_asks(scene):
    built = build_scene(scene)
    assert built.info.physics.sleep and built.model.opt.enableflags & SLEEP
    assert built.model.opt.sleep_tolerance == built.info.physics.sleep_tolerance
    w = World.of_scene(built)
    w.follow(None, None, hold=0.5)  # the bananas rock a little longer than the reset's settle
    assert w.data.tree_asleep[int(w.model.body_treeid[w.rig.hand_body])] < 0  # the arm never sleeps
    assert all(w.data.tree_asleep[tree(w, o.name)] >= 0 for o in w.info.objects)  # every object at rest


def test_a_scene_without_physics_settings_does_not_sleep_and_a_bad_setting_is_refused():
    data = load_scene_data(objects_scene.DATA)
    del data["physics"]
    built = build_from_data(data)
    assert not built.info.physics.sleep and not built.model.opt.enableflags & SLEEP
    data["physics"] = {"sleep": True, "sleep_tolerence": 0.01}
    with pytest.raises(ValueError, match="unknown settings.*sleep_tolerence"):
        build_from_data(data)
    data["physics"] = {"sleep": True, "sleep_tolerance": 0}
    with pytest.raises(ValueError, match="sleep_tolerance must be positive"):
        build_from_data(data)


def test_a_restored_or_forked_world_with_sleeping_objects_goes_on_as_a_fresh_run_bit_for_bit():
    first = World("objects")
    assert first.run(STACK).ok
    snap = first.snapshot()
    assert snap.sleep.any_asleep and island(first, "Cube1") == {tree(first, "Cube1"), tree(first, "Cube2")}
    fork = first.fork()  # a fresh data from a model copy
    assert first.run(MORE).ok
    assert not first.snapshot().sleep.same(snap.sleep)
    fresh = World("objects")  # shares nothing with the first
    assert fresh.run(STACK).ok and fresh.run(MORE).ok
    assert everything(first) == everything(fresh)
    assert fork.run(MORE).ok
    assert everything(fork) == everything(fresh)
    first.restore(snap)  # back in its own data, which went on meanwhile
    assert first.run(MORE).ok
    assert everything(first) == everything(fresh)


def test_a_fork_from_a_reused_model_copy_gets_the_sleep_settings_back():
    w = World("objects")
    copies = ModelCopies(w.model)
    spare = copies.take()
    spare.opt.enableflags &= ~SLEEP
    spare.opt.sleep_tolerance = 0.5
    spare.tree_sleep_policy[:] = int(mujoco.mjtSleepPolicy.mjSLEEP_NEVER)
    del spare
    again = copies.take()
    assert again.opt.enableflags == w.model.opt.enableflags and again.opt.sleep_tolerance == 0.001
    assert np.array_equal(again.tree_sleep_policy, w.model.tree_sleep_policy)


def test_a_released_object_comes_to_rest_on_its_support_before_it_sleeps():
    """Held still, the object's count had reached "ready to sleep"; as the weld ended it fell asleep at once,
    hanging a millimetre above the cube it was let go over (sim/sleep.py restart)."""
    data = load_scene_data(objects_scene.DATA)
    data["physics"] = {"sleep": False}
    awake, sleeping = World.of_scene(build_from_data(data)), World("objects")
    for w in (awake, sleeping):
        assert w.run(STACK).ok
        w.follow(None, None, hold=0.5)
    assert observe.resting_on(sleeping, "Cube1") == "Cube2" == observe.resting_on(awake, "Cube1")
    assert island(sleeping, "Cube1") == {tree(sleeping, "Cube1"), tree(sleeping, "Cube2")}
    drop = observe.center(sleeping, "Cube1")[2] - observe.center(sleeping, "Cube2")[2]
    touching = (observe.size(sleeping, "Cube1")[2] + observe.size(sleeping, "Cube2")[2]) / 2
    assert abs(drop - touching) < 0.0005  # resting on it, not above it
    assert abs(observe.center(sleeping, "Cube1")[2] - observe.center(awake, "Cube1")[2]) < 0.0005


def test_a_sleeping_stack_wakes_when_the_arm_pushes_its_bottom_away_and_the_top_falls():
    w = World("objects")
    assert w.run(STACK).ok
    w.follow(None, None, hold=0.3)
    assert observe.resting_on(w, "Cube1") == "Cube2" and island(w, "Cube1")
    bottom = observe.center(w, "Cube2")
    assert w.execute(Call("move_to_position", {"x": float(bottom[0] - 0.1), "y": float(bottom[1]),
                                               "z": float(bottom[2] + 0.15)})).ok
    assert island(w, "Cube1")  # the arm beside the stack, not touching it: still asleep
    assert w.jog(0, 0, -0.15).ok and w.jog(0.12, 0, 0).ok  # down beside the bottom cube, then through it
    w.follow(None, None, hold=0.5)
    assert observe.center(w, "Cube2")[0] > bottom[0] + 0.03  # pushed away
    assert observe.resting_on(w, "Cube1") == "Table"
    assert abs(observe.center(w, "Cube1")[2] - (w.info.table_height + observe.size(w, "Cube1")[2] / 2)) < 0.002


def test_stacking_onto_a_sleeping_object_wakes_it_and_they_sleep_as_one():
    w = World("objects")
    assert island(w, "Cube2") == {tree(w, "Cube2")}  # asleep alone on the table
    assert w.run(STACK[:2]).ok
    assert island(w, "Cube2")  # the held cube above it has not touched it
    assert w.execute(STACK[2]).ok
    assert island(w, "Cube1") == island(w, "Cube2") == {tree(w, "Cube1"), tree(w, "Cube2")}


def test_a_handed_over_object_stays_awake_in_the_persons_hand_and_the_rest_sleep():
    w = World("feeding")
    program = [Call("grasp_object", {"name": "Cup"}), Call("move_to_object", {"name": "mouth"}),
               Call("release_object", {})]
    assert w.run(program).ok
    w.follow(None, None, hold=0.5)
    holding = observe.person_holding(w)
    assert holding == ["Cup"]
    assert w.data.tree_asleep[tree(w, "Cup")] < 0  # welded to the person's (mocap) hand
    assert all(w.data.tree_asleep[tree(w, o.name)] >= 0 for o in w.info.objects if o.name not in holding)
    on = observe.supports(w)  # the sleeping ones still rest on something
    assert "Cup" not in on and all(on.get(o.name) for o in w.info.objects if o.name not in holding)
