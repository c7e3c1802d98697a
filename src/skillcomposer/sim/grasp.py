"""grasp_object: approach from above across the object's short axis, close until both fingers touch it, weld the
grip (sim/grip.py), lift.

The fingers come down beside the object, so where they land is probed first (sim/grasp_probe.py): a block under
one finger raises the closing height, moves the grasp along a long object, or turns a round one's closing line.

A closure is confirmed only when both finger bodies touch the object; a one-finger touch (the object sat off the
closing line, or the first finger pushed it) is re-centred on where the object now is and closed again. The thin
slices with a documented grasp assist (`grasp_assist: weld`) are held once the fingers close on them at all.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from skillcomposer.core.results import (
    ALREADY_HOLDING,
    DROPPED,
    GRASP_MISSED,
    UNREACHABLE,
    CallResult,
    failure,
    success,
)
from skillcomposer.sim import handover, observe
from skillcomposer.sim.carry import OnStep, interrupted, move, resolve, support_below, unknown
from skillcomposer.sim.grasp_probe import (
    MAX_OPENING,
    PAD_BELOW_TCP,
    PRE_OPEN,
    clear_fingers,
    clear_yaw,
    section,
    surface_at,
)
from skillcomposer.sim.ik import closing_direction, top_down_rotation

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body, Interrupt

APPROACH = 0.10         # pre-grasp height above the object's top
HAND_ABOVE_TCP = 0.03   # the palm starts this far above the tool point: the fingers' usable depth
CLOSE_TRIES = 3         # closures tried (re-centred in between) before a one-finger touch is a miss
NEIGHBOUR_STEP = 0.015  # a re-closure steps this far along the object away from a neighbour a finger met
LIFT_FRACTIONS = (1.0, 0.8, 0.6, 0.4, 0.2)  # of lift_height, tried in turn where the arm cannot rise that far
# Footprints the fingers may close across in any direction.
ROUND_SHAPES = ("sphere", "cylinder", "strawberry", "cup")


def grasp_object(world: Body, on_step: OnStep, name: str, lift_height: float) -> CallResult:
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
        gp, grasp_z = clear_fingers(world, real, gp, phi, width, grasp_z, spec.shape in ROUND_SHAPES)
        # A rolled ball's bounding box is wider than the ball: judge the fit by its real section where it exists.
        span = section(world, real, np.array([gp[0], gp[1], grasp_z]), np.array([math.cos(phi), math.sin(phi), 0.0]))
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


def geometry(world: Body, name: str) -> tuple[np.ndarray, float, float, float, float]:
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


def _approach(world: Body, fn: str, real: str, gp: np.ndarray, top: float, grasp_z: float, phi: float,
              width: float, on_step: OnStep) -> float | CallResult:
    """Drive to a pre-grasp pose above the object and down to the grasp height; the tool yaw, or the failure."""
    spec = world.info.object(real)
    approaches = _approaches(world, gp, top, grasp_z, phi, spec.shape in ROUND_SHAPES,
                             clear_yaw(world, real, gp, width, grasp_z))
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


def _grasp_height(world: Body, real: str, gp: np.ndarray, bottom: float, top: float) -> float:
    """Tool-point height for closing: at the grasp point, within the fingers' depth of the top, fingertips just
    above the object's bottom and above whatever it rests on (pads pressed on the table cannot close)."""
    with world.lock:
        support = support_below(world, real)
        # The bounding box of a tilted object reaches above and below the object itself: where they exist, use
        # its real surfaces on the vertical through the grasp point.
        top = surface_at(world, real, gp, -1.0) or top
        bottom = surface_at(world, real, gp, 1.0) or bottom
    return max(float(gp[2]), top - HAND_ABOVE_TCP, bottom + PAD_BELOW_TCP + 0.001, support + PAD_BELOW_TCP + 0.002)


def _grasp_yaws(world: Body, phi: float, round_: bool, clear: Callable[[float], bool]) -> list[float]:
    """Tool yaws closing along angle phi (any of eight directions for a round object): those whose fingers land
    clear of everything beside the object first, then the ones needing the smaller wrist turn."""
    current = observe.tcp_yaw(world)
    steps = range(8) if round_ else (0, 4)
    cands = [phi + math.pi / 2 + k * math.pi / 4 for k in steps]
    turns = [(c - current + math.pi) % (2 * math.pi) - math.pi for c in cands]
    return [current + t for t in sorted(turns, key=lambda t: (not clear(current + t), abs(t)))]


def _approaches(world: Body, gp: np.ndarray, top: float, grasp_z: float, phi: float, round_: bool,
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


def _close_confirmed(world: Body, fn: str, real: str, width: float, yaw: float,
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


def _reopen(world: Body, fn: str, real: str, width: float, yaw: float, on_step: OnStep) -> CallResult | None:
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


def _finger_blocker(world: Body, real: str) -> np.ndarray | None:
    """Where a finger touches something other than `real` and the table (a neighbour in the way), if anywhere."""
    m, d, rig = world.model, world.data, world.rig
    others = set(rig.object_bodies.values()) - {rig.object_bodies[real]}
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if (b1 in rig.finger_bodies and b2 in others) or (b2 in rig.finger_bodies and b1 in others):
            return c.pos.copy()
    return None


def _centre(world: Body, fn: str, real: str, yaw: float, on_step: OnStep) -> float | None | CallResult:
    """Move the tool point sideways onto the middle of the object's section between the pads; the section's
    width (None where the pads' line misses the object: keep the estimate), or a failure."""
    with world.lock:
        tcp = world.tcp()
        span = section(world, real, tcp, closing_direction(yaw))
    if span is None:
        return None
    mid, across = span
    if float(np.linalg.norm(mid[:2] - tcp[:2])) > 0.002:
        fail = move(world, fn, np.array([mid[0], mid[1], tcp[2]]), 0.4, on_step, yaw=yaw)
        if fail is not None and fail.kind != UNREACHABLE:
            return fail
    return across


def _touching(world: Body, real: str, on_step: OnStep) -> tuple[bool, bool] | Interrupt:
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


def _lift(world: Body, fn: str, real: str, lift_height: float, on_step: OnStep) -> CallResult:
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


def close_gently(world: Body, width: float, squeeze: float, on_step: OnStep) -> Interrupt | None:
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
