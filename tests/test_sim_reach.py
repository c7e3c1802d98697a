"""Full reach: every point the scene promises (the seed layout's footprint, the floor drop strips past the table
edges, the whole stated workspace box) and every object's grasp pose are reached pointing down."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim.ik import top_down_rotation
from skillcomposer.sim.reach import grid, reachable, regions
from skillcomposer.sim.scenes.specs import Region
from skillcomposer.sim.world import World

SCENES = ("objects", "feeding", "bananas")


@pytest.fixture(scope="module", params=SCENES)
def world(request):
    return World(request.param)


def _misses(world, points):
    return [np.round(p, 3).tolist() for p in points if reachable(world.ik, world.home_q, p) is None]


def test_layout_area_covers_the_seed_layout_from_rest_to_30cm_above(world):
    info = world.info
    area = info.layout_area
    assert area is not None
    for name, p in info.initial_positions.items():
        assert area.lo[0] < p[0] < area.hi[0] and area.lo[1] < p[1] < area.hi[1], name
    assert area.lo[2] <= info.table_height + 0.02
    assert area.hi[2] - area.lo[2] >= 0.30


def test_every_grid_point_of_every_region_is_reached_pointing_down(world):
    for region in regions(world.info):
        missed = _misses(world, grid(region, 0.05))
        assert not missed, f"{world.scene} {region.name}: {len(missed)} points out of reach, e.g. {missed[:3]}"


def test_drop_zones_lie_past_the_table_edges_over_the_floor(world):
    info = world.info
    assert len(info.drop_zones) >= 2
    for zone in info.drop_zones:
        c = (np.array(zone.lo) + np.array(zone.hi)) / 2
        outside_x = not info.table_x[0] <= zone.lo[0] <= info.table_x[1] or not (
            info.table_x[0] <= zone.hi[0] <= info.table_x[1])
        outside_y = not info.table_y[0] <= zone.lo[1] <= info.table_y[1] or not (
            info.table_y[0] <= zone.hi[1] <= info.table_y[1])
        assert outside_x or outside_y, zone
        assert not (info.table_x[0] < c[0] < info.table_x[1] and info.table_y[0] < c[1] < info.table_y[1]), zone
        assert zone.lo[2] <= info.table_height + 1e-9 and zone.hi[2] >= info.table_height + 0.3


def test_stated_workspace_box_is_the_reached_one(world):
    lo, hi = np.array(world.info.workspace_lo), np.array(world.info.workspace_hi)
    # The box holds every promised region, so a validator that accepts it accepts every promised target ...
    for region in regions(world.info):
        assert np.all(np.array(region.lo[:2]) >= lo[:2] - 1e-9) and np.all(np.array(region.hi) <= hi + 1e-9)
    # ... and every point of it is reached (a coarser grid over the whole box, corners included).
    missed = _misses(world, grid(Region("workspace", tuple(lo), tuple(hi)), 0.1, z_levels=3))
    assert not missed, f"{world.scene}: workspace points out of reach: {missed[:3]}"
    facts = world.facts()
    assert (facts.workspace_lo, facts.workspace_hi) == (world.info.workspace_lo, world.info.workspace_hi)
    info = world.get_info()
    assert info["workspace"]["lo"] == pytest.approx(list(lo), abs=1e-4)
    assert [z["name"] for z in info["drop_zones"]] == [z.name for z in world.info.drop_zones]


def test_every_object_grasp_pose_is_reached(world):
    """The grasp pose (tool at the object's centre height, fingers closing across its narrow footprint axis)
    and the pre-grasp pose 10 cm above its top, with one wrist yaw, from the start layout."""
    d, rig = world.data, world.rig
    for o in world.info.objects:
        if not o.graspable:
            continue
        size = rig.extent_hi[o.name] - rig.extent_lo[o.name]
        m = d.xmat[rig.object_bodies[o.name]].reshape(3, 3)
        body_yaw = math.atan2(m[1, 0], m[0, 0])
        across = 0.0 if size[0] <= size[1] else math.pi / 2   # close along the narrow body axis
        centre = d.xpos[rig.object_bodies[o.name]].copy()
        top = centre[2] + rig.extent_hi[o.name][2]
        grasp = np.array([centre[0], centre[1], max(centre[2], world.info.table_height + 0.012)])
        ok = False
        for k in (0, 1):
            yaw = body_yaw + across + math.pi / 2 + k * math.pi
            at = world.ik.solve(world.home_q, grasp, top_down_rotation(yaw), iterations=200)
            pre = world.ik.solve(at.q, grasp + [0, 0, top - grasp[2] + 0.10], top_down_rotation(yaw), iterations=200)
            ok = ok or (at.ok() and pre.ok())
        assert ok, f"{world.scene}: {o.name} cannot be grasped from above at {np.round(grasp, 3)}"


def test_arm_vector_carries_the_rail(world):
    n = len(world.home_q)
    assert world.arm_q().shape == (n,) and world.ik.lo.shape == (n,) and world.ik.max_speed.shape == (n,)
    assert n == 8 and world.info.rail is not None


@pytest.mark.parametrize("scene,obj", [("objects", "Orange"), ("feeding", "Bread1")])
def test_object_dropped_in_a_drop_zone_lands_on_the_floor(scene, obj):
    world = World(scene)
    zone = world.info.drop_zones[0]
    target = (np.array(zone.lo) + np.array(zone.hi)) / 2
    target[2] = world.info.table_height + 0.12
    assert world.execute(Call("grasp_object", {"name": obj})).ok
    moved = world.execute(Call("move_to_position", dict(zip("xyz", target.tolist()))))
    assert moved.ok, moved.reason
    rail_before = world.arm_q()[-1]
    assert rail_before * np.sign(target[0]) > 0.2  # the carriage drove toward that table end
    snap = world.snapshot()
    # Dropped, as asked: a gentle set-down cannot lower it 75 cm to the floor and keeps it in the hand, saying so
    # (tests/test_sim_primitives.py), so putting a thing on the floor is a release with a drop.
    released = world.execute(Call("release_object", {"lift_before_release": True, "lift_height": 0.0}))
    assert released.ok, released.reason
    world.follow(None, None, hold=1.5)
    z = world.state()["objects"][obj]["position"][2]
    assert z < 0.1, f"{obj} did not reach the floor (z={z:.3f})"
    world.restore(snap)  # the rail position is part of the restored state
    assert world.arm_q()[-1] == pytest.approx(rail_before, abs=1e-9)
    other = world.fork()
    assert other.arm_q() == pytest.approx(world.arm_q())
