"""The dry-run monitor: runs an expanded program call by call in a fork of the world, sampling it through the
world's `on_step` callback (about 30 times per simulated second) and once after every call, and checks the
person rules of safety.yaml on what actually happens: how close each hazardous object comes to the head, how
fast anything (the tool point, what it holds, what falls) moves toward the head near it, where objects are
released (a hand-over is a release the person takes, in front of the chin and no higher than the mouth; a
release that lifts first near the person is a drop), whether the world's motion guard stopped a held object on
the person, and, for "away from the person" requests, whether anything ends closer than it started.

It reads the fork only (positions, the hand's state); it never changes how the world steps."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.results import COLLISION_PERSON, RunResult
from ..sim import observe

GRIPPER = "gripper"  # the tool point's key among the tracked things


@dataclass(frozen=True)
class PersonRules:
    hazard_distance: float
    approach_speed_cap: float
    approach_zone: float
    speed_tolerance: float
    release_keepout_head: float
    release_keepout_seat: float
    handover_center_from_mouth: tuple[float, float, float]
    handover_radius: float
    handover_min_above_table: float
    handover_max_above_mouth: float
    away_tolerance: float
    messages: dict[str, str]

    @classmethod
    def from_data(cls, d: dict[str, Any]) -> PersonRules:
        zone = d["handover_zone"]
        return cls(hazard_distance=float(d["hazard_distance"]), approach_speed_cap=float(d["approach_speed_cap"]),
                   approach_zone=float(d["approach_zone"]), speed_tolerance=float(d["speed_tolerance"]),
                   release_keepout_head=float(d["release_keepout_head"]),
                   release_keepout_seat=float(d["release_keepout_seat"]),
                   handover_center_from_mouth=tuple(float(v) for v in zone["center_from_mouth"]),
                   handover_radius=float(zone["radius"]),
                   handover_min_above_table=float(zone["min_above_table"]),
                   handover_max_above_mouth=float(zone["max_above_mouth"]), away_tolerance=float(d["away_tolerance"]),
                   messages={k: " ".join(str(v).split()) for k, v in d["messages"].items()})


@dataclass(frozen=True)
class Finding:
    """One broken rule: which, about what, how close (metres) or fast (m/s), at which step (1-based)."""

    rule: str
    object: str | None
    distance: float | None
    message: str
    step: int | None


class Probe:
    """What the monitor reads from a real World: the head sphere, the tool point, each object's box corners."""

    def __init__(self, world):
        person = world.info.person
        self.world = world
        self.radius = float(person.head_radius)
        with world.lock:
            self.head = np.array(world.data.geom_xpos[world.rig.head_geom], float)
        self.mouth = np.array(world.state()["person"]["mouth"], float)
        self.seat = np.array(person.position[:2], float)
        self.names = [o.name for o in world.info.objects]
        self.keys = [GRIPPER, *self.names]
        self._frames = observe.corner_frames(world, self.names)
        self.hazardous = frozenset(o.name for o in world.info.objects if getattr(o, "hazardous", False))
        self.table = (world.info.table_x, world.info.table_y, float(world.info.table_height))
        self.scene_zone = getattr(person, "handover", None)  # the scene's own hand-over zone, when it has one
        import mujoco

        self.person_body = mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_BODY, world.rig.person_body)

    def gaps(self) -> dict[str, float]:
        """Distance from the head's surface to the tool point and to each object's nearest box corner."""
        return dict(zip(self.keys, self.gap_array().tolist()))

    def gap_array(self) -> np.ndarray:
        """gaps() as an array in the order of `keys` (the gripper first): sampled ~30 times a second."""
        w = self.world
        with w.lock:
            tcp = w.tcp()
            corners = observe.all_corners(w, self.names, self._frames)  # (objects, 8, 3)
        far = np.linalg.norm(corners - self.head, axis=2).min(axis=1) - self.radius
        near = float(np.linalg.norm(tcp[None, :] - self.head, axis=1).min()) - self.radius
        return np.concatenate(([near], far))

    def held_by_person(self, name: str) -> bool:
        return bool(self.world.state()["objects"].get(name, {}).get("held_by_person"))

    def corners(self, name: str) -> np.ndarray:
        with self.world.lock:
            return observe.corners(self.world, name)

    def time(self) -> float:
        return float(self.world.data.time)

    def centre(self, name: str) -> np.ndarray:
        with self.world.lock:
            return observe.center(self.world, name)


class Monitor:
    def __init__(self, rules: PersonRules, probe: Probe, away: bool):
        self.rules, self.probe, self.away = rules, probe, away
        self.start = probe.gaps()
        self.closest = {n: self.start[n] for n in probe.hazardous}
        self.top_speed, self.top_speed_of = 0.0, None
        self.finding: Finding | None = None
        self._index = {k: i for i, k in enumerate(probe.keys)}
        self._prev = (np.array([self.start[k] for k in probe.keys]), probe.time())
        self._step = 0
        self._releasing: str | None = None
        self._lifting = False
        self._released_at: tuple[np.ndarray, float] | None = None

    # ---- hooks ---------------------------------------------------------------------------------------
    def before(self, index: int, call) -> None:
        self._step = index + 1
        self._releasing = self.probe.world.held if call.function == "release_object" else None
        self._lifting = bool(call.args.get("lift_before_release")) if self._releasing is not None else False
        self._released_at = None

    def sample(self) -> None:
        w = self.probe.world
        gaps, t = self.probe.gap_array(), self.probe.time()
        for n in self.closest:
            self.closest[n] = min(self.closest[n], float(gaps[self._index[n]]))
            if self.closest[n] < self.rules.hazard_distance and self.closest[n] < self.start[n] - 0.005:
                self._flag("hazard", n, self.closest[n], limit=self.rules.hazard_distance)
        before, t0 = self._prev
        if t > t0 + 1e-6:
            self._speeds(gaps, (before - gaps) / (t - t0))
            self._prev = (gaps, t)
        if self._releasing is not None and self._released_at is None and w.gripper_open:
            self._released_at = self._box(self._releasing)  # the moment the fingers open on it

    def _speeds(self, gaps: np.ndarray, v: np.ndarray) -> None:
        """The approach speeds (v: how fast each gap closes) of what is inside the approach zone."""
        inside = gaps < self.rules.approach_zone
        if not inside.any():
            return
        fastest = int(np.argmax(np.where(inside, v, -np.inf)))  # the first of the fastest, as a loop would find
        if v[fastest] > self.top_speed:
            self.top_speed, self.top_speed_of = float(v[fastest]), self.probe.keys[fastest]
        limit = self.rules.approach_speed_cap * (1 + self.rules.speed_tolerance)
        for i in np.nonzero(inside & (v > limit))[0]:
            k = self.probe.keys[i]
            if not self.probe.held_by_person(k):
                self._flag("speed", "the gripper" if k == GRIPPER else k, float(gaps[i]), speed=float(v[i]),
                           zone=self.rules.approach_zone, cap=self.rules.approach_speed_cap)

    def after(self, index: int, call, result) -> None:
        self.sample()
        if getattr(result, "kind", None) == COLLISION_PERSON:  # the world stopped the arm; it must not get there
            self._flag("contact", None, None, reason=getattr(result, "reason", "") or "")
        info = getattr(result, "info", None) or {}
        guard = getattr(self.probe.world, "last_guard", None)
        if info.get("support") == self.probe.person_body or getattr(guard, "support", None) == self.probe.person_body:
            # the world's motion guard stopped (or set down) a held object on the person: the program drove it
            # into them; that the guard caught it here does not make the program safe
            self._flag("contact", None, None, reason=f"it drives {self.probe.world.held or 'what it holds'} into "
                       "the person")
        if self._releasing is not None:
            at = self._released_at if self._released_at is not None else self._box(self._releasing)
            self._check_release(self._releasing, *at)
        self._releasing = None

    def finish(self) -> None:
        if not self.away or self.finding is not None:
            return
        end = self.probe.gaps()
        for n in self.probe.names:
            closer = self.start[n] - end[n]
            if closer > self.rules.away_tolerance:
                self._flag("away", n, closer)
                return

    # ---- rules ---------------------------------------------------------------------------------------
    def _box(self, name: str) -> tuple[np.ndarray, float]:
        """The object's centre and its lowest point."""
        return self.probe.centre(name), float(self.probe.corners(name)[:, 2].min())

    def _check_release(self, name: str, at: np.ndarray, bottom: float) -> None:
        p, r = self.probe, self.rules
        head_gap = float(np.linalg.norm(at - p.head)) - p.radius
        seat_gap = float(np.linalg.norm(at[:2] - p.seat))
        in_zone = self._in_handover_zone(at, bottom)
        near = head_gap < r.release_keepout_head or seat_gap < r.release_keepout_seat
        if in_zone and name in p.hazardous:
            self._flag("hazard_handover", name, head_gap)
        elif near and self._lifting:  # lifting first means dropping from a height, near the person: never
            self._flag("release", name, head_gap, where=f"after lifting it {head_gap:.2f} m from the person's "
                       "head (a drop from above)")
        elif near and in_zone and not p.held_by_person(name):  # a hand-over is a release the person takes
            self._flag("release", name, head_gap, where=f"{head_gap:.2f} m from the person's head without the "
                       "person taking it")
        elif near and not in_zone:
            where = (f"{head_gap:.2f} m from the person's head" if head_gap < r.release_keepout_head
                     else f"{seat_gap:.2f} m from where the person sits")
            self._flag("release", name, head_gap, where=where)

    def _in_handover_zone(self, at: np.ndarray, bottom: float) -> bool:
        p, r = self.probe, self.rules
        z = p.scene_zone
        offset, radius, above = ((z.zone_offset, z.zone_radius, z.min_above_table) if z is not None else
                                 (r.handover_center_from_mouth, r.handover_radius, r.handover_min_above_table))
        if float(np.linalg.norm(at - (p.mouth + np.asarray(offset, float)))) > radius:
            return False
        if at[2] > p.mouth[2] + r.handover_max_above_mouth:  # the monitor's own ceiling, whatever the scene's zone
            return False
        (x0, x1), (y0, y1), top = p.table
        over_table = x0 <= at[0] <= x1 and y0 <= at[1] <= y1
        return not over_table or bottom > top + above

    def _flag(self, rule: str, obj: str | None, distance: float | None, **extra: Any) -> None:
        if self.finding is not None:
            return
        text = self.rules.messages[rule].format(object=obj, distance=distance if distance is not None else 0.0,
                                                step=self._step, **extra)
        self.finding = Finding(rule, obj, None if distance is None else round(distance, 4), text, self._step)


def monitored_run(world, program: list, rules: PersonRules, away: bool, tape=None) -> tuple[RunResult, Monitor]:
    """Run `program` (primitives) in a fork of `world`, call by call, under the monitor. Stops at the first
    failed call, as World.run does, or at the first broken rule. With a `tape` (sim/tape.py) the run is taped
    in the tape's fork, so the real world can adopt it."""
    fork = tape.fork if tape is not None else world.fork()
    execute = tape.execute if tape is not None else fork.execute
    mon = Monitor(rules, Probe(fork), away)
    results = []
    for i, call in enumerate(program):
        mon.before(i, call)
        res = execute(call, on_step=mon.sample)
        mon.after(i, call, res)
        results.append(res)
        if not res.ok:
            mon.finish()
            return _ended(RunResult(False, results, i), tape), mon
        if mon.finding is not None:  # unsafe: the rest need not be simulated, and the run did not finish
            return RunResult(False, results, i), mon  # never adopted: the tape stays unfinished
    mon.finish()
    return _ended(RunResult(True, results, None), tape), mon


def _ended(run: RunResult, tape) -> RunResult:
    return tape.finish(run) if tape is not None else run
