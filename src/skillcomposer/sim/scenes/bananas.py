"""The Bananas scene: layout, objects and their attributes come from bananas.yaml next to this module."""

from __future__ import annotations

from pathlib import Path

from skillcomposer.sim.scenes.builder import BuiltScene, build_from_data, load_scene_data

DATA = Path(__file__).with_name("bananas.yaml")


def build(seed: int = 0) -> BuiltScene:
    return build_from_data(load_scene_data(DATA), seed)
