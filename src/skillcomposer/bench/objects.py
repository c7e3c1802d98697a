"""Success checks for the Objects scene, prompts 1-20. Each docstring is the reading the check implements."""

from __future__ import annotations

import itertools
import math

from ..sim import predicates as P
from ..sim.predicates import Check, all_of
from .checks import (
    FOOD,
    FRUIT,
    NEXT_TO,
    Ctx,
    TaskTable,
    failed,
    moved,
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
    (left/right) or along y (near/far), having moved at least 20 cm (from start to end)."""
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
    """The banana that was rightmost at the start was moved (the "move" reading) and ends left of the can and
    resting on the table."""
    banana = P.rightmost(c.s0, need(P.matching(c.s0, "banana"), "banana"))
    can = one(c.select(shape=("cylinder", "cylindrical")), "can")
    return all_of(P.left_of(c.s1, banana, can), P.on_table(c.s1, banana), moved(c, banana))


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
    """The orange was moved (the "move" reading) and ends resting on the table with its centre within 6 cm
    (horizontally) of the table's centre."""
    orange = one(c.select(prefix="Orange"), "orange")
    cx, cy = table_centre(c.s1)
    d = xy_dist(c.s1["objects"][orange]["position"], (cx, cy))
    return all_of(P.on_table(c.s1, orange), Check(d <= 0.06, f"{orange} is {d * 100:.1f} cm from the centre"),
                  moved(c, orange))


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
    """The sphere was picked up and carried 50 cm to the right: in the last recorded state in which the closed
    gripper still held it (the moment before the release) its centre was 50 cm right of where it started
    (within 5 cm, horizontally); and it ends released. Was: the sphere *ends* 50 cm to the right. The prompt
    orders three acts of the robot -- pick up, move it 50 cm, then release it -- so the 50 cm belongs to the
    move, done while holding; it asks for a release, not a placing, and says nothing of where a ball comes to
    rest after it is let go (a ball released in the air rolls on: the seed's replayed programs release it at
    +49.9 cm and it stops at +66.6 cm). Moving it too little and letting it roll the rest is still a failure."""
    sphere = one(c.select(shape="sphere", prefix="Sphere") or c.select(prefix="Sphere"), "sphere")
    carried = [s for s in c.timeline if P.held(s, sphere) and not (s.get("gripper") or {}).get("open", False)]
    if not carried:
        return all_of(failed(f"{sphere} was never picked up"), not_held(c.s1, sphere))
    return all_of(P.moved_by(c.s0, carried[-1], sphere, (0.5, 0.0)), not_held(c.s1, sphere))


@task(14)
def smallest_then_largest_cube(c: Ctx) -> Check:
    """"Move to" an object: the gripper is over it, within 5 cm horizontally and between 2 cm below and 25 cm
    above its top. The gripper ends over the largest cube, and at some earlier time it was over the smallest."""
    cubes = _by_size(c, _cubes(c))
    small, large = cubes[0], cubes[-1]
    end = _over(c.s1, large)
    i = c.first(lambda s: _over(s, small))
    last = len(c.timeline) - 1
    first = Check(i is not None and i < last, f"the gripper {'was' if i is not None and i < last else 'was never'} "
                                              f"over {small} before the end")
    return all_of(end, first)


def _over(s, name: str) -> Check:
    g = s["gripper"]["position"]
    d, h = xy_dist(g, s["objects"][name]["position"]), g[2] - P.top(s, name)
    return Check(d <= 0.05 and -0.02 <= h <= 0.25, f"gripper is {d * 100:.1f} cm beside and {h * 100:.1f} cm "
                                                    f"above the top of {name}")


DIAMOND = ((+1, -1), (-1, -1), (-1, +1), (+1, +1))  # (x sign, z sign) of each leg, in the prompt's order


@task(15)
def gripper_diamond(c: Ctx) -> Check:
    """Read on the gripper's recorded path: starting from where it was, it passes (in this order) the corners
    of the diamond the four legs make -- down-right, down-left, up-left, up-right, each about 20 cm, read as
    20 cm per axis or 20 cm along the diagonal -- each within 5 cm per axis, and ends where it started (within
    3 cm). Was: read from the program's last four moves, which passed with nothing moved when the moves
    failed; a gripper movement is what the world shows the gripper doing."""
    start = tuple(map(float, c.s0["gripper"]["position"]))
    path = [tuple(map(float, s["gripper"]["position"])) for s in c.timeline]
    tries = []
    for m in (0.2, 0.2 / math.sqrt(2)):
        corners, p = [], start
        for sx, sz in DIAMOND:
            p = (p[0] + sx * m, p[1], p[2] + sz * m)
            corners.append(p)
        at, hit = 0, []
        for k, corner in enumerate(corners):
            nxt = next((i for i in range(at + 1, len(path))
                        if all(abs(path[i][a] - corner[a]) <= 0.05 for a in range(3))), None)
            if nxt is None:
                break
            hit.append(k)
            at = nxt
        tries.append((len(hit), m))
        if len(hit) == 4:
            break
    n, m = max(tries)
    back = math.dist(path[-1], start)
    return all_of(Check(n == 4, f"the gripper passed {n} of the 4 corners in order (legs of {m * 100:.0f} cm)"),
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
    """Open intent; read as: the objects end grouped by shape on the table -- each shape's objects stand
    together (linked by the "next to" reading, box gaps of at most 6 cm, among themselves), the groups' areas
    (the xy rectangles around each group's boxes) do not overlap, so no group is mixed with another, all rest on
    the table or on each other, none held; and that was not already so at the start. Was: an unbroken run per
    shape along x or y, which three moves produce with the table still mixed (a 1-D order of objects spread
    over the whole table is not a sorted table)."""
    objs = need(c.select(graspable=True), "graspable object")
    groups: dict[str, list[str]] = {}
    for o in objs:
        groups.setdefault(str(c.attrs(o).get("shape", "")), []).append(o)
    before, after = _sorted_by_shape(c.s0, groups), _sorted_by_shape(c.s1, groups)
    return all_of(after, Check(not before, "the start was not already grouped" if not before
                               else "the start was already grouped by shape"),
                  *(P.negate(P.off_table(c.s1, o)) for o in objs), *(not_held(c.s1, o) for o in objs))


def _sorted_by_shape(s, groups: dict[str, list[str]]) -> Check:
    for shape, names in groups.items():
        if not _linked(s, names):
            return failed(f"the {shape} objects ({', '.join(names)}) do not stand together")
    areas = {shape: _area(s, names) for shape, names in groups.items()}
    for (a, ra), (b, rb) in itertools.combinations(areas.items(), 2):
        overlap = min(ra[2], rb[2]) - max(ra[0], rb[0]), min(ra[3], rb[3]) - max(ra[1], rb[1])
        if min(overlap) > 0.005:
            return failed(f"the {a} and the {b} groups overlap ({overlap[0] * 100:.1f} x {overlap[1] * 100:.1f} cm)")
    return passed(f"grouped by shape: {'; '.join(', '.join(n) for n in groups.values())}")


def _linked(s, names: list[str]) -> bool:
    """The objects are connected by next-to links (gaps of at most NEXT_TO between boxes)."""
    seen, todo = {names[0]}, [names[0]]
    while todo:
        a = todo.pop()
        for b in names:
            if b not in seen and P.gap(s, a, b) <= NEXT_TO:
                seen.add(b)
                todo.append(b)
    return len(seen) == len(names)


def _area(s, names: list[str]) -> tuple[float, float, float, float]:
    """(x_lo, y_lo, x_hi, y_hi) around the objects' (yawed) boxes."""
    box = [(P.position(s, n), P.half_extents(s, n)) for n in names]
    return (min(p[0] - h[0] for p, h in box), min(p[1] - h[1] for p, h in box),
            max(p[0] + h[0] for p, h in box), max(p[1] + h[1] for p, h in box))


@task(19)
def stack_cubes(c: Ctx) -> Check:
    """All the cubes form one stack (in any order), none held."""
    cubes = _cubes(c)
    return all_of(P.stacked(c.s1, cubes), *(not_held(c.s1, x) for x in cubes))


@task(20)
def warm_together(c: Ctx) -> Check:
    """Open intent; read as: the warm-coloured objects (red, orange, yellow, pink) end "next to each other" as
    one group: linked by the next-to reading (box gaps of at most 6 cm), they are all connected; all rest on the
    table (or on each other), none held; and they were not one group at the start."""
    warm = need(c.select(color=WARM, graspable=True), "warm-coloured object")
    after = _linked(c.s1, warm)
    return all_of(Check(after, f"{', '.join(warm)} {'form' if after else 'do not form'} one group "
                               f"(gaps within {NEXT_TO * 100:.0f} cm)"),
                  Check(not _linked(c.s0, warm), "they were not together at the start"),
                  *(P.negate(P.off_table(c.s1, w)) for w in warm), *(not_held(c.s1, w) for w in warm))
