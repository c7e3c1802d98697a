"""The five primitives (and manual jog / gripper / home) as physical robot behaviours on a World.

Every function returns a CallResult; bad input and physical failures are reasons, not exceptions.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from skillcomposer.core.results import (
    BAD_ARGS,
    NOTHING_HELD,
    UNKNOWN_OBJECT,
    UNREACHABLE,
    CallResult,
    failure,
    success,
)
from skillcomposer.program.bind import bind
from skillcomposer.sim import handover, observe
from skillcomposer.sim.carry import (
    DEEP,
    OnStep,
    check_held,
    guard_info,
    interrupted,
    move,
    resolve,
    support_below,
    unknown,
)
from skillcomposer.sim.grasp import close_gently, grasp_object
from skillcomposer.sim.motion import Trajectory, plan_joints

if TYPE_CHECKING:
    from skillcomposer.program.model import Call
    from skillcomposer.sim.body import Body


RELEASE_CLEARANCE = 0.01  # each finger backs off this far from a released object before the hand moves away


def dispatch(world: Body, call: Call, on_step: OnStep) -> CallResult:
    fn = call.function
    args, problem = bind(fn, call.args)
    if problem:
        return failure(fn, BAD_ARGS, problem)
    if fn == "get_info":
        with world.lock:
            info = observe.get_info(world, args["name"])
        if "error" in info:
            return failure(fn, UNKNOWN_OBJECT, info["error"], result=info)
        return success(fn, result=info)
    return _HANDLERS[fn](world, on_step, **args)


# ---- primitives ------------------------------------------------------------------------------------------
def move_to_object(world: Body, on_step: OnStep, name: str, offset_x: float, offset_y: float, offset_z: float,
                   duration: float) -> CallResult:
    fn = "move_to_object"
    offset = np.array([offset_x, offset_y, offset_z])
    if name.strip().lower() == "mouth" and world.info.person is not None:
        with world.lock:
            base = world.data.site_xpos[world.rig.mouth_site] + np.asarray(world.info.person.serve_offset)
        target = base + offset
        # The best serving yaw may need a wrist angle out of range; an unreachable plan moves nothing, so the
        # other parallel-to-the-face yaw, then the current one, are tried next. Holding something, the tool
        # stops short where needed so that what it holds stays clear of the face (handover.serve_target).
        for yaw in _serving_yaws(world):
            aim = handover.serve_target(world, target, yaw)
            fail = move(world, fn, aim, duration, on_step, yaw=yaw)
            if fail is None or fail.kind != UNREACHABLE:
                break
        if fail:
            return fail
        held = handover.near_end(world)
        return success(fn, target=observe.r(aim), mouth=observe.mouth(world), gripper=observe.r(world.tcp()),
                       **({"held_near_end": held} if held else {}))
    real = resolve(world, name)
    if real is None:
        return unknown(world, fn, name)
    if real == world.held:
        return failure(fn, BAD_ARGS, f"{real} is in the gripper; move_to_object needs another target")
    with world.lock:
        centre = observe.center(world, real)
    target = centre + offset
    # While holding, aiming at (or a little into) another object means "put it there": the move stops where the
    # held object rests on top, and only an aim more than DEEP below the object's centre is refused.
    fail = move(world, fn, target, duration, on_step, rest_floor=float(centre[2]) - DEEP)
    return fail or success(fn, target=observe.r(target), gripper=observe.r(world.tcp()), **guard_info(world))


def _serving_yaws(world: Body) -> list[float]:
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


def move_to_position(world: Body, on_step: OnStep, x: float, y: float, z: float, duration: float,
                     relative: bool) -> CallResult:
    fn = "move_to_position"
    p = np.array([x, y, z])
    target = world.tcp() + p if relative else p
    fail = move(world, fn, target, duration, on_step)
    return fail or success(fn, target=observe.r(target), gripper=observe.r(world.tcp()), **guard_info(world))


def release_object(world: Body, on_step: OnStep, lift_before_release: bool, lift_height: float) -> CallResult:
    fn = "release_object"
    name = world.held
    if name is None:
        return failure(fn, NOTHING_HELD, "the gripper is not holding anything")
    taken = handover.hand_over(world, on_step, move)  # in front of the person: they take it
    if taken is not None:
        return taken
    if lift_before_release:
        if lift_height > 0:
            fail = move(world, fn, world.tcp() + np.array([0, 0, lift_height]), max(0.6, lift_height / 0.15),
                         on_step)
            if fail:
                return fail
    else:
        with world.lock:
            bottom = float(observe.corners(world, name)[:, 2].min())
            support = support_below(world, name)
        drop = bottom - support - 0.002
        if drop > 0.001:
            # A set-down stops wherever the object comes to rest (the guard), however far that is above the
            # support measured under its centre: another object may stand under part of it.
            fail = move(world, fn, world.tcp() - np.array([0, 0, drop]), max(0.6, drop / 0.15), on_step,
                        rest_floor=-math.inf)
            if fail and fail.kind == UNREACHABLE:
                # Opening here would drop it from `drop` up, which the call did not ask for: keep it, and say so.
                return failure(fn, UNREACHABLE, f"cannot set {name} down here: lowering it {drop * 100:.1f} cm "
                               f"onto what is below is out of reach ({fail.reason}); {name} is still held. Move "
                               f"it over a reachable spot first, or release it with lift_before_release=true "
                               f"to drop it", object=name, drop=round(drop, 3), still_held=True)
            if fail:
                return fail
    # Open only enough to clear it: opened wide at once, a finger swept a berry lying beside it 5 cm across
    # the plate (replay prompt 31). Fully open once the hand has backed off.
    with world.lock:
        wide = observe.gripper_opening(world) / 2 + RELEASE_CLEARANCE
    stop = world.release(on_step, hold=0.5, opening_per_finger=wide)
    if stop is not None:
        return interrupted(fn, stop)
    fail = handover.retreat(world, fn, on_step, move, otherwise_up=0.08)  # away from the person if near
    world.open_fingers()
    if fail:
        return fail
    stop = world.follow(None, on_step, hold=0.3)
    if stop is not None:
        return interrupted(fn, stop)
    with world.lock:
        where = observe.resting_on(world, name)
        pos = observe.r(observe.center(world, name))
    return success(fn, object=name, resting_on=where, position=pos)


# ---- manual control --------------------------------------------------------------------------------------
def jog(world: Body, dx: float, dy: float, dz: float) -> CallResult:
    for v in (dx, dy, dz):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return failure("jog", BAD_ARGS, f"jog needs three finite numbers, got {(dx, dy, dz)!r}")
    step = float(np.linalg.norm([dx, dy, dz]))
    fail = move(world, "jog", world.tcp() + np.array([dx, dy, dz], float), max(0.4, step / 0.15), None)
    return fail or success("jog", gripper=observe.r(world.tcp()))


def set_gripper(world: Body, open_: bool) -> CallResult:
    if open_:
        stop = world.release(None, hold=0.5)
        return interrupted("set_gripper", stop) if stop else success("set_gripper", open=True)
    # Close at the same limited speed as a grasp, then squeeze about 15 N.
    stop = close_gently(world, 0.0, 0.01, None)
    if stop:
        return interrupted("set_gripper", stop)
    for o in world.info.objects:
        if o.graspable and all(observe.finger_contacts(world, o.name)):
            world.grip(o.name)
            break
    return success("set_gripper", open=False, holding=world.held)


def home(world: Body) -> CallResult:
    def point(q: np.ndarray) -> np.ndarray:
        return world.ik.forward(q)[0]
    traj: Trajectory = plan_joints(world.arm_q(), world.home_q, 2.0, point, world.ik.max_speed)
    stop = world.follow(traj, None)
    if stop:
        return interrupted("home", stop)
    return check_held(world, "home") or success("home", gripper=observe.r(world.tcp()))


_HANDLERS = {"move_to_object": move_to_object, "move_to_position": move_to_position,
             "grasp_object": grasp_object, "release_object": release_object}
