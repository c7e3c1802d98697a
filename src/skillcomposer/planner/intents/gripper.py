"""Intents that move the gripper itself (to an object, a place, or by a distance) and wipe the person's mouth."""

from __future__ import annotations

import math
from typing import Any

from ..context import ABOVE, PlanContext
from ..frames import Clause, Dest
from ..guards import CannotPlan


def gripper_motion(pc: PlanContext, c: Clause) -> None:
    dest = c.dests[-1] if c.dests else None
    sc = pc.scene
    if dest is not None and (dest.landmarks or dest.place):
        if dest.place == "user":
            if sc.mouth is None:
                raise CannotPlan("There is no person in this scene to move to.")
            pc.emit("move_to_object", name="mouth", offset_z=ABOVE if c.distance is None else c.distance)
            sc.move_gripper((sc.mouth[0], sc.mouth[1], sc.mouth[2] + ABOVE))
            pc.step("move the gripper to the user's mouth")
            return
        if dest.place == "table_center":
            cx, cy = sc.center
            z = sc.table_height + (c.distance if c.distance is not None else 0.2)
            pc.emit("move_to_position", x=cx, y=cy, z=z)
            sc.move_gripper((cx, cy, z))
            pc.step("move the gripper over the centre of the table")
            return
        if not dest.landmarks:
            raise CannotPlan(f"I can't move the gripper to '{dest.text}'.")
        return _to_landmark(pc, c, dest)
    if c.objects and not c.gripper and not c.dirs:
        L = pc.objs(c)[0]
        pc.emit("move_to_object", name=L.name)
        sc.move_gripper((L.position[0], L.position[1], L.position[2] + ABOVE))
        pc.step(f"move the gripper above {L.name}")
        return
    _by(pc, c)


def _to_landmark(pc: PlanContext, c: Clause, dest: Dest) -> None:
    """"above the crackers", "left of the can", "20 cm above the orange": the gripper beside or over an object."""
    L = pc.landmark(dest.landmarks[0])
    pc.ctx.last = [L.name]
    rel = dest.rel or "to"
    dz = c.distance if (c.distance is not None and rel in ("above", "to", "on")) else ABOVE
    if rel == "above" and c.distance is None:
        dz = max(ABOVE, L.height / 2 + 0.05)
    hx, hy = L.half_extents
    off = {"left_of": (-(hx + 0.05), 0.0), "right_of": (hx + 0.05, 0.0),
           "in_front_of": (0.0, -(hy + 0.05)), "behind": (0.0, hy + 0.05)}.get(rel, (0.0, 0.0))
    args: dict[str, Any] = {"name": L.name}
    if off[0]:
        args["offset_x"] = off[0]
    if off[1]:
        args["offset_y"] = off[1]
    if abs(dz - ABOVE) > 1e-9:
        args["offset_z"] = dz
    pc.emit("move_to_object", **args)
    pc.scene.move_gripper((L.position[0] + off[0], L.position[1] + off[1], L.position[2] + dz))
    where = f"{dz * 100:g} cm above {L.name}" if not off[0] and not off[1] else \
        f"{rel.replace('_', ' ')} {L.name}"
    pc.step(f"move the gripper {where}")


def _by(pc: PlanContext, c: Clause) -> None:
    """"move the gripper 10 cm up": by a distance in the named directions, never into the table."""
    sc = pc.scene
    if not c.dirs:
        raise CannotPlan(f"'{c.text}': where should the gripper go?")
    d = c.distance
    if d is None:
        d = pc.p["default_step"]
        pc.notes.append(f"No distance was given, so I moved the gripper by {d * 100:.0f} cm.")
    v = [0.0, 0.0, 0.0]
    for name in c.dirs:
        dv = pc.lex.direction_vector(name)
        v = [v[k] + dv[k] * d for k in range(3)]
    gx, gy, gz = sc.gripper
    held = pc.held()
    floor = sc.table_height + pc.p["gripper_floor"] + (held.height / 2 if held else 0.0)
    if gz + v[2] < floor:
        raise CannotPlan(f"Moving the gripper {pc.describe_vector(v)} would take it into the table "
                         f"(it is {100 * (gz - sc.table_height):.0f} cm above the table top now).")
    pc.emit("move_to_position", x=v[0], y=v[1], z=v[2], relative=True)
    sc.move_gripper((gx + v[0], gy + v[1], gz + v[2]))
    pc.step(f"move the gripper {pc.describe_vector(v)}")


def wipe(pc: PlanContext, c: Clause) -> None:
    sc = pc.scene
    dest = c.dests[-1] if c.dests else None
    target_user = dest is not None and dest.place == "user" or any(
        np.head[0] == "pron" and np.text in ("mouth",) for np in c.objects) or not c.objects
    if not target_user:
        raise CannotPlan("I can only wipe the user's mouth (I have no wiping motion for objects).")
    if sc.mouth is None:
        raise CannotPlan("There is no person here whose mouth I could wipe.")
    if pc.held() is None:
        cloths = [o for o in sc.movable() if o.type in ("napkin", "cloth", "towel", "tissue")]
        if not cloths:
            raise CannotPlan("I need a napkin to wipe with and there is none here.")
        pc.grasp(cloths[0])
        pc.notes.append(f"I took {cloths[0].name} to wipe with.")
    # the "mouth" target stands off in front of the lips and turns the hand parallel to the face; from there
    # the cloth is brought on (keeping that turn, by a relative move: the lips are outside the absolute
    # workspace) until its near edge is wipe_gap from the mouth point: close enough to wipe, never touching
    # (the safety stage refuses contact and the scene caps the speed there)
    sx, sy = pc.serve_standoff()
    pc.emit("move_to_object", name="mouth", **pc.duration(sc.mouth))
    standoff = math.hypot(sx, sy)
    back = pc.p["wipe_gap"] + max(pc.held().half_extents)  # either horizontal half may face the lips
    on = max(0.0, 1.0 - back / standoff)
    pc.emit("move_to_position", x=-sx * on, y=-sy * on, z=0.0, relative=True, **pc.duration(sc.mouth))
    at = (sc.mouth[0] + sx * (1 - on), sc.mouth[1] + sy * (1 - on), sc.mouth[2])
    stroke = pc.p["wipe_stroke"]
    for _ in range(int(pc.p["wipe_strokes"])):  # side-to-side strokes across the mouth
        pc.emit("move_to_position", x=stroke, y=0.0, z=0.0, relative=True)
        pc.emit("move_to_position", x=-2 * stroke, y=0.0, z=0.0, relative=True)
        pc.emit("move_to_position", x=stroke, y=0.0, z=0.0, relative=True)
    sc.move_gripper(at)
    pc.step(f"wipe the user's mouth with {pc.scene.holding}")
