"""Test-wide environment, set before any test module imports mujoco or gradio.

Without MUJOCO_GL, mujoco picks GLFW, which needs a display: on a headless machine the renderer then aborts the
whole pytest process instead of failing one test. `make test` exports the same values; this keeps a plain
`pytest` run safe too.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")

import pytest
from world_snapshots import restored, scene


def scene_fixtures(name: str, each: str):
    """Two fixtures for a scene: `<name>_world`, one World per test module (building one costs about a second),
    and `each`, that World put back as it was after every test. A module with its own fixture of a name wins."""

    @pytest.fixture(scope="module", name=f"{name}_world")
    def built():
        return scene(name)

    @pytest.fixture(name=each)
    def per_test(request):
        yield from restored(request.getfixturevalue(f"{name}_world"))

    return built, per_test


objects_world, world = scene_fixtures("objects", "world")
feeding_world, feeding = scene_fixtures("feeding", "feeding")
