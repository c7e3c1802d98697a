"""The regions a scene promises the arm reaches pointing down, and a kinematic check of that promise.

Two kinds of region, both read from the scene data (`reach:` in the scene YAML):
- the layout area: the footprint the seed's own layout covers (the bounding box of every object's start
  position, plus `reach.margin`), from resting height (`reach.rest_z` above the table top: the tool point of a
  grasp of the flattest object) up to `reach.above` higher;
- drop zones: strips just past the table's edges where a released object falls to the floor ("throw it on the
  ground", "clear the table"), from the table top's height up to `reach.above` higher.

The check is pure kinematics (IK on the world's own solver, no stepping), so it is cheap enough for a test grid.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from skillcomposer.sim.ik import ArmIK, top_down_rotation
from skillcomposer.sim.scenes.specs import Region, SceneInfo

YAWS = tuple(np.linspace(-math.pi, math.pi, 8, endpoint=False))


def grid(region: Region, step: float, z_levels: int = 3) -> list[np.ndarray]:
    """Points every `step` metres (or closer) across the region's footprint, both ends included, at
    `z_levels` heights from its bottom to its top."""
    xs, ys = (_span(region.lo[k], region.hi[k], step) for k in range(2))
    zs = np.linspace(region.lo[2], region.hi[2], z_levels)
    return [np.array([x, y, z]) for x, y, z in itertools.product(xs, ys, zs)]


def _span(lo: float, hi: float, step: float) -> np.ndarray:
    n = max(1, math.ceil((hi - lo) / step))
    return np.linspace(lo, hi, n + 1)


def regions(info: SceneInfo) -> list[Region]:
    """The layout area first, then the drop zones, as the scene data states them."""
    return [r for r in (info.layout_area, *info.drop_zones) if r is not None]


def reachable(ik: ArmIK, q_seed: np.ndarray, point: np.ndarray, yaws: tuple[float, ...] = YAWS
              ) -> np.ndarray | None:
    """A joint vector putting the tool point at `point` pointing down at one of `yaws`, or None."""
    for yaw in yaws:
        res = ik.solve(q_seed, point, top_down_rotation(yaw), iterations=200)
        if res.ok():
            return res.q
    return None


def reached_fraction(ik: ArmIK, q_seed: np.ndarray, region: Region, step: float = 0.05
                     ) -> tuple[float, list[np.ndarray]]:
    """Fraction of a region's grid points reached, and the points missed."""
    pts = grid(region, step)
    missed = [p for p in pts if reachable(ik, q_seed, p) is None]
    return 1.0 - len(missed) / len(pts), missed
