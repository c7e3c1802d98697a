"""Grasps that hold through every motion the primitives allow, grasps from placed poses, guarded placing, and
argument ranges from program/primitives.json alone (real MuJoCo physics)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from test_sim_primitives import C

from skillcomposer.program import SceneFacts, SchemaStore, bind, validate
from skillcomposer.program.model import Call
from skillcomposer.sim import carry, observe


def in_hand_drift(world, name):
    return float(np.linalg.norm(observe.in_hand(world, name) - world.held_offset))


# ---- held through motions ------------------------------------------------------------------------------
@pytest.mark.parametrize("name,lift", [("Can", 0.5), ("Orange", 0.3), ("Banana2", 0.15)])
def test_round_and_long_objects_stay_in_hand_through_fast_carries(world, name, lift):
    """Before the grip weld these slipped out during 2 s moves (benchmarks/grasp_bench.py)."""
    res = world.execute(C("grasp_object", name=name, lift_height=lift))
    assert res.ok, res
    lo, hi = world.info.workspace_lo, world.info.workspace_hi
    for x, y, z in ((hi[0] - 0.03, hi[1] - 0.03, hi[2] - 0.03), (lo[0] + 0.03, lo[1] + 0.03, 0.9),
                    (0.0, 0.0, 1.0)):
        move = world.execute(C("move_to_position", x=x, y=y, z=z, duration=0.2))
        assert move.ok, move
        assert world.held == name and in_hand_drift(world, name) < 0.01
    world.follow(None, None, hold=1.0)
    assert world.state()["objects"][name]["held"] and in_hand_drift(world, name) < 0.01


def test_the_highest_lift_the_schema_allows_is_accepted(world):
    res = world.execute(C("grasp_object", name="Cube2", lift_height=bind.maximum("grasp_object", "lift_height")))
    assert res.ok, res
    assert res.info["lifted"] > 0.1  # as high as the arm reaches; a shortfall is stated, not an error
    if res.info["lifted"] < 0.5 - 1e-9:
        assert "out of reach" in res.info["note"]


def tear_mid_move(world, name: str = "Cube3"):
    """The injected slip of the reliability tests: grasp `name`, then tear it out of the hand mid-move."""
    assert world.execute(C("grasp_object", name=name)).ok
    adr = world.model.jnt_qposadr[world.model.body(name).jntadr[0]]

    def tear():
        if world.held == name and world.tcp()[0] > 0.05:
            world.data.qpos[adr:adr + 3] = [0.0, -0.2, 0.8]
            mujoco.mj_forward(world.model, world.data)

    return world.execute(C("move_to_position", x=0.2, y=0.0, z=0.0, relative=True), on_step=tear)


def test_a_torn_away_object_is_reported_as_a_slip(world):
    res = tear_mid_move(world)
    assert not res.ok and res.kind == "dropped" and "slipped out" in res.reason
    assert world.held is None and not world.data.eq_active.any()


# ---- grasps from placed poses ------------------------------------------------------------------------------
def test_strawberries_are_graspable_after_one_was_put_on_the_plate(feeding):
    """The Feeding bug: after one pick-and-place onto the plate the others closed on one finger only."""
    run = feeding.run([C("grasp_object", name="Strawberry1"), C("move_to_object", name="Plate"),
                       C("release_object")])
    assert run.ok, [str(r) for r in run.results]
    assert feeding.state()["objects"]["Strawberry1"]["resting_on"] == "Plate"
    for other in ("Strawberry2", "Strawberry3"):
        snap = feeding.snapshot()
        res = feeding.execute(C("grasp_object", name=other))
        assert res.ok, res
        feeding.restore(snap)
    res = feeding.execute(C("grasp_object", name="Strawberry1"))  # and the one on the plate
    assert res.ok, res


def test_a_block_grasped_again_from_on_top_of_another(world):
    run = world.run([C("grasp_object", name="Cube3"), C("move_to_object", name="Cube1", offset_z=0.0),
                     C("release_object")])
    assert run.ok, [str(r) for r in run.results]
    assert world.state()["objects"]["Cube3"]["resting_on"] == "Cube1"
    res = world.execute(C("grasp_object", name="Cube3"))
    assert res.ok, res


# ---- guarded placing ---------------------------------------------------------------------------------------
def test_a_target_a_little_too_low_rests_the_object_on_the_table(feeding):
    assert feeding.execute(C("grasp_object", name="Peach")).ok
    xy = observe.center(feeding, "Peach")[:2]
    res = feeding.execute(C("move_to_position", x=float(xy[0]), y=float(xy[1]) - 0.04, z=0.765))
    assert res.ok, res
    assert res.info["rests_on"] == "Table" and "rests on the Table" in res.info["note"]
    bottom = observe.corners(feeding, "Peach")[:, 2].min()
    assert bottom == pytest.approx(feeding.info.table_height, abs=0.006)
    assert feeding.held == "Peach"
    rel = feeding.execute(C("release_object"))
    assert rel.ok and rel.info["resting_on"] == "Table"


def test_move_to_object_with_zero_offset_puts_it_on_that_object(world):
    assert world.execute(C("grasp_object", name="Cube1")).ok
    res = world.execute(C("move_to_object", name="Cube2", offset_z=0.0))
    assert res.ok, res
    assert res.info["rests_on"] == "Cube2"
    assert world.execute(C("release_object")).ok
    world.follow(None, None, hold=0.5)
    s = world.state()
    assert s["objects"]["Cube1"]["resting_on"] == "Cube2"
    assert np.linalg.norm(np.subtract(s["objects"]["Cube1"]["position"][:2], s["objects"]["Cube2"]["position"][:2])) < 0.015


def test_a_target_deep_in_the_table_is_refused_and_nothing_moves(world):
    assert world.execute(C("grasp_object", name="Cube2")).ok
    before = world.state()
    xy = observe.center(world, "Cube2")[:2]
    res = world.execute(C("move_to_position", x=float(xy[0]), y=float(xy[1]), z=world.info.table_height - 0.05))
    assert not res.ok and res.kind == "unreachable"
    assert "into the Table" in res.reason and res.info["depth"] > carry.DEEP
    assert world.state()["gripper"] == before["gripper"]
    res = world.execute(C("move_to_object", name="Cube1", offset_z=-0.1))
    assert not res.ok and "into the" in res.reason


def test_an_ordinary_move_reports_no_guarded_stop(world):
    assert world.execute(C("grasp_object", name="Cube2")).ok
    res = world.execute(C("move_to_position", x=0.0, y=0.0, z=0.05, relative=True))
    assert res.ok and "rests_on" not in res.info and "note" not in res.info


# ---- one source of truth for argument ranges -------------------------------------------------------------
def numeric_limits():
    for schema in SchemaStore().primitives():
        for p in schema.params:
            if p.type == "number" and p.maximum is not None:
                yield schema.name, p


def test_the_simulator_accepts_exactly_what_the_validator_accepts():
    store = SchemaStore()
    facts = SceneFacts(object_names=("Cube1",), workspace_lo=None, workspace_hi=None)
    required = {"move_to_object": {"name": "Cube1"}, "grasp_object": {"name": "Cube1"},
                "move_to_position": {"x": 0.0, "y": 0.0, "z": 0.0, "relative": True}, "release_object": {}}
    checked = 0
    for fn, p in numeric_limits():
        for value, fine in ((p.maximum, True), (p.maximum + 1e-3, False)):
            args = {**required[fn], p.name: value}
            problems = validate([Call(fn, args)], store, facts)
            _, bind_problem = bind.bind(fn, args)
            assert (not problems) == fine and (bind_problem is None) == fine, (fn, p.name, value, problems,
                                                                                 bind_problem)
            checked += 1
    assert checked >= 8


def test_a_validated_lift_is_never_refused_by_the_dry_run(world):
    res = world.execute(C("grasp_object", name="Cube3", lift_height=0.5))
    assert res.kind != "bad_args", res
    res = world.execute(C("release_object", lift_before_release=True, lift_height=0.7))
    assert res.kind == "bad_args" and "at most 0.5" in res.reason


def test_a_finger_beside_a_banana_does_not_come_down_on_the_block_next_to_it(world):
    """A block touching the banana's side at its middle lies under one finger's landing spot (the grasp_bench
    misses: a banana resting against or across blocks). The grasp moves along the banana to where both fingers
    land clear and closes on its body: before, the finger stood on the block and the pads pinched the tip."""
    m, d = world.model, world.data
    b = observe.center(world, "Banana1")
    width = float(observe.size(world, "Banana1")[1])
    adr = m.jnt_qposadr[m.body("Cube2").jntadr[0]]
    d.qpos[adr:adr + 3] = [b[0] + width / 2 + 0.026, b[1], world.info.table_height + 0.023]
    mujoco.mj_forward(m, d)
    world.follow(None, None, hold=0.5)
    res = world.execute(C("grasp_object", name="Banana1"))
    assert res.ok, res
    assert res.info["opening"] > 0.5 * width
