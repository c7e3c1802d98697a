"""Test-wide environment, set before any test module imports mujoco or gradio.

Without MUJOCO_GL, mujoco picks GLFW, which needs a display: on a headless machine the renderer then aborts the
whole pytest process instead of failing one test. `make test` exports the same values; this keeps a plain
`pytest` run safe too.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")

import pytest  # noqa: E402 - after the environment above
from world_snapshots import restored, scene


@pytest.fixture(scope="module")
def objects_world():
    """One objects scene per test module (building it costs about a second)."""
    return scene("objects")


@pytest.fixture
def world(objects_world):
    """The objects scene, put back as it was after each test. A module with its own `world` fixture wins."""
    yield from restored(objects_world)


@pytest.fixture(scope="module")
def feeding_world():
    """One feeding scene per test module."""
    return scene("feeding")


@pytest.fixture
def feeding(feeding_world):
    """The feeding scene, put back as it was after each test."""
    yield from restored(feeding_world)
