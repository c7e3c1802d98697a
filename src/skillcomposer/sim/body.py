"""The simulated body: one MuJoCo scene with the Panda, its grip, and the stepping engine the primitives drive.

`Body` owns the state a grasp changes. What is held, its grip weld (sim/grip.py), the held object's contacts with
the hand (off while the weld holds, where the scene asks for it) and the fingers change only through its methods
(close_fingers, grip, open_fingers, release, let_go, slipped), so they cannot disagree: between calls
`grip_problems()` is empty. The primitives (sim/primitives.py and the modules it uses) ask; they never write these
fields. `World` (sim/world.py) adds the calls and the observations on top.

Threading: `lock` (an RLock) is held while the physics steps (one short control chunk at a time) and while a
renderer copies the state out, so frames can be drawn between chunks. `on_step` callbacks run outside the lock
about every 1/30 s of simulated time.
"""

from __future__ import annotations

import copy
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Self

import mujoco
import numpy as np

from skillcomposer.core.errors import SkillComposerError
from skillcomposer.core.results import COLLISION_PERSON
from skillcomposer.sim import grip, observe, sleep
from skillcomposer.sim.ik import ArmIK, RailFollow, vector_norm
from skillcomposer.sim.modelcopy import ModelCopies
from skillcomposer.sim.motion import MAX_JOINT_SPEED, Trajectory
from skillcomposer.sim.rig import Rig
from skillcomposer.sim.scenes import build_scene
from skillcomposer.sim.scenes.specs import BuiltScene, SceneInfo

CHUNK_STEPS = 5          # control updates every 5 physics steps (20 ms at the 4 ms timestep)
FRAME_PERIOD = 1 / 30    # on_step cadence in simulated seconds
SETTLE_MAX = 0.6         # extra seconds a motion may take to converge on its end point
OPEN = 0.04              # each finger's opening when fully open (8 cm between the pads)
_STATE_SPEC = sleep.STATE_SPEC  # the state vector; sleep.restore puts it back with the sleep state
# MuJoCo resets the data itself when these fire (auto-reset); the warning counters are how we notice.
_BAD = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


class Unstable(SkillComposerError):
    """Physics produced NaN or diverged; execute() restores the pre-call snapshot and reports it."""


@dataclass(frozen=True)
class Snapshot:
    state: np.ndarray
    held: str | None
    held_offset: np.ndarray
    gripper_open: bool
    grip_relpose: dict[str, np.ndarray]
    safety: dict[str, Any]
    contact_types: np.ndarray  # model.geom_contype: which object's hand contacts are off (not in MuJoCo's state)
    squeeze: float | None
    sleep: sleep.SleepState  # which bodies sleep (not in MuJoCo's state either; sim/sleep.py)


@dataclass
class Interrupt:
    kind: str
    reason: str
    info: dict[str, Any] = field(default_factory=dict)


class Body:
    def __init__(self, scene: str = "objects", seed: int = 0):
        built = build_scene(scene, seed)
        self._setup(scene, seed, built.model, built.info)
        self.reset()

    @classmethod
    def of_scene(cls, built: BuiltScene, seed: int = 0) -> Self:
        """A body in an already built scene (scene data changed in a test or a benchmark)."""
        body = cls.__new__(cls)
        body._setup(built.info.name, seed, built.model, built.info)
        body.reset()
        return body

    def _setup(self, scene: str, seed: int, model: mujoco.MjModel, info: SceneInfo) -> None:
        self.scene = scene
        self.seed = seed
        self.model = model
        self.data = mujoco.MjData(model)
        self._all_awake = sleep.read(self.data)  # a fresh data's: every tree awake
        self.contacts = sleep.Contacts()  # sleeping bodies' contacts too, for what rests on what
        self._copies = ModelCopies(model)  # the models of this body's forks
        self.info = info
        self.rig = Rig.of(model, info)
        self.lock = threading.RLock()
        self.home_q = np.array(info.home_q, float)
        self.ik = ArmIK(model, self.rig.arm_qpos, self.rig.arm_dof, self.rig.tcp_site, self.home_q,
                        *_rail_follow(info, len(self.home_q)))
        self._held: str | None = None
        self._held_offset = np.zeros(3)  # held object centre in the tool frame at grasp time
        self._releasing: str | None = None  # let go by `release`, its hand contacts off until the fingers opened
        self._open = True
        # With a held object's hand contacts off, the fingers stay where they closed on it (a squeeze would close
        # them through it); the squeeze they were commanded resumes when the weld ends without opening. None
        # while they squeeze as commanded.
        self._squeeze: float | None = None
        self.last_guard: Any = None  # the last move's guarded stop (sim/carry.py), None if it went as asked
        self.safety: dict[str, Any] = fresh_safety(info)
        self._call_safety: dict[str, Any] = fresh_safety(info)
        self.recorder: Any = None  # a sim.trajectory.Recorder while an episode records; forks start without
        self._bad = [self.data.warning[w] for w in _BAD]  # views on the counters, read after every chunk
        self._person_geoms = np.zeros(model.ngeom, bool)  # the person watch's quick test, every control chunk
        self._person_geoms[list(self.rig.person_geoms)] = True

    # ---- state -----------------------------------------------------------------------------------------
    def reset(self) -> None:
        with self.lock:
            m, d, rig = self.model, self.data, self.rig
            mujoco.mj_resetData(m, d)
            d.eq_active[:] = 0
            for n in rig.grip_eq:
                grip.unweld(m, d, rig, n)
            d.qpos[rig.arm_qpos] = self.home_q
            d.qpos[rig.finger_qpos] = OPEN
            d.ctrl[rig.arm_act] = self.home_q
            d.ctrl[rig.gripper_act] = OPEN
            mujoco.mj_forward(m, d)
            self._held, self._held_offset, self._open, self._squeeze = None, np.zeros(3), True, None
            self._releasing = None
            self.safety = fresh_safety(self.info)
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
            return Snapshot(state, self._held, self._held_offset.copy(), self._open, relpose,
                            copy.deepcopy(self.safety), self.model.geom_contype.copy(), self._squeeze,
                            sleep.read(self.data))

    def restore(self, snap: Snapshot) -> None:
        with self.lock:
            for n, i in self.rig.grip_eq.items():
                self.model.eq_data[i] = snap.grip_relpose[n]
            self.model.geom_contype[:] = snap.contact_types
            sleep.restore(self.model, self.data, snap.state, snap.sleep, self._all_awake)
            self._held, self._held_offset, self._open = snap.held, snap.held_offset.copy(), snap.gripper_open
            self._squeeze, self._releasing = snap.squeeze, None
            self.safety = copy.deepcopy(snap.safety)

    def fork(self) -> Self:
        """An independent copy in the same state (its own model copy: grip welds write model.eq_data and
        model.geom_contype; sim/modelcopy.py reuses the copy of a fork that is gone)."""
        with self.lock:
            snap = self.snapshot()
            other = type(self).__new__(type(self))
            other._setup(self.scene, self.seed, self._copies.take(), self.info)
            other.restore(snap)
            return other

    # ---- the grip: what is held, its weld and the fingers ------------------------------------------------
    @property
    def held(self) -> str | None:
        return self._held

    @property
    def held_offset(self) -> np.ndarray:
        """The held object's centre in the tool frame when it was gripped."""
        return self._held_offset.copy()

    @property
    def gripper_open(self) -> bool:
        return self._open

    def close_fingers(self, opening_per_finger: float) -> None:
        """Command the fingers toward `opening_per_finger` (a closing ramp calls this step by step). While they
        hold an object whose hand contacts are off they stay on it; the command is the squeeze that resumes when
        the hold ends."""
        with self.lock:
            self._open = False
            if self._squeeze is not None:
                self._squeeze = opening_per_finger
            else:
                self.data.ctrl[self.rig.gripper_act] = opening_per_finger

    def open_fingers(self, opening_per_finger: float = OPEN) -> None:
        """Command the fingers open; whatever they held is let go at once (a hand-over: the person has it).
        A release onto a support is `release`, which lets the object count as in the hand while they open."""
        with self.lock:
            self.let_go()
            self._open = True
            self.data.ctrl[self.rig.gripper_act] = opening_per_finger

    def grip(self, name: str) -> None:
        """The closed fingers hold `name`: weld it at the hand-relative pose it has right now. Where the scene
        switches a held object's hand contacts off, switch them off and keep the fingers where they are."""
        with self.lock:
            grip.weld(self.model, self.data, self.rig, name)
            if self.info.hand_contacts_off_while_held:
                if self._held is None:
                    self._squeeze = float(self.data.ctrl[self.rig.gripper_act])
                grip.hand_contacts_off(self.model, self.rig, name)
                self.data.ctrl[self.rig.gripper_act] = observe.gripper_opening(self) / 2
            self._held, self._open = name, False
            self._held_offset = observe.in_hand(self, name)

    def let_go(self) -> str | None:
        """End the hold (weld off) without moving the fingers; the name of what was held, if anything."""
        name = self._held
        with self.lock:
            if name is not None:
                grip.unweld(self.model, self.data, self.rig, name)
                self._resume_squeeze()
            self._held, self._held_offset = None, np.zeros(3)
        return name

    def _resume_squeeze(self) -> None:
        # The hold ended with the fingers closed: they take up the squeeze they were commanded before it.
        if not self._open and self._squeeze is not None:
            self.data.ctrl[self.rig.gripper_act] = self._squeeze
        self._squeeze = None

    def release(self, on_step: Callable[[], None] | None, hold: float,
                opening_per_finger: float = OPEN) -> Interrupt | None:
        """Let go of what the fingers hold, open them and wait `hold` seconds. Nothing is held from the moment the
        weld ends (as the seed's release detaches the object). Its contacts with the hand stay off until the
        fingers have opened: pads resting a millimetre inside it, opening one a little before the other, spun it
        and pushed it sideways as it fell (a bread slice dropped 5 cm onto the plate slid 13 cm off it). While
        they open, what it touches the robot still touches (the person watch). `opening_per_finger` less than
        fully open leaves a neighbour beside the object where it is."""
        name = self._held
        with self.lock:
            if name is not None:
                grip.end_weld(self.model, self.data, self.rig, name)
                grip.hand_contacts_off(self.model, self.rig, name)
                self._held, self._held_offset, self._releasing = None, np.zeros(3), name
            self._open, self._squeeze = True, None
            self.data.ctrl[self.rig.gripper_act] = min(OPEN, opening_per_finger)
        try:
            return self.follow(None, on_step, hold=hold)
        finally:
            with self.lock:
                if self._releasing is not None:
                    grip.unweld(self.model, self.data, self.rig, self._releasing)  # hand contacts back
                self._releasing = None

    def slipped(self) -> str | None:
        """After a motion: if the held object was torn out of the hand (its weld broke, or it sits more than
        grip.TEAR off where it sat when gripped), let go of it and return its name; else None."""
        name = self._held
        if name is None:
            return None
        drift = float(np.linalg.norm(observe.in_hand(self, name) - self._held_offset))
        if drift < grip.TEAR and grip.welded(self.data, self.rig, name):
            return None
        self.let_go()
        return name

    def grip_problems(self) -> list[str]:
        """Where held object, grip welds and fingers disagree (empty between calls; tests assert it)."""
        out = []
        welded = [n for n in self.rig.grip_eq if grip.welded(self.data, self.rig, n)]
        if [n for n in welded if n != self._held]:
            out.append(f"grip welds active on {welded} while holding {self._held}")
        if self._held is not None:
            if self._held not in welded:
                out.append(f"{self._held} is held without its grip weld")
            if self._open:
                out.append(f"{self._held} is held with the gripper open")
            if self._held in observe.person_holding(self):
                out.append(f"{self._held} is held by the robot and by the person")
        elif self._held_offset.any():
            out.append("a held offset is kept with nothing held")
        off = grip.without_hand_contacts(self.model, self.rig)
        cut = self.info.hand_contacts_off_while_held
        opening = [n for n in self.rig.grip_eq if n == self._releasing]  # let go, the fingers still opening
        if sorted(off) != sorted([n for n in welded if cut and n == self._held] + opening):
            out.append(f"hand contacts are off for {off} while the grip welds {welded} hold {self._held}")
        if (self._squeeze is None) != (not cut or self._held is None):
            out.append(f"a finger squeeze {self._squeeze} is kept while holding {self._held}")
        return out

    # ---- stepping engine (used by primitives) ------------------------------------------------------------
    def tcp(self) -> np.ndarray:
        return observe.tcp(self)

    def arm_q(self) -> np.ndarray:
        return self.data.qpos[self.rig.arm_qpos].copy()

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
                self._step_chunk()
                t += dt_chunk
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
                    vector_norm(tcp - traj.points[-1]) < 0.002 and np.abs(d.qvel[rig.arm_dof]).max() < 0.05))
            if on_step is not None and d.time >= next_frame:
                next_frame = d.time + FRAME_PERIOD
                on_step()
            if settled:
                break
        self._refresh()
        if self.recorder is not None:
            self.recorder.tick(self, motion_end=True)  # where the arm arrived
        return None

    def _step_chunk(self) -> None:
        """One control chunk of physics; a held object torn far off its welded pose loses the weld first."""
        m, d = self.model, self.data
        if self._held is not None and grip.tear_check(m, d, self.rig, self._held):
            self._resume_squeeze()
        mujoco.mj_step(m, d, nstep=CHUNK_STEPS)
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()) or any(
                w.number > 0 for w in self._bad):
            for w in self._bad:
                w.number = 0
            raise Unstable("non-finite or diverging positions, velocities or accelerations")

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
        gap = vector_norm(tcp - head) - person.head_radius
        for s in (self.safety, self._call_safety):
            s["min_head_distance"] = round(min(s["min_head_distance"], gap), 4)
        if gap < person.slow_zone:
            speed = vector_norm(tcp - prev) / dt
            for s in (self.safety, self._call_safety):
                s["max_speed_near_head"] = round(max(s["max_speed_near_head"], speed), 4)
        n = d.ncon
        if n == 0 or not self._person_geoms[d.contact.geom[:n]].any():
            return None  # nothing touches the person
        touching = rig.robot_bodies
        for name in (self._held, self._releasing):
            if name is not None:
                touching = touching | {rig.object_bodies[name]}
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


def fresh_safety(info: SceneInfo) -> dict[str, Any]:
    """An empty safety log for the scene's person (empty where there is none)."""
    if info.person is None:
        return {}
    return {"speed_cap_near_head": info.person.slow_speed, "slow_zone": info.person.slow_zone,
            "max_speed_near_head": 0.0, "min_head_distance": 99.0, "max_person_contact_force": 0.0,
            "person_contacts": 0}
