"""A world put back as it was after a test: the snapshot/restore that every scene fixture wraps around its test
(tests/conftest.py, and modules with worlds of their own)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any


def restored(world: Any) -> Iterator[Any]:
    """Yield `world`, then restore the snapshot taken before (use as `yield from restored(w)` in a fixture)."""
    snap = world.snapshot()
    yield world
    world.restore(snap)


def scene(name: str) -> Any:
    """A real World of the named scene; mujoco is imported only when a test asks for one (collecting must not)."""
    from skillcomposer.sim.world import World

    return World(name)
