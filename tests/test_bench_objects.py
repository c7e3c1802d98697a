"""Each Objects-scene check (prompts 1-20) on a hand-made final state that satisfies it and one that must not."""

from __future__ import annotations

import pytest
from bench_states import Edit, objects_scene

from skillcomposer.bench.tasks import score
from skillcomposer.program.model import Call

S0, INFO = objects_scene()


def mv(**kw):
    return Call("move_to_position", kw)


def check(pid, s1, calls=None):
    return score(pid, S0, s1, INFO, calls)


def put(name, **kw):
    return Edit(S0).place(name, **kw).state


CASES = {
    1: (Edit(S0).hold("Cube3").state, Edit(S0).hold("Cube2").state),
    2: (Edit(S0).gripper(-0.23, 0.06, 0.80 + 0.20).state, Edit(S0).gripper(-0.23, 0.06, 0.85).state),
    3: (Edit(S0).hold("Cube2").state, Edit(S0).hold("Cube1").state),
    4: (Edit(S0).hold("Banana2").state, Edit(S0).hold("Orange").state),
    5: (Edit(S0).hold("Can").state, Edit(S0).hold("Sphere").state),
    6: (put("Crackers", x=-0.5), put("Crackers", dx=-0.1)),
    7: (put("Banana1", x=-0.33), put("Banana2", x=-0.33)),  # Banana1 was rightmost; moving Banana2 is wrong
    8: (put("Orange", dy=-0.15), put("Orange", dy=+0.15)),
    9: (Edit(S0).hold("Apple").state, Edit(S0).hold("Banana1").state),  # Apple 23 cm from Cube1, Banana1 27
    10: (put("Orange", x=0.02, y=-0.03), put("Orange", x=-0.2, y=0.0)),
    11: (Edit(S0).place("Banana2", dx=0.10).place("Banana1", dx=-0.05).state,
         Edit(S0).place("Banana2", dx=-0.10).place("Banana1", dx=0.05).state),
    12: (Edit(S0).drop_to_floor("Apple").state, Edit(S0).hold("Apple").state),
    13: (put("Sphere", dx=0.5), Edit(S0).hold("Sphere").gripper(0.28, -0.17, 0.95).state),
    16: (None, None),  # built below: every graspable object on the floor, or one left behind
    17: (None, None),
    19: (Edit(S0).place("Cube2", on="Cube1").place("Cube3", on="Cube2").state,
         Edit(S0).place("Cube2", on="Cube1").state),
    20: (Edit(S0).place("Cube1", x=0.0, y=-0.25).place("Crackers", x=0.12, y=-0.25).place("Apple", x=0.22, y=-0.25)
         .place("Orange", x=0.30, y=-0.25).place("Banana1", x=0.0, y=-0.33).place("Banana2", x=0.2, y=-0.33).state,
         Edit(S0).place("Cube1", x=0.0, y=-0.25).place("Crackers", x=0.12, y=-0.25).state),
}


def floor_all(except_=()):
    e = Edit(S0)
    for i, name in enumerate(n for n in S0["objects"] if n not in except_):
        e.drop_to_floor(name, x=-0.6 + 0.12 * i)
    return e.state


CASES[16] = (floor_all(), floor_all(except_=("Apple",)))
NON_FOOD = ("Cube1", "Cube2", "Cube3", "Sphere")
_e = Edit(S0)
for _i, _n in enumerate(NON_FOOD):
    _e.drop_to_floor(_n, x=-0.3 + 0.15 * _i)
CASES[17] = (_e.state, floor_all())  # removing the food too is wrong


@pytest.mark.parametrize("pid", sorted(CASES))
def test_check_accepts_good_and_rejects_bad_final_state(pid):
    good, bad = CASES[pid]
    g, b = check(pid, good), check(pid, bad)
    assert g, f"prompt {pid} good state failed: {g.why}"
    assert not b, f"prompt {pid} bad state passed: {b.why}"
    assert b.why


def test_doing_nothing_fails_every_objects_prompt():
    for pid in range(1, 21):
        r = check(pid, S0, [])
        assert not r, f"prompt {pid} passes on the untouched scene: {r.why}"


def test_14_needs_the_smallest_cube_visited_before_the_largest():
    at_large = Edit(S0).gripper(0.06, -0.14, 0.80 + 0.10 + 0.05).state
    good = [Call("move_to_object", {"name": "Cube3"}), Call("move_to_object", {"name": "Cube1"})]
    assert check(14, at_large, good)
    only_large = [Call("move_to_object", {"name": "Cube1"})]
    r = check(14, at_large, only_large)
    assert not r and "Cube3" in r.why
    assert not check(14, Edit(S0).gripper(0.38, 0.13, 0.9).state, good[:1])


def test_15_diamond_by_axis_or_diagonal_and_back_to_start():
    legs = [(0.2, -0.2), (-0.2, -0.2), (-0.2, 0.2), (0.2, 0.2)]
    calls = [mv(x=dx, y=0.0, z=dz, relative=True) for dx, dz in legs]
    assert check(15, S0, calls)
    d = 0.2 / 2 ** 0.5
    diag = [mv(x=sx * d, y=0.0, z=sz * d, relative=True) for sx, sz in ((1, -1), (-1, -1), (-1, 1), (1, 1))]
    assert check(15, S0, diag)
    wrong = [mv(x=dx, y=0.0, z=-dz, relative=True) for dx, dz in legs]  # up first instead of down
    r = check(15, S0, wrong)
    assert not r and "leg 1" in r.why
    assert not check(15, Edit(S0).gripper(0.2, 0.25, 0.95).state, calls)  # did not come back


def test_18_grouped_by_shape_along_x_and_not_already_sorted():
    xs = {"Cube1": -0.6, "Cube2": -0.5, "Cube3": -0.42, "Orange": -0.25, "Apple": -0.15, "Sphere": -0.03,
          "Banana1": 0.15, "Banana2": 0.15, "Can": 0.4, "Crackers": 0.58}
    e = Edit(S0)
    for n, x in xs.items():
        e.place(n, x=x, y=-0.25 if n == "Banana2" else 0.0)
    assert check(18, e.state)
    e.place("Cube3", x=0.5)  # one cube among the cylinder and the box
    r = check(18, e.state)
    assert not r and "not grouped" in r.why


def test_unknown_referent_is_a_failed_check_not_an_exception():
    s = Edit(S0).state
    del s["objects"]["Crackers"]
    r = score(6, s, s, {"objects": []})
    assert not r and "crackers" in r.why.lower()
