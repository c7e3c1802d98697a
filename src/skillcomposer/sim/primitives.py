"""The five primitives (and manual jog / gripper / home) as physical robot behaviours on a World.

Every function returns a CallResult; bad input and physical failures are reasons, not exceptions.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING, Any, Callable, Iterator

import mujoco
import numpy as np

from skillcomposer.sim import observe
from skillcomposer.sim.ik import top_down_rotation
from skillcomposer.sim.motion import PlanFailure, Trajectory, plan_joints, plan_line
from skillcomposer.sim.results import (ALREADY_HOLDING, BAD_ARGS, DROPPED, GRASP_MISSED, NOTHING_HELD,
                                       UNKNOWN_OBJECT, UNREACHABLE, CallResult, failure, success)

if TYPE_CHECKING:
    from skillcomposer.program.model import Call
    from skillcomposer.sim.world import Interrupt, World

OnStep = Callable[[], None] | None
MAX_OPENING = 0.08
APPROACH = 0.10        # pre-grasp height above the object's top
PAD_BELOW_TCP = 0.0095  # fingertips reach this far below the tool point
HAND_ABOVE_TCP = 0.03   # the palm starts this far above the tool point: the fingers' usable depth
TABLE_CLEARANCE = 0.005
# Footprints the fingers may close across in any direction.
ROUND_SHAPES = ("sphere", "cylinder", "strawberry", "cup")

_PARAMS: dict[str, dict[str, tuple[str, Any]]] = {
    "get_info": {"name": ("str?", None)},
    "move_to_object": {"name": ("str", ...), "offset_x": ("num", 0.0), "offset_y": ("num", 0.0),
                       "offset_z": ("num", 0.1), "duration": ("num", 2.0)},
    "grasp_object": {"name": ("str", ...), "lift_height": ("num", 0.15)},
    "release_object": {"lift_before_release": ("bool", False), "lift_height": ("num", 0.1)},
    "move_to_position": {"x": ("num", ...), "y": ("num", ...), "z": ("num", ...), "duration": ("num", 2.0),
                         "relative": ("bool", False)},
}


def dispatch(world: "World", call: "Call", on_step: OnStep) -> CallResult:
    fn = call.function
    if fn not in _PARAMS:
        return failure(fn, BAD_ARGS, f"unknown primitive {fn!r}; the primitives are {', '.join(_PARAMS)}")
    args, problem = _bind(fn, call.args)
    if problem:
        return failure(fn, BAD_ARGS, problem)
    if fn == "get_info":
        info = world.get_info(args["name"])
        if "error" in info:
            return failure(fn, UNKNOWN_OBJECT, info["error"], result=info)
        return success(fn, result=info)
    return _HANDLERS[fn](world, on_step, **args)


def _bind(fn: str, raw: dict[str, Any]) -> tuple[dict[str, Any], str | None]:
    spec = _PARAMS[fn]
    extra = set(raw) - set(spec)
    if extra:
        return {}, f"{fn}: unknown argument(s) {', '.join(sorted(extra))}; it takes {', '.join(spec) or 'none'}"
    out: dict[str, Any] = {}
    for name, (typ, default) in spec.items():
        if name not in raw or (raw[name] is None and default is not ...):
            if default is ...:
                return {}, f"{fn}: missing required argument {name!r}"
            out[name] = default
            continue
        v = raw[name]
        if typ == "num":
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                return {}, f"{fn}: {name} must be a finite number, got {v!r}"
            out[name] = float(v)
        elif typ == "bool":
            if not isinstance(v, bool):
                return {}, f"{fn}: {name} must be true or false, got {v!r}"
            out[name] = v
        else:
            if not isinstance(v, str):
                return {}, f"{fn}: {name} must be a string, got {v!r}"
            out[name] = v
    for name in ("duration",):
        if name in out and not 0.0 < out[name] <= 60.0:
            return {}, f"{fn}: duration must be between 0 and 60 seconds, got {out[name]:g}"
    if "lift_height" in out and not 0.0 <= out["lift_height"] <= 0.5:
        return {}, f"{fn}: lift_height must be between 0 and 0.5 m, got {out['lift_height']:g}"
    return out, None


# ---- motion helpers ------------------------------------------------------------------------------------------
def _speed_cap(world: "World", reach: float = 0.0) -> Callable[[np.ndarray], float | None] | None:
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


def _move(world: "World", fn: str, target: np.ndarray, duration: float, on_step: OnStep,
          yaw: float | None = None) -> CallResult | None:
    """Move the tool point in a straight line; None on success, else the failure."""
    target = np.asarray(target, float)
    floor = world.info.table_height + TABLE_CLEARANCE
    held_drop = 0.0
    if world.held is not None:
        held_drop = float(world.tcp()[2] - observe.corners(world, world.held)[:, 2].min())
    if target[2] - held_drop < floor - 1e-6 and not _over_empty_floor(world, target):
        what = f"the held {world.held} would go" if world.held else "the gripper would go"
        return failure(fn, UNREACHABLE, f"target z={target[2]:.3f} is too low: {what} into the table "
                                        f"(table top at z={world.info.table_height:.3f})", target=observe.r(target))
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
                     _speed_cap(world, reach), reach)
    if isinstance(plan, PlanFailure):
        base = np.asarray(world.info.robot_base)
        reach = float(np.linalg.norm(plan.point - base))
        return failure(fn, UNREACHABLE,
                       f"the point {observe.r(plan.point, 3)} is out of reach of the arm pointing down "
                       f"({reach:.2f} m from the robot base; the closest reachable pose misses it by "
                       f"{plan.miss:.3f} m). The reachable box is x {world.info.workspace_lo[0]}..{world.info.workspace_hi[0]}, "
                       f"y {world.info.workspace_lo[1]}..{world.info.workspace_hi[1]}, "
                       f"z {world.info.workspace_lo[2]}..{world.info.workspace_hi[2]}",
                       target=observe.r(target), distance_from_base=round(reach, 3), miss=round(plan.miss, 3))
    stop = world.follow(plan, on_step)
    if stop is not None:
        return _interrupted(fn, stop)
    return _check_held(world, fn)


def _over_empty_floor(world: "World", p: np.ndarray) -> bool:
    info = world.info
    return not (info.table_x[0] <= p[0] <= info.table_x[1] and info.table_y[0] <= p[1] <= info.table_y[1])


def _interrupted(fn: str, stop: "Interrupt") -> CallResult:
    return failure(fn, stop.kind, stop.reason, **stop.info)


def _check_held(world: "World", fn: str) -> CallResult | None:
    """After a motion with something in hand: did it stay between the fingers?"""
    name = world.held
    if name is None or name in world.rig.assist_eq:
        return None
    # Contacts flicker on a firm grasp, so judge by where the object is: still where it was in the hand.
    left, right = observe.finger_contacts(world, name)
    if np.linalg.norm(observe.in_hand(world, name) - world.held_offset) < 0.02 and (left or right):
        return None
    world.held = None
    return failure(fn, DROPPED, f"{name} slipped out of the fingers during the motion",
                   object=name, position=observe.r(observe.center(world, name)))


def _unknown(world: "World", fn: str, name: str) -> CallResult:
    names = [o.name for o in world.info.objects]
    extra = " ('mouth' exists only in the feeding scene)" if name.lower() == "mouth" else ""
    return failure(fn, UNKNOWN_OBJECT, f"there is no object {name!r}{extra}{observe.suggest(name, names)}",
                   known=names)


def _resolve(world: "World", name: str) -> str | None:
    names = {o.name.lower(): o.name for o in world.info.objects}
    return names.get(name.strip().lower())


# ---- primitives ------------------------------------------------------------------------------------------
def move_to_object(world: "World", on_step: OnStep, name: str, offset_x: float, offset_y: float, offset_z: float,
                   duration: float) -> CallResult:
    fn = "move_to_object"
    offset = np.array([offset_x, offset_y, offset_z])
    if name.strip().lower() == "mouth" and world.info.person is not None:
        with world.lock:
            base = world.data.site_xpos[world.rig.mouth_site] + np.asarray(world.info.person.serve_offset)
        target = base + offset
        # The best serving yaw may need a wrist angle out of range; an unreachable plan moves nothing, so the
        # other parallel-to-the-face yaw, then the current one, are tried next.
        for yaw in _serving_yaws(world):
            fail = _move(world, fn, target, duration, on_step, yaw=yaw)
            if fail is None or fail.kind != UNREACHABLE:
                break
        return fail or success(fn, target=observe.r(target), mouth=observe.mouth(world),
                               gripper=observe.r(world.tcp()))
    real = _resolve(world, name)
    if real is None:
        return _unknown(world, fn, name)
    if real == world.held:
        return failure(fn, BAD_ARGS, f"{real} is in the gripper; move_to_object needs another target")
    with world.lock:
        target = observe.center(world, real) + offset
    fail = _move(world, fn, target, duration, on_step)
    return fail or success(fn, target=observe.r(target), gripper=observe.r(world.tcp()))


def _serving_yaws(world: "World") -> list[float]:
    """Tool yaws for serving at the mouth, best first: the 21 cm wide hand turned parallel to the face (fingers
    closing along x), preferring the one that points the held object's far end at the person; the current yaw
    last."""
    current = observe.tcp_yaw(world)
    offset = np.zeros(3)
    if world.held is not None:
        offset = observe.center(world, world.held) - world.tcp()
    scored = []
    for cand in (math.pi / 2, -math.pi / 2):
        turn = (cand - current + math.pi) % (2 * math.pi) - math.pi
        c, s = math.cos(turn), math.sin(turn)
        toward_person = s * offset[0] + c * offset[1]
        scored.append((toward_person - 0.001 * abs(turn), current + turn))
    return [yaw for _, yaw in sorted(scored, reverse=True)] + [current]


def move_to_position(world: "World", on_step: OnStep, x: float, y: float, z: float, duration: float,
                     relative: bool) -> CallResult:
    fn = "move_to_position"
    p = np.array([x, y, z])
    target = world.tcp() + p if relative else p
    fail = _move(world, fn, target, duration, on_step)
    return fail or success(fn, target=observe.r(target), gripper=observe.r(world.tcp()))


def _grasp_geometry(world: "World", name: str) -> tuple[np.ndarray, float, float, float, float]:
    """Grasp point, closing-direction angle, width across the fingers, bottom z and top z of the object."""
    spec = world.info.object(name)
    b = world.rig.object_bodies[name]
    pts = observe.corners(world, name)
    xy = pts[:, :2] - pts[:, :2].mean(0)
    # Long axis of the footprint by PCA; the fingers close across it.
    cov = xy.T @ xy
    vals, vecs = np.linalg.eigh(cov)
    short = vecs[:, 0]
    width = float(np.ptp(xy @ short))
    if vals[0] > 0.8 * vals[1]:  # round or square footprint: keep the body's own axes for a clean grasp
        m = world.data.xmat[b].reshape(3, 3)
        short = m[:2, 1] / (np.linalg.norm(m[:2, 1]) or 1.0)
        width = float(np.ptp(xy @ short))
    phi = math.atan2(short[1], short[0])
    gp = world.data.xmat[b].reshape(3, 3) @ np.asarray(spec.grasp_point) + world.data.xpos[b]
    return gp, phi, width, float(pts[:, 2].min()), float(pts[:, 2].max())


def _grasp_yaws(world: "World", phi: float, round_: bool) -> list[float]:
    """Tool yaws closing along angle phi (any of eight directions for a round object), the ones needing the
    smaller wrist turn first."""
    current = observe.tcp_yaw(world)
    steps = range(8) if round_ else (0, 4)
    cands = [phi + math.pi / 2 + k * math.pi / 4 for k in steps]
    turns = [(c - current + math.pi) % (2 * math.pi) - math.pi for c in cands]
    return [current + t for t in sorted(turns, key=abs)]


def _approaches(world: "World", gp: np.ndarray, top: float, grasp_z: float, phi: float, round_: bool
                ) -> Iterator[tuple[float, float]]:
    """(yaw, approach height) pairs whose grasp and pre-grasp poses both have IK solutions, best first.

    Lazy: the caller stops at the first approach it can actually drive to."""
    q0 = world.data.ctrl[world.rig.arm_act].copy()
    grasp_ok: dict[float, np.ndarray | None] = {}
    ik = world.ik
    # First pass: only poses with every joint clear of its limits (a wrist pinned at its limit cannot keep the
    # fingers level on the way down); second pass: anything with a solution.
    for margin in (0.05, 0.0):
        for height in (APPROACH, 0.06, 0.035):
            for yaw in _grasp_yaws(world, phi, round_):
                rot = top_down_rotation(yaw)
                if yaw not in grasp_ok:
                    at = ik.solve(q0, np.array([gp[0], gp[1], grasp_z]), rot, iterations=200)
                    grasp_ok[yaw] = at.q if at.ok() else None
                q_at = grasp_ok[yaw]
                if q_at is None or np.any(q_at < ik.lo + margin) or np.any(q_at > ik.hi - margin):
                    continue
                pre = ik.solve(q_at, np.array([gp[0], gp[1], top + height]), rot, iterations=200)
                if pre.ok():
                    yield yaw, height


def grasp_object(world: "World", on_step: OnStep, name: str, lift_height: float) -> CallResult:
    fn = "grasp_object"
    real = _resolve(world, name)
    if real is None:
        return _unknown(world, fn, name)
    if world.held is not None:
        return failure(fn, ALREADY_HOLDING, f"the gripper already holds {world.held}; release it first",
                       holding=world.held)
    spec = world.info.object(real)
    if not spec.graspable:
        return failure(fn, GRASP_MISSED, f"{real} cannot be picked up (it is not graspable: {spec.shape})")
    with world.lock:
        gp, phi, width, bottom, top = _grasp_geometry(world, real)
    if width > MAX_OPENING - 0.006:
        return failure(fn, GRASP_MISSED, f"{real} is {width * 100:.1f} cm across, too wide for the 8 cm "
                                         "finger opening", width=round(width, 3))
    grasp_z = max(gp[2], top - HAND_ABOVE_TCP, bottom + PAD_BELOW_TCP + 0.001)
    approaches = _approaches(world, gp, top, grasp_z, phi, spec.shape in ROUND_SHAPES)
    reach = float(np.linalg.norm(gp - np.asarray(world.info.robot_base)))
    unreachable = failure(fn, UNREACHABLE, f"{real} at {observe.r(gp, 3)} is out of reach for a grasp from above "
                                           f"({reach:.2f} m from the robot base)", distance_from_base=round(reach, 3))
    first = next(approaches, None)
    if first is None:
        return unreachable
    # Open just wide enough: a full 8 cm opening would land the fingers on neighbouring objects.
    world.set_gripper_ctrl(min(0.04, width / 2 + 0.008))
    world.gripper_open = True
    p0 = world.tcp()
    first_pre = top + first[1]
    if p0[2] < first_pre - 0.01:
        fail = _move(world, fn, np.array([p0[0], p0[1], first_pre]), 0.8, on_step)
        if fail and fail.kind != UNREACHABLE:
            return fail
    for yaw, height in itertools.chain([first], approaches):
        # A straight path to the pre-grasp pose may still run the wrist into a limit: then nothing moved and
        # the next approach is tried.
        fail = _move(world, fn, np.array([gp[0], gp[1], top + height]), 1.5, on_step, yaw=yaw)
        if fail is None:
            break
        if fail.kind != UNREACHABLE:
            return fail
    else:
        return unreachable
    at = np.array([gp[0], gp[1], grasp_z])
    fail = _move(world, fn, at, 1.0, on_step, yaw=yaw)
    if fail:
        return fail
    world.gripper_open = False
    stop = _close_gently(world, width, spec.grip_squeeze, on_step)
    if stop is not None:
        return _interrupted(fn, stop)
    # Pad contacts flicker on a firm grasp; look over a few control chunks.
    left = right = False
    for _ in range(4):
        lt, rt = observe.finger_contacts(world, real)
        left, right = left or lt, right or rt
        if left and right:
            break
        stop = world.follow(None, on_step, hold=0.02)
        if stop is not None:
            return _interrupted(fn, stop)
    opening = observe.gripper_opening(world)
    if not (left or right) and opening < width - 0.004:
        return failure(fn, GRASP_MISSED, f"the gripper closed on nothing: {real} was not between the fingers",
                       opening=round(opening, 4))
    if real in world.rig.assist_eq:
        if not (left or right) and opening < width - 0.004:
            return failure(fn, GRASP_MISSED, f"the fingers missed {real}", opening=round(opening, 4))
        _weld(world, real)
    elif not (left and right):
        touching = "only one finger touches" if (left or right) else "no finger touches"
        return failure(fn, GRASP_MISSED, f"the grasp did not close on {real}: {touching} it",
                       opening=round(opening, 4))
    world.held = real
    world.held_offset = observe.in_hand(world, real)
    z0 = float(observe.center(world, real)[2])
    lifted = 0.0
    if lift_height > 0:
        # Close to the base the arm cannot rise far pointing down: lift as high as it can, and say so.
        for lifted in (lift_height, 0.6 * lift_height, 0.3 * lift_height):
            fail = _move(world, fn, world.tcp() + np.array([0, 0, lifted]), max(0.8, lifted / 0.15), on_step)
            if fail is None or fail.kind != UNREACHABLE:
                break
        if fail:
            return fail
        rise = float(observe.center(world, real)[2]) - z0
        if rise < 0.5 * lifted:
            _unweld(world, real)
            world.held = None
            return failure(fn, DROPPED, f"{real} slipped out of the fingers while lifting", object=real,
                           rise=round(rise, 3))
    info: dict[str, Any] = {"object": real, "opening": round(observe.gripper_opening(world), 4),
                            "gripper": observe.r(world.tcp()), "lifted": round(lifted, 3)}
    if lifted < lift_height - 1e-9:
        info["note"] = f"lifted only {lifted:.3f} m: higher is out of reach here"

    if real in world.rig.assist_eq:
        info["assist"] = "weld"
        info["assist_reason"] = spec.grasp_assist_reason
    return success(fn, **info)


def _close_gently(world: "World", width: float, squeeze: float, on_step: OnStep) -> "Interrupt | None":
    """Close the fingers at a limited speed, then squeeze.

    Slamming the pads shut drives them deep into a thin object (a 1 cm utensil handle) before the soft contact
    pushes back, and they can pass through it; closing at about 5 cm/s avoids that.
    """
    start = float(world.data.ctrl[world.rig.gripper_act])
    target = max(-0.03, width / 2 - squeeze)
    touch = max(width / 2 - 0.002, target)
    steps = max(1, int(np.ceil(max(0.0, start - touch) / 0.001)))
    for k in range(1, steps + 1):
        world.set_gripper_ctrl(start + (touch - start) * k / steps)
        stop = world.follow(None, on_step, hold=0.02)
        if stop is not None:
            return stop
    world.set_gripper_ctrl(target)
    return world.follow(None, on_step, hold=0.4)


def _weld(world: "World", name: str) -> None:
    """Hold a physically ungraspable object at the hand-relative pose it has right now."""
    m, d, rig = world.model, world.data, world.rig
    eq = rig.assist_eq[name]
    hb, ob = rig.hand_body, rig.object_bodies[name]
    with world.lock:
        hq, oq = d.xquat[hb], d.xquat[ob]
        inv = np.zeros(4)
        mujoco.mju_negQuat(inv, hq)
        relq = np.zeros(4)
        mujoco.mju_mulQuat(relq, inv, oq)
        relp = np.zeros(3)
        mujoco.mju_rotVecQuat(relp, d.xpos[ob] - d.xpos[hb], inv)
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = relp
        m.eq_data[eq, 6:10] = relq
        m.eq_data[eq, 10] = 1.0
        d.eq_active[eq] = 1


def _unweld(world: "World", name: str) -> None:
    eq = world.rig.assist_eq.get(name)
    if eq is not None:
        with world.lock:
            world.data.eq_active[eq] = 0


def _support_below(world: "World", name: str) -> float:
    """Height of whatever is under the held object (table, plate, another object, floor)."""
    m, d = world.model, world.data
    pts = observe.corners(world, name)
    bottom = pts[:, 2].min()
    c = pts.mean(0)
    probes = [c] + [c + 0.6 * (p - c) for p in pts[:4]]
    best = 0.0
    geomid = np.array([-1], dtype=np.int32)
    robot_group = np.array([1, 1, 1, 1, 1, 1], dtype=np.uint8)
    for p in probes:
        start = np.array([p[0], p[1], bottom - 0.0005])
        dist = mujoco.mj_ray(m, d, start, np.array([0.0, 0.0, -1.0]), robot_group, 1,
                             world.rig.object_bodies[name], geomid)
        if dist >= 0 and m.geom_bodyid[geomid[0]] not in world.rig.robot_bodies:
            best = max(best, float(start[2] - dist))
    return best


def release_object(world: "World", on_step: OnStep, lift_before_release: bool, lift_height: float) -> CallResult:
    fn = "release_object"
    name = world.held
    if name is None:
        return failure(fn, NOTHING_HELD, "the gripper is not holding anything")
    if lift_before_release:
        if lift_height > 0:
            fail = _move(world, fn, world.tcp() + np.array([0, 0, lift_height]), max(0.6, lift_height / 0.15),
                         on_step)
            if fail:
                return fail
    else:
        with world.lock:
            bottom = float(observe.corners(world, name)[:, 2].min())
            support = _support_below(world, name)
        drop = bottom - support - 0.002
        if drop > 0.001:
            fail = _move(world, fn, world.tcp() - np.array([0, 0, drop]), max(0.6, drop / 0.15), on_step)
            if fail and fail.kind != UNREACHABLE:
                return fail
    _unweld(world, name)
    world.set_gripper_ctrl(0.04)
    world.gripper_open = True
    stop = world.follow(None, on_step, hold=0.5)
    world.held = None
    if stop is not None:
        return _interrupted(fn, stop)
    up = 0.08
    fail = _move(world, fn, world.tcp() + np.array([0, 0, up]), 0.7, on_step)
    if fail and fail.kind != UNREACHABLE:
        return fail
    stop = world.follow(None, on_step, hold=0.3)
    if stop is not None:
        return _interrupted(fn, stop)
    with world.lock:
        where = observe.resting_on(world, name)
        pos = observe.r(observe.center(world, name))
    return success(fn, object=name, resting_on=where, position=pos)


# ---- manual control --------------------------------------------------------------------------------------
def jog(world: "World", dx: float, dy: float, dz: float) -> CallResult:
    for v in (dx, dy, dz):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return failure("jog", BAD_ARGS, f"jog needs three finite numbers, got {(dx, dy, dz)!r}")
    step = float(np.linalg.norm([dx, dy, dz]))
    fail = _move(world, "jog", world.tcp() + np.array([dx, dy, dz], float), max(0.4, step / 0.15), None)
    return fail or success("jog", gripper=observe.r(world.tcp()))


def set_gripper(world: "World", open_: bool) -> CallResult:
    if open_:
        if world.held is not None:
            _unweld(world, world.held)
        world.set_gripper_ctrl(0.04)
        world.gripper_open = True
        stop = world.follow(None, None, hold=0.5)
        world.held = None
        return _interrupted("set_gripper", stop) if stop else success("set_gripper", open=True)
    world.gripper_open = False
    # Close at the same limited speed as a grasp, then squeeze about 15 N.
    stop = _close_gently(world, 0.0, 0.01, None)
    if stop:
        return _interrupted("set_gripper", stop)
    for o in world.info.objects:
        if all(observe.finger_contacts(world, o.name)):
            world.held = o.name
            world.held_offset = observe.in_hand(world, o.name)
            break
    return success("set_gripper", open=False, holding=world.held)


def home(world: "World") -> CallResult:
    def point(q: np.ndarray) -> np.ndarray:
        return world.ik.forward(q)[0]
    traj: Trajectory = plan_joints(world.arm_q(), world.home_q, 2.0, point)
    stop = world.follow(traj, None)
    if stop:
        return _interrupted("home", stop)
    return _check_held(world, "home") or success("home", gripper=observe.r(world.tcp()))


_HANDLERS = {"move_to_object": move_to_object, "move_to_position": move_to_position,
             "grasp_object": grasp_object, "release_object": release_object}
