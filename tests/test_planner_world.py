"""End to end in the simulator: the offline planner's programs run in the real World, judged by sim.predicates.

Slow (real physics): marked `slow`, run in CI. Each case is the seed's example prompt or one of two rephrasings.
"""

from __future__ import annotations

import pytest

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.sim import predicates as P
from skillcomposer.sim.world import World

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


def run(planner, env, text):
    world = World(env)
    info, s0 = world.get_info(), world.state()
    r = planner.interpret(text, info)
    assert r.refusal is None, r.refusal
    result = world.run(r.program)
    return s0, world.state(), result, r


def yellow_fruit_held(s0, s1):
    holding = s1["gripper"]["holding"]
    return P.all_of(P.Check(holding in ("Banana1", "Banana2"), f"holding {holding} (the yellow fruits are bananas)"),
                    P.held(s1, holding or "Banana1"))


def banana_left_of_can(s0, s1):
    right = P.rightmost(s0, P.matching(s0, "banana"))
    return P.all_of(P.left_of(s1, right, "Can"), P.on_table(s1, right))


def sphere_moved_right(s0, s1):
    return P.all_of(P.moved_by(s0, s1, "Sphere", (0.5, 0.0)), P.negate(P.held(s1, "Sphere")))


def cubes_stacked(s0, s1):
    return P.stacked(s1, ["Cube1", "Cube2", "Cube3"])


def fork_at_mouth(s0, s1):
    return P.all_of(P.at_mouth(s1, "Fork"), P.held(s1, "Fork"))


def banana_fed_peach_down(s0, s1):
    return P.all_of(P.at_mouth(s1, "Banana"), P.negate(P.held(s1, "Peach")), P.on_table(s1, "Peach"))


CASES = [
    ("objects", "Grab a yellow fruit", yellow_fruit_held),
    ("objects", "Pick up any yellow fruit", yellow_fruit_held),
    ("objects", "Could you take one of the yellow fruits?", yellow_fruit_held),
    ("objects", "Move rightmost banana to the left of the can", banana_left_of_can),
    ("objects", "Put the banana on the far right to the left of the can", banana_left_of_can),
    ("objects", "Place the rightmost banana left of the can", banana_left_of_can),
    ("objects", "Pick up the sphere, move it to the right 50cm, then release it", sphere_moved_right),
    ("objects", "Grab the ball, then move it 50 cm to the right and let go of it", sphere_moved_right),
    ("objects", "Lift the sphere, shift it right by 0.5 m and then release it", sphere_moved_right),
    ("objects", "Stack all the cubes", cubes_stacked),
    ("objects", "Pile up the blocks", cubes_stacked),
    ("objects", "Please stack every cube", cubes_stacked),
    ("feeding", "Put the fork up to the user's mouth", fork_at_mouth),
    ("feeding", "Bring the fork to the person's mouth", fork_at_mouth),
    ("feeding", "Hold the fork up to the user's lips", fork_at_mouth),
    ("feeding", "Feed the peach first and then the banana to the user", banana_fed_peach_down),
    ("feeding", "Give the user the peach, then the banana", banana_fed_peach_down),
    ("feeding", "First feed the peach to the person, after that feed them the banana", banana_fed_peach_down),
]


@pytest.mark.parametrize("env,text,check", CASES, ids=[c[1] for c in CASES])
def test_seed_prompt_in_the_simulator(planner, env, text, check):
    s0, s1, result, r = run(planner, env, text)
    failed = None if result.ok else f"{r.program[result.failed_index]}: {result.results[result.failed_index].reason}"
    verdict = check(s0, s1)
    assert result.ok and verdict, f"{failed or ''} {verdict.why}"


@pytest.mark.parametrize("text", ["Pick up the torch", "Florp the banana", "Move the banana 3 m to the left"])
def test_refused_requests_move_nothing(planner, text):
    world = World("objects")
    before = world.state()
    r = planner.interpret(text, world.get_info())
    assert r.program is None and r.refusal
    assert world.state() == before
