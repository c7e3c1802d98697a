"""Intents over several objects: stack them, swap two, sort or line them up, group them, clear a surface or the
table, make a dish of them."""

from __future__ import annotations

import itertools
import math

from .. import placement
from ..context import PlanContext
from ..frames import NP, Clause, Dest
from ..guards import CannotPlan
from ..refer import Unresolvable
from ..scene import Obj
from .place import off_table, place


def stack(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    objs = pc.objs(c)
    base: Obj | None = None
    if dest is not None and dest.landmarks:
        base = pc.landmark(dest.landmarks[0])
        objs = [o for o in objs if o.name != base.name]
    if len(objs) + (1 if base else 0) < 2:
        raise CannotPlan(f"'{c.text}': there is only {objs[0].name if objs else 'nothing'}; "
                         "nothing to stack it on.")
    objs = sorted(objs, key=lambda o: (pc.shape_hint(o) == "sphere", -o.volume))  # round ones on top
    if base is None:
        base, objs = objs[0], objs[1:]
        pc.notes.append(f"I stacked largest at the bottom: {base.name}, then "
                        f"{', '.join(o.name for o in objs)}.")
    # Only the top of a stack may be round: as for "put X on Y" (placement._on), nothing stays on top of a ball.
    round_ = [o.name for o in [base, *objs] if pc.shape_hint(o) == "sphere"]
    if len(round_) > 1 or (round_ and round_[0] == base.name):
        under = round_ if len(round_) > 1 else [base.name]
        listed = under[0] if len(under) == 1 else f"{', '.join(under[:-1])} and {under[-1]}"
        raise CannotPlan(f"I can't stack these: {listed} {'are' if len(under) > 1 else 'is'} "
                         "round, and nothing stays on top of a ball; a stack can have one round thing, on top.")
    for o in objs:
        if (pc.shape_hint(o)) == "sphere":
            pc.notes.append(f"{o.name} is round and may roll off the stack.")
    below = base
    for o in objs:
        pc.grasp(o)
        held = pc.scene.objects[o.name]
        bz = pc.scene.objects[below.name]
        z = bz.top + held.height / 2 + pc.p["drop_clearance"]
        pc.emit("move_to_object", name=bz.name, offset_z=z - bz.position[2])
        pc.scene.move_gripper((bz.position[0], bz.position[1], z))
        pc.emit("release_object")
        pc.settle(bz.position[0], bz.position[1])
        pc.step(f"put {o.name} on {bz.name}")
        below = pc.scene.objects[o.name]
    pc.ctx.last = [base.name] + [o.name for o in objs]


def swap(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c)
    if len(objs) != 2:
        raise CannotPlan(f"Swapping needs exactly two objects; '{c.text}' names {len(objs)}.")
    a, b = objs
    a_home, b_home = (a.position[0], a.position[1]), (b.position[0], b.position[1])
    pc.grasp(a)
    temp = pc.free_spot(pc.scene.objects[a.name], a_home,
                        accept=lambda x, y: math.hypot(x - b_home[0], y - b_home[1]) > a.radius + b.radius
                        and math.hypot(x - a_home[0], y - a_home[1]) > a.radius + b.radius)
    if temp is None:
        raise CannotPlan(f"There's no free spot to set {a.name} aside while swapping.")
    pc.carry_to(temp)
    pc.grasp(b)
    spot_b = pc.scene.free_spot(a_home, b.half_extents, 0.0, 0.0, pc.p["search_step"], 0.2,
                                ignore={b.name})
    pc.carry_to(spot_b or a_home)
    pc.grasp(pc.scene.objects[a.name])
    spot_a = pc.scene.free_spot(b_home, a.half_extents, 0.0, 0.0, pc.p["search_step"], 0.2,
                                ignore={a.name})
    pc.carry_to(spot_a or b_home)
    pc.step(f"swap {a.name} and {b.name} (setting {a.name} aside first)")


def sort(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c, default_it=False) or pc.scene.movable()
    key = c.sort_key or "size"
    if c.sort_key is None:
        pc.notes.append("No property was given, so I sorted by size.")
    sc = pc.scene
    if key in ("size", "x"):
        ordered = sorted(objs, key=lambda o: o.volume if key == "size" else o.position[0])
        line_up(pc, ordered)
        pc.notes.append(f"I lined them up left to right by {key if key == 'size' else 'position'}"
                        f"{', smallest first' if key == 'size' else ''}.")
        return
    prop = (lambda o: pc.ref.shape_of(o) or o.type) if key == "shape" else (lambda o: o.color or "none")
    groups: dict[str, list[Obj]] = {}
    for o in sorted(objs, key=lambda o: o.position[0]):
        groups.setdefault(prop(o), []).append(o)
    names = sorted(groups)
    n = len(names)
    x0, x1 = sc.area_x
    y0, _y1 = sc.area_y
    width = (x1 - x0) / n
    for gi, g in enumerate(names):
        cx = x0 + width * (gi + 0.5)
        y = y0
        for o in groups[g]:
            o = sc.objects[o.name]
            y += o.half_extents[1]
            pref = (cx, y)
            spot = pc.free_spot(o, pref, accept=lambda x, yy, cx=cx, w=width: abs(x - cx) < w / 2)
            if spot is None:
                raise CannotPlan(f"There is no room to put {o.name} in the '{g}' group.")
            if math.hypot(o.position[0] - spot[0], o.position[1] - spot[1]) > 0.02 or \
                    abs(o.position[0] - cx) > width / 2:
                pc.grasp(o)
                pc.carry_to(spot)
            y = sc.objects[o.name].position[1] + sc.objects[o.name].half_extents[1] + pc.p["clearance"]
    pc.notes.append(f"I grouped them by {key} into columns from left to right: {', '.join(names)}.")
    pc.step(f"sort {len(objs)} objects by {key}")


def line_up(pc: PlanContext, ordered: list[Obj]) -> None:
    sc = pc.scene
    total = sum(2 * o.half_extents[0] for o in ordered) + pc.p["clearance"] * (len(ordered) - 1)
    x = sc.center[0] - total / 2
    y = sc.center[1]
    for o in ordered:
        o = sc.objects[o.name]
        hx = o.half_extents[0]
        pref = (x + hx, y)
        spot = pc.free_spot(o, pref, accept=lambda xx, yy, lo=x, hx=hx: xx - hx >= lo - 0.005)
        if spot is None:
            raise CannotPlan(f"There is no room to line up {o.name}.")
        pc.grasp(o)
        pc.carry_to(spot)
        x = spot[0] + hx + pc.p["clearance"]
    pc.step("line up " + ", ".join(o.name for o in ordered))


def group(pc: PlanContext, c: Clause) -> None:
    objs = pc.objs(c)
    if len(objs) < 2:
        raise CannotPlan(f"'{c.text}' names only {len(objs)} object; nothing to put it next to.")
    mx = sum(o.position[0] for o in objs) / len(objs)
    my = sum(o.position[1] for o in objs) / len(objs)
    anchor = min(objs, key=lambda o: math.hypot(o.position[0] - mx, o.position[1] - my))
    pc.notes.append(f"I kept {anchor.name} where it is and put the others next to it.")
    placed = [anchor.name]
    for o in sorted(objs, key=lambda o: math.hypot(o.position[0] - anchor.position[0],
                                                    o.position[1] - anchor.position[1])):
        if o.name == anchor.name:
            continue
        if min(placement.gap(pc.scene, o.name, p) for p in placed) <= pc.p["clearance"] * 2:
            placed.append(o.name)  # already beside one of the group
            continue
        pc.grasp(o)
        o = pc.scene.objects[o.name]
        a = pc.scene.objects[anchor.name]
        spot = pc.free_spot(o, (a.position[0], a.position[1]),
                            accept=lambda x, y, o=o: min(placement.gap_at(pc.scene, o, x, y, p) for p in placed)
                            <= pc.p["clearance"] * 2)
        if spot is None:
            raise CannotPlan(f"There is no free room next to the group for {o.name}.")
        pc.carry_to(spot)
        placed.append(o.name)
    pc.step("put " + ", ".join(o.name for o in objs) + " next to each other")


def clear(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    sc = pc.scene
    objs: list[Obj]
    surface: Obj | None = None
    if c.objects:
        objs = pc.objs(c)
        surfaces = [o for o in objs if o.surface and not o.graspable]
        if surfaces and len(objs) == 1:
            surface = surfaces[0]
            objs = sc.supported_by(surface.name)
    else:
        objs = [o for o in sc.movable() if not o.held and o.resting_on != "floor"]
    if not objs:
        raise CannotPlan(f"There is nothing to clear{' from ' + surface.name if surface else ''}.")
    if dest is not None and dest.place not in ("table", None) or (dest is not None and dest.landmarks):
        for o in objs:
            place(pc, o, dest)
        return
    for o in objs:
        if surface is not None:
            place(pc, o, Dest(None, place="table", text="on the table"))
        else:
            off_table(pc, o)
    if surface is None:
        pc.notes.append("I took the objects off the table by dropping them just past its nearest side edge.")


def make(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    dish_np = next((np for np in c.objects if np.head[0] == "dish"), None)
    if dish_np is None:
        raise Unresolvable(f"I don't know how to make '{' '.join(np.text for np in c.objects) or c.text}'. "
                           "Tell me which objects to put where.")
    recipe = pc.lex.dish(dish_np.head[1])
    sc = pc.scene
    surface_dest = dest if dest is None or dest.place != "user" else None  # "make her a sandwich": for her
    if surface_dest is None:
        plates = [o for o in sc.objects.values() if o.type == "plate" or (o.surface and o.type != "table")]
        surface_dest = Dest("on", [NP(text=plates[0].name, head=("name", plates[0].name))],
                            text=f"on {plates[0].name}") if plates else Dest(None, place="table_center")
    if "layers" in recipe:
        filling = dish_np.dish_filling or recipe.get("default_filling")
        used: set[str] = set()
        layers: list[Obj] = []
        for word in recipe["layers"]:
            word = filling if word == "$filling" else word
            cands = [o for o in sc.movable() if pc.ref.is_noun(o, word) and o.name not in used]
            if not cands:
                raise CannotPlan(f"A {dish_np.head[1]} needs {', '.join(recipe['layers'])} "
                                 f"(with {filling}); I found no {'more ' if used else ''}{word} here.")
            pick = pc.ref.by_user_distance(cands)[0]
            used.add(pick.name)
            layers.append(pick)
        place(pc, layers[0], surface_dest)
        for below, o in itertools.pairwise(layers):
            place(pc, o, Dest("on", [NP(text=below.name, head=("name", below.name))], text=f"on {below.name}"))
        pc.notes.append(f"A {dish_np.head[1]} here is {', '.join(o.name for o in layers)} stacked bottom to top.")
        return
    items = [o for o in sc.movable() if any(pc.ref.in_category(o, cat) for cat in ("food",))]
    for cat in dish_np.categories:
        items = [o for o in items if pc.ref.in_category(o, cat)]
    if not items:
        raise CannotPlan(f"I found nothing here for '{dish_np.text}'.")
    what = " ".join(dish_np.categories) or "food"
    pc.notes.append(f"I read '{dish_np.text}' as putting the {what} items "
                    f"({', '.join(o.name for o in items)}) {surface_dest.text or 'together'}.")
    for o in items:
        place(pc, o, surface_dest)
