"""Real-scene states for the benchmark check tests: a real World, changed by placing objects in its model.

Where a test cannot run the hand-written program through the body (reach and grasp limits are being fixed in
parallel, and physics is slow on the shared machine), it builds the state the program would leave by setting the
free joints' qpos of the real scene model: objects are translated (keeping their orientation) and settled by real
physics; "held" puts the arm there by the world's own IK with the object at the tool centre and marks it held,
as a grasp does. Every state and trajectory sample comes from the real World's `state()` /
`sim.trajectory.sample()`, so sizes, the mouth and the table are the scene's own.
"""

from __future__ import annotations

import mujoco
import numpy as np

from skillcomposer.bench.tasks import score
from skillcomposer.sim import observe
from skillcomposer.sim.ik import top_down_rotation
from skillcomposer.sim.trajectory import sample

FLOOR_X = 0.85  # beside the table (both scenes' tables end within 0.6 m of the centre line)


class Stage:
    """One real World, restored to its start before every case (`reset`), changed step by step; every step
    records a trajectory sample, as the world does at the end of a motion."""

    def __init__(self, world):
        self.w = world
        self.start = world.snapshot()
        self.s0, self.info = world.state(), world.get_info()
        self.samples: list[dict] = []

    def reset(self) -> Stage:
        self.w.restore(self.start)
        self.samples = []
        return self

    # ---- reading
    def pos(self, name: str) -> np.ndarray:
        return observe.center(self.w, name)

    def size(self, name: str) -> np.ndarray:
        return observe.size(self.w, name)

    def top(self, name: str) -> float:
        return float(self.pos(name)[2] + self.size(name)[2] / 2)

    def mouth(self) -> np.ndarray:
        return np.array(observe.mouth(self.w))

    def score(self, pid: int, settle: bool = True):
        s1 = self.end(settle)
        return score(pid, self.s0, s1, self.info, self.samples)

    def end(self, settle: bool = True) -> dict:
        if settle and self.w.held is None:
            self.settle()
        return self.w.state()

    # ---- changing
    def mark(self) -> Stage:
        self.samples.append(sample(self.w))
        return self

    def _move_body(self, name: str, centre) -> None:
        w = self.w
        body = w.rig.object_bodies[name]
        jnt = w.model.body_jntadr[body]
        adr = w.model.jnt_qposadr[jnt]
        shift = np.asarray(centre, float) - observe.center(w, name)
        w.data.qpos[adr:adr + 3] += shift
        w.data.qvel[w.model.jnt_dofadr[jnt]:w.model.jnt_dofadr[jnt] + 6] = 0.0
        mujoco.mj_forward(w.model, w.data)

    def place(self, name: str, x: float | None = None, y: float | None = None, *, dx: float = 0.0,
              dy: float = 0.0, on: str | None = None, floor: bool = False) -> Stage:
        """Set `name` down (released) at (x, y) + (dx, dy) (default: where it is, or on `on`'s centre), resting on
        the table, on `on`, or on the floor beside the table."""
        if self.w.held == name:
            self.release()
        p = self.pos(name)
        if on is not None and x is None and y is None:
            x, y = self.pos(on)[0], self.pos(on)[1]
        x = (p[0] if x is None else x) + dx
        y = (p[1] if y is None else y) + dy
        base = 0.0 if floor else (self.top(on) if on is not None else self.w.info.table_height)
        self._move_body(name, (x, y, base + self.size(name)[2] / 2 + 0.001))
        return self.mark()

    def floor(self, name: str, x: float | None = None) -> Stage:
        return self.place(name, x=FLOOR_X if x is None else x, floor=True)

    def gripper(self, at, yaw: float = 0.0) -> Stage:
        """Put the tool centre at `at` by the world's IK (top-down); a held object comes along."""
        self._arm_to(at, yaw)
        return self.mark()

    def _arm_to(self, at, yaw: float = 0.0) -> None:
        w = self.w
        res = w.ik.solve(w.arm_q(), np.asarray(at, float), top_down_rotation(yaw))
        assert res.pos_error < 0.01, f"the arm cannot reach {list(at)} (IK error {res.pos_error:.3f} m)"
        w.data.qpos[w.rig.arm_qpos] = res.q
        w.data.ctrl[w.rig.arm_act] = res.q
        w.data.qvel[:] = 0.0
        mujoco.mj_forward(w.model, w.data)
        if w.held is not None:
            self._move_body(w.held, observe.tcp(w))

    def hold(self, name: str, at=None) -> Stage:
        """The gripper holds `name` at `at` (default: lifted 10 cm from where it is), closed on it."""
        at = self.pos(name) + np.array([0.0, 0.0, 0.10]) if at is None else np.asarray(at, float)
        if self.w.held not in (None, name):
            self.release()
        self._arm_to(at)
        if self.w.held is None:
            self._move_body(name, observe.tcp(self.w))
            self.w.grip(name)  # the world's own grip: held, weld and fingers agree
        return self.mark()

    def release(self) -> Stage:
        self.w.open_fingers()
        return self

    def settle(self, seconds: float = 0.3) -> Stage:
        """Real physics for a moment (the arm holding its pose), so what was placed comes to rest."""
        assert self.w.held is None, "settling would drop the held object: release it first"
        self.w.follow(None, None, hold=seconds)
        return self.mark()


# ---- the three cases every prompt's check gets (both scenes' test files use them)

KINDS = ("correct", "nothing", "wrong")


def check_case(st: Stage, case, pid: int, kind: str) -> None:
    """case = (build the correct program's state, [build a wrong program's state, ...])."""
    correct, wrongs = case
    if kind == "correct":
        correct(st.reset())
        r = st.score(pid)
        assert r, f"prompt {pid}: the correct state failed: {r.why}"
    elif kind == "nothing":
        r = st.reset().score(pid, settle=False)
        assert not r, f"prompt {pid} passes with nothing done: {r.why}"
        assert "cannot check" not in r.why and "the scene has no" not in r.why
    else:
        for k, wrong in enumerate(wrongs):
            wrong(st.reset())
            r = st.score(pid)
            assert not r, f"prompt {pid}: wrong program {k} passed: {r.why}"


def run_real(st: Stage, *calls: tuple[str, dict]):
    """Run primitives through the real body from the start, recording; returns (RunResult, judge(pid))."""
    from skillcomposer.program.model import Call
    from skillcomposer.sim.trajectory import recording

    st.reset()
    with recording(st.w) as rec:
        res = st.w.run([Call(f, a) for f, a in calls])
    s1 = st.w.state()
    return res, (lambda pid: score(pid, st.s0, s1, st.info, rec.samples))
