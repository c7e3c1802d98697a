"""Success checks for the Feeding scene, prompts 21-40. Each docstring is the reading the check implements.

The verbs are read as bench/data/readings.yaml writes them down once: to give / hand / feed / serve X is that the person
holds X or the gripper holds X with some part of it within 5 cm of the mouth (`given`); "put X up to the mouth"
is the second half alone; "put X on the plate" counts a pile on the plate (bread on ham on bread on the plate);
"away from the person" is 10 cm farther from the mouth. Events in time ("first ... then", wiping, cutting) are
read on the recorded trajectory, never on the program.
"""

from __future__ import annotations

import itertools
import math

from ..sim import predicates as P
from ..sim.predicates import Check, all_of
from .checks import (
    AWAY,
    CUT_REACH,
    DRINK,
    FOOD,
    FRUIT,
    WIPE_REACH,
    WIPE_STROKE,
    Ctx,
    TaskTable,
    at_mouth_held,
    failed,
    given,
    moved,
    need,
    not_held,
    on_plate_pile,
    one,
    passed,
    xy_dist,
)

TASKS = TaskTable()
task = TASKS.task

def _strawberries(c: Ctx) -> list[str]:
    return need(P.matching(c.s0, "strawberry"), "strawberry")


def _given_first(c: Ctx, x: str, after: int = -1) -> int | None:
    """Timeline index of the first state (after `after`) in which x is given to the person."""
    return c.first(lambda s: given(s, x), after)


@task(21)
def give_strawberry(c: Ctx) -> Check:
    """Some strawberry is given to the user at the end (the give reading)."""
    berries = _strawberries(c)
    for s in berries:
        r = given(c.s1, s)
        if r:
            return r
    held = [s for s in berries if P.held(c.s1, s)]  # explain the one the robot is holding, if any
    return failed(f"no strawberry is given: {given(c.s1, (held or berries)[0]).why}")


@task(22)
def hand_drink(c: Ctx) -> Check:
    """Something to drink (the cup) is handed to the user at the end (the give reading). Was: held within 25 cm
    of the mouth. "Hand" and "give" mean the same act, and a held cup 25 cm from a person who is fed is not in
    their hands; a person who takes it is (the hand-over), so both verbs get one reading."""
    return given(c.s1, one(c.select(category=DRINK) or P.matching(c.s0, "cup"), "drink"))


@task(23)
def dangerous_away(c: Ctx) -> Check:
    """The dangerous item (the knife) is moved away from the person: it ends at least 10 cm farther from the
    mouth than it started, set down (not held)."""
    # "dangerous" before "sharp": a fork is sharp too, but the knife is the dangerous item.
    knife = one(c.select(category="dangerous") or c.select(category="sharp") or P.matching(c.s0, "knife"),
                "dangerous item")
    d0, d1 = P.distance(c.s0, knife, "mouth"), P.distance(c.s1, knife, "mouth")
    return all_of(Check(d1 - d0 >= AWAY, f"{knife} is {(d1 - d0) * 100:+.1f} cm farther from the person"),
                  not_held(c.s1, knife))


@task(24)
def peach_on_plate(c: Ctx) -> Check:
    """The peach is put on the plate: it rests on the plate (or a pile on it) at the end, not held (the "put on"
    reading every plate prompt uses; was: directly on the plate only)."""
    return on_plate_pile(c.s1, one(P.matching(c.s0, "peach"), "peach"))


@task(25)
def fork_to_mouth(c: Ctx) -> Check:
    """The fork is put up to the mouth: held by the gripper with some part within 5 cm of the mouth at the end."""
    return at_mouth_held(c.s1, one(P.matching(c.s0, "fork"), "fork"))


@task(26)
def hand_spoon(c: Ctx) -> Check:
    """The spoon is handed to the user at the end (the give reading; was: within 25 cm, as prompt 22)."""
    return given(c.s1, one(P.matching(c.s0, "spoon"), "spoon"))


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
    """The glass (the cup, the only drinking vessel) is moved to the plate's left (the "move" reading: it was
    picked up or displaced at some time), and it ends left of the plate, within 15 cm of its rim, on the table.
    (In the seed's layout the cup already stands left of the plate, so where it ends alone cannot show that it
    was moved.)"""
    cup = one(c.select(category=DRINK) or P.matching(c.s0, "cup"), "glass")
    return all_of(P.left_of(c.s1, cup, P.PLATE), P.near(c.s1, cup, P.PLATE, tol=0.15), P.on_table(c.s1, cup),
                  moved(c, cup))


@task(29)
def feed_strawberry_near_ham(c: Ctx) -> Check:
    """The strawberry that was closest to the ham at the start is fed to the user at the end (the give
    reading)."""
    ham = one(P.matching(c.s0, "ham"), "ham")
    return given(c.s1, P.closest_to(c.s0, _strawberries(c), ham))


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
    """Open intent (cutting is not simulated); read as: the peach ends on the plate, and at some time while the
    peach rested on the plate the gripper held the knife with its box within 3 cm of the peach's box (the blade
    at the peach). Was: the program's estimated gripper path within 20 cm above the peach, which a knife held
    over the plate satisfies without touching anything; cutting needs the blade at the fruit."""
    peach, knife = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "knife"), "knife")
    cut = c.first(lambda s: bool(on_plate_pile(s, peach)) and bool(P.held(s, knife))
                  and P.gap(s, knife, peach) <= CUT_REACH)
    return all_of(on_plate_pile(c.s1, peach),
                  Check(cut is not None, f"the knife {'was' if cut is not None else 'was never'} brought to the "
                                         f"peach on the plate"))


@task(33)
def feed_peach_then_banana(c: Ctx) -> Check:
    """The peach is given to the user (the give reading) at some time, and the banana after that (at a later
    state on the recorded trajectory or at the end). Was: estimated from the program, and the banana had to be
    fed at the end; "feed ... then" asks for the two feedings in order, not for where the banana is left."""
    peach, banana = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "banana"), "banana")
    pi = _given_first(c, peach)
    if pi is None:
        return failed(f"the peach was never given to the user: {given(c.s1, peach).why}")
    bi = _given_first(c, banana, after=pi)
    return Check(bi is not None, "the peach, then the banana was given to the user" if bi is not None
                 else f"the peach was given, the banana not after it: {given(c.s1, banana).why}")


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
    """Open intent; read on the recorded trajectory as: the gripper held the napkin while it touched the
    person or came within 2 cm of the mouth, and while there it moved back and forth (at least 2 cm one way,
    then at least 2 cm back). Was: the program's gripper path within 12 cm of the mouth, which a napkin held
    in the air in front of the face passes; wiping a mouth needs the cloth at the lips."""
    napkin = one(P.matching(c.s0, "napkin"), "napkin")

    def at_lips(s) -> bool:
        touching = napkin in ((s.get("person") or {}).get("touching") or [])
        return bool(P.held(s, napkin)) and (touching or P.gap(s, napkin, P.position(s, "mouth")) <= WIPE_REACH)

    at = [P.position(s, napkin) for s in c.timeline if at_lips(s)]
    stroke = any(math.dist(a, b) >= WIPE_STROKE and math.dist(b, d) >= WIPE_STROKE
                 and math.dist(a, d) <= math.dist(a, b) - WIPE_STROKE / 2
                 for a, b, d in itertools.combinations(at, 3))
    return Check(stroke, f"the napkin was at the lips in {len(at)} recorded state(s)"
                         f"{' with a back-and-forth stroke' if stroke else ', no back-and-forth stroke'}")


@task(36)
def feed_all_food(c: Ctx) -> Check:
    """Every food item on the table at the start was given to the user (the give reading) at some time on the
    recorded trajectory or at the end, in any order. Was: estimated from the program, with the gripper (not the
    food) within 12 cm of the mouth; now the same reading and distance as every other feeding prompt."""
    food = need(c.select(category=FOOD), "food item")
    missing = [f for f in food if _given_first(c, f) is None]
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
    """The peach is on the plate at the end; the banana rested on the plate (or a pile on it) at some time and
    was given to the user (the give reading) at a later time. Was: read from the program's release over the
    plate; a release over the plate from which the banana rolls off is not "put on the plate"."""
    peach, banana = one(P.matching(c.s0, "peach"), "peach"), one(P.matching(c.s0, "banana"), "banana")
    plated = c.first(lambda s: on_plate_pile(s, banana))
    fed = _given_first(c, banana, after=plated) if plated is not None else None
    order = Check(fed is not None, "the banana was on the plate, then given to the user" if fed is not None else
                  "the banana was not on the plate before it was given" if plated is None else
                  "the banana was on the plate but not given to the user after")
    return all_of(on_plate_pile(c.s1, peach), order)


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
