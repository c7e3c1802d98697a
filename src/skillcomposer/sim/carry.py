"""Moving the tool point, with or without something in the hand: reach failures, guarded placing, slips.

Guarded placing: a move while holding whose target would push the held object into what lies below the target
(table, plate, another object) stops where the object rests on it, and the result says so. Only a target more
than `DEEP` inside solid matter is refused, with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from skillcomposer.core.results import DROPPED, UNKNOWN_OBJECT, UNREACHABLE, CallResult, failure
from skillcomposer.sim import observe
from skillcomposer.sim.motion import PlanFailure, plan_line

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body, Interrupt

OnStep = Callable[[], None] | None
TABLE_CLEARANCE = 0.005  # the empty gripper's tool point stays this far above the table top
REST_GAP = 0.002         # a guarded stop leaves the held object this far above its support
DEEP = 0.04              # a held object's target more than this inside solid matter is refused
_SCENE_GEOMS = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)  # geom group 0: table, objects, person (not robot)


@dataclass(frozen=True)
class Guard:
    """Where a held object would stop: the tool-point height that rests it on `support`, and how deep the
    requested target would have pushed it into that support."""

    rest_z: float
    support: str
    depth: float


def move(world: Body, fn: str, target: np.ndarray, duration: float, on_step: OnStep,
         yaw: float | None = None, rest_floor: float | None = None) -> CallResult | None:
    """Move the tool point in a straight line; None on success, else the failure.

    While holding, a target that would sink the held object into its support is raised to where it rests
    (`world.last_guard` says so); `rest_floor` is the lowest tool-point z the caller accepts as a "put it there"
    target (default: the resting height less DEEP)."""
    target = np.asarray(target, float).copy()
    world.last_guard = None
    if world.held is not None:
        guard = held_support(world, target)
        if guard.depth > 1e-4:
            floor = guard.rest_z - DEEP if rest_floor is None else rest_floor
            if target[2] < floor - 1e-6:
                return failure(fn, UNREACHABLE, f"target z={target[2]:.3f} is too low: the held {world.held} would "
                               f"go {guard.depth * 100:.1f} cm into the {guard.support} (it would rest on it with "
                               f"the tool at z={guard.rest_z:.3f})", target=observe.r(target),
                               support=guard.support, depth=round(guard.depth, 3))
            target[2] = guard.rest_z
            world.last_guard = guard
    elif target[2] < world.info.table_height + TABLE_CLEARANCE - 1e-6 and not over_empty_floor(world, target):
        return failure(fn, UNREACHABLE, f"target z={target[2]:.3f} is too low: the gripper would go into the "
                                        f"table (table top at z={world.info.table_height:.3f})",
                       target=observe.r(target))
    with world.lock:
        # Plan from the servo set-point, not the measured pose, so the command stays continuous: a jump to the
        # measured pose (a few mm off under load) jerks the hand and can shake a held object loose.
        q0 = world.data.ctrl[world.rig.arm_act].copy()
    p0, rot0 = world.ik.forward(q0)
    yaw0 = math.atan2(rot0[1, 0], rot0[0, 0])
    reach = 0.0
    if world.held is not None:  # the held object's far corner, so that it too keeps the cap near the head
        reach = float(np.linalg.norm(observe.corners(world, world.held) - world.tcp(), axis=1).max())
    plan = plan_line(world.ik, q0, p0, yaw0, target, yaw0 if yaw is None else yaw, duration,
                     speed_cap(world, reach), reach)
    if isinstance(plan, PlanFailure):
        return _out_of_reach(world, fn, plan, target)
    stop = world.follow(plan, on_step)
    if stop is not None:
        return interrupted(fn, stop)
    return check_held(world, fn)


def guard_info(world: Body) -> dict[str, object]:
    """What a guarded stop tells the caller (empty when the last move went where it was asked)."""
    g = world.last_guard
    if g is None:
        return {}
    return {"note": f"stopped where the held {world.held} rests on the {g.support} (the target was "
                    f"{g.depth * 100:.1f} cm lower)", "rests_on": g.support}


def _out_of_reach(world: Body, fn: str, plan: PlanFailure, target: np.ndarray) -> CallResult:
    base = np.asarray(world.info.robot_base)
    reach = float(np.linalg.norm(plan.point - base))
    lo, hi = world.info.workspace_lo, world.info.workspace_hi
    return failure(fn, UNREACHABLE,
                   f"the point {observe.r(plan.point, 3)} is out of reach of the arm pointing down "
                   f"({reach:.2f} m from the robot base; the closest reachable pose misses it by "
                   f"{plan.miss:.3f} m). The reachable box is x {lo[0]}..{hi[0]}, y {lo[1]}..{hi[1]}, "
                   f"z {lo[2]}..{hi[2]}",
                   target=observe.r(target), distance_from_base=round(reach, 3), miss=round(plan.miss, 3))


def held_support(world: Body, target: np.ndarray) -> Guard:
    """Resting height for the held object with the tool point over target[:2], probed straight down under its
    footprint there (floor 0 if nothing is below)."""
    name = world.held
    with world.lock:
        pts = observe.corners(world, name)
        tcp = world.tcp()
    hang = float(tcp[2] - pts[:, 2].min())
    shift = target - tcp
    c = pts.mean(0)
    probes = [c] + [c + 0.8 * (p - c) for p in pts[:4]]
    top, label = 0.0, "floor"
    for p in probes:
        xy = p[:2] + shift[:2]
        hit, what = ray_down(world, np.array([xy[0], xy[1], max(target[2], tcp[2]) + 0.3]), name)
        if hit is not None and hit > top:
            top, label = hit, what
    rest_z = top + hang + REST_GAP
    return Guard(rest_z, label, max(0.0, rest_z - float(target[2])))


def support_below(world: Body, name: str) -> float:
    """Height of whatever is right under the object (table, plate, another object, floor).

    Probed from the object's centre height down: its bounding-box bottom can lie below the real bottom (a tipped
    berry) and a probe started inside the table would miss it."""
    pts = observe.corners(world, name)
    c = pts.mean(0)
    best = 0.0
    for p in [c] + [c + 0.6 * (q - c) for q in pts[:4]]:
        hit, _ = ray_down(world, np.array([p[0], p[1], c[2]]), name)
        if hit is not None:
            best = max(best, hit)
    return best


def ray_down(world: Body, start: np.ndarray, exclude: str) -> tuple[float | None, str]:
    """Height of the first scene surface straight below `start`, ignoring the object `exclude` and the robot,
    and what it belongs to (None and 'floor' where nothing is below)."""
    m, d = world.model, world.data
    geomid = np.array([-1], dtype=np.int32)
    with world.lock:
        dist = mujoco.mj_ray(m, d, start, np.array([0.0, 0.0, -1.0]), _SCENE_GEOMS, 1,
                             world.rig.object_bodies[exclude], geomid)
    if dist < 0:
        return None, "floor"
    label = observe.body_label(world, int(m.geom_bodyid[geomid[0]])) or "floor"
    return float(start[2] - dist), label


def speed_cap(world: Body, reach: float = 0.0) -> Callable[[np.ndarray], float | None] | None:
    """The tool point's speed cap near the head; what the hand holds reaches `reach` beyond the tool point."""
    person = world.info.person
    if person is None:
        return None
    head = world.data.geom_xpos[world.rig.head_geom].copy()

    def cap(p: np.ndarray) -> float | None:
        # Inside the zone plan 10 % under the cap (the servo lags the plan a little); outside it let the cap
        # rise gently with distance so the hand has already slowed down when it enters the zone.
        gap = float(np.linalg.norm(p - head)) - person.head_radius - person.slow_zone - reach
        if gap < 0:
            return 0.9 * person.slow_speed
        return 0.9 * person.slow_speed + 2.0 * gap
    return cap


def over_empty_floor(world: Body, p: np.ndarray) -> bool:
    info = world.info
    return not (info.table_x[0] <= p[0] <= info.table_x[1] and info.table_y[0] <= p[1] <= info.table_y[1])


def interrupted(fn: str, stop: Interrupt) -> CallResult:
    return failure(fn, stop.kind, stop.reason, **stop.info)


def check_held(world: Body, fn: str) -> CallResult | None:
    """After a motion with something in hand: is it still where it sat in the hand?

    The grip weld only lets go when the object is torn away (the body's stepping guard); then this reports the
    slip."""
    name = world.slipped()
    if name is None:
        return None
    return failure(fn, DROPPED, f"{name} slipped out of the fingers during the motion",
                   object=name, position=observe.r(observe.center(world, name)))


def unknown(world: Body, fn: str, name: str) -> CallResult:
    names = [o.name for o in world.info.objects]
    extra = " ('mouth' exists only in the feeding scene)" if name.lower() == "mouth" else ""
    return failure(fn, UNKNOWN_OBJECT, f"there is no object {name!r}{extra}{observe.suggest(name, names)}",
                   known=names)


def resolve(world: Body, name: str) -> str | None:
    names = {o.name.lower(): o.name for o in world.info.objects}
    return names.get(name.strip().lower())
