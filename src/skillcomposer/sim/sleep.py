"""Sleeping bodies (MuJoCo's sleep islands, on where the scene data's `physics: {sleep: true}` asks for it): what a
snapshot must keep of them, how to put it back exactly, and the contacts a sleeping body no longer has.

An object at rest for 10 steps goes to sleep: MuJoCo stops stepping it and skips its contacts with the table and
with other sleeping bodies until something awake touches it (or its support is moved away by the arm touching it).
Two things follow that the rest of the simulator must know:
  - The sleep state is not in MuJoCo's state vector (`mj_getState`): `tree_asleep` and the arrays derived from it
    are kept beside it (`SleepState`), and a restore writes them back and recomputes the sleeping bodies' frozen
    poses first (`restore`), so a restored world steps on bit for bit as the one it was taken from.
  - A sleeping object has no contacts in `data.contact`, so what rests on what cannot be read from it. `Contacts`
    gives a data whose contacts are those of every body, sleeping or not, by running the collision stage on a
    scratch copy with every body counted awake (the world's own data is never touched).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

# tree_asleep is the source of truth; the others are what mj_updateSleep derives from it (not callable from Python).
_ARRAYS = ("tree_asleep", "tree_awake", "body_awake", "body_awake_ind", "parent_awake_ind", "dof_awake_ind")
_COUNTS = ("ntree_awake", "nbody_awake", "nparent_awake", "nv_awake")
STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION


@dataclass(frozen=True)
class SleepState:
    arrays: tuple[np.ndarray, ...]
    counts: tuple[int, ...]

    @property
    def any_asleep(self) -> bool:
        return self.counts[0] < len(self.arrays[0])

    def same(self, other: SleepState) -> bool:
        return self.counts == other.counts and all(np.array_equal(a, b) for a, b in zip(self.arrays, other.arrays))


def read(data: mujoco.MjData) -> SleepState:
    return SleepState(tuple(getattr(data, a).copy() for a in _ARRAYS), tuple(int(getattr(data, c)) for c in _COUNTS))


def write(data: mujoco.MjData, s: SleepState) -> None:
    for name, value in zip(_ARRAYS, s.arrays):
        getattr(data, name)[:] = value
    for name, value in zip(_COUNTS, s.counts):
        setattr(data, name, value)


def restore(model: mujoco.MjModel, data: mujoco.MjData, state: np.ndarray, sleep: SleepState,
            all_awake: SleepState) -> None:
    """Put the physics state and the sleep state back into `data` (any data of this model: the world's own or a
    fork's fresh one). A sleeping body's positions are not recomputed by MuJoCo (they are kept from when it fell
    asleep, and a recomputed pose that differs from the kept one wakes it), so they are first computed with every
    tree awake, from the same positions: the values the sleeping body was frozen with."""
    mujoco.mj_setState(model, data, state, STATE_SPEC)
    if sleep.any_asleep:
        write(data, all_awake)
        mujoco.mj_forward(model, data)
    write(data, sleep)
    mujoco.mj_forward(model, data)


class Contacts:
    """The contacts of every body, sleeping ones included, for readers of what rests on what (sim/observe.py)."""

    def __init__(self) -> None:
        self._scratch: mujoco.MjData | None = None
        self._awake: SleepState | None = None

    def of(self, model: mujoco.MjModel, data: mujoco.MjData) -> mujoco.MjData:
        """`data` itself when nothing sleeps; else a scratch copy with the collision stage run for every body."""
        if data.ntree_awake == model.ntree:
            return data
        if self._scratch is None:
            self._scratch = mujoco.MjData(model)
            self._awake = read(self._scratch)
        scratch = self._scratch
        mujoco.mj_copyData(scratch, model, data)
        write(scratch, self._awake)
        mujoco.mj_collision(model, scratch)
        return scratch


def restart(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> None:
    """Count an awake body's tree as just moved, so it sleeps only after 10 more steps at rest. For a force that
    MuJoCo does not watch going away: a held object's weld ending. Held still, its count had reached "ready", and
    with the weld gone it fell asleep at once, hanging in the air where the fingers let go of it."""
    tree = model.body_treeid[body]
    if data.tree_asleep[tree] < 0:
        data.tree_asleep[tree] = -(1 + mujoco.mjMINAWAKE)
