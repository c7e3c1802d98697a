"""The grip weld: once both fingers have really closed on an object, the hand holds it rigidly until release.

Modelling choice (README, "Grasping"): friction alone between two rigid pads and a light object slips under the
accelerations of ordinary moves at our 4 ms timestep (benchmarks/grasp_bench.py measured it), so a confirmed
two-finger closure activates a weld between hand and object at the pose measured right then, as the seed's
RCareWorld attached grasped objects. The weld is never made on a miss or a one-finger touch. It breaks, and the
object falls, when something tears the object more than `TEAR` (4 cm) away from that pose (an injected slip, a
collision strong enough to move it): Body.slipped then lets go of it and the move reports the slip.

Where the scene asks for it (SceneInfo.hand_contacts_off_while_held), the object's contacts with the hand and
fingers are switched off while the weld holds (collision bits, sim/scenes/specs.py): they would only press on what
the weld already holds, and they made a carry four times dearer to simulate than moving empty. The object still
collides with everything else; the grasp itself (both fingers closing on it) is detected before the weld, with
every contact on.

These are the weld's mechanics on one model; sim/body.py's Body alone calls them, so what is held, its weld and
the fingers change together.
"""

from __future__ import annotations

import mujoco
import numpy as np

from skillcomposer.sim import sleep
from skillcomposer.sim.rig import Rig
from skillcomposer.sim.scenes.specs import CONTACT_HELD, CONTACT_WORLD

TEAR = 0.04  # metres off the welded pose that count as torn out of the hand (a fast move lags ~1 cm)


def weld(model: mujoco.MjModel, data: mujoco.MjData, rig: Rig, name: str) -> None:
    """Activate `name`'s grip weld at the hand-relative pose it has right now (only graspable objects have one)."""
    eq = rig.grip_eq.get(name)
    if eq is None:
        return
    relp, relq = _relative_pose(data, rig, name)
    model.eq_data[eq, 0:3] = 0.0
    model.eq_data[eq, 3:6] = relp
    model.eq_data[eq, 6:10] = relq
    model.eq_data[eq, 10] = 1.0
    data.eq_active[eq] = 1


def hand_contacts_off(model: mujoco.MjModel, rig: Rig, name: str) -> None:
    """Switch the welded object's contacts with the hand and fingers off (unweld switches them on again)."""
    if name in rig.grip_eq:
        _set_type(model, rig, name, CONTACT_WORLD, CONTACT_HELD)


def unweld(model: mujoco.MjModel, data: mujoco.MjData, rig: Rig, name: str) -> None:
    """End the weld and switch the object's hand contacts on again."""
    end_weld(model, data, rig, name)
    if name in rig.grip_eq:
        _set_type(model, rig, name, CONTACT_HELD, CONTACT_WORLD)


def end_weld(model: mujoco.MjModel, data: mujoco.MjData, rig: Rig, name: str) -> None:
    """End the weld only: a release keeps the hand contacts off while the fingers open, so that pads resting a
    millimetre inside the object do not kick it as their contacts come back. The object may sleep again only
    once it has come to rest on its own (sim/sleep.py restart)."""
    eq = rig.grip_eq.get(name)
    if eq is not None and data.eq_active[eq]:
        data.eq_active[eq] = 0
        sleep.restart(model, data, rig.object_bodies[name])


def without_hand_contacts(model: mujoco.MjModel, rig: Rig) -> list[str]:
    """The objects whose contacts with the hand are switched off (the held one while its weld holds)."""
    return [n for n, gs in rig.object_geoms.items() if any(model.geom_contype[g] == CONTACT_HELD for g in gs)]


def welded(data: mujoco.MjData, rig: Rig, name: str) -> bool:
    eq = rig.grip_eq.get(name)
    return eq is not None and bool(data.eq_active[eq])


def tear_check(model: mujoco.MjModel, data: mujoco.MjData, rig: Rig, name: str) -> bool:
    """Break the weld of a held object that something moved far off its welded pose (called every chunk);
    whether it broke now."""
    if not welded(data, rig, name):
        return False
    eq = rig.grip_eq[name]
    relp, _ = _relative_pose(data, rig, name)
    if float(np.linalg.norm(relp - model.eq_data[eq, 3:6])) > TEAR:
        unweld(model, data, rig, name)
        return True
    return False


def _set_type(model: mujoco.MjModel, rig: Rig, name: str, old: int, new: int) -> None:
    geoms = np.asarray(rig.object_geoms[name], int)
    model.geom_contype[geoms[model.geom_contype[geoms] == old]] = new


def _relative_pose(data: mujoco.MjData, rig: Rig, name: str) -> tuple[np.ndarray, np.ndarray]:
    hb, ob = rig.hand_body, rig.object_bodies[name]
    inv = np.zeros(4)
    mujoco.mju_negQuat(inv, data.xquat[hb])
    relq = np.zeros(4)
    mujoco.mju_mulQuat(relq, inv, data.xquat[ob])
    relp = np.zeros(3)
    mujoco.mju_rotVecQuat(relp, data.xpos[ob] - data.xpos[hb], inv)
    return relp, relq
