"""Placement geometry: where a held object goes for a destination, computed from the symbolic scene.

Functions of the scene, the planning numbers (planning.yaml) and the objects involved; they change nothing but
the `notes` list they are given (what rule was applied, in words). Landmarks arrive resolved (the planning context
resolves phrases); a placement that cannot be made raises CannotPlan saying why.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .frames import Dest
from .guards import CannotPlan, join_words, round_in_middle
from .scene import Obj, Scene, Vec

Spot = tuple[float, float]
Target = tuple[Spot, Obj | None, str]  # where (x, y), the object to aim relative to, and a phrase for the step
Params = dict[str, float]
ShapeOf = Callable[[Obj], str | None]

__all__ = ["CannotPlan", "drop_zone", "free_spot", "gap", "gap_at", "off_table_point", "side_spot", "target"]


def free_spot(sc: Scene, p: Params, o: Obj, preferred: Spot, accept=lambda x, y: True,
              clearance: float | None = None) -> Spot | None:
    return sc.free_spot(preferred, o.half_extents, p["clearance"] if clearance is None else clearance,
                        p["edge_margin"], p["search_step"], p["search_radius"], ignore={o.name}, accept=accept)


def gap_at(sc: Scene, o: Obj, x: float, y: float, other: str) -> float:
    """The gap between o's footprint if it stood at (x, y) and `other`'s footprint."""
    b = sc.objects[other]
    (ha, hb), (hc, hd) = o.half_extents, b.half_extents
    dx = max(0.0, abs(x - b.position[0]) - ha - hc)
    dy = max(0.0, abs(y - b.position[1]) - hb - hd)
    return math.hypot(dx, dy)


def gap(sc: Scene, a: str, b: str) -> float:
    o = sc.objects[a]
    return gap_at(sc, o, o.position[0], o.position[1], b)


# the axis (0: x, 1: y) and the sign along it that each side of a landmark lies on
_SIDES = {"left_of": (0, -1), "right_of": (0, 1), "in_front_of": (1, -1), "behind": (1, 1)}


def side_spot(sc: Scene, p: Params, o: Obj, L: Obj, rel: str, offset: Spot, limit: float) -> Spot | None:
    """A free spot on `rel`'s side of L, beside it: past L's footprint that way, the two footprints at most
    `limit` apart (planning.yaml's beside_gap; next_to_gap for "next to"), and L-to-spot no more than
    `beside_angle` off that direction unless the spot is within L's own extent across (a long landmark has a
    long side). Farther is no longer "left of L" but somewhere else on the table; None when nowhere there is
    free (the caller says so)."""
    lx, ly = L.position[0], L.position[1]
    (hxl, hyl), (hxo, hyo) = L.half_extents, o.half_extents
    axis, sign = _SIDES[rel]
    reach = (hxl + hxo, hyl + hyo)[axis]
    band = max((hyl, hxl)[axis], 0.06)
    slope = math.tan(math.radians(p["beside_angle"]))

    def beside(x: float, y: float) -> bool:
        along = sign * ((x - lx, y - ly)[axis])
        across = abs((y - ly, x - lx)[axis])
        return (along >= reach and across <= max(band, along * slope)
                and gap_at(sc, o, x, y, L.name) <= limit)
    return free_spot(sc, p, o, (lx + offset[0], ly + offset[1]), beside)


def crowding(sc: Scene, o: Obj, L: Obj, rel: str, limit: float) -> list[str]:
    """What stands on `rel`'s side of L within `limit` of it: the objects a spot there would have to avoid."""
    axis, sign = _SIDES[rel]
    names = []
    for b in sc.objects.values():
        if b.name in (o.name, L.name) or b.held or b.resting_on == L.name:
            continue
        if sign * (b.position[axis] - L.position[axis]) > 0 and gap(sc, b.name, L.name) <= limit:
            names.append(b.name)
    return names


def drop_zone(sc: Scene, start: Vec, right: bool) -> tuple[Vec, Vec] | None:
    """The stated floor drop zone past the table's edge on the object's side (left/right), else the nearest."""
    if not sc.drop_zones:
        return None
    side = [z for z in sc.drop_zones if (z[0][0] >= sc.x_range[1] if right else z[1][0] <= sc.x_range[0])]

    def dist(z: tuple[Vec, Vec]) -> float:
        return sum(((z[0][k] + z[1][k]) / 2 - start[k]) ** 2 for k in range(2))
    return min(side or sc.drop_zones, key=dist)


def off_table_point(sc: Scene, p: Params, o: Obj, slot: int) -> tuple[Vec, bool]:
    """Where to let go of `o` to take it off the table (past the edge on its side), and whether that is the
    right-hand edge; `slot` spreads successive drops along the edge."""
    start = sc.start.get(o.name, o.position)
    right = start[0] >= sc.center[0]
    x = sc.x_range[1] + p["off_table_margin"] if right else sc.x_range[0] - p["off_table_margin"]
    lo, hi = sc.y_range[0] + 0.1, sc.y_range[1] - 0.1
    z = sc.table_height + o.height / 2 + 0.1
    zone = drop_zone(sc, start, right)
    if zone is not None:  # the scene states where the arm reaches past the edge: drop there
        x, lo, hi = (zone[0][0] + zone[1][0]) / 2, zone[0][1] + 0.01, zone[1][1] - 0.01
        z = min(max(z, zone[0][2]), zone[1][2])
    y = min(max(start[1], lo), hi)
    y = min(max(y + 0.06 * (slot % 3 - 1), lo), hi)
    if zone is None and sc.reach_known and not sc.in_area(x, y):
        raise CannotPlan(f"I can't take {o.name} off the table: the table's edge (x = "
                         f"{sc.x_range[1] if right else sc.x_range[0]:.2f} m) is beyond the arm's reach "
                         f"(x {sc.area_x[0]:.2f}..{sc.area_x[1]:.2f} m).")
    return (x, y, z), right


# -- destinations ------------------------------------------------------------------------------------------
def target(sc: Scene, p: Params, o: Obj, dest: Dest, marks: list[Obj], shape_of: ShapeOf,
           notes: list[str]) -> Target:
    """Where (x, y) the held object `o` should go for `dest`, the object to aim relative to, and a phrase.
    `marks` are the destination's landmarks, resolved."""
    if dest.place in _PLACES:
        return _PLACES[dest.place](sc, p, o, dest, notes)
    if dest.rel == "away_from":
        return _away(sc, p, o, dest, marks, notes)
    if dest.place == "user":
        raise CannotPlan("internal: hand-overs are not placements")
    if not dest.landmarks:
        raise CannotPlan(f"I don't know where '{dest.text}' is.")
    rel = dest.rel or "on"
    if rel == "between":
        return _between(sc, p, o, dest, marks)
    L = marks[0]
    if L.name == o.name:
        raise CannotPlan(f"I can't put {o.name} relative to itself.")
    if rel == "to" and L.surface and not L.graspable:
        rel = "on"  # "move the strawberries to the plate": onto it
    if rel in ("on", "above"):
        return _on(sc, p, o, L, shape_of, notes)
    return _beside(sc, p, o, L, rel, dest, notes)


def _center(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    spot = free_spot(sc, p, o, sc.center)
    if spot is None:
        raise CannotPlan("There is no free room near the centre of the table.")
    off = math.hypot(spot[0] - sc.center[0], spot[1] - sc.center[1])
    if off > 0.01:
        # the centre is a point, so nearer is better: a finer grid within what the coarse one found may come
        # closer to it between the grid's points
        fine = sc.free_spot(sc.center, o.half_extents, p["clearance"], p["edge_margin"], p["search_step"] / 4, off,
                            ignore={o.name})
        if fine is not None:
            spot, off = fine, math.hypot(fine[0] - sc.center[0], fine[1] - sc.center[1])
    if off > 0.01:
        notes.append(f"The very centre of the table is taken, so I used the nearest free spot, {off * 100:.0f} cm "
                     "from it.")
    return spot, None, "in the centre of the table"


def _other_side(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    cx, cy = sc.center
    start = sc.start.get(o.name, o.position)
    if abs(start[0] - cx) >= 0.05:
        pref = (2 * cx - start[0], start[1])
        accept = (lambda x, y: (x - cx) * (start[0] - cx) < 0)
        notes.append(f"I read 'the other side' as the opposite side left/right of the table's "
                     f"centre line (x = {cx:.2f}).")
    else:
        pref = (start[0], 2 * cy - start[1])
        accept = (lambda x, y: (y - cy) * (start[1] - cy) < 0)
        notes.append("I read 'the other side' as the opposite half, front/back, of the table.")
    spot = free_spot(sc, p, o, pref, accept)
    if spot is None:
        raise CannotPlan("There is no free room on the other side of the table.")
    return spot, None, "on the other side of the table"


def _table_side(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    near_left = o.position[0] < sc.center[0]
    x = sc.x_range[0] + o.radius + p["edge_margin"] if near_left else sc.x_range[1] - o.radius - p["edge_margin"]
    cx = sc.center[0]
    spot = free_spot(sc, p, o, (x, o.position[1]), lambda sx, sy: (sx < cx) == near_left)
    if spot is None:
        raise CannotPlan("There is no free room at the side of the table.")
    notes.append(f"I moved {o.name} to the nearest side of the table ({'left' if near_left else 'right'}).")
    return spot, None, "at the side of the table"


def _side(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    w = sc.x_range[1] - sc.x_range[0]
    d = sc.y_range[1] - sc.y_range[0]
    start = sc.start.get(o.name, o.position)
    pref = {"left": (sc.x_range[0] + 0.2 * w, start[1]), "right": (sc.x_range[1] - 0.2 * w, start[1]),
            "toward_user": (start[0], sc.y_range[0] + 0.2 * d),
            "away_user": (start[0], sc.y_range[1] - 0.2 * d)}[dest.side]
    cx, cy = sc.center
    half = {"left": lambda x, y: x < cx, "right": lambda x, y: x > cx,
            "toward_user": lambda x, y: y < cy, "away_user": lambda x, y: y > cy}[dest.side]
    spot = free_spot(sc, p, o, pref, half)  # a crowded side is said, not filled from the other half
    if spot is None:
        raise CannotPlan(f"There is no free room on the {dest.side.replace('_', ' ')} side of the table.")
    return spot, None, f"on the {dest.side.replace('_', ' ')} side of the table"


def _back(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    home = sc.start.get(o.name)
    if home is None:
        raise CannotPlan(f"I don't know where {o.name} was before.")
    spot = free_spot(sc, p, o, (home[0], home[1]))
    if spot is None:
        raise CannotPlan(f"{o.name}'s old spot is taken.")
    off = math.hypot(spot[0] - home[0], spot[1] - home[1])
    if off > p["set_down_tolerance"]:
        notes.append(f"{o.name}'s old spot is taken, so I put it {off * 100:.0f} cm from there.")
    return spot, None, "back where it was"


def _table(sc: Scene, p: Params, o: Obj, dest: Dest, notes: list[str]) -> Target:
    src = sc.start.get(o.name, o.position)
    spot = free_spot(sc, p, o, (src[0], src[1]))
    if spot is None:
        raise CannotPlan("There is no free room on the table.")
    return spot, None, "on the table"


_PLACES = {"table_center": _center, "other_side": _other_side, "table_side": _table_side, "side": _side,
           "back": _back, "table": _table}


def _away(sc: Scene, p: Params, o: Obj, dest: Dest, marks: list[Obj], notes: list[str]) -> Target:
    ref = marks[0].position if marks else sc.user_point(p["operator_distance"])
    start = sc.start.get(o.name, o.position)
    corners = [(x, y) for x in sc.x_range for y in sc.y_range]
    far = max(corners, key=lambda q: math.hypot(q[0] - ref[0], q[1] - ref[1]))
    d0 = math.hypot(start[0] - ref[0], start[1] - ref[1])
    # 10 cm farther if there is room; else farther at all, never a spot that is not farther
    spot = free_spot(sc, p, o, far, accept=lambda x, y: math.hypot(x - ref[0], y - ref[1]) > d0 + 0.1,
                     ) or free_spot(sc, p, o, far, accept=lambda x, y: math.hypot(x - ref[0], y - ref[1]) > d0)
    if spot is None:
        raise CannotPlan("There is no free room farther away.")
    notes.append(f"I moved {o.name} to the free spot on the table farthest from "
                 f"{'the person' if dest.place == 'user' or not dest.landmarks else 'there'}.")
    return spot, None, "away" + (" from the person" if not dest.landmarks else "")


def _between(sc: Scene, p: Params, o: Obj, dest: Dest, pair: list[Obj]) -> Target:
    if len(pair) != 2:  # "between the can and the apple", "between the two bananas"
        raise CannotPlan(f"'{dest.text}': between what and what?")
    a, b = pair
    mx, my = (a.position[0] + b.position[0]) / 2, (a.position[1] + b.position[1]) / 2
    ab = math.hypot(b.position[0] - a.position[0], b.position[1] - a.position[1]) or 1.0

    def between(x, y):
        t = ((x - a.position[0]) * (b.position[0] - a.position[0])
             + (y - a.position[1]) * (b.position[1] - a.position[1])) / ab ** 2
        off = abs((x - a.position[0]) * (b.position[1] - a.position[1])
                  - (y - a.position[1]) * (b.position[0] - a.position[0])) / ab
        return 0.2 < t < 0.8 and off < max(a.radius, b.radius)
    spot = free_spot(sc, p, o, (mx, my), between, clearance=p["clearance"] / 2)
    if spot is None:
        raise CannotPlan(f"There is no room for {o.name} between {a.name} and {b.name}.")
    return spot, None, f"between {a.name} and {b.name}"


def _on(sc: Scene, p: Params, o: Obj, L: Obj, shape_of: ShapeOf, notes: list[str]) -> Target:
    lx, ly = L.position[0], L.position[1]
    if not (L.surface and not L.graspable):
        if shape_of(L) == "sphere":
            raise CannotPlan(f"I can't put {o.name} on {L.name}: {L.name} is round, and nothing stays on top "
                             "of a ball.")
        return (lx, ly), L, f"on top of {L.name}"
    # a plate or tray: spread things over it; what fits lies wholly inside its rim by surface_margin (a thing on
    # the rim rolls or tips off); a thing too long for that keeps its centre nearer the middle the longer it is
    (hxl, hyl), (hxo, hyo) = L.half_extents, o.half_extents
    inside = min(hxl, hyl) - max(hxo, hyo) - p["surface_margin"]
    if inside < 0:
        inside = min(hxl, hyl) - 0.5 * max(hxo, hyo) - p["surface_margin"]
    spot = sc.free_spot((lx, ly), o.half_extents, p["clearance"] / 2, p["edge_margin"], p["search_step"],
                        max(inside, 0.0), ignore={o.name, L.name})
    if spot is None:
        if (ball := round_in_middle(sc, L, o, shape_of)) is not None:
            raise CannotPlan(f"There is no room left on {L.name} for {o.name}, and {ball.name} in "
                             "its middle is round.")
        notes.append(f"{L.name} is full, so I set {o.name} on top of what is in its centre.")
        spot = (lx, ly)
    return spot, L, f"on {L.name}"


def _beside(sc: Scene, p: Params, o: Obj, L: Obj, rel: str, dest: Dest, notes: list[str]) -> Target:
    lx, ly = L.position[0], L.position[1]
    (hxl, hyl), (hxo, hyo) = L.half_extents, o.half_extents
    cl = p["clearance"]
    sides = {"left_of": (-(hxl + hxo + cl), 0.0), "right_of": (hxl + hxo + cl, 0.0),
             "in_front_of": (0.0, -(hyl + hyo + cl)), "behind": (0.0, hyl + hyo + cl)}
    if rel in ("next_to", "to"):
        start = sc.start.get(o.name, o.position)
        order = sorted(sides, key=lambda k: math.hypot(lx + sides[k][0] - start[0], ly + sides[k][1] - start[1]))
        for k in order:
            spot = side_spot(sc, p, o, L, k, sides[k], p["next_to_gap"])
            if spot is not None:
                if rel == "to":
                    notes.append(f"I read 'to {L.name}' as next to it.")
                return spot, L, f"next to {L.name}"
        raise CannotPlan(f"There is no free room next to {L.name}.")
    if rel in sides:
        spot = side_spot(sc, p, o, L, rel, sides[rel], p["beside_gap"])
        if spot is None:
            there = crowding(sc, o, L, rel, p["beside_gap"] + 2 * max(o.half_extents))
            raise CannotPlan(f"There is no free room {rel.replace('_', ' ')} {L.name}"
                             + (f": {join_words(there)} stand{'s' if len(there) == 1 else ''} there." if there
                                else " on the table."))
        return spot, L, f"{rel.replace('_', ' ')} {L.name}"
    if rel == "from":
        raise CannotPlan(f"'{dest.text}': where should it go?")
    raise CannotPlan(f"I don't know how to put something '{dest.text}'.")
