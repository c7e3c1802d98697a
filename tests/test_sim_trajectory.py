"""The world's trajectory recorder on the real scenes: what a sample holds, its rate, motion ends, and that dry
runs (forks) record nothing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim.trajectory import PERIOD, Recorder, full_states, recording, touching_person


@pytest.fixture
def w(feeding):  # the feeding scene (tests/conftest.py), restored after each test
    return feeding


def test_a_motion_is_sampled_at_the_period_and_at_its_end(w):
    start = np.array(w.state()["gripper"]["position"])
    target = start + (0.10, -0.05, -0.10)
    with recording(w) as rec:
        res = w.execute(Call("move_to_position", {"x": float(target[0]), "y": float(target[1]),
                                                  "z": float(target[2])}))
    assert res.ok, res
    assert w.recorder is None  # detached after the block
    ts = [s["t"] for s in rec.samples]
    assert len(ts) >= 3 and ts == sorted(ts)
    gaps = np.diff(ts)
    assert gaps.max() <= PERIOD + 0.03  # a control chunk (20 ms) of slack
    assert np.linalg.norm(np.array(rec.samples[-1]["gripper"]["position"]) - target) < 0.01  # the arrival
    # The gripper moves between the two ends, so the samples see it on its way.
    d = [np.linalg.norm(np.array(s["gripper"]["position"]) - start) for s in rec.samples]
    assert any(0.02 < x < np.linalg.norm(target - start) - 0.02 for x in d)


def test_a_sample_is_a_state_without_constants_and_full_states_puts_them_back(w):
    s0 = w.state()
    with recording(w) as rec:
        w.execute(Call("grasp_object", {"name": "Peach"}))
    smp = rec.samples[-1]
    assert "table" not in smp and "size" not in smp["objects"]["Peach"]
    assert smp["person"]["touching"] == [] and smp["person"]["mouth"] == s0["person"]["mouth"]
    assert set(smp["objects"]) == set(s0["objects"])
    full = full_states(rec.samples, s0)[-1]
    assert full["table"] == s0["table"] and full["objects"]["Peach"]["size"] == s0["objects"]["Peach"]["size"]
    assert smp["gripper"]["holding"] == "Peach" and smp["objects"]["Peach"]["held"] is True
    assert any(not s["objects"]["Peach"]["held"] for s in rec.samples)  # before the fingers closed


def test_a_dry_run_in_a_fork_records_nothing(w):
    with recording(w) as rec:
        fork = w.fork()
        assert fork.recorder is None
        fork.execute(Call("move_to_position", {"x": 0.0, "y": 0.0, "z": 1.0}))
    assert rec.samples == []


def test_a_bad_period_is_refused():
    with pytest.raises(ValueError, match="period"):
        Recorder(period=0)


def test_full_states_copies_samples_as_deeply_as_deepcopy(w):
    import copy

    s0 = w.state()
    with recording(w) as rec:
        w.execute(Call("move_to_position", {"x": 0.0, "y": 0.0, "z": 0.05, "relative": True}))
    before = copy.deepcopy(rec.samples)
    full = full_states(rec.samples, s0)
    assert [{k: v for k, v in f.items() if k != "table"} for f in full] != before  # sizes were put back
    full[0]["objects"]["Peach"]["position"][0] = 99.0  # a check that scribbles on its copy ...
    full[0]["person"]["touching"].append("robot")
    assert rec.samples == before  # ... leaves the recorded samples alone


def test_touching_person_names_what_touches_the_person(w):
    assert touching_person(w) == []
    name = w.info.objects[0].name
    body = w.rig.object_bodies[name]
    adr = w.model.jnt_qposadr[w.model.body_jntadr[body]]
    w.data.qpos[adr:adr + 3] = w.data.geom_xpos[w.rig.head_geom]  # the object inside the person's head
    mujoco.mj_forward(w.model, w.data)
    assert touching_person(w) == [name]
