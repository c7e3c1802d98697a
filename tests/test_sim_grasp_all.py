"""Every graspable object in every scene can be picked up, carried and set down again (real physics)."""

from __future__ import annotations

import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim.scenes import build_scene
from skillcomposer.sim.world import World

pytestmark = pytest.mark.slow

CASES = [(scene, o.name) for scene in ("objects", "feeding", "bananas")
         for o in build_scene(scene).info.objects if o.graspable]


@pytest.fixture(scope="module")
def worlds():
    made = {}

    def get(scene):
        if scene not in made:
            w = World(scene)
            made[scene] = (w, w.snapshot())
        w, snap = made[scene]
        w.restore(snap)
        return w
    return get


@pytest.mark.parametrize("scene,name", CASES)
def test_pick_carry_place(worlds, scene, name):
    w = worlds(scene)
    z0 = w.state()["objects"][name]["position"][2]
    res = w.execute(Call("grasp_object", {"name": name, "lift_height": 0.1}))
    assert res.ok, res
    assert w.state()["objects"][name]["position"][2] > z0 + 0.05
    move = w.execute(Call("move_to_position", {"x": 0.0, "y": -0.03, "z": 0.0, "relative": True}))
    assert move.ok, move
    rel = w.execute(Call("release_object", {}))
    assert rel.ok, rel
    w.follow(None, None, hold=0.5)
    s = w.state()
    assert s["gripper"]["holding"] is None
    assert s["objects"][name]["resting_on"] in ("Table", "Plate") or s["objects"][name]["position"][2] < z0 + 0.03
