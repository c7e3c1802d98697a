"""Forks' model copies (sim/modelcopy.py) on a real scene: a reused copy equals a fresh one, whatever changed in
the model since, and a copy a live fork still uses is never handed out again."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim.modelcopy import ModelCopies, copy_into
from skillcomposer.sim.world import World


@pytest.fixture(scope="module")
def world():
    return World("objects")


def _fields(m: mujoco.MjModel) -> dict[str, object]:
    out = {n: getattr(m, n).copy() for n in dir(m) if not n.startswith("_") and isinstance(getattr(m, n), np.ndarray)}
    for struct in (m.opt, m.stat, m.vis.global_, m.vis.map, m.vis.quality, m.vis.rgba, m.vis.scale):
        for n in dir(struct):
            v = getattr(struct, n)
            if not n.startswith("_") and isinstance(v, (np.ndarray, int, float)):
                out[f"{type(struct).__name__}.{n}"] = np.array(v, copy=True)
    return out


def _same(a: dict[str, object], b: dict[str, object]) -> list[str]:
    return [k for k in a if not np.array_equal(a[k], b[k])]


def test_a_reused_copy_takes_every_change_made_to_the_model_since():
    model = copy.deepcopy(World("objects").model)
    copies = ModelCopies(model)
    first = copies.take()
    assert _same(_fields(model), _fields(first)) == []
    model.geom_friction[5] = [0.3, 0.01, 0.001]
    model.opt.timestep = 0.003
    model.vis.global_.fovy = 33.0
    model.eq_data[0, :3] = 0.25
    copy_into(model, first)
    assert _same(_fields(model), _fields(first)) == []


def test_a_copy_is_reused_only_after_its_fork_is_gone(world):
    fork = world.fork()
    in_use = id(fork.model)  # an id, not a reference: a reference would keep the copy in use
    other = world.fork()
    assert id(other.model) != in_use  # the first fork still has it
    del fork, other
    again = world.fork()
    assert id(again.model) == in_use


def test_a_fork_on_a_reused_copy_runs_as_one_on_a_fresh_copy(world):
    program = [Call("grasp_object", {"name": "Cube1"}), Call("move_to_object", {"name": "Cube2", "offset_z": 0.12}),
               Call("release_object", {})]
    world.fork()  # leaves a spare copy behind
    reused = world.fork()
    assert reused.model is world._copies._spare
    fresh = type(world).__new__(type(world))
    fresh._setup(world.scene, world.seed, copy.deepcopy(world.model), world.info)
    fresh.restore(world.snapshot())
    runs = [f.run(program) for f in (reused, fresh)]
    assert [r.ok for r in runs] == [True, True]
    assert np.array_equal(reused.snapshot().state, fresh.snapshot().state)
