"""Scene registry: `build_scene(name, seed)` returns the MjSpec, compiled MjModel and scene facts."""

from __future__ import annotations

from collections.abc import Callable

from skillcomposer.sim.scenes import bananas, feeding, objects
from skillcomposer.sim.scenes.specs import BuiltScene, SceneInfo

SCENES: dict[str, Callable[[int], BuiltScene]] = {
    "objects": objects.build,
    "feeding": feeding.build,
    "bananas": bananas.build,
}


def build_scene(name: str, seed: int = 0) -> BuiltScene:
    if name not in SCENES:
        raise ValueError(f"unknown scene {name!r}; choose one of {', '.join(SCENES)}")
    return SCENES[name](seed)


__all__ = ["SCENES", "BuiltScene", "SceneInfo", "build_scene"]
