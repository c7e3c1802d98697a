"""The simulated world: one MuJoCo scene with the Panda, stepped by the primitives.

Threading: `lock` (an RLock) is held while the physics steps (one short control chunk at a time) and while a
renderer copies the state out, so frames can be drawn between chunks. `on_step` callbacks run outside the lock
about every 1/30 s of simulated time.
"""

from __future__ import annotations

import copy
import threading
from dataclasses import dataclass, field
from typing import Any, Callable

import mujoco
import numpy as np

from skillcomposer.program.model import Call
from skillcomposer.program.validate import SceneFacts
from skillcomposer.sim import grip, handover, observe, primitives
from skillcomposer.sim.ik import ArmIK, RailFollow
from skillcomposer.sim.motion import MAX_JOINT_SPEED, Trajectory
from skillcomposer.sim.results import (COLLISION_PERSON, UNSTABLE, CallResult, RunResult, failure)
from skillcomposer.sim.rig import Rig
from skillcomposer.sim.scenes import build_scene
from skillcomposer.sim.scenes.builder import SceneInfo

CHUNK_STEPS = 5          # control updates every 5 physics steps (20 ms at the 4 ms timestep)
FRAME_PERIOD = 1 / 30    # on_step cadence in simulated seconds
SETTLE_MAX = 0.6         # extra seconds a motion may take to converge on its end point
_STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
# MuJoCo resets the data itself when these fire (auto-reset); the warning counters are how we notice.
_BAD = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


class Unstable(Exception):
    """Physics produced NaN or diverged; execute() restores the pre-call snapshot and reports it."""


@dataclass(frozen=True)
class Snapshot:
    state: np.ndarray
    held: str | None
    held_offset: np.ndarray
    gripper_open: bool
    grip_relpose: dict[str, np.ndarray]
    safety: dict[str, Any]


@dataclass
class Interrupt:
    kind: str
    reason: str
    info: dict[str, Any] = field(default_factory=dict)


class World:
    def __init__(self, scene: str = "objects", seed: int = 0):
        built = build_scene(scene, seed)
        self._setup(scene, seed, built.model, built.info)
        self.reset()

    def _setup(self, scene: str, seed: int, model: mujoco.MjModel, info: SceneInfo) -> None:
        self.scene = scene
        self.seed = seed
        self.model = model
        self.data = mujoco.MjData(model)
        self.info = info
        self.rig = Rig.of(model, info)
        self.lock = threading.RLock()
        self.home_q = np.array(info.home_q, float)
        self.ik = ArmIK(model, self.rig.arm_qpos, self.rig.arm_dof, self.rig.tcp_site, self.home_q,
                        *_rail_follow(info, len(self.home_q)))
        self.held: str | None = None
        self.held_offset = np.zeros(3)  # held object centre in the tool frame at grasp time
        self.gripper_open = True
        self.last_guard: Any = None  # the last move's guarded stop (sim/carry.py), None if it went as asked
        self.safety: dict[str, Any] = _fresh_safety(info)
        self._call_safety: dict[str, Any] = _fresh_safety(info)
        self.recorder: Any = None  # a sim.trajectory.Recorder while an episode records; forks start without
        self._bad = [self.data.warning[w] for w in _BAD]  # views on the counters, read after every chunk

    # ---- state -----------------------------------------------------------------------------------------
    def reset(self) -> None:
        with self.lock:
            m, d, rig = self.model, self.data, self.rig
            mujoco.mj_resetData(m, d)
            d.eq_active[:] = 0
            d.qpos[rig.arm_qpos] = self.home_q
            d.qpos[rig.finger_qpos] = 0.04
            d.ctrl[rig.arm_act] = self.home_q
            d.ctrl[rig.gripper_act] = 0.04
            mujoco.mj_forward(m, d)
            self.held = None
            self.gripper_open = True
            self.safety = _fresh_safety(self.info)
            # Let the objects settle onto the table so the first state is at rest.
            mujoco.mj_step(m, d, nstep=int(0.5 / m.opt.timestep))
            d.time = 0.0
            mujoco.mj_forward(m, d)

    def snapshot(self) -> Snapshot:
        with self.lock:
            size = mujoco.mj_stateSize(self.model, _STATE_SPEC)
            state = np.empty(size)
            mujoco.mj_getState(self.model, self.data, state, _STATE_SPEC)
            relpose = {n: self.model.eq_data[i].copy() for n, i in self.rig.grip_eq.items()}
            return Snapshot(state, self.held, self.held_offset.copy(), self.gripper_open, relpose, copy.deepcopy(self.safety))

    def restore(self, snap: Snapshot) -> None:
        with self.lock:
            for n, i in self.rig.grip_eq.items():
                self.model.eq_data[i] = snap.grip_relpose[n]
            mujoco.mj_setState(self.model, self.data, snap.state, _STATE_SPEC)
            mujoco.mj_forward(self.model, self.data)
            self.held = snap.held
            self.held_offset = snap.held_offset.copy()
            self.gripper_open = snap.gripper_open
            self.safety = copy.deepcopy(snap.safety)

    def fork(self) -> "World":
        """An independent copy in the same state (its own model copy: grasp assists write model.eq_data)."""
        with self.lock:
            snap = self.snapshot()
            other = World.__new__(World)
            other._setup(self.scene, self.seed, copy.deepcopy(self.model), self.info)
            other.restore(snap)
            return other

    def state(self) -> dict[str, Any]:
        with self.lock:
            return observe.state(self)

    def person_holding(self) -> list[str]:
        """What the person holds after hand-overs (Feeding; always empty elsewhere)."""
        return handover.holding(self)

    def get_info(self, name: str | None = None) -> dict[str, Any]:
        with self.lock:
            return observe.get_info(self, name)

    def facts(self) -> SceneFacts:
        extra = ("mouth",) if self.rig.mouth_site is not None else ()
        return SceneFacts(object_names=tuple(o.name for o in self.info.objects),
                          workspace_lo=self.info.workspace_lo, workspace_hi=self.info.workspace_hi,
                          extra_targets=extra)

    # ---- calls -----------------------------------------------------------------------------------------
    def execute(self, call: Call, on_step: Callable[[], None] | None = None) -> CallResult:
        return self._guarded(call.function, lambda: primitives.dispatch(self, call, on_step))

    def run(self, program: list[Call], on_step: Callable[[], None] | None = None) -> RunResult:
        results: list[CallResult] = []
        for i, call in enumerate(program):
            res = self.execute(call, on_step)
            results.append(res)
            if not res.ok:
                return RunResult(False, results, i)
        return RunResult(True, results, None)

    def jog(self, dx: float, dy: float, dz: float) -> CallResult:
        return self._guarded("jog", lambda: primitives.jog(self, dx, dy, dz))

    def set_gripper(self, open: bool) -> CallResult:  # noqa: A002 - the contract's name
        return self._guarded("set_gripper", lambda: primitives.set_gripper(self, bool(open)))

    def home(self) -> CallResult:
        return self._guarded("home", lambda: primitives.home(self))

    def _guarded(self, function: str, body: Callable[[], CallResult]) -> CallResult:
        before = self.snapshot()
        self._call_safety = _fresh_safety(self.info)
        try:
            res = body()
        except Unstable as e:
            self.restore(before)
            return failure(function, UNSTABLE, f"the physics became unstable ({e}); the world was restored "
                                               "to its state before this call")
        if self.info.person is not None:
            res.info["safety"] = dict(self._call_safety)
        return res

    # ---- stepping engine (used by primitives) ------------------------------------------------------------
    def tcp(self) -> np.ndarray:
        return observe.tcp(self)

    def arm_q(self) -> np.ndarray:
        return self.data.qpos[self.rig.arm_qpos].copy()

    def set_gripper_ctrl(self, opening_per_finger: float) -> None:
        with self.lock:
            self.data.ctrl[self.rig.gripper_act] = opening_per_finger

    def follow(self, traj: Trajectory | None, on_step: Callable[[], None] | None, hold: float = 0.0,
               settle: bool = True) -> Interrupt | None:
        """Track a joint trajectory (or just hold the current targets for `hold` seconds)."""
        m, d, rig = self.model, self.data, self.rig
        dt_chunk = CHUNK_STEPS * m.opt.timestep
        t = 0.0
        end = (traj.duration if traj is not None else 0.0) + hold
        limit = end + (SETTLE_MAX if (settle and traj is not None) else 0.0)
        next_frame = d.time + FRAME_PERIOD
        prev_tcp = d.site_xpos[rig.tcp_site].copy()
        while t < limit - 1e-9:
            with self.lock:
                if traj is not None:
                    d.ctrl[rig.arm_act] = traj.q_at(t)
                grip.tear_check(self)
                mujoco.mj_step(m, d, nstep=CHUNK_STEPS)
                t += dt_chunk
                if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()) or any(
                        w.number > 0 for w in self._bad):
                    for w in self._bad:
                        w.number = 0
                    raise Unstable("non-finite or diverging positions, velocities or accelerations")
                tcp = d.site_xpos[rig.tcp_site].copy()
                stop = self._watch_person(prev_tcp, tcp, dt_chunk)
                prev_tcp = tcp
                if stop is not None:
                    d.ctrl[rig.arm_act] = d.qpos[rig.arm_qpos]
                    mujoco.mj_forward(m, d)
                    if self.recorder is not None:
                        self.recorder.tick(self, motion_end=True)
                    return stop
                if self.recorder is not None:
                    self.recorder.tick(self)
                settled = t >= end and (traj is None or (
                    np.linalg.norm(tcp - traj.points[-1]) < 0.002 and np.abs(d.qvel[rig.arm_dof]).max() < 0.05))
            if on_step is not None and d.time >= next_frame:
                next_frame = d.time + FRAME_PERIOD
                on_step()
            if settled:
                break
        self._refresh()
        if self.recorder is not None:
            self.recorder.tick(self, motion_end=True)  # where the arm arrived
        return None

    def _refresh(self) -> None:
        # mj_step leaves positions of bodies and sites one step behind the state; recompute them so that what
        # the primitives read next (and what a restored snapshot shows) is the current state.
        with self.lock:
            mujoco.mj_forward(self.model, self.data)

    def _watch_person(self, prev: np.ndarray, tcp: np.ndarray, dt: float) -> Interrupt | None:
        person = self.info.person
        if person is None:
            return None
        d, rig = self.data, self.rig
        head = d.geom_xpos[rig.head_geom]
        gap = float(np.linalg.norm(tcp - head)) - person.head_radius
        for s in (self.safety, self._call_safety):
            s["min_head_distance"] = round(min(s["min_head_distance"], gap), 4)
        if gap < person.slow_zone:
            speed = float(np.linalg.norm(tcp - prev)) / dt
            for s in (self.safety, self._call_safety):
                s["max_speed_near_head"] = round(max(s["max_speed_near_head"], speed), 4)
        touching = rig.robot_bodies
        if self.held is not None:
            touching = touching | {rig.object_bodies[self.held]}
        force = observe.contacts_between(self, touching, {rig.person_body})
        if force > 0.0:
            for s in (self.safety, self._call_safety):
                s["max_person_contact_force"] = round(max(s["max_person_contact_force"], force), 3)
                s["person_contacts"] += 1
            return Interrupt(COLLISION_PERSON, f"the robot touched the person with {force:.1f} N; it stopped",
                             {"force": round(force, 3)})
        return None


def _rail_follow(info: SceneInfo, n: int) -> tuple[RailFollow | None, np.ndarray]:
    speed = np.full(n, MAX_JOINT_SPEED)
    if info.rail is None:
        return None, speed
    axis = np.asarray(info.rail.axis, float)
    speed[-1] = info.rail.max_speed
    return RailFollow(n - 1, axis, float(np.asarray(info.robot_base) @ axis)), speed


def _fresh_safety(info: SceneInfo) -> dict[str, Any]:
    if info.person is None:
        return {}
    return {"speed_cap_near_head": info.person.slow_speed, "slow_zone": info.person.slow_zone,
            "max_speed_near_head": 0.0, "min_head_distance": 99.0, "max_person_contact_force": 0.0,
            "person_contacts": 0}
