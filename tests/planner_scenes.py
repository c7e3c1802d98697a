"""Hand-written get_info() snapshots in the ARCHITECTURE.md shape, for the offline planner's unit tests.

Positions follow the seed's scene layouts (Unity (X, Y, Z) -> our (X, Z, Y), re-centred on the table); sizes are
plausible real-world sizes. These are fixtures, not the simulator's scenes (tests through the World use those).
"""

from __future__ import annotations

import copy

TABLE_Z = 0.75


def _obj(name, x, y, size, color, shape, size_class, categories, graspable=True, surface=False, resting_on="Table"):
    return {"name": name, "position": [x, y, TABLE_Z + size[2] / 2], "size": list(size), "yaw_deg": 0.0,
            "color": color, "shape": shape, "size_class": size_class, "categories": list(categories),
            "graspable": graspable, "surface": surface, "resting_on": resting_on, "held": False}


def objects_scene():
    objs = [
        _obj("Banana1", 0.06, 0.15, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
        _obj("Cube2", 0.52, -0.11, (0.075, 0.075, 0.075), "blue", "cube", "medium", ["toy"]),
        _obj("Crackers", 0.58, 0.08, (0.16, 0.06, 0.21), "red", "box", "large", ["food"]),
        _obj("Orange", -0.58, 0.10, (0.075, 0.075, 0.075), "orange", "sphere", "small", ["fruit", "food"]),
        _obj("Can", -0.23, 0.07, (0.066, 0.066, 0.12), "blue", "cylinder", "medium", ["drink", "container"]),
        _obj("Cube1", 0.06, -0.13, (0.1, 0.1, 0.1), "red", "cube", "large", ["toy"]),
        _obj("Banana2", -0.48, -0.10, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
        _obj("Cube3", 0.38, 0.14, (0.05, 0.05, 0.05), "green", "cube", "small", ["toy"]),
        _obj("Apple", 0.25, 0.01, (0.08, 0.08, 0.08), "red", "sphere", "small", ["fruit", "food"]),
        _obj("Sphere", -0.22, -0.16, (0.1, 0.1, 0.1), "green", "sphere", "large", ["toy"]),
    ]
    return {"scene": "objects", "frame": "x: user's right, y: away from user, z: up; metres", "objects": objs,
            "gripper": {"position": [0.0, 0.1, TABLE_Z + 0.4], "open": True, "holding": None},
            "table": {"height": TABLE_Z, "x_range": [-0.75, 0.75], "y_range": [-0.35, 0.35]}}


def feeding_scene():
    objs = [
        _obj("Banana", -0.35, -0.17, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
        _obj("Plate", 0.25, 0.03, (0.24, 0.24, 0.02), "white", "plate", "large", ["tableware"], graspable=False,
             surface=True),
        _obj("Spoon", 0.01, 0.09, (0.16, 0.035, 0.02), "white", "spoon", "small", ["utensil", "cutlery"]),
        _obj("Fork", 0.47, 0.10, (0.18, 0.025, 0.02), "white", "fork", "small", ["utensil", "cutlery", "sharp"]),
        _obj("Strawberry3", -0.44, 0.13, (0.035, 0.035, 0.04), "red", "strawberry", "small", ["fruit", "food"]),
        _obj("Cup", 0.02, -0.14, (0.08, 0.08, 0.1), "white", "cylinder", "medium", ["drink", "container"]),
        _obj("Ham", -0.33, 0.10, (0.09, 0.09, 0.01), "pink", "slice", "small", ["food", "meat"]),
        _obj("Peach", -0.20, -0.09, (0.07, 0.07, 0.07), "yellow", "sphere", "small", ["fruit", "food"]),
        _obj("Napkin", 0.60, 0.07, (0.12, 0.12, 0.01), "white", "flat", "small", ["cloth"]),
        _obj("Knife", -0.06, 0.09, (0.2, 0.025, 0.015), "white", "knife", "small",
             ["utensil", "cutlery", "sharp", "dangerous"]),
        _obj("Strawberry2", -0.23, 0.01, (0.035, 0.035, 0.04), "red", "strawberry", "small", ["fruit", "food"]),
        _obj("Bread2", -0.20, 0.14, (0.1, 0.1, 0.02), "brown", "slice", "small", ["food"]),
        _obj("Strawberry1", -0.29, -0.03, (0.035, 0.035, 0.04), "red", "strawberry", "small", ["fruit", "food"]),
        _obj("Bread1", -0.44, -0.01, (0.1, 0.1, 0.02), "brown", "slice", "small", ["food"]),
    ]
    return {"scene": "feeding", "frame": "x: user's right, y: away from user, z: up; metres", "objects": objs,
            "gripper": {"position": [0.0, 0.15, TABLE_Z + 0.4], "open": True, "holding": None},
            "table": {"height": TABLE_Z, "x_range": [-0.6, 0.7], "y_range": [-0.3, 0.3]},
            "person": {"mouth": [0.0, -0.55, TABLE_Z + 0.45], "serve_point": [0.0, -0.46, TABLE_Z + 0.35]}}


def bananas_scene():
    objs = [
        _obj("Banana 1", 0.13, 0.16, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
        _obj("Banana 2", 0.18, -0.13, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
        _obj("Banana 3", -0.16, 0.00, (0.18, 0.04, 0.04), "yellow", "banana", "medium", ["fruit", "food"]),
    ]
    return {"scene": "bananas", "frame": "x: user's right, y: away from user, z: up; metres", "objects": objs,
            "gripper": {"position": [0.0, 0.1, TABLE_Z + 0.4], "open": True, "holding": None},
            "table": {"height": TABLE_Z, "x_range": [-0.5, 0.5], "y_range": [-0.35, 0.35]}}


SCENES = {"objects": objects_scene, "feeding": feeding_scene, "bananas": bananas_scene}


def scene(name):
    return copy.deepcopy(SCENES[name]())
