"""Simulate once: a dry run in a fork, kept so the real world can adopt it instead of simulating it again.

The physics is deterministic: the same program from the same state reaches bit-for-bit the same state (tests/
test_sim_tape.py proves it against a real second run). So once a program's dry run is accepted, running it again
in the real world only repeats the work. A `Tape` forks the world and keeps, while the fork runs:
  - `frames`: what a camera needs to draw (time, positions, mocap) after every 20 ms control chunk (STREAM_FPS
    of simulated time), and once after every call;
  - the trajectory samples a `Recorder` on the real world would have taken (a branch of it rides on the fork);
  - `final`: the fork's exact end state (a World Snapshot: physics state, which bodies sleep, grasp welds, what is
    held, safety log),
    and the run's per-call results.
`adopt(world, tape, on_step)` then plays the frames into the real world (calling `on_step` after each, so the UI's
pacer shows them at real speed and its streamer draws them), restores the exact final state, hands the samples
to the world's recorder and returns the dry run's RunResult. It refuses (returns None, so the caller simulates)
when the world is not where the tape started, or a recorder is attached that the tape did not branch.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from skillcomposer.core.results import RunResult

# Frames kept per simulated second: one per 20 ms control chunk (sim/body.py), more than the UI camera draws
# (ui/app.py CAMERA_FPS), so every tick of the camera's frame grid has a new state to show; at 30 a second, on
# 20 ms chunks, they came 20 or 40 ms apart and the camera could never draw more than 30.
STREAM_FPS = 50.0
# What a frame holds: enough to draw the scene, not to step it (the final Snapshot is exact).
_FRAME_SPEC = (mujoco.mjtState.mjSTATE_TIME | mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_MOCAP_POS
               | mujoco.mjtState.mjSTATE_MOCAP_QUAT)


class Tape:
    def __init__(self, world, fps: float = STREAM_FPS):
        self.start = world.snapshot()
        self.fork = world.fork()
        source = getattr(world, "recorder", None)
        self.branch = source.branch() if source is not None else None  # samples as the real recorder would
        self.fork.recorder = _Ticker(self, 1.0 / fps)  # World.follow ticks it after every control chunk
        self._size = mujoco.mj_stateSize(self.fork.model, _FRAME_SPEC)
        self.frames: list[np.ndarray] = []
        self.final = None
        self.run: RunResult | None = None
        self.last_guard: Any = None

    def frame(self) -> None:
        buf = np.empty(self._size)
        mujoco.mj_getState(self.fork.model, self.fork.data, buf, _FRAME_SPEC)
        while self.frames and self.frames[-1][0] >= buf[0]:  # a call ending on a frame's instant, or a restore
            self.frames.pop()
        self.frames.append(buf)

    def execute(self, call, on_step: Callable[[], None] | None = None):
        """One call in the fork, taped; a frame after it shows where it ended."""
        res = self.fork.execute(call, on_step=on_step)
        self.frame()
        return res

    def run_program(self, program: list, on_step: Callable[[], None] | None = None) -> RunResult:
        """World.run's semantics in the fork: stop at the first failed call."""
        results = []
        for i, call in enumerate(program):
            res = self.execute(call, on_step)
            results.append(res)
            if not res.ok:
                return self.finish(RunResult(False, results, i))
        return self.finish(RunResult(True, results, None))

    def finish(self, run: RunResult) -> RunResult:
        self.final, self.run, self.last_guard = self.fork.snapshot(), run, self.fork.last_guard
        self.fork.recorder, self.fork = None, None  # adoption needs only what is kept above: free the copy
        return run

    @property
    def seconds(self) -> float:
        """Simulated seconds the taped run took."""
        return float(self.final.state[0] - self.start.state[0]) if self.final is not None else 0.0


def tape_for(world) -> Tape | None:
    """A tape for a real World; None for anything else (a test's stand-in world simulates nothing to keep), or
    when the world's recorder cannot branch (its samples could not be handed over)."""
    from skillcomposer.sim.world import World

    recorder = getattr(world, "recorder", None)
    if not isinstance(world, World) or (recorder is not None and not hasattr(recorder, "branch")):
        return None
    return Tape(world)


def starts_at(world, snap) -> bool:
    """Whether `world` is exactly in the snapshot's state (physics, sleeping bodies, welds, what is held)."""
    now = world.snapshot()
    return (np.array_equal(now.state, snap.state) and now.sleep.same(snap.sleep) and now.held == snap.held
            and now.gripper_open == snap.gripper_open and np.array_equal(now.held_offset, snap.held_offset)
            and now.grip_relpose.keys() == snap.grip_relpose.keys()
            and all(np.array_equal(now.grip_relpose[k], v) for k, v in snap.grip_relpose.items()))


def adopt(world, tape: Tape, on_step: Callable[[], None] | None = None) -> RunResult | None:
    """Make the taped run the world's own (see the module docstring); None if it cannot be adopted."""
    recorder = getattr(world, "recorder", None)
    if tape.run is None or not starts_at(world, tape.start) or (recorder is None) != (tape.branch is None):
        return None
    if on_step is not None:
        for buf in tape.frames:  # the viewer sees the run at the speed the caller's on_step paces it
            with world.lock:
                mujoco.mj_setState(world.model, world.data, buf, _FRAME_SPEC)
                mujoco.mj_forward(world.model, world.data)
            on_step()
    world.restore(tape.final)
    world.last_guard = tape.last_guard
    if recorder is not None:
        recorder.merge(tape.branch)
    return tape.run


class _Ticker:
    """Rides on the fork as its recorder: keeps a frame each 1/fps of simulated time, on a fixed grid (a 20 ms
    control chunk crossing a grid point), and passes every tick on to the branch of the real world's recorder."""

    def __init__(self, tape: Tape, period: float):
        self.tape, self.period = tape, period
        self.next = float(tape.start.state[0])

    def tick(self, world, motion_end: bool = False) -> None:
        t = float(world.data.time)
        if t + 1e-9 >= self.next or t < self.next - 2 * self.period:  # due, or a restore went back in time
            self.tape.frame()
            self.next = (np.floor(t / self.period + 1e-6) + 1) * self.period
        if self.tape.branch is not None:
            self.tape.branch.tick(world, motion_end)
