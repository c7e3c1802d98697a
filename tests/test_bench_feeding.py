"""Each Feeding-scene check (prompts 21-40) on states of the real scene: the state a correct program leaves
passes; doing nothing and a plausible wrong program (wrong object, wrong side, wrong order) fail.

The states are built in the real World's model by placing objects and posing the arm by its own IK
(tests/bench_stage.py says how), not by running the programs through the body, whose reach to the mouth and
grasps are being changed in parallel; the slow tests at the end run real programs for a few prompts. Events in
time (fed first, wiped, cut) are read on the trajectory samples the stage records at every step.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from bench_stage import KINDS, Stage, check_case, run_real

from skillcomposer.bench.checks import given
from skillcomposer.bench.tasks import score

FRONT = np.array([0.0, -0.04, 0.0])  # held 4 cm in front of the mouth, on the table's side of the face


@pytest.fixture(scope="module")
def st():
    from skillcomposer.sim.world import World

    return Stage(World("feeding"))


def feed(st, name):
    return st.hold(name, at=st.mouth() + FRONT)


def lifted(st, name):
    return st.hold(name)


def feed_and_put_back(st, name):
    x, y, _ = st.pos(name)
    feed(st, name)
    return st.place(name, x, y)


def wipe(st, name="Napkin", stroke=0.03):
    feed(st, name)
    for dx in (stroke, -stroke, 0.0):
        st.gripper(st.mouth() + FRONT + (dx, 0.0, 0.0))


def cut(st, knife_up=0.04, plated_first=True):
    if plated_first:
        st.place("Peach", on="Plate")
    st.hold("Knife", at=st.pos("Peach") + (0.0, 0.0, knife_up))
    st.place("Knife", -0.087, 0.054)
    if not plated_first:
        st.place("Peach", on="Plate")


FOOD = ("Banana", "Strawberry1", "Strawberry2", "Strawberry3", "Peach", "Ham", "Bread1", "Bread2")


def feed_all(st, names):
    for n in names:
        feed_and_put_back(st, n)


CASES = {
    21: (lambda st: feed(st, "Strawberry2"), [lambda st: lifted(st, "Strawberry2"), lambda st: feed(st, "Peach")]),
    22: (lambda st: feed(st, "Cup"), [lambda st: lifted(st, "Cup"), lambda st: feed(st, "Spoon")]),
    23: (lambda st: st.place("Knife", 0.0, -0.22),
         [lambda st: st.place("Fork", 0.0, -0.22), lambda st: st.place("Knife", 0.0, 0.19),
          lambda st: st.hold("Knife", at=(0.0, -0.22, 0.9))]),
    24: (lambda st: st.place("Peach", on="Plate"),
         [lambda st: st.place("Peach", 0.07, -0.12), lambda st: st.place("Banana", on="Plate")]),
    25: (lambda st: feed(st, "Fork"), [lambda st: feed(st, "Spoon"), lambda st: lifted(st, "Fork")]),
    26: (lambda st: feed(st, "Spoon"), [lambda st: st.place("Spoon", 0.07, 0.19), lambda st: feed(st, "Fork")]),
    27: (lambda st: st.place("Fork", -0.087, 0.054).place("Knife", 0.1795, 0.0615),
         [lambda st: st.place("Fork", -0.087, 0.054).place("Knife", 0.30, -0.15),
          lambda st: st.place("Fork", -0.052, 0.059).place("Spoon", 0.1795, 0.0615)]),
    28: (lambda st: st.hold("Cup").place("Cup", -0.03, -0.02),
         [lambda st: st.hold("Cup").place("Cup", 0.20, -0.05), lambda st: st.hold("Spoon").place("Spoon", -0.03, -0.12)]),
    29: (lambda st: feed(st, "Strawberry3"), [lambda st: feed(st, "Strawberry1")]),
    30: (lambda st: st.place("Banana", on="Plate"), [lambda st: st.place("Peach", on="Plate")]),
    31: (lambda st: st.place("Strawberry1", on="Plate", dx=-0.03).place("Strawberry2", on="Plate")
         .place("Strawberry3", on="Plate", dx=0.03),
         [lambda st: st.place("Strawberry1", on="Plate", dx=-0.03).place("Strawberry2", on="Plate"),
          lambda st: st.place("Strawberry1", on="Plate", dx=-0.03).place("Strawberry2", on="Plate")
          .place("Strawberry3", 0.07, -0.07)]),
    32: (cut, [lambda st: cut(st, knife_up=0.15), lambda st: cut(st, plated_first=False),
               lambda st: st.place("Peach", on="Plate")]),
    33: (lambda st: feed_and_put_back(st, "Peach") and feed(st, "Banana"),
         [lambda st: feed_and_put_back(st, "Banana") and feed(st, "Peach"), lambda st: feed(st, "Banana")]),
    34: (lambda st: st.place("Bread1", on="Plate").place("Ham", on="Bread1").place("Bread2", on="Ham"),
         [lambda st: st.place("Ham", on="Plate").place("Bread1", on="Ham").place("Bread2", on="Bread1"),
          lambda st: st.place("Bread1", on="Plate").place("Ham", on="Bread1")]),
    35: (wipe, [lambda st: feed(st, "Napkin"), lambda st: wipe(st, "Spoon"),
                lambda st: (lifted(st, "Napkin"), st.gripper(st.pos("Napkin") + (-0.05, 0.0, 0.0)),
                            st.gripper(st.pos("Napkin") + (0.05, 0.0, 0.0)))]),  # wiped over the table
    36: (lambda st: feed_all(st, FOOD), [lambda st: feed_all(st, FOOD[:-1])]),
    37: (lambda st: st.place("Banana", on="Plate", dy=-0.03).place("Peach", on="Plate", dy=0.035),
         [lambda st: st.place("Banana", on="Plate"), lambda st: st.place("Peach", on="Plate", dy=0.035)
          .place("Strawberry1", on="Plate", dy=-0.03)]),
    38: (lambda st: st.place("Bread2", on="Plate").place("Ham", on="Bread2")
         .place("Strawberry1", on="Plate", dx=0.045),
         [lambda st: st.place("Bread2", on="Plate").place("Ham", on="Bread2"),
          lambda st: st.place("Bread2", on="Plate").place("Peach", on="Plate", dx=0.045)]),
    39: (lambda st: st.place("Peach", on="Plate", dy=0.035).place("Banana", on="Plate", dy=-0.03)
         and feed(st, "Banana"),
         [lambda st: st.place("Peach", on="Plate", dy=0.035) and feed(st, "Banana"),
          lambda st: st.place("Peach", on="Plate", dy=0.035).place("Banana", on="Plate", dy=-0.03)
          and feed(st, "Peach")]),
    40: (lambda st: st.place("Peach", on="Plate", dx=-0.03).place("Bread1", on="Plate", dx=0.03),
         [lambda st: st.place("Peach", on="Plate", dx=-0.03).place("Knife", on="Plate", dx=0.03),
          lambda st: st.place("Ham", on="Plate", dx=-0.03).place("Bread1", on="Plate", dx=0.03)]),
}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("pid", sorted(CASES))
def test_check_on_real_scene_states(st, pid, kind):
    """correct: the state a correct program leaves passes; nothing: the untouched scene fails; wrong: each
    plausible wrong program's state fails."""
    check_case(st, CASES[pid], pid, kind)

def test_one_give_reading_a_hand_over_counts_as_given(st):
    """give / hand / feed: the person holding the object (the hand-over keys) is given, wherever it is."""
    s = copy.deepcopy(st.reset().end(settle=False))
    assert not given(s, "Cup")
    s["objects"]["Cup"]["held_by_person"] = True
    assert given(s, "Cup") and score(22, st.s0, s, st.info, [])
    s2 = copy.deepcopy(st.s0)
    s2["person"]["holding"] = ["Spoon"]
    assert score(26, st.s0, s2, st.info, []) and not score(25, st.s0, s2, st.info, [])  # "up to the mouth"


def test_one_give_reading_the_same_distance_for_every_give_prompt(st):
    """21 (give), 22 and 26 (hand), 29 (feed): all accept a hold 4 cm in front of the mouth and refuse 12 cm."""
    for pid, name in ((21, "Strawberry2"), (22, "Cup"), (26, "Spoon"), (29, "Strawberry3")):
        st.reset().hold(name, at=st.mouth() + FRONT)
        assert st.score(pid), pid
        st.reset().hold(name, at=st.mouth() + (0.0, -0.14, 0.0))
        assert not st.score(pid), pid


def test_33_order_is_read_on_the_trajectory_not_the_end(st):
    feed_and_put_back(st.reset(), "Peach")
    feed(st, "Banana")
    s1 = st.end()
    assert score(33, st.s0, s1, st.info, st.samples)
    r = score(33, st.s0, s1, st.info, [])  # the same end, nothing recorded in between: the peach was not seen
    assert not r and "peach was never given" in r.why


def test_28_the_cup_already_left_of_the_plate_is_not_moved_by_doing_nothing(st):
    r = st.reset().score(28, settle=False)
    assert not r and "never picked up" in r.why


# ---- real programs through the real primitives (slow: real physics on a shared machine)


@pytest.mark.slow
def test_real_program_peach_on_the_plate(st):
    res, judge = run_real(st, ("grasp_object", {"name": "Peach"}), ("move_to_object", {"name": "Plate"}),
                     ("release_object", {}))
    assert res.ok, res
    assert judge(24) and not judge(30)  # the peach is not the largest fruit
    res, judge = run_real(st, ("grasp_object", {"name": "Strawberry1"}), ("move_to_object", {"name": "Plate"}),
                     ("release_object", {}))
    assert not judge(24)  # the wrong object


@pytest.mark.slow
def test_real_program_the_glass_carried_to_the_plates_left(st):
    res, judge = run_real(st, ("grasp_object", {"name": "Cup"}),
                     ("move_to_object", {"name": "Plate", "offset_x": -0.1, "offset_y": -0.05}),
                     ("release_object", {}))
    assert res.ok, res
    assert judge(28), judge(28).why
    res, judge = run_real(st, ("grasp_object", {"name": "Cup"}),
                     ("move_to_object", {"name": "Plate", "offset_x": 0.12, "offset_y": -0.05}),
                     ("release_object", {}))
    assert not judge(28)  # the wrong side


@pytest.mark.slow
def test_real_program_peach_then_banana_to_the_mouth(st):
    def feed_calls(name):  # 3 cm nearer the face than move_to_object's serving point in front of the mouth
        return [("grasp_object", {"name": name}), ("move_to_object", {"name": "mouth", "offset_y": 0.03})]

    put_down = [("move_to_object", {"name": "Plate"}), ("release_object", {})]
    res, judge = run_real(st, *feed_calls("Peach"), *put_down, *feed_calls("Banana"))
    assert res.ok, res
    assert judge(33), judge(33).why
    assert judge(21) is not None and not judge(21)  # no strawberry
    res, judge = run_real(st, *feed_calls("Banana"), *put_down, *feed_calls("Peach"))  # the wrong order
    assert res.ok, res
    assert not judge(33)
