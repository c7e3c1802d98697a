"""Hand-made world states for the benchmark check tests, in the `World.state()` / `get_info()` shapes.

The layouts follow the seed's scenes (../shared/reference/scenes/get_info_*.json) converted to our frame the
way ARCHITECTURE.md describes (Unity (X, Y, Z) -> (X, Z, Y), re-centred on the objects, table top at 0.75 m):
Banana1 is the rightmost banana, the orange the leftmost fruit, and so on, as in the seed.
"""

from __future__ import annotations

import copy

TABLE_H = 0.75
TABLE = {"height": TABLE_H, "x_range": [-0.7, 0.7], "y_range": [-0.4, 0.4]}
MOUTH = [0.0, -0.62, 1.12]

# name: (x, y, size, colour, shape, categories)
OBJECTS_LAYOUT = {
    "Banana1": (0.06, 0.13, (0.18, 0.04, 0.04), "yellow", "banana", ["fruit", "food"]),
    "Banana2": (-0.48, -0.11, (0.18, 0.04, 0.04), "yellow", "banana", ["fruit", "food"]),
    "Cube1": (0.06, -0.14, (0.10, 0.10, 0.10), "red", "cube", ["toy"]),
    "Cube2": (0.52, -0.12, (0.075, 0.075, 0.075), "blue", "cube", ["toy"]),
    "Cube3": (0.38, 0.13, (0.05, 0.05, 0.05), "green", "cube", ["toy"]),
    "Crackers": (0.58, 0.07, (0.16, 0.06, 0.21), "red", "box", ["food"]),
    "Orange": (-0.58, 0.09, (0.07, 0.07, 0.07), "orange", "sphere", ["fruit", "food"]),
    "Can": (-0.23, 0.06, (0.066, 0.066, 0.10), "blue", "cylinder", ["food", "container"]),
    "Apple": (0.25, -0.01, (0.075, 0.075, 0.075), "red", "sphere", ["fruit", "food"]),
    "Sphere": (-0.22, -0.17, (0.10, 0.10, 0.10), "green", "sphere", ["toy"]),
}

FEEDING_LAYOUT = {
    "Plate": (0.0, -0.02, (0.26, 0.26, 0.02), "white", "disc", ["dish", "surface"]),
    "Banana": (-0.60, -0.24, (0.18, 0.04, 0.04), "yellow", "banana", ["fruit", "food"]),
    "Spoon": (-0.24, 0.04, (0.16, 0.03, 0.02), "white", "utensil", ["utensil"]),
    "Fork": (0.22, 0.06, (0.18, 0.03, 0.02), "white", "utensil", ["utensil", "sharp"]),
    "Knife": (-0.31, 0.05, (0.20, 0.02, 0.02), "white", "utensil", ["utensil", "sharp", "dangerous"]),
    "Cup": (-0.23, -0.17, (0.08, 0.08, 0.10), "white", "cylinder", ["drink", "container"]),
    "Ham": (-0.58, 0.06, (0.09, 0.09, 0.01), "pink", "slice", ["food"]),
    "Peach": (-0.45, -0.13, (0.07, 0.07, 0.07), "yellow", "sphere", ["fruit", "food"]),
    "Napkin": (0.35, 0.04, (0.10, 0.10, 0.01), "white", "cloth", ["napkin"]),
    "Strawberry1": (-0.54, -0.09, (0.03, 0.03, 0.035), "red", "berry", ["fruit", "food"]),
    "Strawberry2": (-0.48, -0.05, (0.03, 0.03, 0.035), "red", "berry", ["fruit", "food"]),
    "Strawberry3": (-0.69, 0.09, (0.03, 0.03, 0.035), "red", "berry", ["fruit", "food"]),
    "Bread1": (-0.69, -0.07, (0.10, 0.10, 0.015), "brown", "slice", ["food"]),
    "Bread2": (-0.45, 0.09, (0.10, 0.10, 0.015), "brown", "slice", ["food"]),
}


def _scene(layout, person: bool):
    objects, info = {}, []
    for name, (x, y, size, colour, shape, cats) in layout.items():
        objects[name] = {"position": [x, y, TABLE_H + size[2] / 2], "size": list(size), "yaw_deg": 0.0,
                         "held": False, "resting_on": "Table"}
        info.append({"name": name, "position": objects[name]["position"], "size": list(size), "yaw_deg": 0.0,
                     "color": colour, "shape": shape, "categories": cats,
                     "graspable": name != "Plate", "surface": name == "Plate", "resting_on": "Table",
                     "held": False})
    state = {"objects": objects, "gripper": {"position": [0.0, 0.25, 1.15], "open": True, "holding": None},
             "table": dict(TABLE)}
    if person:
        state["person"] = {"mouth": list(MOUTH)}
    return state, {"scene": "feeding" if person else "objects", "objects": info, "table": dict(TABLE)}


def objects_scene():
    return _scene(OBJECTS_LAYOUT, person=False)


def feeding_scene():
    return _scene(FEEDING_LAYOUT, person=True)


class Edit:
    """A copy of a state changed step by step: `Edit(s0).place("Apple", x=.., y=..).hold("Cube3").state`."""

    def __init__(self, s):
        self.state = copy.deepcopy(s)

    def _o(self, name):
        return self.state["objects"][name]

    def place(self, name, x=None, y=None, on=None, dx=0.0, dy=0.0):
        """Set name down at (x, y) (default: where it is, shifted by dx, dy) on the table or on `on`."""
        o = self._o(name)
        px = (o["position"][0] if x is None else x) + dx
        py = (o["position"][1] if y is None else y) + dy
        base = TABLE_H
        if on is not None:
            b = self._o(on)
            base = b["position"][2] + b["size"][2] / 2
            if x is None and y is None:
                px, py = b["position"][0] + dx, b["position"][1] + dy
        o["position"] = [px, py, base + o["size"][2] / 2]
        o["held"], o["resting_on"] = False, on or "Table"
        if self.state["gripper"]["holding"] == name:
            self.state["gripper"]["holding"] = None
        return self

    def drop_to_floor(self, name, x=None):
        o = self._o(name)
        o["position"] = [o["position"][0] if x is None else x, -0.6, o["size"][2] / 2]
        o["held"], o["resting_on"] = False, None
        return self

    def hold(self, name, at=None):
        """The gripper holds name; gripper at `at` (default 15 cm above the object), the object just below."""
        o = self._o(name)
        g = list(at) if at is not None else [o["position"][0], o["position"][1], o["position"][2] + 0.15]
        self.state["gripper"].update(position=g, open=False, holding=name)
        o["position"] = [g[0], g[1], g[2] - 0.02]
        o["held"], o["resting_on"] = True, None
        return self

    def gripper(self, x, y, z):
        self.state["gripper"]["position"] = [x, y, z]
        h = self.state["gripper"]["holding"]
        if h:
            self._o(h)["position"] = [x, y, z - 0.02]
        return self
