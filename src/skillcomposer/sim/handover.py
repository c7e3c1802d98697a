"""Hand-overs to the person (Feeding) and the retreat after any release near them.

A release whose held object is inside the hand-over zone (a sphere in front of the face, clear of the table
top; feeding.yaml `person.handover`) is a hand-over: one of the person's hands (a mocap body) moves to the
object and holds it with a weld whose relative pose is fixed in the model, the robot opens its fingers and
backs away. The object leaves the table physics (it hangs on the hand, neither dropped nor pushed into the
person), and `state()` says so: `objects[name]["held_by_person"]` and `person["holding"]`. Everything the
hand-over changes is MuJoCo state (mocap pose, equality activation), so snapshot, restore and fork keep it.

After any release with the tool near the head the hand retreats horizontally away from the head and a little
up, rather than straight up beside the face.

Serving a held object at the mouth (`serve_target`), the tool stops short of the serve point where the object
reaches toward the person from the grasp (a long item grasped off its centre), so that its box's near end stays
`person.serve_gap` in front of the mouth; `near_end` says where it ended.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from skillcomposer.core.results import BAD_ARGS, UNREACHABLE, CallResult, failure, success
from skillcomposer.sim import observe
from skillcomposer.sim.scenes.person import person_hand_weld
from skillcomposer.sim.scenes.specs import HandoverSpec

if TYPE_CHECKING:
    from skillcomposer.sim.body import Body

Move = Callable[..., "CallResult | None"]  # sim.carry.move(world, fn, target, duration, on_step)
OnStep = Callable[[], None] | None


def spec(world: Body) -> HandoverSpec | None:
    person = world.info.person
    return person.handover if person is not None else None


def _weld(world: Body, hand: str, name: str) -> int | None:
    if not world.info.object(name).graspable:
        return None
    return int(world.model.equality(person_hand_weld(hand, name)).id)


def holder(world: Body, name: str) -> str | None:
    """The person's hand holding `name`, if any."""
    return observe.person_hands(world).get(name)


def holding(world: Body) -> list[str]:
    """Objects the person holds, in scene order."""
    return observe.person_holding(world)


def zone_center(world: Body) -> np.ndarray:
    h = spec(world)
    assert h is not None
    return world.data.site_xpos[world.rig.mouth_site] + np.asarray(h.zone_offset)


def in_zone(world: Body, name: str) -> bool:
    h = spec(world)
    if h is None:
        return False
    c = observe.center(world, name)
    over_table = (world.info.table_x[0] <= c[0] <= world.info.table_x[1]
                  and world.info.table_y[0] <= c[1] <= world.info.table_y[1])
    if not over_table and np.linalg.norm(c[:2] - np.asarray(world.info.person.position)) <= h.person_reach:
        # Off the table within the person's arm's reach: lowering it would set it on their lap or chair.
        return True
    if np.linalg.norm(c - zone_center(world)) > h.zone_radius:
        return False
    bottom = float(observe.corners(world, name)[:, 2].min())
    return not over_table or bottom > world.info.table_height + h.min_above_table


def retreat_target(world: Body) -> np.ndarray | None:
    """Where the tool backs off to after a release near the head, or None when it is not near."""
    h = spec(world)
    if h is None:
        return None
    tcp = world.tcp()
    head = world.data.geom_xpos[world.rig.head_geom]
    gap = float(np.linalg.norm(tcp - head)) - world.info.person.head_radius
    if gap > h.near_person:
        return None
    away = tcp[:2] - head[:2]
    if np.linalg.norm(away) < 1e-3:  # right above the head: back off toward the robot
        away = np.asarray(world.info.robot_base[:2]) - head[:2]
    away = away / np.linalg.norm(away)
    return tcp + np.array([*(h.retreat * away), h.retreat_up])


def retreat(world: Body, fn: str, on_step: OnStep, move: Move, otherwise_up: float) -> CallResult | None:
    """Back off after a release: away from the head when near it, else straight up `otherwise_up`.
    An unreachable retreat is not a failure (the hand stays where it let go)."""
    target = retreat_target(world)
    duration = 1.2
    if target is None:
        target, duration = world.tcp() + np.array([0.0, 0.0, otherwise_up]), 0.7
    fail = move(world, fn, target, duration, on_step)
    return fail if fail is not None and fail.kind != UNREACHABLE else None


def hand_over(world: Body, on_step: OnStep, move: Move) -> CallResult | None:
    """If the held object is in the hand-over zone, give it to the person; None when it is not.

    `move` is the primitives' straight-line move. The person's hand takes the object, then the robot's fingers
    let go of it and open."""
    fn = "release_object"
    h, name = spec(world), world.held
    if h is None or name is None or not in_zone(world, name):
        return None
    taken = holding(world)
    busy = set(observe.person_hands(world).values())
    free = [hand for hand in h.hands if hand not in busy]
    if not free:
        return failure(fn, BAD_ARGS, f"the person's hands are full (holding {', '.join(taken)}), so they cannot "
                                     f"take {name}; the robot keeps it: put it on the table instead",
                       person_holding=taken)
    hand = free[0]
    m, d = world.model, world.data
    with world.lock:
        b = world.rig.object_bodies[name]
        mocap = int(m.body_mocapid[m.body(hand).id])
        d.mocap_pos[mocap] = d.xpos[b]
        d.mocap_quat[mocap] = d.xquat[b]
        d.eq_active[_weld(world, hand, name)] = 1
    world.open_fingers()
    stop = world.follow(None, on_step, hold=0.5)
    if stop is not None:
        return failure(fn, stop.kind, stop.reason, **stop.info)
    fail = retreat(world, fn, on_step, move, otherwise_up=0.08)
    if fail is not None:
        return fail
    # The person draws it in, out of the serving zone, so the next serve has room.
    stop = _draw_in(world, hand, on_step)
    if stop is not None:
        return failure(fn, stop.kind, stop.reason, **stop.info)
    with world.lock:
        pos = observe.r(observe.center(world, name))
    return success(fn, object=name, handed_to_person=True, person_hand=hand, position=pos,
                   gripper=observe.r(world.tcp()))


def held_pose(world: Body, hand: str) -> np.ndarray:
    """Where a hand keeps what it took: in front of the person, above the table's far edge (feeding.yaml)."""
    h = spec(world)
    assert h is not None
    px, py = world.info.person.position
    dx, dy, dz = h.holds[h.hands.index(hand)]
    return np.array([px + dx, py + dy, world.info.table_height + dz])


def _draw_in(world: Body, hand: str, on_step: OnStep, duration: float = 0.8):
    m, d = world.model, world.data
    mocap = int(m.body_mocapid[m.body(hand).id])
    start = d.mocap_pos[mocap].copy()
    goal = held_pose(world, hand)
    steps = max(1, int(duration / 0.02))
    for k in range(1, steps + 1):
        s = k / steps
        s = s * s * (3 - 2 * s)  # smooth start and stop: the weld drags the object along without a jerk
        with world.lock:
            d.mocap_pos[mocap] = start + s * (goal - start)
        stop = world.follow(None, on_step, hold=0.02)
        if stop is not None:
            return stop
    return world.follow(None, on_step, hold=0.3)


def let_go(world: Body, name: str) -> None:
    """The person lets go of `name` (the robot has taken it back); their hand returns to rest."""
    hand = holder(world, name)
    h = spec(world)
    if hand is None or h is None:
        return
    m, d = world.model, world.data
    with world.lock:
        d.eq_active[_weld(world, hand, name)] = 0
        mocap = int(m.body_mocapid[m.body(hand).id])
        d.mocap_pos[mocap] = h.hand_rest[h.hands.index(hand)]
        d.mocap_quat[mocap] = (1.0, 0.0, 0.0, 0.0)


# ---- serving a held object at the mouth ------------------------------------------------------------------
def toward_person(world: Body) -> np.ndarray:
    """Horizontal unit vector from the serve point to the mouth: the way a served thing points at the person."""
    off = -np.asarray(world.info.person.serve_offset, float)
    off[2] = 0.0
    return off / max(float(np.linalg.norm(off)), 1e-9)


def _face_front(world: Body, d: np.ndarray) -> float:
    """The head's frontmost extent along `d` (its sphere reaches 7 mm past the mouth point, above the mouth)."""
    head = world.data.geom_xpos[world.rig.head_geom]
    return float(head @ d) - world.info.person.head_radius


def held_reach(world: Body, yaw: float) -> float:
    """How far past the tool point the held object's box reaches toward the person once the hand has turned to
    `yaw` (the tool stays pointing down, so its corners turn with the hand about the vertical); 0 when nothing
    is held or it reaches no farther than the tool point."""
    if world.held is None:
        return 0.0
    with world.lock:
        rel = observe.corners(world, world.held) - world.tcp()
        turn = yaw - observe.tcp_yaw(world)
    c, s = np.cos(turn), np.sin(turn)
    turned = np.stack([c * rel[:, 0] - s * rel[:, 1], s * rel[:, 0] + c * rel[:, 1]], axis=1)
    return max(0.0, float((turned @ toward_person(world)[:2]).max()))


def serve_target(world: Body, target: np.ndarray, yaw: float) -> np.ndarray:
    """`target` moved back from the person just enough that the held object's near end stops `serve_gap` in
    front of the mouth, whatever the grasp; unchanged when it already stops that far off (or nothing is held)."""
    if world.held is None:
        return target
    d = toward_person(world)
    with world.lock:
        clear = float(world.data.site_xpos[world.rig.mouth_site] @ d) - float(target @ d) - held_reach(world, yaw)
    short = world.info.person.serve_gap - clear
    return target - d * short if short > 0 else target


def near_end(world: Body) -> dict[str, object] | None:
    """Where the held object's nearest point to the person is now: its distance in front of the mouth point
    and of the face (along the serving direction), and the gap the serve keeps. None when nothing is held."""
    name = world.held
    if name is None:
        return None
    d = toward_person(world)
    with world.lock:
        nearest = float((observe.corners(world, name) @ d).max())
        mouth = float(world.data.site_xpos[world.rig.mouth_site] @ d)
        face = _face_front(world, d)
    return {"object": name, "from_mouth": round(mouth - nearest, 4), "from_face": round(face - nearest, 4),
            "serve_gap": world.info.person.serve_gap}
