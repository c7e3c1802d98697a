"""grasp_object: approach from above across the object's short axis, close until both fingers touch it, weld the
grip (sim/grip.py), lift.

The fingers come down beside the object, so what lies there matters as much as what it rests on: a block under
one finger (an object resting against or across others) stops the hand above the object. The closing height is
raised over it where the pads still meet the object, a long object is taken at another point along it, and a
round one is closed from a direction whose fingers land clear.

A closure is confirmed only when both finger bodies touch the object; a one-finger touch (the object sat off the
closing line, or the first finger pushed it) is re-centred on where the object now is and closed again. The thin
slices with a documented grasp assist (`grasp_assist: weld`) are held once the fingers close on them at all.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING, Any, Callable, Iterator

import mujoco
import numpy as np

from skillcomposer.sim import handover, observe
from skillcomposer.sim.carry import OnStep, interrupted, move, ray_down, resolve, support_below, unknown
from skillcomposer.sim.ik import closing_direction, top_down_rotation
from skillcomposer.sim.results import (ALREADY_HOLDING, DROPPED, GRASP_MISSED, UNREACHABLE, CallResult, failure,
                                       success)

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body, Interrupt

MAX_OPENING = 0.08
APPROACH = 0.10         # pre-grasp height above the object's top
PAD_BELOW_TCP = 0.0095  # fingertips reach this far below the tool point
HAND_ABOVE_TCP = 0.03   # the palm starts this far above the tool point: the fingers' usable depth
PRE_OPEN = 0.008        # each finger opens this much wider than the object's half width
FINGER_REACH = (0.002, 0.01, 0.018)  # outward from a pad's face: where a finger's foot covers the ground
FINGER_SPAN = 0.009     # half the finger's width along the object
PAD_BITE = 0.003         # a raised grasp needs the object's section this far below the tool point, within the pads
SHIFTS = (0.01, 0.02, 0.03, 0.04, 0.05)  # grasp-point shifts along a long object where a finger lands on something
CLOSE_TRIES = 3         # closures tried (re-centred in between) before a one-finger touch is a miss
NEIGHBOUR_STEP = 0.015  # a re-closure steps this far along the object away from a neighbour a finger met
LIFT_FRACTIONS = (1.0, 0.8, 0.6, 0.4, 0.2)  # of lift_height, tried in turn where the arm cannot rise that far
# Footprints the fingers may close across in any direction.
ROUND_SHAPES = ("sphere", "cylinder", "strawberry", "cup")


def grasp_object(world: "Body", on_step: OnStep, name: str, lift_height: float) -> CallResult:
    fn = "grasp_object"
    real = resolve(world, name)
    if real is None:
        return unknown(world, fn, name)
    if world.held is not None:
        return failure(fn, ALREADY_HOLDING, f"the gripper already holds {world.held}; release it first",
                       holding=world.held)
    spec = world.info.object(real)
    if not spec.graspable:
        return failure(fn, GRASP_MISSED, f"{real} cannot be picked up (it is not graspable: {spec.shape})")
    with world.lock:
        gp, phi, width, bottom, top = geometry(world, real)
        grasp_z = _grasp_height(world, real, gp, bottom, top)
        gp, grasp_z = _clear_fingers(world, real, gp, phi, width, grasp_z, spec.shape in ROUND_SHAPES)
        # A rolled ball's bounding box is wider than the ball: judge the fit by its real section where it exists.
        span = _span(world, real, np.array([gp[0], gp[1], grasp_z]), np.array([math.cos(phi), math.sin(phi), 0.0]))
    if span is not None:
        width = min(width, span[1])
    if width > MAX_OPENING - 0.006:
        return failure(fn, GRASP_MISSED, f"{real} is {width * 100:.1f} cm across, too wide for the 8 cm "
                                         "finger opening", width=round(width, 3))
    yaw = _approach(world, fn, real, gp, top, grasp_z, phi, width, on_step)
    if isinstance(yaw, CallResult):
        return yaw
    fail = _close_confirmed(world, fn, real, width, yaw, on_step)
    if fail:
        return fail
    return _lift(world, fn, real, lift_height, on_step)


def geometry(world: "Body", name: str) -> tuple[np.ndarray, float, float, float, float]:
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


def _approach(world: "Body", fn: str, real: str, gp: np.ndarray, top: float, grasp_z: float, phi: float,
              width: float, on_step: OnStep) -> float | CallResult:
    """Drive to a pre-grasp pose above the object and down to the grasp height; the tool yaw, or the failure."""
    spec = world.info.object(real)
    approaches = _approaches(world, gp, top, grasp_z, phi, spec.shape in ROUND_SHAPES,
                             _clear_yaw(world, real, gp, width, grasp_z))
    reach = float(np.linalg.norm(gp - np.asarray(world.info.robot_base)))
    unreachable = failure(fn, UNREACHABLE, f"{real} at {observe.r(gp, 3)} is out of reach for a grasp from above "
                                           f"({reach:.2f} m from the robot base)", distance_from_base=round(reach, 3))
    first = next(approaches, None)
    if first is None:
        return unreachable
    # Open just wide enough: a full 8 cm opening would land the fingers on neighbouring objects.
    world.open_fingers(min(0.04, width / 2 + PRE_OPEN))
    p0 = world.tcp()
    first_pre = top + first[1]
    if p0[2] < first_pre - 0.01:
        fail = move(world, fn, np.array([p0[0], p0[1], first_pre]), 0.8, on_step)
        if fail and fail.kind != UNREACHABLE:
            return fail
    for yaw, height in itertools.chain([first], approaches):
        # A straight path to the pre-grasp pose may still run the wrist into a limit: then nothing moved and
        # the next approach is tried.
        fail = move(world, fn, np.array([gp[0], gp[1], top + height]), 1.5, on_step, yaw=yaw)
        if fail is None:
            break
        if fail.kind != UNREACHABLE:
            return fail
    else:
        return unreachable
    fail = move(world, fn, np.array([gp[0], gp[1], grasp_z]), 1.0, on_step, yaw=yaw)
    return fail or yaw


def _grasp_height(world: "Body", real: str, gp: np.ndarray, bottom: float, top: float) -> float:
    """Tool-point height for closing: at the grasp point, within the fingers' depth of the top, fingertips just
    above the object's bottom and above whatever it rests on (pads pressed on the table cannot close)."""
    with world.lock:
        support = support_below(world, real)
        # The bounding box of a tilted object reaches above and below the object itself: where they exist, use
        # its real surfaces on the vertical through the grasp point.
        top = _surface_at(world, real, gp, -1.0) or top
        bottom = _surface_at(world, real, gp, 1.0) or bottom
    return max(float(gp[2]), top - HAND_ABOVE_TCP, bottom + PAD_BELOW_TCP + 0.001, support + PAD_BELOW_TCP + 0.002)


def _finger_floor(world: "Body", real: str, p: np.ndarray, phi: float, width: float) -> float:
    """Highest surface other than the object under the two fingers as they come down open beside it at p."""
    across = np.array([math.cos(phi), math.sin(phi), 0.0])
    along = np.array([-across[1], across[0], 0.0])
    half = min(MAX_OPENING / 2, width / 2 + PRE_OPEN)
    floor = 0.0
    for side, out, a in itertools.product((-1.0, 1.0), FINGER_REACH, (-FINGER_SPAN, 0.0, FINGER_SPAN)):
        q = p + side * (half + out) * across + a * along
        hit, _ = ray_down(world, np.array([q[0], q[1], p[2] + 0.3]), real)
        floor = max(floor, hit or 0.0)
    return floor


def _clear_fingers(world: "Body", real: str, gp: np.ndarray, phi: float, width: float, grasp_z: float,
                   round_: bool) -> tuple[np.ndarray, float]:
    """Grasp point and height with both fingertips above whatever lies beside the object: an object resting
    across two others has a support under a finger, not only under itself, and a finger landing on it stops the
    hand before the pads reach the object. The fingers are raised where the pads still overlap the object there;
    else the grasp point moves along a long object to where they land clear; else it stays as it was."""
    across = np.array([math.cos(phi), math.sin(phi), 0.0])
    along = np.array([-across[1], across[0], 0.0])

    def need(p: np.ndarray) -> float:
        return _finger_floor(world, real, p, phi, width) + PAD_BELOW_TCP + 0.002

    def holds(p: np.ndarray, z: float) -> bool:
        q = np.array([p[0], p[1], z - PAD_BITE])
        sides = (_ray_hit(world, real, q + 0.1 * across, -across), _ray_hit(world, real, q - 0.1 * across, across))
        return None not in sides

    if round_:  # any closing direction will do: _grasp_yaws prefers the clear ones
        return gp, grasp_z
    z = need(gp)
    if z <= grasp_z:
        return gp, grasp_z
    if holds(gp, z):
        return gp, z
    for shift, sign in itertools.product(SHIFTS, (1.0, -1.0)):
        p = gp + sign * shift * along
        if holds(p, grasp_z):
            z = need(p)
            if z <= grasp_z or holds(p, z):
                return p, max(z, grasp_z)
    return gp, grasp_z


def _clear_yaw(world: "Body", real: str, gp: np.ndarray, width: float, grasp_z: float) -> Callable[[float], bool]:
    """Whether, closing at tool yaw y, both fingertips at grasp_z stay above everything beside the object."""
    seen: dict[float, bool] = {}

    def clear(yaw: float) -> bool:
        if yaw not in seen:
            d = closing_direction(yaw)
            floor = _finger_floor(world, real, gp, math.atan2(d[1], d[0]), width)
            seen[yaw] = floor + PAD_BELOW_TCP + 0.002 <= grasp_z + 1e-4
        return seen[yaw]
    return clear


def _surface_at(world: "Body", real: str, p: np.ndarray, up: float) -> float | None:
    """z where a vertical ray through p first meets the object, coming from above (up=-1) or below (up=+1)."""
    start = np.array([p[0], p[1], p[2] - up * 0.5])
    hit = _ray_hit(world, real, start, np.array([0.0, 0.0, up]))
    return None if hit is None else float(start[2] + up * hit)


def _grasp_yaws(world: "Body", phi: float, round_: bool, clear: Callable[[float], bool]) -> list[float]:
    """Tool yaws closing along angle phi (any of eight directions for a round object): those whose fingers land
    clear of everything beside the object first, then the ones needing the smaller wrist turn."""
    current = observe.tcp_yaw(world)
    steps = range(8) if round_ else (0, 4)
    cands = [phi + math.pi / 2 + k * math.pi / 4 for k in steps]
    turns = [(c - current + math.pi) % (2 * math.pi) - math.pi for c in cands]
    return [current + t for t in sorted(turns, key=lambda t: (not clear(current + t), abs(t)))]


def _approaches(world: "Body", gp: np.ndarray, top: float, grasp_z: float, phi: float, round_: bool,
                clear: Callable[[float], bool]) -> Iterator[tuple[float, float]]:
    """(yaw, approach height) pairs whose grasp and pre-grasp poses both have IK solutions, best first.

    Lazy: the caller stops at the first approach it can actually drive to."""
    q0 = world.data.ctrl[world.rig.arm_act].copy()
    grasp_ok: dict[float, np.ndarray | None] = {}
    ik = world.ik
    # First pass: only poses with every joint clear of its limits (a wrist pinned at its limit cannot keep the
    # fingers level on the way down); second pass: anything with a solution.
    for margin in (0.05, 0.0):
        for height in (APPROACH, 0.06, 0.035):
            for yaw in _grasp_yaws(world, phi, round_, clear):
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


def _close_confirmed(world: "Body", fn: str, real: str, width: float, yaw: float,
                     on_step: OnStep) -> CallResult | None:
    """Centre the fingers on the object's real section, close until both touch it, then weld the grip."""
    spec = world.info.object(real)
    assisted = spec.grasp_assist == "weld"
    for attempt in range(CLOSE_TRIES):
        if attempt:  # the first finger pushed it or met a neighbour: open again, and centre on where it is now
            fail = _reopen(world, fn, real, width, yaw, on_step)
            if fail:
                return fail
        across = _centre(world, fn, real, yaw, on_step)
        if isinstance(across, CallResult):
            return across
        across = across or width
        stop = close_gently(world, across, spec.grip_squeeze, on_step)
        if stop is not None:
            return interrupted(fn, stop)
        touch = _touching(world, real, on_step)
        if not isinstance(touch, tuple):
            return interrupted(fn, touch)
        left, right = touch
        opening = observe.gripper_opening(world)
        if not (left or right) and opening < across - 0.004:
            return failure(fn, GRASP_MISSED, f"the gripper closed on nothing: {real} was not between the fingers",
                           opening=round(opening, 4))
        if (left and right) or assisted:
            break
        if attempt == CLOSE_TRIES - 1:
            return failure(fn, GRASP_MISSED, f"the grasp did not close on {real}: only one finger touches it "
                                             f"after {CLOSE_TRIES} centred closures", opening=round(opening, 4))
    handover.let_go(world, real)  # taking back what the person holds: they let go of it
    world.grip(real)
    return None


def _reopen(world: "Body", fn: str, real: str, width: float, yaw: float, on_step: OnStep) -> CallResult | None:
    """Open the fingers; if one of them met a neighbour, step along the object's long axis away from it."""
    blocker = _finger_blocker(world, real)
    world.open_fingers(min(0.04, width / 2 + PRE_OPEN))
    stop = world.follow(None, on_step, hold=0.3)
    if stop is not None:
        return interrupted(fn, stop)
    if blocker is None:
        return None
    tcp = world.tcp()
    along = np.cross(closing_direction(yaw), [0.0, 0.0, 1.0])
    step = -math.copysign(NEIGHBOUR_STEP, float((blocker - tcp) @ along)) * along
    for p in (tcp + [0, 0, 0.03], tcp + step + [0, 0, 0.03], tcp + step):
        fail = move(world, fn, p, 0.4, on_step, yaw=yaw)
        if fail is not None:
            return None if fail.kind == UNREACHABLE else fail
    return None


def _finger_blocker(world: "Body", real: str) -> np.ndarray | None:
    """Where a finger touches something other than `real` and the table (a neighbour in the way), if anywhere."""
    m, d, rig = world.model, world.data, world.rig
    others = set(rig.object_bodies.values()) - {rig.object_bodies[real]}
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if (b1 in rig.finger_bodies and b2 in others) or (b2 in rig.finger_bodies and b1 in others):
            return c.pos.copy()
    return None


def _centre(world: "Body", fn: str, real: str, yaw: float, on_step: OnStep) -> float | None | CallResult:
    """Move the tool point sideways onto the middle of the object's section between the pads; the section's
    width (None where the pads' line misses the object: keep the estimate), or a failure."""
    with world.lock:
        tcp = world.tcp()
        span = _span(world, real, tcp, closing_direction(yaw))
    if span is None:
        return None
    mid, across = span
    if float(np.linalg.norm(mid[:2] - tcp[:2])) > 0.002:
        fail = move(world, fn, np.array([mid[0], mid[1], tcp[2]]), 0.4, on_step, yaw=yaw)
        if fail is not None and fail.kind != UNREACHABLE:
            return fail
    return across


def _span(world: "Body", real: str, tcp: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Middle point and width of the object along the closing line d, at the pads' heights (widest wins)."""
    best = None
    for dz in (-0.008, -0.004, 0.0, 0.004):
        p = tcp + np.array([0.0, 0.0, dz])
        a = _ray_hit(world, real, p + 0.1 * d, -d)
        b = _ray_hit(world, real, p - 0.1 * d, d)
        if a is None or b is None:
            continue
        s1, s2 = p + (0.1 - a) * d, p - (0.1 - b) * d
        across = float(np.linalg.norm(s1 - s2))
        if best is None or across > best[1]:
            best = ((s1 + s2) / 2, across)
    return best


def _ray_hit(world: "Body", real: str, start: np.ndarray, vec: np.ndarray) -> float | None:
    m, d = world.model, world.data
    hits = [mujoco.mju_rayGeom(d.geom_xpos[g], d.geom_xmat[g], m.geom_size[g], start, vec, int(m.geom_type[g]))
            for g in world.rig.object_geoms[real]]
    hits = [h for h in hits if h >= 0]
    return min(hits) if hits else None


def _touching(world: "Body", real: str, on_step: OnStep) -> tuple[bool, bool] | "Interrupt":
    # Pad contacts flicker on a firm grasp; look over a few control chunks.
    left = right = False
    for _ in range(4):
        lt, rt = observe.finger_contacts(world, real)
        left, right = left or lt, right or rt
        if left and right:
            break
        stop = world.follow(None, on_step, hold=0.02)
        if stop is not None:
            return stop
    return left, right


def _lift(world: "Body", fn: str, real: str, lift_height: float, on_step: OnStep) -> CallResult:
    z0 = float(observe.center(world, real)[2])
    lifted = 0.0
    if lift_height > 0:
        # Close to the base the arm cannot rise far pointing down: lift as high as it can, and say so.
        for frac in LIFT_FRACTIONS:
            lifted = frac * lift_height
            fail = move(world, fn, world.tcp() + np.array([0, 0, lifted]), max(0.8, lifted / 0.15), on_step)
            if fail is None or fail.kind != UNREACHABLE:
                break
        if fail:
            return fail
        rise = float(observe.center(world, real)[2]) - z0
        if rise < 0.5 * lifted:
            world.let_go()
            return failure(fn, DROPPED, f"{real} slipped out of the fingers while lifting", object=real,
                           rise=round(rise, 3))
    spec = world.info.object(real)
    info: dict[str, Any] = {"object": real, "opening": round(observe.gripper_opening(world), 4),
                            "gripper": observe.r(world.tcp()), "lifted": round(lifted, 3)}
    if lifted < lift_height - 1e-9:
        info["note"] = f"lifted only {lifted:.3f} m: higher is out of reach here"
    if spec.grasp_assist == "weld":
        info["assist"] = "weld"
        info["assist_reason"] = spec.grasp_assist_reason
    return success(fn, **info)


def close_gently(world: "Body", width: float, squeeze: float, on_step: OnStep) -> "Interrupt | None":
    """Close the fingers at a limited speed, then squeeze.

    Slamming the pads shut drives them deep into a thin object (a 1 cm utensil handle) before the soft contact
    pushes back, and they can pass through it; closing at about 5 cm/s avoids that.
    """
    start = float(world.data.ctrl[world.rig.gripper_act])
    target = max(-0.03, width / 2 - squeeze)
    touch = max(width / 2 - 0.002, target)
    steps = max(1, int(np.ceil(max(0.0, start - touch) / 0.001)))
    for k in range(1, steps + 1):
        world.close_fingers(start + (touch - start) * k / steps)
        stop = world.follow(None, on_step, hold=0.02)
        if stop is not None:
            return stop
    world.close_fingers(target)
    return world.follow(None, on_step, hold=0.4)
