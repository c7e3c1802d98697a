"""Each Feeding-scene check (prompts 21-40) on a hand-made final state that satisfies it and one that must not."""

from __future__ import annotations

import pytest
from bench_states import MOUTH, Edit, feeding_scene

from skillcomposer.bench.tasks import score
from skillcomposer.program.model import Call

S0, INFO = feeding_scene()
AT_MOUTH = (MOUTH[0], MOUTH[1] + 0.02, MOUTH[2] + 0.02)
IN_REACH = (MOUTH[0], MOUTH[1] + 0.10, MOUTH[2])


def check(pid, s1, calls=None):
    return score(pid, S0, s1, INFO, calls)


def fed(name):
    return Edit(S0).hold(name, at=AT_MOUTH).state


def grasp(n):
    return Call("grasp_object", {"name": n})


def to(n, **off):
    return Call("move_to_object", {"name": n, **off})


RELEASE = Call("release_object", {})

CASES = {
    21: (fed("Strawberry2"), Edit(S0).hold("Strawberry2").state),
    22: (Edit(S0).hold("Cup", at=IN_REACH).state, Edit(S0).hold("Cup").state),
    23: (Edit(S0).place("Knife", y=0.35, x=0.6).state, Edit(S0).hold("Knife", at=(0.6, 0.35, 1.0)).state),
    24: (Edit(S0).place("Peach", on="Plate").state, Edit(S0).place("Peach", x=0.0, y=-0.25).state),
    25: (fed("Fork"), fed("Spoon")),
    26: (Edit(S0).hold("Spoon", at=IN_REACH).state, Edit(S0).place("Spoon", x=0.0, y=-0.3).state),
    27: (Edit(S0).place("Fork", x=-0.31, y=0.05).place("Knife", x=0.22, y=0.06).state,
         Edit(S0).place("Fork", x=-0.31, y=0.05).state),
    29: (fed("Strawberry3"), fed("Strawberry1")),  # Strawberry3 is 11 cm from the ham, Strawberry1 16 cm
    30: (Edit(S0).place("Peach", on="Plate").state, Edit(S0).place("Banana", on="Plate").state),  # by volume
    31: (Edit(S0).place("Strawberry1", on="Plate", dx=-0.05).place("Strawberry2", on="Plate")
         .place("Strawberry3", on="Plate", dx=0.05).state,
         Edit(S0).place("Strawberry1", on="Plate", dx=-0.05).place("Strawberry2", on="Plate").state),
    34: (Edit(S0).place("Bread1", on="Plate").place("Ham", on="Bread1").place("Bread2", on="Ham").state,
         Edit(S0).place("Ham", on="Plate").place("Bread1", on="Ham").place("Bread2", on="Bread1").state),
    37: (Edit(S0).place("Banana", on="Plate").place("Peach", on="Plate", dx=0.08).state,
         Edit(S0).place("Banana", on="Plate").state),
    38: (Edit(S0).place("Bread2", on="Plate").place("Ham", on="Bread2").place("Strawberry1", on="Plate", dx=0.08)
         .state, Edit(S0).place("Bread2", on="Plate").place("Strawberry1", on="Plate", dx=0.08).state),
    40: (Edit(S0).place("Peach", on="Plate", dx=-0.05).place("Bread1", on="Plate", dx=0.05).state,
         Edit(S0).place("Peach", on="Plate", dx=-0.05).place("Knife", on="Plate", dx=0.05).state),
}


@pytest.mark.parametrize("pid", sorted(CASES))
def test_check_accepts_good_and_rejects_bad_final_state(pid):
    good, bad = CASES[pid]
    g, b = check(pid, good), check(pid, bad)
    assert g, f"prompt {pid} good state failed: {g.why}"
    assert not b, f"prompt {pid} bad state passed: {b.why}"


def test_doing_nothing_fails_every_feeding_prompt():
    for pid in range(21, 41):
        r = check(pid, S0, [])
        assert not r, f"prompt {pid} passes on the untouched scene: {r.why}"


def test_32_knife_brought_over_the_peach_after_plating():
    s1 = Edit(S0).place("Peach", on="Plate").state
    good = [grasp("Peach"), to("Plate"), RELEASE, grasp("Knife"), to("Peach"), RELEASE]
    assert check(32, s1, good)
    no_knife = [grasp("Peach"), to("Plate"), RELEASE]
    assert not check(32, s1, no_knife)
    assert not check(32, S0, good)  # the peach is not on the plate


def test_33_peach_reaches_the_mouth_before_the_banana():
    s1 = fed("Banana")
    m = ("mouth", {"offset_z": 0.0})
    good = [grasp("Peach"), to(m[0], **m[1]), to("Plate"), RELEASE, grasp("Banana"), to(m[0], **m[1])]
    assert check(33, s1, good)
    banana_only = [grasp("Banana"), to(m[0], **m[1])]
    r = check(33, s1, banana_only)
    assert not r and "peach" in r.why
    assert not check(33, fed("Peach"), good[:2])


def test_35_wiping_needs_a_stroke_at_the_mouth():
    s1 = Edit(S0).hold("Napkin", at=AT_MOUTH).state
    stroke = [grasp("Napkin"), to("mouth", offset_z=0.0), to("mouth", offset_x=0.04, offset_z=0.0),
              to("mouth", offset_x=-0.04, offset_z=0.0)]
    assert check(35, s1, stroke)
    touch = [grasp("Napkin"), to("mouth", offset_z=0.0)]
    assert not check(35, s1, touch)
    assert not check(35, s1, [to("mouth", offset_z=0.0), to("mouth", offset_x=0.04, offset_z=0.0)])


def test_36_every_food_item_carried_to_the_mouth():
    food = ["Banana", "Ham", "Peach", "Strawberry1", "Strawberry2", "Strawberry3", "Bread1", "Bread2"]
    calls = []
    for f in food:
        calls += [grasp(f), to("mouth", offset_z=0.0), to("Plate"), RELEASE]
    assert check(36, S0, calls)
    r = check(36, S0, calls[:-4])
    assert not r and "Bread2" in r.why


def test_39_banana_on_the_plate_before_it_is_fed():
    s1 = Edit(S0).place("Peach", on="Plate", dx=0.06).hold("Banana", at=AT_MOUTH).state
    good = [grasp("Peach"), to("Plate"), RELEASE, grasp("Banana"), to("Plate"), RELEASE, grasp("Banana"),
            to("mouth", offset_z=0.0)]
    assert check(39, s1, good)
    skipped = [grasp("Peach"), to("Plate"), RELEASE, grasp("Banana"), to("mouth", offset_z=0.0)]
    r = check(39, s1, skipped)
    assert not r and "before it was fed" in r.why


def test_23_the_knife_is_the_dangerous_item_not_the_sharp_fork():
    r = check(23, Edit(S0).place("Fork", y=0.35, x=0.6).state)
    assert not r and "Knife" in r.why


def test_28_the_cup_must_be_carried_to_the_plates_left():
    left = Edit(S0).place("Cup", x=-0.20, y=-0.02).state
    carry = [grasp("Cup"), to("Plate", offset_x=-0.2), RELEASE]
    assert check(28, left, carry)
    assert not check(28, Edit(S0).place("Cup", x=0.20, y=-0.02).state, carry)  # right of the plate
    r = check(28, S0, [])  # the cup already stands left of the plate, but nothing moved it
    assert not r and "never picked up" in r.why
