"""The holds around a grasp and a release end once the state has settled (sim/settle.py), never later than their
fixed durations: a squeeze once the pads stop pressing in, a release once the fingers have opened and the object
is at rest, a dropped object only after it has landed and stopped."""

from __future__ import annotations

import numpy as np

from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim.settle import Settled
from skillcomposer.sim.world import World


def asleep(w: World, name: str) -> bool:
    return w.data.tree_asleep[w.model.body_treeid[w.rig.object_bodies[name]]] >= 0


def timed(w: World, run) -> float:
    t0 = float(w.data.time)
    run()
    return float(w.data.time) - t0


def test_a_set_down_release_ends_when_the_fingers_are_open_and_the_object_rests():
    w = World("objects")
    assert w.execute(Call("grasp_object", {"name": "Cube1"})).ok
    assert w.execute(Call("move_to_object", {"name": "Cube2", "offset_z": 0.12})).ok
    res = w.execute(Call("release_object", {}))
    assert res.ok and res.info["resting_on"] == "Cube2"
    assert asleep(w, "Cube1")  # at rest by MuJoCo's own criterion when the wait ended
    opening = observe.gripper_opening(w)
    assert abs(opening - 0.08) < 0.002  # fully open, as after the fixed pause


def test_the_release_hold_is_shorter_than_the_fixed_one_and_a_dropped_object_lands_first():
    w = World("objects")
    assert w.execute(Call("grasp_object", {"name": "Cube1", "lift_height": 0.15})).ok
    settled = Settled(w, "Cube1", opening=True)
    took = timed(w, lambda: w.release(None, hold=0.5, until=settled))
    assert took < 0.5 - 1e-9
    assert observe.resting_on(w, "Cube1") == "Table" and asleep(w, "Cube1")
    fall = np.sqrt(2 * 0.14 / 9.81)  # it was let go some 14 cm above the table
    assert took > fall  # not while it fell


def test_a_squeeze_ends_once_the_pads_stop_and_the_grasp_still_holds():
    w = World("objects")
    assert w.execute(Call("move_to_object", {"name": "Cube1", "offset_z": 0.0})).ok
    w.close_fingers(0.0)
    took = timed(w, lambda: w.follow(None, None, hold=0.4, until=Settled(w)))
    assert 0.04 - 1e-9 <= took < 0.4
    before = observe.gripper_opening(w)
    w.follow(None, None, hold=0.2)
    assert abs(observe.gripper_opening(w) - before) < 0.0005  # it had stopped pressing in
    res = World("objects").execute(Call("grasp_object", {"name": "Cube1"}))
    assert res.ok and abs(res.info["opening"] - 0.0598) < 0.001


def test_a_hold_whose_state_never_settles_lasts_its_full_length():
    w = World("objects")
    assert w.execute(Call("grasp_object", {"name": "Cube1"})).ok
    # the held cube never sleeps (welded to the arm), so a criterion that waits for it to rest never ends early
    took = timed(w, lambda: w.follow(None, None, hold=0.3, until=Settled(w, "Cube1")))
    assert abs(took - 0.3) < 1e-6
