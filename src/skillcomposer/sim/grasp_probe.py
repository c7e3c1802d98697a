"""Probing an object and what lies beside it before a grasp closes: its real surfaces and its section along the
closing line (ray casts against its geoms), and the ground under each finger's landing spot (sim/grasp.py).

The fingers come down beside the object, so what lies there matters as much as what it rests on: a block under
one finger (an object resting against or across others) stops the hand above the object. `clear_fingers` raises
the closing height over it where the pads still meet the object, or takes a long object at another point along
it; `clear_yaw` tells which closing directions of a round object land clear.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from skillcomposer.sim.carry import ray_down
from skillcomposer.sim.ik import closing_direction

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body

MAX_OPENING = 0.08
PAD_BELOW_TCP = 0.0095  # fingertips reach this far below the tool point
PRE_OPEN = 0.008        # each finger opens this much wider than the object's half width
FINGER_REACH = (0.002, 0.01, 0.018)  # outward from a pad's face: where a finger's foot covers the ground
FINGER_SPAN = 0.009     # half the finger's width along the object
PAD_BITE = 0.003         # a raised grasp needs the object's section this far below the tool point, within the pads
SHIFTS = (0.01, 0.02, 0.03, 0.04, 0.05)  # grasp-point shifts along a long object where a finger lands on something


def finger_floor(world: Body, real: str, p: np.ndarray, phi: float, width: float) -> float:
    """Highest surface other than the object under the two fingers as they come down open beside it at p."""
    across = np.array([math.cos(phi), math.sin(phi), 0.0])
    along = np.array([-across[1], across[0], 0.0])
    half = min(MAX_OPENING / 2, width / 2 + PRE_OPEN)
    floor = 0.0
    for side, out, a in itertools.product((-1.0, 1.0), FINGER_REACH, (-FINGER_SPAN, 0.0, FINGER_SPAN)):
        q = p + side * (half + out) * across + a * along
        hit, _ = ray_down(world, np.array([q[0], q[1], p[2] + 0.3]), real)
        floor = max(floor, hit or 0.0)
    return floor


def clear_fingers(world: Body, real: str, gp: np.ndarray, phi: float, width: float, grasp_z: float,
                   round_: bool) -> tuple[np.ndarray, float]:
    """Grasp point and height with both fingertips above whatever lies beside the object: an object resting
    across two others has a support under a finger, not only under itself, and a finger landing on it stops the
    hand before the pads reach the object. The fingers are raised where the pads still overlap the object there;
    else the grasp point moves along a long object to where they land clear; else it stays as it was."""
    across = np.array([math.cos(phi), math.sin(phi), 0.0])
    along = np.array([-across[1], across[0], 0.0])

    def need(p: np.ndarray) -> float:
        return finger_floor(world, real, p, phi, width) + PAD_BELOW_TCP + 0.002

    def holds(p: np.ndarray, z: float) -> bool:
        q = np.array([p[0], p[1], z - PAD_BITE])
        sides = (ray_hit(world, real, q + 0.1 * across, -across), ray_hit(world, real, q - 0.1 * across, across))
        return None not in sides

    if round_:  # any closing direction will do: _grasp_yaws prefers the clear ones
        return gp, grasp_z
    z = need(gp)
    if z <= grasp_z:
        return gp, grasp_z
    if holds(gp, z):
        return gp, z
    for shift, sign in itertools.product(SHIFTS, (1.0, -1.0)):
        p = gp + sign * shift * along
        if holds(p, grasp_z):
            z = need(p)
            if z <= grasp_z or holds(p, z):
                return p, max(z, grasp_z)
    return gp, grasp_z


def clear_yaw(world: Body, real: str, gp: np.ndarray, width: float, grasp_z: float) -> Callable[[float], bool]:
    """Whether, closing at tool yaw y, both fingertips at grasp_z stay above everything beside the object."""
    seen: dict[float, bool] = {}

    def clear(yaw: float) -> bool:
        if yaw not in seen:
            d = closing_direction(yaw)
            floor = finger_floor(world, real, gp, math.atan2(d[1], d[0]), width)
            seen[yaw] = floor + PAD_BELOW_TCP + 0.002 <= grasp_z + 1e-4
        return seen[yaw]
    return clear


def surface_at(world: Body, real: str, p: np.ndarray, up: float) -> float | None:
    """z where a vertical ray through p first meets the object, coming from above (up=-1) or below (up=+1)."""
    start = np.array([p[0], p[1], p[2] - up * 0.5])
    hit = ray_hit(world, real, start, np.array([0.0, 0.0, up]))
    return None if hit is None else float(start[2] + up * hit)


def section(world: Body, real: str, tcp: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Middle point and width of the object along the closing line d, at the pads' heights (widest wins)."""
    best = None
    for dz in (-0.008, -0.004, 0.0, 0.004):
        p = tcp + np.array([0.0, 0.0, dz])
        a = ray_hit(world, real, p + 0.1 * d, -d)
        b = ray_hit(world, real, p - 0.1 * d, d)
        if a is None or b is None:
            continue
        s1, s2 = p + (0.1 - a) * d, p - (0.1 - b) * d
        across = float(np.linalg.norm(s1 - s2))
        if best is None or across > best[1]:
            best = ((s1 + s2) / 2, across)
    return best


def ray_hit(world: Body, real: str, start: np.ndarray, vec: np.ndarray) -> float | None:
    m, d = world.model, world.data
    hits = [mujoco.mju_rayGeom(d.geom_xpos[g], d.geom_xmat[g], m.geom_size[g], start, vec, int(m.geom_type[g]))
            for g in world.rig.object_geoms[real]]
    hits = [h for h in hits if h >= 0]
    return min(hits) if hits else None
