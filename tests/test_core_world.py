"""`core.world.WorldLike` is what the simulator's World offers: every member, with the same parameters."""

from __future__ import annotations

import inspect

from skillcomposer.core.world import WorldLike
from skillcomposer.sim.world import World


def _members() -> list[str]:
    own = {**vars(WorldLike), **getattr(WorldLike, "__annotations__", {})}
    return sorted(n for n in own if not n.startswith("_"))


def test_the_world_has_every_member_of_the_protocol_with_the_same_parameters():
    world = World("objects")
    names = _members()
    assert {"get_info", "facts", "state", "run", "fork", "snapshot", "restore", "sim_time", "safety"} <= set(names)
    for name in names:
        assert hasattr(world, name), name
        spec = getattr(WorldLike, name, None)
        if callable(spec):
            want = list(inspect.signature(spec).parameters)
            assert list(inspect.signature(getattr(World, name)).parameters) == want, name
    assert isinstance(world.safety, dict) and isinstance(world.scene, str)


def test_sim_time_is_the_simulation_clock():
    world = World("objects")
    assert world.sim_time() == 0.0  # the settling steps before the first state do not count
    world.jog(0.0, 0.0, 0.02)
    assert world.sim_time() > 0.0
    world.reset()
    assert world.sim_time() == 0.0
