"""Each Objects-scene check (prompts 1-20) on states of the real scene: the state a correct program leaves
passes; doing nothing and a plausible wrong program (wrong object, wrong side, wrong order) fail.

The states are built in the real World's model by placing objects (tests/bench_stage.py says how) rather than by
running the programs through the body, whose reach and grasps are being changed in parallel; the slow tests at
the end run real programs through the real primitives for a few prompts.
"""

from __future__ import annotations

import pytest
from bench_stage import KINDS, Stage, check_case, run_real

from skillcomposer.bench.tasks import score


@pytest.fixture(scope="module")
def st():
    from skillcomposer.sim.world import World

    return Stage(World("objects"))


def over(st, name, up=0.10):
    p = st.pos(name)
    return (p[0], p[1], st.top(name) + up)


def legs(st, m, signs):
    p = list(st.w.state()["gripper"]["position"])
    for sx, sz in signs:
        p = [p[0] + sx * m, p[1], p[2] + sz * m]
        st.gripper(p)


DIAMOND = ((1, -1), (-1, -1), (-1, 1), (1, 1))


def table(st):
    """The real scene's table: (centre x, centre y, near edge y, far edge y), so the states built below follow
    the scene's table rather than one layout's numbers."""
    t = st.s0["table"]
    (x0, x1), (y0, y1) = t["x_range"], t["y_range"]
    return (x0 + x1) / 2, (y0 + y1) / 2, y0, y1


def groups(st, spread=False):
    """Cubes, spheres and bananas in three groups along a row near the table's near edge, the can and the
    crackers apart near its far edge (spread=True: the same x order, scattered in y over the table)."""
    _, mid, near, far = table(st)
    row, back = near + 0.08, far - 0.06
    rows = {"Cube1": (-0.45, row), "Cube2": (-0.37, row), "Cube3": (-0.30, row),
            "Orange": (-0.05, row), "Apple": (0.03, row), "Sphere": (0.12, row),
            "Banana1": (0.35, row), "Banana2": (0.35, row + 0.08), "Can": (-0.40, back), "Crackers": (0.30, back)}
    scatter = {"Cube2": mid, "Cube3": back - 0.06, "Apple": back - 0.06, "Sphere": mid, "Banana2": back - 0.08}
    for name, (x, y) in rows.items():
        st.place(name, x, scatter.get(name, y) if spread else y)


def warm(st, skip=()):
    """The warm-coloured objects in one cluster of two rows on the far half of the table, clear of where the
    bananas start (the wrong state that leaves one there must not be a group)."""
    a, b = warm_rows(st)
    spots = {"Cube1": (-0.42, a), "Crackers": (-0.32, a), "Apple": (-0.22, a),
             "Banana2": (-0.42, b), "Banana1": (-0.27, b), "Orange": (-0.20, b)}
    for name, (x, y) in spots.items():
        if name not in skip:
            st.place(name, x, y)


def warm_rows(st):
    far = table(st)[3]
    return far - 0.17, far - 0.08


def near_centre(st, name, dx=0.0, dy=0.0):
    cx, cy, _, _ = table(st)
    return st.place(name, cx + dx, cy + dy)


def floor_all(st, names):
    for i, n in enumerate(names):
        st.place(n, x=0.85, y=-0.3 + 0.1 * i, floor=True)


GRASPABLE = ("Banana1", "Banana2", "Cube1", "Cube2", "Cube3", "Crackers", "Orange", "Can", "Apple", "Sphere")
NON_FOOD = ("Cube1", "Cube2", "Cube3", "Can", "Sphere")

# prompt id: (the state a correct program leaves, [plausible wrong programs' states])
CASES = {
    1: (lambda st: st.hold("Cube3"), [lambda st: st.hold("Cube2")]),
    2: (lambda st: st.gripper(over(st, "Can", 0.18)), [lambda st: st.gripper(over(st, "Sphere", 0.18)),
                                                       lambda st: st.gripper(over(st, "Can", 0.05))]),
    3: (lambda st: st.hold("Cube2"), [lambda st: st.hold("Cube1"), lambda st: st.hold("Cube3")]),
    4: (lambda st: st.hold("Banana2"), [lambda st: st.hold("Orange")]),
    5: (lambda st: st.hold("Can"), [lambda st: st.hold("Sphere")]),
    6: (lambda st: st.hold("Crackers").place("Crackers", -0.45, 0.25),
        [lambda st: st.place("Crackers", dx=-0.1), lambda st: st.place("Can", 0.45, 0.25)]),
    7: (lambda st: st.place("Banana1", -0.25, 0.22),
        [lambda st: st.place("Banana2", -0.25, 0.22), lambda st: st.place("Banana1", 0.05, 0.25)]),
    8: (lambda st: st.place("Orange", dy=-0.15),
        [lambda st: st.place("Orange", dy=0.15), lambda st: st.place("Banana2", dy=-0.15)]),
    9: (lambda st: st.hold("Apple"), [lambda st: st.hold("Banana1")]),
    10: (lambda st: near_centre(st, "Orange", -0.03),
         [lambda st: near_centre(st, "Orange", -0.20, 0.15), lambda st: near_centre(st, "Apple", -0.03)]),
    11: (lambda st: st.place("Banana2", dx=0.10).place("Banana1", dx=-0.05),
         [lambda st: st.place("Banana2", dx=-0.10).place("Banana1", dx=0.05),
          lambda st: st.place("Banana1", dx=0.10).place("Banana2", dx=-0.05)]),
    12: (lambda st: st.hold("Apple").floor("Apple"), [lambda st: st.hold("Apple"), lambda st: st.floor("Orange")]),
    13: (lambda st: st.hold("Sphere", at=st.pos("Sphere") + (0.5, -0.045, 0.10)).place("Sphere"),
         [lambda st: st.hold("Sphere", at=st.pos("Sphere") + (0.5, -0.045, 0.03)),
          lambda st: st.place("Sphere", dx=-0.4),
          # carried 20 cm, released, and rolled on to +50 cm: the move was 20 cm
          lambda st: st.hold("Sphere", at=st.pos("Sphere") + (0.2, 0.0, 0.10)).place("Sphere", dx=0.3)]),
    14: (lambda st: st.gripper(over(st, "Cube3")).gripper(over(st, "Cube1")),
         [lambda st: st.gripper(over(st, "Cube1")).gripper(over(st, "Cube3")),
          lambda st: st.gripper(over(st, "Cube1"))]),
    15: (lambda st: legs(st, 0.2, DIAMOND),
         [lambda st: legs(st, 0.2, [(-sx, sz) for sx, sz in DIAMOND]), lambda st: legs(st, 0.2, DIAMOND[:2])]),
    16: (lambda st: floor_all(st, GRASPABLE), [lambda st: floor_all(st, [n for n in GRASPABLE if n != "Apple"])]),
    17: (lambda st: floor_all(st, NON_FOOD), [lambda st: floor_all(st, GRASPABLE),
                                              lambda st: floor_all(st, NON_FOOD[:-1])]),
    18: (groups, [lambda st: groups(st, spread=True),
                  lambda st: (groups(st), st.place("Cube3", 0.20, table(st)[2] + 0.12))]),
    19: (lambda st: st.place("Cube2", on="Cube1").place("Cube3", on="Cube2"),
         [lambda st: st.place("Cube2", on="Cube1"), lambda st: st.place("Cube3", on="Cube1").place("Apple", on="Cube3")]),
    20: (warm, [lambda st: warm(st, skip=("Banana2",)), lambda st: (warm(st, skip=("Cube1",)),
                                                                     st.place("Cube2", -0.42, warm_rows(st)[0]))]),
}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("pid", sorted(CASES))
def test_check_on_real_scene_states(st, pid, kind):
    """correct: the state a correct program leaves passes; nothing: the untouched scene fails; wrong: each
    plausible wrong program's state fails."""
    check_case(st, CASES[pid], pid, kind)

def test_15_reads_the_diagonal_legs_too(st):
    legs(st.reset(), 0.2 / 2 ** 0.5, DIAMOND)
    assert st.score(15)


def test_15_a_diamond_only_in_the_program_is_not_one_in_the_world(st):
    """The old check read the program's moves: with nothing moved, the world shows no diamond."""
    st.reset()
    r = score(15, st.s0, st.end(settle=False), st.info, [])
    assert not r and "0 of the 4 corners" in r.why


def test_18_a_row_ordered_by_shape_but_scattered_is_still_mixed(st):
    groups(st.reset(), spread=True)
    r = st.score(18)
    assert not r and "do not stand together" in r.why


def test_unknown_referent_is_a_failed_check_not_an_exception(st):
    s = st.reset().end(settle=False)
    del s["objects"]["Crackers"]
    r = score(6, s, s, {"objects": []})
    assert not r and "crackers" in r.why.lower()


# ---- real programs through the real primitives (slow: real physics on a shared machine)


def run(st, *calls):
    res, judge = run_real(st, *calls)
    assert res.ok, res
    return judge


@pytest.mark.slow
def test_real_program_grab_the_green_cube(st):
    judge = run(st, ("grasp_object", {"name": "Cube3"}))
    assert judge(1) and not judge(3)
    judge = run(st, ("grasp_object", {"name": "Cube2"}))  # the wrong cube
    assert not judge(1) and judge(3)


@pytest.mark.slow
def test_real_program_smallest_then_largest_cube_is_read_on_the_recorded_path(st):
    judge = run(st, ("move_to_object", {"name": "Cube3"}), ("move_to_object", {"name": "Cube1"}))
    assert judge(14)
    judge = run(st, ("move_to_object", {"name": "Cube1"}))
    r = judge(14)
    assert not r and "never" in r.why


def test_the_readings_are_one_data_file_with_words_and_positive_distances():
    from skillcomposer.bench.checks import AT_MOUTH, NEXT_TO, readings

    rs = readings()
    assert {"give", "put_on", "next_to", "side", "away_from_person", "move", "wipe", "cut"} <= set(rs)
    assert all(r.words and all(v > 0 for v in r.distances.values()) for r in rs.values())
    assert (AT_MOUTH, NEXT_TO) == (rs["give"].distances["at_mouth"], rs["next_to"].distances["gap"])


@pytest.mark.slow
def test_real_program_20cm_above_the_blue_can(st):
    judge = run(st, ("move_to_object", {"name": "Can", "offset_z": 0.2}))
    assert judge(2), judge(2).why
    judge = run(st, ("move_to_object", {"name": "Sphere", "offset_z": 0.2}))  # the wrong object
    assert not judge(2)


@pytest.mark.slow
def test_real_program_the_diamond_is_read_on_the_recorded_path(st):
    def legs(signs):
        return [("move_to_position", {"x": sx * 0.2, "y": 0.0, "z": sz * 0.2, "relative": True}) for sx, sz in signs]

    judge = run(st, *legs(DIAMOND))
    assert judge(15), judge(15).why
    judge = run(st, *legs([(-sx, sz) for sx, sz in DIAMOND]))  # left first: the mirrored diamond
    assert not judge(15)
