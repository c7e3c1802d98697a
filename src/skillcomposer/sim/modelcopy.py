"""Copies of a compiled model for forks (dry runs), reused once the fork that had one is gone.

A fork needs its own model: grip welds write `model.eq_data` and `model.geom_contype`. A fresh copy of a scene's
model costs about 21 ms, most of it the operating system handing out 35 MB of new pages (the scene's meshes);
writing every field into a copy made before costs about 6 ms. A copy is reused only when nothing else refers to
it any more (its fork, the fork's data and its IK are gone), and then every array and every option of the
model is written into it, so the reused copy equals a fresh one whatever was changed in the model meanwhile.
"""

from __future__ import annotations

import copy
import sys

import mujoco
import numpy as np

_STRUCTS = ("opt", "stat")
_VISUAL = ("global_", "headlight", "map", "quality", "rgba", "scale")
_array_fields: list[str] = []  # the same for every MjModel: found once


class ModelCopies:
    """Hands out copies of `model`; keeps one to reuse."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self._spare: mujoco.MjModel | None = None

    def take(self) -> mujoco.MjModel:
        spare = self._spare
        # References: this object's, the local name, getrefcount's argument; any more and a fork still has it.
        if spare is not None and sys.getrefcount(spare) <= 3:
            copy_into(self.model, spare)
            return spare
        fresh = copy.deepcopy(self.model)
        if spare is None:
            self._spare = fresh
        return fresh


def copy_into(src: mujoco.MjModel, dst: mujoco.MjModel) -> None:
    """Write every array and option of `src` into `dst`, a copy of the same compiled model."""
    if not _array_fields:
        _array_fields.extend(n for n in dir(src) if not n.startswith("_") and isinstance(getattr(src, n), np.ndarray))
    for name in _array_fields:
        np.copyto(getattr(dst, name), getattr(src, name))
    for name in _STRUCTS:
        _copy_struct(getattr(src, name), getattr(dst, name))
    for name in _VISUAL:
        _copy_struct(getattr(src.vis, name), getattr(dst.vis, name))


def _copy_struct(src: object, dst: object) -> None:
    for name in dir(src):
        if name.startswith("_"):
            continue
        value = getattr(src, name)
        if isinstance(value, np.ndarray):
            np.copyto(getattr(dst, name), value)
        elif isinstance(value, (int, float)):
            setattr(dst, name, value)
