"""World API: exact snapshot/restore, independent forks, determinism, callbacks, locking, manual control."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim.world import World

ARRAYS = ("qpos", "qvel", "act", "ctrl", "qacc_warmstart", "mocap_pos", "mocap_quat", "eq_active")


def arrays(world):
    d = world.data
    return {k: np.array(getattr(d, k)).copy() for k in ARRAYS} | {"time": np.array([d.time])}


def same(a, b):
    return all(a[k].tobytes() == b[k].tobytes() for k in a)


def test_snapshot_restore_is_bit_exact(world):
    world.execute(Call("grasp_object", {"name": "Cube3", "lift_height": 0.05}))
    snap = world.snapshot()
    at_snap = arrays(world)
    world.execute(Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 0.0, "relative": True}))
    after = arrays(world)
    assert not same(at_snap, after)
    world.restore(snap)
    assert same(arrays(world), at_snap)
    assert world.held == "Cube3"
    # Replaying the same call from the restored state reproduces the same physics bit for bit.
    world.execute(Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 0.0, "relative": True}))
    assert same(arrays(world), after)


def test_restore_brings_back_held_state_and_weld_assist():
    w = World("feeding")
    empty = w.snapshot()
    assert w.execute(Call("grasp_object", {"name": "Ham"})).ok
    holding = w.snapshot()
    eq = w.rig.grip_eq["Ham"]
    relpose = w.model.eq_data[eq].copy()
    w.restore(empty)
    assert w.held is None and not w.data.eq_active[eq]
    w.model.eq_data[eq] = 0.0
    w.restore(holding)
    assert w.held == "Ham" and w.data.eq_active[eq] and np.array_equal(w.model.eq_data[eq], relpose)


def test_fork_is_independent(world):
    before = arrays(world)
    state_before = world.state()
    fork = world.fork()
    assert same(arrays(fork), before) and fork.state() == state_before
    assert fork.model is not world.model and fork.data is not world.data and fork.lock is not world.lock
    run = fork.run([Call("grasp_object", {"name": "Cube1"}), Call("move_to_object", {"name": "Cube2", "offset_z": 0.12}),
                    Call("release_object", {})])
    assert run.ok
    assert fork.state()["objects"]["Cube1"]["resting_on"] == "Cube2"
    assert same(arrays(world), before) and world.state() == state_before


def test_same_seed_same_physics():
    a, b = World("bananas", seed=1), World("bananas", seed=1)
    prog = [Call("grasp_object", {"name": "Banana1"}), Call("release_object", {})]
    a.run(prog)
    b.run(prog)
    assert same(arrays(a), arrays(b))


def test_state_is_json_and_matches_the_contract(world):
    s = world.state()
    json.dumps(s)
    assert set(s) == {"objects", "gripper", "table"}
    assert set(s["objects"]["Cube1"]) == {"position", "size", "yaw_deg", "held", "resting_on"}
    assert set(s["gripper"]) == {"position", "open", "holding"}
    assert set(s["table"]) == {"height", "x_range", "y_range"}


def test_on_step_runs_at_about_30_hz_of_sim_time(world):
    times = []
    t0 = world.data.time
    world.execute(Call("move_to_position", {"x": 0.0, "y": 0.0, "z": -0.1, "relative": True, "duration": 1.0}),
                  on_step=lambda: times.append(world.data.time))
    elapsed = world.data.time - t0
    assert len(times) == pytest.approx(elapsed * 30, rel=0.25)
    gaps = np.diff(times)
    assert gaps.max() < 0.05


def test_lock_is_released_between_chunks(world):
    """Another thread can take the lock while a motion runs (so a renderer can draw frames mid-motion).

    At every frame callback a second thread takes the lock and reads the sim time; a motion that held the lock
    across chunks would leave it waiting. The 10 s join is a deadlock bound, not a speed check.
    """
    seen = []

    def read_under_lock():
        with world.lock:
            seen.append(world.data.time)

    def on_step():
        t = threading.Thread(target=read_under_lock)
        t.start()
        t.join(timeout=10)
        assert not t.is_alive(), "the world's lock stayed held between physics chunks"

    world.execute(Call("move_to_position", {"x": 0.05, "y": 0.0, "z": 0.0, "relative": True, "duration": 0.5}),
                  on_step=on_step)
    assert len(set(seen)) > 3


def test_reset_puts_everything_back():
    w = World("objects")
    fresh = w.state()
    w.run([Call("grasp_object", {"name": "Cube1"}), Call("move_to_position", {"x": 0.1, "y": 0, "z": 0, "relative": True})])
    assert w.state() != fresh
    w.reset()
    assert w.state() == fresh


def test_manual_jog_gripper_home(world):
    p0 = np.array(world.state()["gripper"]["position"])
    res = world.jog(0.0, -0.05, -0.05)
    assert res.ok
    assert np.allclose(world.state()["gripper"]["position"], p0 + [0, -0.05, -0.05], atol=0.004)
    assert world.set_gripper(False).ok and world.state()["gripper"]["open"] is False
    assert world.set_gripper(True).ok and world.state()["gripper"]["open"] is True
    assert world.home().ok
    assert np.allclose(world.arm_q(), world.home_q, atol=0.01)
    bad = world.jog(float("nan"), 0, 0)
    assert not bad.ok and bad.kind == "bad_args"


def test_manual_close_on_an_object_holds_it(world):
    assert world.execute(Call("move_to_object", {"name": "Cube3", "offset_z": 0.0})).ok
    res = world.set_gripper(False)
    assert res.ok and res.info["holding"] == "Cube3"
    assert world.jog(0, 0, 0.08).ok
    assert world.state()["objects"]["Cube3"]["held"]


def test_get_info_states_the_workspace_the_validator_checks():
    from skillcomposer.sim.world import World

    for scene in ("objects", "feeding"):
        w = World(scene)
        info, facts = w.get_info(), w.facts()
        assert info["workspace"]["lo"] == pytest.approx(list(facts.workspace_lo), abs=1e-4)
        assert info["workspace"]["hi"] == pytest.approx(list(facts.workspace_hi), abs=1e-4)
