"""Scene registry: `build_scene(name, seed)` returns the MjSpec, compiled MjModel and scene facts."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import yaml

from skillcomposer.config import ConfigError, is_scene_file
from skillcomposer.sim.scenes import bananas, feeding, objects
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.scenes.specs import BuiltScene, SceneInfo

SCENES: dict[str, Callable[[int], BuiltScene]] = {
    "objects": objects.build,
    "feeding": feeding.build,
    "bananas": bananas.build,
}


class SceneFileError(ConfigError):
    """A scene file (`--scene FILE.yaml`) that cannot be read or built: one line naming the file and the part."""


def build_scene(name: str, seed: int = 0) -> BuiltScene:
    if name in SCENES:
        return SCENES[name](seed)
    if is_scene_file(name):
        return _build_file(Path(name).expanduser(), seed)
    raise ValueError(f"unknown scene {name!r}; choose one of {', '.join(SCENES)}, or a scene file FILE.yaml")


def _build_file(path: Path, seed: int) -> BuiltScene:
    try:
        data = load_scene_data(path)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise SceneFileError(f"scene file {path}: cannot read it ({_one_line(e)})") from None
    if not isinstance(data, dict) or not isinstance(data.get("objects"), list):
        raise SceneFileError(f"scene file {path}: not a scene (a mapping with 'table', 'robot', 'objects', ...; "
                             "see src/skillcomposer/sim/scenes/objects.yaml)")
    try:
        return build_from_data(data, seed)
    except KeyError as e:
        raise SceneFileError(f"scene file {path}: missing {e} (see src/skillcomposer/sim/scenes/objects.yaml "
                             "for every part a scene needs)") from None
    except (TypeError, ValueError, IndexError, AttributeError) as e:
        raise SceneFileError(f"scene file {path}: {type(e).__name__}: {_one_line(e)}") from None


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split())[:200]


__all__ = ["SCENES", "BuiltScene", "SceneFileError", "SceneInfo", "build_scene"]
