"""Placement geometry (planner/placement.py): a spot "left of X" (right of, in front of, behind, next to) stands
beside X or the planner says it can't; it never drifts across the table.

Through the planner on get_info fixtures, and on the simulator's feeding scene in the sweep's jittered layouts
(world seeds 1-4 move objects up to 5 mm / 3 degrees), where a grid spot beside the plate can fall a few
millimetres short of the free strip and the search used to settle 40 cm away.
"""

from __future__ import annotations

import math

import pytest
from planner_scenes import TABLE_Z, scene

from skillcomposer.planner.context import load_params
from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.sim.world import World

P = load_params()


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


def _box(info, name):
    return next(o for o in info["objects"] if o["name"] == name)


def _gap(a_xy, a_size, b):
    dx = max(0.0, abs(a_xy[0] - b["position"][0]) - (a_size[0] + b["size"][0]) / 2)
    dy = max(0.0, abs(a_xy[1] - b["position"][1]) - (a_size[1] + b["size"][1]) / 2)
    return math.hypot(dx, dy)


def _released_at(program, info):
    move = next(c for c in program if c.function == "move_to_object")
    base = _box(info, move.args["name"])["position"]
    return base[0] + move.args.get("offset_x", 0.0), base[1] + move.args.get("offset_y", 0.0)


@pytest.mark.parametrize("seed", range(5))
def test_glass_left_of_plate_stays_beside_it_in_every_layout(planner, seed):
    info = World("feeding", seed).get_info()
    r = planner.interpret("Move the glass to the left of the plate", info)
    assert r.program is not None, r.refusal or r.question
    x, y = _released_at(r.primitive_program, info)
    cup, plate = _box(info, "Cup"), _box(info, "Plate")
    assert x < plate["position"][0] - (plate["size"][0] + cup["size"][0]) / 2  # past the plate's left edge
    assert _gap((x, y), cup["size"], plate) <= P["beside_gap"] + 1e-6


def _crowded():
    """The fixture's feeding table with the plate's left side filled by three long bread slices."""
    info = scene("feeding")
    plate = _box(info, "Plate")
    px, py = plate["position"][:2]
    for k, name in enumerate(("Bread3", "Bread4", "Bread5")):
        info["objects"].append({"name": name, "position": [px - 0.17 - 0.1 * k, py, TABLE_Z + 0.01],
                                "size": [0.1, 0.5, 0.02], "yaw_deg": 0.0, "color": "brown", "shape": "slice",
                                "size_class": "small", "categories": ["food"], "graspable": True,
                                "surface": False, "resting_on": "Table", "held": False})
    return info


def test_a_full_side_is_said_not_filled_from_far_away(planner):
    r = planner.interpret("Put the cup to the left of the plate", _crowded())
    assert r.program is None
    assert "left of Plate" in r.refusal and "Bread3" in r.refusal, r.refusal


def test_the_other_sides_still_work_when_one_is_full(planner):
    info = _crowded()
    r = planner.interpret("Put the cup in front of the plate", info)
    assert r.program is not None, r.refusal
    x, y = _released_at(r.primitive_program, info)
    cup, plate = _box(info, "Cup"), _box(info, "Plate")
    assert y < plate["position"][1] - (plate["size"][1] + cup["size"][1]) / 2
    assert _gap((x, y), cup["size"], plate) <= P["beside_gap"] + 1e-6


def test_a_diagonal_spot_within_the_angle_counts_as_beside(planner):
    """The strip straight beside the plate is taken, but a spot front-left within beside_angle is still
    "left of" it (the benchmark's check reads only x; a listener would agree up to about 45 degrees)."""
    info = scene("feeding")
    plate = _box(info, "Plate")
    px, py = plate["position"][:2]
    info["objects"].append({"name": "Bread3", "position": [px - 0.2, py + 0.05, TABLE_Z + 0.01],
                            "size": [0.12, 0.2, 0.02], "yaw_deg": 0.0, "color": "brown", "shape": "slice",
                            "size_class": "small", "categories": ["food"], "graspable": True, "surface": False,
                            "resting_on": "Table", "held": False})
    r = planner.interpret("Put the cup to the left of the plate", info)
    assert r.program is not None, r.refusal
    x, y = _released_at(r.primitive_program, info)
    along, across = px - x, abs(y - py)
    assert along > 0 and across <= max(plate["size"][1] / 2, along * math.tan(math.radians(P["beside_angle"])))


def test_a_hand_over_reaches_on_from_the_serve_point_get_info_states(planner):
    """The planner reads where move_to_object("mouth") stops from get_info: a serve point stated farther off
    makes it reach on farther, and with none stated it plans no hand-over rather than guess."""
    def reach(standoff):
        info = scene("feeding")
        mouth = info["person"]["mouth"]
        info["person"]["serve_point"] = [mouth[0], mouth[1] + standoff, mouth[2] - 0.1]
        r = planner.interpret("give the user a strawberry", info)
        serve = r.primitive_program[-1]
        assert serve.function == "move_to_object" and serve.args["name"] == "mouth"
        return math.hypot(serve.args.get("offset_x", 0.0), serve.args.get("offset_y", 0.0))
    assert reach(0.14) == pytest.approx(reach(0.09) + 0.05, abs=0.002)
    info = scene("feeding")
    del info["person"]["serve_point"]
    r = planner.interpret("give the user a strawberry", info)
    assert r.program is None and "serve point" in r.refusal


def _fill(info, x_lo, x_hi, y_lo, y_hi):
    """Cover a stretch of the table with bread slices (a crowded half)."""
    k = 0
    for x in [x_lo + 0.06 + 0.12 * i for i in range(int((x_hi - x_lo) / 0.12))]:
        for y in [y_lo + 0.06 + 0.12 * j for j in range(int((y_hi - y_lo) / 0.12))]:
            k += 1
            info["objects"].append({"name": f"Slice{k}", "position": [x, y, TABLE_Z + 0.01],
                                    "size": [0.11, 0.11, 0.02], "yaw_deg": 0.0, "color": "brown",
                                    "shape": "slice", "size_class": "small", "categories": ["food"],
                                    "graspable": True, "surface": False, "resting_on": "Table", "held": False})
    return info


def test_a_full_half_of_the_table_is_said_not_filled_from_the_other(planner):
    info = scene("objects")
    info["objects"] = [o for o in info["objects"] if o["name"] == "Cube3"]
    (x0, x1), (y0, y1) = info["table"]["x_range"], info["table"]["y_range"]
    _fill(info, x0, (x0 + x1) / 2, y0, y1)
    r = planner.interpret("Put the small cube on the left side of the table", info)
    assert r.program is None and "left side of the table" in r.refusal, r.refusal
    r = planner.interpret("Put the small cube on the right side of the table", info)
    assert r.program is not None, r.refusal
    assert _released_or_target(r.primitive_program)[0] > (x0 + x1) / 2


def _released_or_target(program):
    move = [c for c in program if c.function == "move_to_position"][-1]
    return move.args["x"], move.args["y"]


@pytest.mark.parametrize("seed", range(5))
def test_the_centre_taken_is_the_nearest_free_point_and_said(planner, seed):
    """A few millimetres of jitter block the coarse grid's point 4 cm from the centre; the next grid point is
    6 cm off, but a finer search finds free room nearer, and the reply says how far off the centre it is."""
    info = World("objects", seed).get_info()
    r = planner.interpret("Move the orange to the center of the table", info)
    move = next(c for c in r.primitive_program if c.function == "move_to_position")
    (x0, x1), (y0, y1) = info["table"]["x_range"], info["table"]["y_range"]
    off = math.hypot(move.args["x"] - (x0 + x1) / 2, move.args["y"] - (y0 + y1) / 2)
    assert off <= 0.05
    assert any(f"{off * 100:.0f} cm from it" in n for n in r.notes), r.notes
