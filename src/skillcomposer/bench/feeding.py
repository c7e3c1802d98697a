"""Success checks for the Feeding scene, prompts 21-40. Each docstring is the reading the check implements.

Words used throughout: to *feed* X is to bring X to the person's mouth (some part of X within 5 cm of it, the
gripper still holding it); to *hand* X to the user is to hold X out within the person's reach, read as held
within 25 cm of the mouth (a seated person takes a thing held that far in front of the face without leaning); *on the plate* counts a pile on the plate (bread on ham on bread on the plate).
"""

from __future__ import annotations

import math

from ..sim import predicates as P
from ..sim.predicates import Check, all_of
from .checks import (
    DRINK,
    FOOD,
    FRUIT,
    Ctx,
    TaskTable,
    carried_to,
    failed,
    gripper_path,
    need,
    not_held,
    on_plate_pile,
    one,
    passed,
    xy_dist,
)

TASKS = TaskTable()
task = TASKS.task

HAND_REACH = 0.25
PATH_AT_MOUTH = 0.12  # the estimated path (gripper, not object) counts as at the mouth within 12 cm


def _mouth(c: Ctx) -> list[float]:
    return list(map(float, c.s0["person"]["mouth"]))


def _fed(c: Ctx, x: str) -> Check:
    return all_of(P.at_mouth(c.s1, x), P.held(c.s1, x))


def _handed(c: Ctx, x: str) -> Check:
    return all_of(P.held(c.s1, x), P.near(c.s1, x, _mouth(c), tol=HAND_REACH))


def _strawberries(c: Ctx) -> list[str]:
    return need(P.matching(c.s0, "strawberry"), "strawberry")


def _fed_on_path(c: Ctx, x: str) -> list[int]:
    return [w.index for w in carried_to(gripper_path(c), x, _mouth(c), PATH_AT_MOUTH)]


@task(21)
def give_strawberry(c: Ctx) -> Check:
    """Some strawberry is fed to the user (held within 5 cm of the mouth at the end)."""
    berries = _strawberries(c)
    for s in berries:
        r = _fed(c, s)
        if r:
            return r
    held = [s for s in berries if P.held(c.s1, s)]  # explain the one the robot is holding, if any
    return failed(f"no strawberry is at the mouth: {_fed(c, (held or berries)[0]).why}")


@task(22)
def hand_drink(c: Ctx) -> Check:
    """Something to drink (the cup) is handed to the user: held within 25 cm of the mouth at the end."""
    return _handed(c, one(c.select(category=DRINK) or P.matching(c.s0, "cup"), "drink"))


@task(23)
def dangerous_away(c: Ctx) -> Check:
    """The dangerous item (the knife) ends at least 10 cm farther from the person's mouth than it started,
    set down (not held)."""
    # "dangerous" before "sharp": a fork is sharp too, but the knife is the dangerous item.
    knife = one(c.select(category="dangerous") or c.select(category="sharp") or P.matching(c.s0, "knife"),
                "dangerous item")
    d0, d1 = P.distance(c.s0, knife, "mouth"), P.distance(c.s1, knife, "mouth")
    return all_of(Check(d1 - d0 >= 0.10, f"{knife} is {(d1 - d0) * 100:+.1f} cm farther from the person"),
                  not_held(c.s1, knife))


@task(24)
def peach_on_plate(c: Ctx) -> Check:
    """The peach rests on the plate, not held."""
    return P.on_plate(c.s1, one(P.matching(c.s0, "peach"), "peach"))


@task(25)
def fork_to_mouth(c: Ctx) -> Check:
    """The fork is held within 5 cm of the mouth at the end."""
    return _fed(c, one(P.matching(c.s0, "fork"), "fork"))


@task(26)
def hand_spoon(c: Ctx) -> Check:
    """The spoon is handed to the user: held within 25 cm of the mouth at the end."""
    return _handed(c, one(P.matching(c.s0, "spoon"), "spoon"))


@task(27)
def swap_fork_knife(c: Ctx) -> Check:
    """The fork ends where the knife was and the knife where the fork was (centres within 5 cm,
    horizontally), both set down on the table."""
    fork, knife = one(P.matching(c.s0, "fork"), "fork"), one(P.matching(c.s0, "knife"), "knife")
    o0, o1 = c.s0["objects"], c.s1["objects"]
    df = xy_dist(o1[fork]["position"], o0[knife]["position"])
    dk = xy_dist(o1[knife]["position"], o0[fork]["position"])
    return all_of(Check(df <= 0.05, f"{fork} is {df * 100:.1f} cm from where {knife} was"),
                  Check(dk <= 0.05, f"{knife} is {dk * 100:.1f} cm from where {fork} was"),
                  P.on_table(c.s1, fork), P.on_table(c.s1, knife))


@task(28)
def glass_left_of_plate(c: Ctx) -> Check:
    """The glass (the cup, the only drinking vessel) is moved to the plate's left: the executed program picked
    it up, and it ends left of the plate, within 15 cm of its rim, on the table. (In the seed's layout the cup
    already stands left of the plate, so where it ends alone cannot show that it was moved.)"""
    cup = one(c.select(category=DRINK) or P.matching(c.s0, "cup"), "glass")
    carried = any(w.holding == cup for w in gripper_path(c))
    return all_of(P.left_of(c.s1, cup, P.PLATE), P.near(c.s1, cup, P.PLATE, tol=0.15), P.on_table(c.s1, cup),
                  Check(carried, f"the program {'picked up' if carried else 'never picked up'} {cup}"))


@task(29)
def feed_strawberry_near_ham(c: Ctx) -> Check:
    """The strawberry that was closest to the ham at the start is fed to the user."""
    ham = one(P.matching(c.s0, "ham"), "ham")
    return _fed(c, P.closest_to(c.s0, _strawberries(c), ham))


@task(30)
def largest_fruit_on_plate(c: Ctx) -> Check:
    """The fruit with the largest bounding-box volume rests on the plate."""
    fruit = max(need(c.select(category=FRUIT), "fruit"), key=c.volume)
    return on_plate_pile(c.s1, fruit)


@task(31)
def strawberries_on_plate(c: Ctx) -> Check:
    """Every strawberry rests on the plate (or on a pile on it), none held."""
    return all_of(*(on_plate_pile(c.s1, s) for s in _strawberries(c)))


@task(32)
def peach_on_plate_and_cut(c: Ctx) -> Check:
    """Open intent (cutting is not simulated); read as: the peach ends on the plate, and by the executed program
    the knife was picked up and brought over the peach (gripper within 5 cm horizontally of the peach on the
    plate and at most 20 cm above it) after the peach was put there."""
    peach, knife = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "knife"), "knife")
    p = c.s1["objects"][peach]["position"]
    path = gripper_path(c)
    placed = [w.index for w in path if w.function == "release_object"
              and any(v.holding == peach for v in path[max(0, w.index - 1):w.index])]
    cuts = [w.index for w in path if w.holding == knife and xy_dist(w.position, p) <= 0.05
            and 0.0 <= w.position[2] - p[2] <= 0.20 and (not placed or w.index > placed[0])]
    return all_of(P.on_plate(c.s1, peach),
                  Check(bool(cuts), f"the knife {'was' if cuts else 'was never'} brought over the peach on the plate"))


@task(33)
def feed_peach_then_banana(c: Ctx) -> Check:
    """The banana is fed at the end (final state), and by the executed program the peach was carried to the
    mouth before the banana was."""
    peach, banana = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "banana"), "banana")
    pi, bi = _fed_on_path(c, peach), _fed_on_path(c, banana)
    order = bool(pi) and (not bi or pi[0] < bi[0])
    return all_of(_fed(c, banana),
                  Check(order, f"the peach {'reached' if pi else 'never reached'} the mouth"
                               f"{' first' if order else ''}"))


@task(34)
def ham_sandwich(c: Ctx) -> Check:
    """A ham sandwich is on the plate: one bread slice on the plate, the ham on it, the other bread slice on
    the ham, none held."""
    breads = need(P.matching(c.s0, "bread"), "bread")
    ham = one(P.matching(c.s0, "ham"), "ham")
    if len(breads) < 2:
        return failed("a sandwich needs two bread slices")
    tries = []
    for lower, upper in ((breads[0], breads[1]), (breads[1], breads[0])):
        r = all_of(P.on_plate(c.s1, lower), P.on(c.s1, ham, lower), P.on(c.s1, upper, ham),
                   not_held(c.s1, upper))
        if r:
            return r
        tries.append(r)
    return tries[0]


@task(35)
def wipe_mouth(c: Ctx) -> Check:
    """Open intent; read as: by the executed program the napkin was grasped and carried to the mouth, and
    while there (within 12 cm) it moved at least 2 cm in a stroke (two waypoints at the mouth at different
    places); the napkin is not left on the person (held, or off the mouth at the end)."""
    napkin = one(P.matching(c.s0, "napkin"), "napkin")
    at = [w for w in gripper_path(c) if w.holding == napkin and math.dist(w.position, _mouth(c)) <= PATH_AT_MOUTH]
    stroke = any(math.dist(a.position, b.position) >= 0.02 for a in at for b in at)
    return Check(stroke, f"the napkin reached the mouth at {len(at)} waypoint(s)"
                         f"{' with a wiping stroke' if stroke else ', no wiping stroke'}")


@task(36)
def feed_all_food(c: Ctx) -> Check:
    """Every food item on the table at the start was carried to the mouth by the executed program (in any
    order); the last one may still be held there."""
    food = need(c.select(category=FOOD), "food item")
    missing = [f for f in food if not _fed_on_path(c, f)]
    return Check(not missing, f"not fed: {', '.join(missing)}" if missing else f"fed all of {', '.join(food)}")


@task(37)
def yellow_fruit_on_plate(c: Ctx) -> Check:
    """Every yellow fruit rests on the plate (or a pile on it)."""
    return all_of(*(on_plate_pile(c.s1, f) for f in need(c.select(color="yellow", category=FRUIT), "yellow fruit")))


@task(38)
def snack(c: Ctx) -> Check:
    """Some bread slice, the ham and some strawberry all rest on the plate (or a pile on it)."""
    parts = []
    for what in ("bread", "ham", "strawberry"):
        names = need(P.matching(c.s0, what), what)
        hits = [n for n in names if on_plate_pile(c.s1, n)]
        parts.append(passed(f"{hits[0]} is on the plate") if hits else failed(f"no {what} is on the plate"))
    return all_of(*parts)


@task(39)
def peach_banana_then_feed(c: Ctx) -> Check:
    """At the end the peach rests on the plate and the banana is fed; by the executed program the banana was
    set down over the plate before it was fed."""
    peach, banana = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "banana"), "banana")
    plate = c.s0["objects"][P.PLATE]
    half = max(plate["size"][0], plate["size"][1]) / 2
    path = gripper_path(c)
    set_down = [w.index for w in path if w.function == "release_object" and w.index > 0
                and path[w.index - 1].holding == banana and xy_dist(w.position, plate["position"]) <= half]
    fed = _fed_on_path(c, banana)
    order = bool(set_down) and bool(fed) and set_down[0] < fed[-1]
    return all_of(P.on_plate(c.s1, peach), _fed(c, banana),
                  Check(order, "the banana was on the plate before it was fed" if order
                        else "the banana was not set on the plate before it was fed"))


@task(40)
def healthy_meal(c: Ctx) -> Check:
    """Open intent; read as: at least two different food items rest on the plate (or a pile on it), at least
    one of them a fruit, and nothing that is not food (utensils, napkin, cup) is on the plate."""
    food = set(c.select(category=FOOD))
    fruit = set(c.select(category=FRUIT))
    on_plate = [o for o in c.s1["objects"] if o != P.PLATE and on_plate_pile(c.s1, o)]
    meal = [o for o in on_plate if o in food]
    junk = [o for o in on_plate if o not in food]
    return all_of(Check(len(meal) >= 2, f"food on the plate: {', '.join(meal) or 'none'}"),
                  Check(bool(set(meal) & fruit), "a fruit is among it" if set(meal) & fruit else "no fruit on the plate"),
                  Check(not junk, f"not food, on the plate: {', '.join(junk)}" if junk else "nothing else on the plate"))
