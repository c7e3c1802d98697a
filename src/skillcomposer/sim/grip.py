"""The grip weld: once both fingers have really closed on an object, the hand holds it rigidly until release.

Modelling choice (README, "Grasping"): friction alone between two rigid pads and a light object slips under the
accelerations of ordinary moves at our 4 ms timestep (benchmarks/grasp_bench.py measured it), so a confirmed
two-finger closure activates a weld between hand and object at the pose measured right then, as the seed's
RCareWorld attached grasped objects. The weld is never made on a miss or a one-finger touch. It breaks, and the
object falls, when something tears the object more than `TEAR` (4 cm) away from that pose (an injected slip, a collision
strong enough to move it): check_held then reports the slip.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:
    from skillcomposer.sim.world import World

TEAR = 0.04  # metres off the welded pose that count as torn out of the hand (a fast move lags ~1 cm)


def attach(world: "World", name: str) -> None:
    """Hold `name` at the hand-relative pose it has right now."""
    m, d, rig = world.model, world.data, world.rig
    eq = rig.grip_eq[name]
    with world.lock:
        relp, relq = _relative_pose(world, name)
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = relp
        m.eq_data[eq, 6:10] = relq
        m.eq_data[eq, 10] = 1.0
        d.eq_active[eq] = 1


def detach(world: "World", name: str | None) -> None:
    eq = world.rig.grip_eq.get(name) if name is not None else None
    if eq is not None:
        with world.lock:
            world.data.eq_active[eq] = 0


def gripping(world: "World", name: str) -> bool:
    eq = world.rig.grip_eq.get(name)
    return eq is not None and bool(world.data.eq_active[eq])


def tear_check(world: "World") -> None:
    """Break the weld of a held object that something moved far off its welded pose (called every chunk)."""
    name = world.held
    if name is None or not gripping(world, name):
        return
    eq = world.rig.grip_eq[name]
    relp, _ = _relative_pose(world, name)
    if float(np.linalg.norm(relp - world.model.eq_data[eq, 3:6])) > TEAR:
        world.data.eq_active[eq] = 0


def _relative_pose(world: "World", name: str) -> tuple[np.ndarray, np.ndarray]:
    d, rig = world.data, world.rig
    hb, ob = rig.hand_body, rig.object_bodies[name]
    inv = np.zeros(4)
    mujoco.mju_negQuat(inv, d.xquat[hb])
    relq = np.zeros(4)
    mujoco.mju_mulQuat(relq, inv, d.xquat[ob])
    relp = np.zeros(3)
    mujoco.mju_rotVecQuat(relp, d.xpos[ob] - d.xpos[hb], inv)
    return relp, relq
