"""When a wait may end early: the holds around a grasp and a release (a squeeze after closing, the hold while the
fingers open, the pause after they have opened) last until the state has settled, and at most as long as their
fixed durations did. `Body.follow(..., until=...)` asks one of these after every 20 ms control chunk.

Settled means, over two control chunks in a row:
  - the fingers: each pad moves less than FINGER_REST (m/s) — a squeeze has pressed in as far as the servo's force
    clamp lets it; an opening has also come within OPENED of the commanded opening;
  - a released object: at rest by MuJoCo's own sleep criterion where the scene sleeps (its velocities under the
    sleep tolerance for 10 steps: its tree is asleep), else its velocities under that tolerance.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from skillcomposer.sim import observe, sleep

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body

FINGER_REST = 0.002  # m/s per pad
OPENED = 0.0005      # m per finger from the commanded opening
CHUNKS = 2           # control chunks in a row the criterion must hold


class Settled:
    """A callable for Body.follow's `until`: true once the fingers (and `name`, if given) have settled."""

    def __init__(self, world: Body, name: str | None = None, opening: bool = False):
        self.world, self.name, self.opening = world, name, opening
        self.last = observe.gripper_opening(world)
        self.time = float(world.data.time)
        self.streak = 0

    def __call__(self) -> bool:
        w = self.world
        now, t = observe.gripper_opening(w), float(w.data.time)
        speed = abs(now - self.last) / 2 / max(t - self.time, 1e-9)
        self.last, self.time = now, t
        ok = speed < FINGER_REST and (not self.opening or self._opened()) and (self.name is None or self._rests())
        self.streak = self.streak + 1 if ok else 0
        return self.streak >= CHUNKS

    def _opened(self) -> bool:
        w = self.world
        return bool(np.all(np.abs(w.data.qpos[w.rig.finger_qpos] - w.data.ctrl[w.rig.gripper_act]) < OPENED))

    def _rests(self) -> bool:
        m, d = self.world.model, self.world.data
        body = self.world.rig.object_bodies[self.name]
        if m.opt.enableflags & sleep.SLEEP_FLAG:
            return sleep.body_asleep(m, d, body)
        adr = m.body_dofadr[body]
        return bool(np.abs(d.qvel[adr:adr + m.body_dofnum[body]]).max() < m.opt.sleep_tolerance)
