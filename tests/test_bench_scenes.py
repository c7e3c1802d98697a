"""The checks against the real scenes' initial states: every prompt's referents resolve (colours, shapes,
categories as the world reports them) and doing nothing passes no prompt."""

from __future__ import annotations

import pytest

from skillcomposer.bench.suite import load_suite
from skillcomposer.bench.tasks import score


@pytest.fixture(scope="module", params=["objects", "feeding"])
def scene(request):
    from skillcomposer.sim.world import World

    w = World(request.param)
    return request.param, w.state(), w.get_info()


def test_every_check_resolves_its_objects_and_fails_on_the_untouched_scene(scene):
    name, s0, info = scene
    for p in load_suite().for_scene(name):
        r = score(p.id, s0, s0, info, [])
        assert not r, f"prompt {p.id} passes with nothing done: {r.why}"
        assert "cannot check" not in r.why and "the scene has no" not in r.why, f"prompt {p.id}: {r.why}"
