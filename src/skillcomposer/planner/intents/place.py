"""Intents that take one object somewhere: pick it up, hand it over, put it on or beside something, move it by a
distance, take it off the table, let go of it or drop it."""

from __future__ import annotations

import math

from .. import placement
from ..context import DEFAULT_LIFT, MAX_LIFT, PlanContext, is_user, r3
from ..frames import Clause, Dest
from ..guards import CannotPlan, taken_by
from ..refer import Question
from ..scene import Obj


def pick(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c)
    if len(objs) > 1:
        raise CannotPlan(f"I can hold only one thing at a time, and '{c.text}' means "
                         f"{len(objs)} ({', '.join(o.name for o in objs)}). Where should they go?")
    o = objs[0]
    lift = DEFAULT_LIFT
    if c.distance is not None and ("up" in c.dirs or (not c.dirs and c.verb_word in ("lift", "lift up"))):
        lift = c.distance  # "lift the cube 10 cm"
        if lift > MAX_LIFT:
            raise CannotPlan(f"I can lift things at most {MAX_LIFT * 100:.0f} cm, not {lift * 100:.0f} cm.")
    if pc.scene.holding == o.name:
        pc.notes.append(f"I was already holding {o.name}.")
    pc.grasp(o, lift)
    pc.step(f"pick up {o.name}")


def handover_all(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c)
    for o in objs:
        handover(pc, o)


def handover(pc: PlanContext, o: Obj) -> None:
    pc.grasp(o)
    mouth = pc.scene.mouth
    if mouth is None:
        p = (o.position[0], pc.scene.area_y[0], pc.scene.table_height + 0.25)
        pc.emit("move_to_position", x=p[0], y=p[1], z=p[2])
        pc.scene.move_gripper(p)
        pc.notes.append(f"There is no person in this scene, so I held {o.name} out at the near edge of the "
                        "table.")
    else:
        # the simulator's "mouth" target stands off in front of the lips; the item is brought on toward the
        # mouth (from the table's side) until its near edge is at the serve point, serve_gap from the mouth:
        # aimed there, not at the edge of what counts as "at the mouth", since where it sits in the hand is
        # known only to a centimetre
        held = pc.scene.objects[o.name]
        standoff = math.hypot(*pc.serve_standoff())
        # a sharp utensil stays farther off: where along it the fingers hold it is not known here, and its
        # point may reach past the box the scene states
        gap = pc.p["sharp_serve_gap"] if "sharp" in held.categories else pc.p["serve_gap"]
        extra = max(0.0, standoff - gap - max(held.half_extents))
        cx, cy = pc.scene.center
        dx, dy = mouth[0] - cx, mouth[1] - cy
        n = math.hypot(dx, dy) or 1.0
        offsets = {}
        if extra > 0.005:
            offsets = {"offset_x": r3(dx / n * extra), "offset_y": r3(dy / n * extra)}
        pc.emit("move_to_object", name="mouth", **offsets, **pc.duration(mouth))
        pc.scene.move_gripper(mouth)
    pc.handed.add(o.name)
    pc.step(f"hold {o.name} at the user's mouth")


def place_all(pc: PlanContext, c: Clause, dest: Dest) -> None:
    objs = pc.objs(c)
    if len(objs) > 1 and dest.rel == "on" and dest.landmarks:
        # one surface for several: in the order given, but round things last (what comes after them could
        # land on them, and they roll off)
        objs = sorted(objs, key=lambda o: pc.shape_hint(o) == "sphere")
    for o in objs:
        place(pc, o, dest)


def place(pc: PlanContext, o: Obj, dest: Dest, drop: bool = False) -> None:
    if is_user(dest):
        return handover(pc, o)
    if dest.place == "ground":
        return off_table(pc, o)
    pc.grasp(o)
    o = pc.scene.objects[o.name]
    spot, landmark, what = placement.target(pc.scene, pc.p, o, dest, pc.landmarks_of(dest), pc.shape_hint,
                                             pc.notes)
    if drop and pc.rolls(o):
        _not_dropped(pc, o, f" {what}")
        drop = False
    if drop:
        x, y = spot
        z = pc.carry_z(x, y) + 0.05
        pc.emit("move_to_position", x=x, y=y, z=z)
        pc.scene.move_gripper((x, y, z))
        pc.emit("release_object", lift_before_release=True)
        pc.settle(x, y)
    else:
        pc.carry_to(spot, landmark)
    pc.step(f"put {o.name} {what}")


def off_table(pc: PlanContext, o: Obj) -> None:
    pc.grasp(o)
    o = pc.scene.objects[o.name]
    (x, y, z), right = placement.off_table_point(pc.scene, pc.p, o, pc.off_table_slots)
    pc.off_table_slots += 1
    pc.emit("move_to_position", x=x, y=y, z=z, **pc.duration((x, y, z)))
    pc.scene.move_gripper((x, y, z))
    pc.emit("release_object", lift_before_release=True)
    pc.scene.drop_off_table(x, y)
    pc.step(f"drop {o.name} off the {'right' if right else 'left'} edge of the table")


def move_by(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c)
    d = c.distance
    if d is None:
        d = pc.p["default_step"]
        pc.notes.append(f"No distance was given, so I moved by {d * 100:.0f} cm.")
    if not c.dirs:
        raise CannotPlan(f"'{c.text}': {d * 100:g} cm in which direction?")
    v = [0.0, 0.0, 0.0]
    for name in c.dirs:
        dv = pc.lex.direction_vector(name)
        v = [v[k] + dv[k] * d for k in range(3)]
    for o in objs:
        was_held = pc.scene.holding == o.name
        if v[0] == 0 and v[1] == 0 and v[2] > 0 and not was_held:
            pc.grasp(o, v[2])
            pc.step(f"lift {o.name} by {v[2] * 100:g} cm")
            continue
        pc.grasp(o)
        o = pc.scene.objects[o.name]
        gx, gy, gz = pc.scene.gripper
        tx, ty = gx + v[0], gy + v[1]
        if not was_held or len(objs) > 1:
            if not pc.scene.on_table(tx, ty, 0.0, 0.0):
                raise CannotPlan(
                    f"Moving {o.name} {pc.describe_vector(v)} would put it off the table (the table spans "
                    f"x {pc.scene.x_range[0]:.2f}..{pc.scene.x_range[1]:.2f} m, "
                    f"y {pc.scene.y_range[0]:.2f}..{pc.scene.y_range[1]:.2f} m).")
            if not pc.scene.is_free(tx, ty, o.half_extents, 0.0, ignore={o.name}):
                if (x := taken_by(pc.scene, o, tx, ty)) is not None:
                    raise Question(f"{x.name} stands where {o.name} would go {pc.describe_vector(v)}. "
                                   f"Should I move {x.name} first, or put {o.name} somewhere else?")
                pc.notes.append(f"The spot {pc.describe_vector(v)} of where {o.name} was is close to "
                                "another object; it may touch it.")
        pc.emit("move_to_position", x=v[0], y=v[1], z=v[2], relative=True,
                **pc.duration((gx + v[0], gy + v[1], gz + v[2])))
        pc.scene.move_gripper((gx + v[0], gy + v[1], gz + v[2]))
        if not was_held or len(objs) > 1:
            pc.emit("release_object")
            pc.settle(tx, ty)
            pc.step(f"move {o.name} {pc.describe_vector(v)}")
        else:
            pc.step(f"carry {o.name} {pc.describe_vector(v)} (still holding it)")


def release(pc: PlanContext, c: Clause) -> None:
    held = pc.held()
    if held is None:
        raise CannotPlan("I'm not holding anything, so there is nothing to release.")
    if c.objects:
        named = pc.objs(c)
        if held is None or [o.name for o in named] != [held.name]:
            raise CannotPlan(f"I'm not holding {', '.join(o.name for o in named)}"
                             + (f" (I'm holding {held.name})." if held else ", I'm not holding anything."))
    if held is None:
        raise CannotPlan("I'm not holding anything, so there is nothing to release.")
    x, y, _ = pc.scene.gripper
    on_table = pc.scene.on_table(x, y, 0.0, 0.0)
    if on_table:
        pc.check_set_down(held, x, y)
    pc.emit("release_object")
    if on_table:
        pc.settle(x, y)
    else:
        pc.scene.drop_off_table(x, y)
    pc.ctx.last = [held.name]
    pc.step(f"release {held.name}")


def drop(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    objs = pc.objs(c) if c.objects else ([pc.held()] if pc.held() else pc.objs(c))
    for o in objs:
        if dest is None:
            if pc.scene.holding != o.name:
                pc.grasp(o)
            x, y, _ = pc.scene.gripper
            pc.check_set_down(pc.scene.objects[o.name], x, y)
            if pc.rolls(o):  # dropped, a round thing rolls on to where no one can say: set it down there
                pc.emit("release_object")
                _not_dropped(pc, o, "")
            else:
                pc.emit("release_object", lift_before_release=True)
            pc.settle(x, y)
            pc.step(f"drop {o.name}")
        elif dest.place == "ground":
            off_table(pc, o)
        else:
            place(pc, o, dest, drop=True)


def _not_dropped(pc: PlanContext, o: Obj, where: str) -> None:
    pc.notes.append(f"I set {o.name} down{where} instead of dropping it: it is round, and dropped it would roll "
                    "on to where I can't tell.")
