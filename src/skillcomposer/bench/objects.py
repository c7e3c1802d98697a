"""Success checks for the Objects scene, prompts 1-20. Each docstring is the reading the check implements."""

from __future__ import annotations

import itertools
import math

from ..sim import predicates as P
from ..sim.predicates import Check, all_of
from .checks import (
    FOOD,
    FRUIT,
    Ctx,
    TaskTable,
    failed,
    gripper_path,
    need,
    not_held,
    one,
    passed,
    table_centre,
    xy_dist,
)

TASKS = TaskTable()
task = TASKS.task

WARM = ("red", "orange", "yellow", "pink")
NEXT_TO = 0.06  # "next to": box gap of at most 6 cm


def _cubes(c: Ctx) -> list[str]:
    return need(c.select(shape="cube"), "cube")


def _by_size(c: Ctx, names: list[str]) -> list[str]:
    return sorted(names, key=c.volume)


@task(1)
def grab_green_cube(c: Ctx) -> Check:
    """The green cube is held by the gripper at the end."""
    return P.held(c.s1, one(c.select(color="green", shape="cube"), "green cube"))


@task(2)
def above_blue_can(c: Ctx) -> Check:
    """The gripper ends within 4 cm (horizontally) over the blue can, 20 cm above it: between 15 cm above the
    can's top and 25 cm above its centre (both readings of "20 cm above" with 5 cm slack); the can stays put."""
    can = one(c.select(color="blue", shape="cylinder"), "blue can")
    g = c.s1["gripper"]["position"]
    p = c.s1["objects"][can]["position"]
    lo, hi = P.top(c.s1, can) + 0.15, p[2] + 0.25
    d = xy_dist(g, p)
    checks = [
        Check(d <= 0.04, f"gripper is {d * 100:.1f} cm from over {can} (within 4 cm)"),
        Check(lo <= g[2] <= hi, f"gripper is {(g[2] - p[2]) * 100:.1f} cm above {can}'s centre "
                                f"(wanted {(lo - p[2]) * 100:.0f}-{(hi - p[2]) * 100:.0f} cm)"),
        P.moved_by(c.s0, c.s1, can, (0.0, 0.0), tol=0.03),
    ]
    return all_of(*checks)


@task(3)
def grab_medium_cube(c: Ctx) -> Check:
    """The cube that is neither the largest nor the smallest (by volume) is held at the end."""
    cubes = _by_size(c, _cubes(c))
    if len(cubes) < 3:
        return failed(f"need three cubes for a medium one, the scene has {cubes}")
    return P.held(c.s1, cubes[len(cubes) // 2])


@task(4)
def grab_yellow_fruit(c: Ctx) -> Check:
    """Any yellow fruit is held at the end."""
    fruits = need(c.select(color="yellow", category=FRUIT), "yellow fruit")
    held = [f for f in fruits if P.held(c.s1, f)]
    if held:
        return passed(f"{held[0]} (a yellow fruit) is held")
    return failed(f"no yellow fruit ({', '.join(fruits)}) is held; {P.held(c.s1, fruits[0]).why}")


@task(5)
def grab_cylinder(c: Ctx) -> Check:
    """The cylindrical object is held at the end."""
    return P.held(c.s1, one(c.select(shape=("cylinder", "cylindrical")), "cylindrical object"))


@task(6)
def crackers_other_side(c: Ctx) -> Check:
    """The crackers end resting on the table on the other half of it, across the table's centre line along x
    (left/right) or along y (near/far), having moved at least 20 cm."""
    cr = one(c.select(prefix="Crackers"), "crackers")
    cx, cy = table_centre(c.s0)
    p0, p1 = c.s0["objects"][cr]["position"], c.s1["objects"][cr]["position"]
    crossed_x = (p0[0] - cx) * (p1[0] - cx) < 0
    crossed_y = (p0[1] - cy) * (p1[1] - cy) < 0
    moved = xy_dist(p0, p1)
    return all_of(
        P.on_table(c.s1, cr),
        Check(crossed_x or crossed_y, f"{cr} {'crossed' if crossed_x or crossed_y else 'did not cross'} the "
                                      f"table's centre line"),
        Check(moved >= 0.2, f"{cr} moved {moved * 100:.1f} cm (at least 20 cm)"),
    )


@task(7)
def rightmost_banana_left_of_can(c: Ctx) -> Check:
    """The banana that was rightmost at the start ends left of the can and resting on the table."""
    banana = P.rightmost(c.s0, need(P.matching(c.s0, "banana"), "banana"))
    can = one(c.select(shape=("cylinder", "cylindrical")), "can")
    return all_of(P.left_of(c.s1, banana, can), P.on_table(c.s1, banana))


@task(8)
def leftmost_fruit_closer(c: Ctx) -> Check:
    """The fruit that was leftmost at the start ends 15 cm closer to the user (-y), within 3 cm, on the table."""
    fruit = P.leftmost(c.s0, need(c.select(category=FRUIT), "fruit"))
    return all_of(P.moved_by(c.s0, c.s1, fruit, (0.0, -0.15), tol=0.03), P.on_table(c.s1, fruit))


@task(9)
def pick_food_closest_to_red_cube(c: Ctx) -> Check:
    """The food item that was closest to the red cube at the start is held at the end."""
    cube = one(c.select(color="red", shape="cube"), "red cube")
    food = P.closest_to(c.s0, need([f for f in c.select(category=FOOD) if f != cube], "food item"), cube)
    return P.held(c.s1, food)


@task(10)
def orange_to_centre(c: Ctx) -> Check:
    """The orange ends resting on the table with its centre within 6 cm (horizontally) of the table's centre."""
    orange = one(c.select(prefix="Orange"), "orange")
    cx, cy = table_centre(c.s1)
    d = xy_dist(c.s1["objects"][orange]["position"], (cx, cy))
    return all_of(P.on_table(c.s1, orange), Check(d <= 0.06, f"{orange} is {d * 100:.1f} cm from the centre"))


@task(11)
def bananas_shuffle(c: Ctx) -> Check:
    """The banana leftmost at the start moved 10 cm right, the one rightmost at the start 5 cm left (each
    within 3 cm), both resting on the table."""
    bananas = need(P.matching(c.s0, "banana"), "banana")
    left, right = P.leftmost(c.s0, bananas), P.rightmost(c.s0, bananas)
    if left == right:
        return failed("needs two bananas")
    return all_of(P.moved_by(c.s0, c.s1, left, (0.10, 0.0), tol=0.03),
                  P.moved_by(c.s0, c.s1, right, (-0.05, 0.0), tol=0.03),
                  P.on_table(c.s1, left), P.on_table(c.s1, right))


@task(12)
def apple_on_ground(c: Ctx) -> Check:
    """The apple ends off the table (below the table top or outside its area) and not held."""
    apple = one(c.select(prefix="Apple"), "apple")
    return all_of(P.off_table(c.s1, apple), not_held(c.s1, apple))


@task(13)
def sphere_right_50(c: Ctx) -> Check:
    """The sphere ends 50 cm to the right of where it was (within 5 cm, horizontally) and released."""
    sphere = one(c.select(shape="sphere", prefix="Sphere") or c.select(prefix="Sphere"), "sphere")
    return all_of(P.moved_by(c.s0, c.s1, sphere, (0.5, 0.0)), not_held(c.s1, sphere))


@task(14)
def smallest_then_largest_cube(c: Ctx) -> Check:
    """The gripper ends over the largest cube (within 5 cm horizontally, at most 25 cm above its top) and, by
    the executed program, was over the smallest cube before that."""
    cubes = _by_size(c, _cubes(c))
    small, large = cubes[0], cubes[-1]
    g = c.s1["gripper"]["position"]
    p = c.s1["objects"][large]["position"]
    d, h = xy_dist(g, p), g[2] - P.top(c.s1, large)
    end = Check(d <= 0.05 and -0.02 <= h <= 0.25,
                f"gripper ends {d * 100:.1f} cm beside and {h * 100:.1f} cm above the top of {large}")
    sp = c.s0["objects"][small]["position"]
    visits = [w.index for w in gripper_path(c)
              if xy_dist(w.position, sp) <= 0.05 and -0.02 <= w.position[2] - P.top(c.s0, small) <= 0.25]
    first = Check(bool(visits), f"the program {'went' if visits else 'never went'} over {small} first")
    return all_of(end, first)


@task(15)
def gripper_diamond(c: Ctx) -> Check:
    """The executed program's last four gripper moves go down-right, down-left, up-left, up-right (each
    about 20 cm, counted as 20 cm per axis or 20 cm along the diagonal, within 5 cm per axis), and the gripper
    ends where it started (within 3 cm)."""
    moves = [w for w in gripper_path(c) if w.function in ("move_to_position", "move_to_object")]
    start = tuple(map(float, c.s0["gripper"]["position"]))
    points = [start] + [w.position for w in moves]
    if len(points) < 5:
        return failed(f"the program made {len(moves)} gripper moves, four are needed")
    legs = [tuple(b[i] - a[i] for i in range(3)) for a, b in itertools.pairwise(points[-5:])]
    want = [(+1, -1), (-1, -1), (-1, +1), (+1, +1)]  # (x sign, z sign) per leg
    bad = []
    for k, (leg, (sx, sz)) in enumerate(zip(legs, want), start=1):
        ok = any(abs(leg[0] - sx * m) <= 0.05 and abs(leg[2] - sz * m) <= 0.05 and abs(leg[1]) <= 0.05
                 for m in (0.2, 0.2 / math.sqrt(2)))
        if not ok:
            bad.append(f"leg {k} moved ({leg[0]:+.2f}, {leg[1]:+.2f}, {leg[2]:+.2f})")
    end = c.s1["gripper"]["position"]
    back = math.dist(end, start)
    return all_of(Check(not bad, "; ".join(bad) or "the four legs have the asked directions"),
                  Check(back <= 0.03, f"gripper ends {back * 100:.1f} cm from where it started"))


@task(16)
def clear_table(c: Ctx) -> Check:
    """Every graspable object ends off the table."""
    objs = need(c.select(graspable=True), "graspable object")
    return all_of(*(P.off_table(c.s1, o) for o in objs))


@task(17)
def remove_non_food(c: Ctx) -> Check:
    """Every graspable non-food object ends off the table; every food item is still on it (on the table top or
    on something on it), not held."""
    food = set(c.select(category=FOOD))
    others = need([o for o in c.select(graspable=True) if o not in food], "non-food item")
    kept = [P.negate(P.off_table(c.s1, f)) for f in sorted(food)]
    return all_of(*(P.off_table(c.s1, o) for o in others), *kept, *(not_held(c.s1, f) for f in sorted(food)))


@task(18)
def sort_by_shape(c: Ctx) -> Check:
    """Open intent; read as: afterwards the objects are grouped by shape in a row, i.e. ordered along x
    (or along y) every shape's objects form one unbroken run, all on the table, and that was not already so
    at the start (something had to be sorted)."""
    objs = need(c.select(graspable=True), "graspable object")
    shape = {o: str(c.attrs(o).get("shape", "")) for o in objs}

    def grouped(s, axis: int) -> bool:
        order = sorted(objs, key=lambda o: s["objects"][o]["position"][axis])
        runs = [k for k, _ in itertools.groupby(shape[o] for o in order)]
        return len(runs) == len(set(runs))

    before = grouped(c.s0, 0) or grouped(c.s0, 1)
    after_x, after_y = grouped(c.s1, 0), grouped(c.s1, 1)
    on = [P.negate(P.off_table(c.s1, o)) for o in objs]
    axis = "x" if after_x else "y" if after_y else None
    return all_of(Check(axis is not None, f"objects {'are grouped by shape along ' + axis if axis else 'are not grouped by shape along x or y'}"),
                  Check(not before, "the start was not already grouped" if not before else "the start was already grouped by shape"),
                  *on)


@task(19)
def stack_cubes(c: Ctx) -> Check:
    """All the cubes form one stack (in any order), none held."""
    cubes = _cubes(c)
    return all_of(P.stacked(c.s1, cubes), *(not_held(c.s1, x) for x in cubes))


@task(20)
def warm_together(c: Ctx) -> Check:
    """Open intent; read as: the warm-coloured objects (red, orange, yellow, pink) end as one cluster: linking
    two when their boxes are within 6 cm, they are all connected; all rest on the table (or on each other), none
    held; and they were not one cluster at the start."""
    warm = need(c.select(color=WARM, graspable=True), "warm-coloured object")

    def connected(s) -> bool:
        seen, todo = {warm[0]}, [warm[0]]
        while todo:
            a = todo.pop()
            for b in warm:
                if b not in seen and P.gap(s, a, b) <= NEXT_TO:
                    seen.add(b)
                    todo.append(b)
        return len(seen) == len(warm)

    after = connected(c.s1)
    return all_of(Check(after, f"{', '.join(warm)} {'form' if after else 'do not form'} one group "
                               f"(gaps within {NEXT_TO * 100:.0f} cm)"),
                  Check(not connected(c.s0), "they were not together at the start"),
                  *(P.negate(P.off_table(c.s1, w)) for w in warm), *(not_held(c.s1, w) for w in warm))
