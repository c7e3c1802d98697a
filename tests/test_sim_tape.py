"""Simulate once (sim/tape.py): a taped dry run adopted by the real world ends bit-for-bit where a real second run
of the same program ends, with the same per-call results and the same trajectory samples; a viewer sees the
taped frames at the stream's rate; a tape that does not start where the world is, is refused."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest

from skillcomposer.agent.safety import SafetyStage
from skillcomposer.program.model import Call
from skillcomposer.sim.tape import STREAM_FPS, Tape, adopt
from skillcomposer.sim.trajectory import recording
from skillcomposer.sim.world import World


def C(fn, **args):
    return Call(fn, args)


PICK_PLACE = [C("grasp_object", name="Cube1"), C("move_to_object", name="Cube2", offset_z=0.12),
              C("release_object"), C("grasp_object", name="Apple"), C("move_to_object", name="Crackers", offset_z=0.2),
              C("release_object")]
FEED = [C("grasp_object", name="Cup"), C("move_to_object", name="mouth"), C("release_object")]


def same_world(a: World, b: World) -> None:
    sa, sb = a.snapshot(), b.snapshot()
    assert np.array_equal(sa.state, sb.state), np.abs(sa.state - sb.state).max()
    assert sa.sleep.same(sb.sleep)
    assert (sa.held, sa.gripper_open) == (sb.held, sb.gripper_open)
    assert all(np.array_equal(sa.grip_relpose[k], sb.grip_relpose[k]) for k in sa.grip_relpose)
    assert sa.safety == sb.safety
    assert a.state() == b.state()


def same_run(x, y) -> None:
    assert (x.ok, x.failed_index) == (y.ok, y.failed_index)
    assert [(r.ok, r.function, r.kind, r.reason) for r in x.results] == \
        [(r.ok, r.function, r.kind, r.reason) for r in y.results]


@pytest.mark.parametrize("scene,program", [("objects", PICK_PLACE), ("feeding", FEED)])
def test_adopted_dry_run_equals_a_real_second_run(scene, program):
    adopted, real = World(scene), World(scene)  # built alike: the second run shares nothing with the first
    same_world(adopted, real)
    with recording(adopted) as rec_a, recording(real) as rec_r:
        tape = Tape(adopted)
        if scene == "feeding":  # the safety stage's monitored dry run is the one kept
            info = adopted.get_info()
            dry, verdict = SafetyStage().dry_run("hand me the cup", program, adopted, info, tape=tape)
            assert verdict.ok and verdict.simulated, verdict.message
        else:
            dry = tape.run_program(program)
        assert dry.ok, dry.results[-1]
        same_world(real, adopted.fork())  # the dry run left the real world alone
        ran = adopted_run = adopt(adopted, tape)
        second = real.run(program)
    assert adopted_run is not None
    same_run(ran, second)
    same_world(adopted, real)
    assert rec_a.samples and rec_a.samples == rec_r.samples
    # both go on alike: the adopted state is a state the physics continues from exactly
    more = [C("move_to_object", name="Orange", offset_z=0.25)]
    adopted.run(more), real.run(more)
    same_world(adopted, real)


def test_a_failed_run_is_adopted_as_failed():
    adopted, real = World("objects"), World("objects")
    program = [C("grasp_object", name="Can"), C("grasp_object", name="Orange")]  # the second: already holding
    tape = Tape(adopted)
    tape.run_program(program)
    ran, second = adopt(adopted, tape), real.run(program)
    assert not second.ok and second.failed_index == 1
    same_run(ran, second)
    same_world(adopted, real)


def test_a_viewer_sees_the_taped_frames_at_the_stream_rate():
    world, real = World("objects"), World("objects")
    tape = Tape(world)
    tape.run_program(PICK_PLACE[:3])
    times: list[float] = []
    assert adopt(world, tape, on_step=lambda: times.append(float(world.data.time))) is not None
    assert len(times) == len(tape.frames)
    assert all(b > a for a, b in pairwise(times)), "frames play in order"
    # 50 per simulated second (one per control chunk, above the camera's rate), each at most a chunk late
    assert len(times) == pytest.approx(tape.seconds * STREAM_FPS, rel=0.05)
    assert np.diff(times).max() <= 1 / STREAM_FPS + 0.02 + 1e-9
    real.run(PICK_PLACE[:3])
    same_world(world, real)  # after the frames, the exact final state


def test_a_tape_is_refused_when_the_world_moved_or_a_recorder_differs():
    world = World("objects")
    tape = Tape(world)
    tape.run_program(PICK_PLACE[:1])
    world.run([C("move_to_object", name="Orange", offset_z=0.25)])
    before = world.snapshot()
    assert adopt(world, tape) is None
    assert np.array_equal(world.snapshot().state, before.state)  # refused: nothing changed

    fresh = World("objects")
    untaped = Tape(fresh)  # made without a recorder on the world
    untaped.run_program(PICK_PLACE[:1])
    with recording(fresh):
        assert adopt(fresh, untaped) is None  # its samples would be missing from the record
