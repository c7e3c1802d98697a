"""A symbolic copy of the scene (from get_info) that the planner updates as it plans, plus free-space search.

The planner never touches the simulator: it reads get_info() once and then tracks where each planned call leaves
things, so a later step ("then put the banana left of it") sees the earlier steps' results.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

Vec = tuple[float, float, float]


def name_key(name: str) -> str:
    """How names are compared: lower case, letters and digits only ("Banana 1" == "banana1")."""
    return re.sub(r"[^a-z0-9]", "", name.lower())


def object_type(name: str) -> str:
    """The kind of object a name denotes: "Banana1" -> "banana", "Strawberry 3" -> "strawberry",
    "RedCube" -> "cube" (the last CamelCase word)."""
    base = re.sub(r"[\s_\-]*\d+$", "", name.strip())
    parts = re.findall(r"[A-Z]?[a-z]+|[A-Z]+(?![a-z])", base) or [base]
    return parts[-1].lower()


@dataclass
class Obj:
    name: str
    position: Vec
    size: Vec
    color: str | None = None
    shape: str | None = None
    size_class: str | None = None
    categories: tuple[str, ...] = ()
    graspable: bool = True
    surface: bool = False
    resting_on: str | None = None
    held: bool = False
    yaw_deg: float = 0.0

    @property
    def type(self) -> str:
        return object_type(self.name)

    @property
    def radius(self) -> float:
        """Radius of the footprint's bounding circle (yaw-independent)."""
        return 0.5 * math.hypot(self.size[0], self.size[1])

    @property
    def half_extents(self) -> tuple[float, float]:
        """Half the footprint's width along x and y, with the object's yaw."""
        c, s = abs(math.cos(math.radians(self.yaw_deg))), abs(math.sin(math.radians(self.yaw_deg)))
        return (0.5 * (c * self.size[0] + s * self.size[1]), 0.5 * (s * self.size[0] + c * self.size[1]))

    @property
    def height(self) -> float:
        return self.size[2]

    @property
    def top(self) -> float:
        return self.position[2] + self.size[2] / 2

    @property
    def volume(self) -> float:
        return self.size[0] * self.size[1] * self.size[2]

    def describe(self) -> str:
        bits = [b for b in (self.size_class, self.color) if b]
        return f"{self.name} ({', '.join(bits)})" if bits else self.name


def _vec(v: Any, default: Vec | None = (0.0, 0.0, 0.0)) -> Vec | None:
    try:
        return (float(v[0]), float(v[1]), float(v[2]))
    except (TypeError, IndexError, ValueError):
        return default


@dataclass
class Scene:
    objects: dict[str, Obj]
    gripper: Vec
    holding: str | None
    table_height: float
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    mouth: Vec | None = None
    serve_point: Vec | None = None  # where move_to_object("mouth") aims before its offsets (get_info states it)
    scene_name: str = ""
    start: dict[str, Vec] = field(default_factory=dict)  # positions when planning began
    # Where things may be put: the table, narrowed to the arm's reach. get_info may state the reach as
    # "workspace": {"lo": [x, y, z], "hi": [x, y, z]}; without it the area the objects already occupy (plus a
    # margin) stands in for it, since scenes are laid out within reach.
    area_x: tuple[float, float] = (0.0, 0.0)
    area_y: tuple[float, float] = (0.0, 0.0)
    reach_known: bool = False
    # Floor drop zones get_info states ("drop_zones": [{"name", "lo", "hi"}]): boxes past the table's edges
    # that the arm reaches, where a release puts a thing on the floor.
    drop_zones: list[tuple[Vec, Vec]] = field(default_factory=list)

    @staticmethod
    def from_info(info: dict[str, Any]) -> Scene:
        objects: dict[str, Obj] = {}
        for o in info.get("objects") or []:
            if not isinstance(o, dict) or not isinstance(o.get("name"), str):
                continue
            objects[o["name"]] = Obj(
                name=o["name"],
                position=_vec(o.get("position")),
                size=_vec(o.get("size"), (0.05, 0.05, 0.05)),
                color=(o.get("color") or None),
                shape=(o.get("shape") or None),
                size_class=(o.get("size_class") or None),
                categories=tuple(str(c).lower() for c in o.get("categories") or ()),
                graspable=bool(o.get("graspable", True)),
                surface=bool(o.get("surface", False)),
                resting_on=o.get("resting_on"),
                held=bool(o.get("held", False)),
                yaw_deg=float(o.get("yaw_deg") or 0.0),
            )
        table = info.get("table") or {}
        zs = [o.position[2] - o.size[2] / 2 for o in objects.values() if not o.held]
        height = float(table.get("height", min(zs) if zs else 0.0))
        xs = [o.position[0] for o in objects.values()] or [0.0]
        ys = [o.position[1] for o in objects.values()] or [0.0]
        x_range = tuple(table.get("x_range") or (min(xs) - 0.1, max(xs) + 0.1))
        y_range = tuple(table.get("y_range") or (min(ys) - 0.1, max(ys) + 0.1))
        grip = info.get("gripper") or {}
        person = info.get("person") or {}
        if not isinstance(person, dict):
            person = {}
        mouth = _vec(person["mouth"]) if person.get("mouth") is not None else None
        serve = _vec(person["serve_point"]) if person.get("serve_point") is not None else None
        holding = grip.get("holding") or next((o.name for o in objects.values() if o.held), None)
        scene = Scene(
            objects=objects,
            gripper=_vec(grip.get("position"), (0.0, 0.0, height + 0.4)),
            holding=holding,
            table_height=height,
            x_range=(float(x_range[0]), float(x_range[1])),
            y_range=(float(y_range[0]), float(y_range[1])),
            mouth=mouth,
            serve_point=serve,
            scene_name=str(info.get("scene", "")),
        )
        scene.start = {n: o.position for n, o in objects.items()}
        scene._set_area(info.get("workspace"))
        for z in info.get("drop_zones") or []:
            lo, hi = (_vec(z.get(k), None) if isinstance(z, dict) else None for k in ("lo", "hi"))
            if lo is not None and hi is not None:
                scene.drop_zones.append((lo, hi))
        return scene

    def _set_area(self, workspace: Any, margin: float = 0.03) -> None:
        lo = hi = None
        if isinstance(workspace, dict):
            lo, hi = _vec(workspace.get("lo"), None), _vec(workspace.get("hi"), None)
        if lo is not None and hi is not None:
            self.reach_known = True
        else:
            pts = [o.position for o in self.objects.values() if not o.held] or [self.gripper]
            lo = (min(p[0] for p in pts) - margin, min(p[1] for p in pts) - margin, 0.0)
            hi = (max(p[0] for p in pts) + margin, max(p[1] for p in pts) + margin, 0.0)
        self.area_x = (max(self.x_range[0], lo[0]), min(self.x_range[1], hi[0]))
        self.area_y = (max(self.y_range[0], lo[1]), min(self.y_range[1], hi[1]))
        if self.area_x[0] >= self.area_x[1] or self.area_y[0] >= self.area_y[1]:
            self.area_x, self.area_y = self.x_range, self.y_range

    def in_area(self, x: float, y: float) -> bool:
        return self.area_x[0] <= x <= self.area_x[1] and self.area_y[0] <= y <= self.area_y[1]

    @property
    def area_center(self) -> tuple[float, float]:
        return ((self.area_x[0] + self.area_x[1]) / 2, (self.area_y[0] + self.area_y[1]) / 2)

    # -- lookups -------------------------------------------------------------------------------------------
    @property
    def center(self) -> tuple[float, float]:
        return ((self.x_range[0] + self.x_range[1]) / 2, (self.y_range[0] + self.y_range[1]) / 2)

    def names(self) -> list[str]:
        return list(self.objects)

    def movable(self) -> list[Obj]:
        return [o for o in self.objects.values() if o.graspable]

    def by_key(self, key: str) -> Obj | None:
        return next((o for o in self.objects.values() if name_key(o.name) == key), None)

    def user_point(self, operator_distance: float) -> Vec:
        """Where "the user" / "me" is: the person's mouth in feeding, else a point in front of the near edge."""
        if self.mouth is not None:
            return self.mouth
        cx, _ = self.center
        return (cx, self.y_range[0] - operator_distance, self.table_height)

    def supported_by(self, name: str) -> list[Obj]:
        return [o for o in self.objects.values() if o.resting_on == name and not o.held]

    # -- symbolic updates ----------------------------------------------------------------------------------
    def grasp(self, name: str, lift: float) -> None:
        o = self.objects[name]
        self.gripper = (o.position[0], o.position[1], o.position[2] + lift)
        self.objects[name] = replace(o, held=True, resting_on=None, position=self.gripper)
        self.holding = name

    def move_gripper(self, p: Vec) -> None:
        self.gripper = p
        if self.holding:
            self.objects[self.holding] = replace(self.objects[self.holding], position=p)

    def release_onto(self, x: float, y: float) -> str:
        """Set the held object down at (x, y) on whatever is highest there; returns what it rests on."""
        name = self.holding
        assert name is not None
        o = self.objects[name]
        support, z = self.surface_at(x, y, o.radius * 0.5, exclude={name})
        self.objects[name] = replace(o, held=False, resting_on=support, position=(x, y, z + o.height / 2))
        self.holding = None
        self.gripper = (x, y, self.gripper[2])
        return support

    def drop_off_table(self, x: float, y: float) -> None:
        name = self.holding
        assert name is not None
        o = self.objects[name]
        self.objects[name] = replace(o, held=False, resting_on="floor", position=(x, y, 0.0))
        self.holding = None

    def surface_at(self, x: float, y: float, r: float, exclude: set[str]) -> tuple[str, float]:
        """The highest thing under the point (x, y) widened by r, and its top z (the table if nothing)."""
        best, z = "Table", self.table_height
        for o in self.objects.values():
            if o.name in exclude or o.held or o.resting_on == "floor":
                continue
            hx, hy = o.half_extents
            if abs(o.position[0] - x) < hx + r and abs(o.position[1] - y) < hy + r and o.top > z:
                best, z = o.name, o.top
        return best, z

    def top_along(self, a: tuple[float, float], b: tuple[float, float], r: float, exclude: set[str]) -> float:
        """The highest top of anything whose footprint, widened by r, the straight segment a->b passes over (the
        table top if nothing): a carried object moving in a straight line must clear it."""
        z = self.table_height
        ax, ay = a
        dx, dy = b[0] - ax, b[1] - ay
        n2 = dx * dx + dy * dy
        for o in self.objects.values():
            if o.name in exclude or o.held or o.resting_on == "floor" or o.top <= z:
                continue
            t = 0.0 if n2 < 1e-12 else min(1.0, max(0.0, ((o.position[0] - ax) * dx + (o.position[1] - ay) * dy) / n2))
            hx, hy = o.half_extents
            if abs(ax + t * dx - o.position[0]) < hx + r and abs(ay + t * dy - o.position[1]) < hy + r:
                z = o.top
        return z

    # -- free space ----------------------------------------------------------------------------------------
    # Footprints are axis-aligned boxes of the object's size turned by its yaw: a banana is long and thin, and a
    # bounding circle would make a cluttered table look full.
    def on_table(self, x: float, y: float, r: float, margin: float) -> bool:
        return (self.x_range[0] + r + margin <= x <= self.x_range[1] - r - margin
                and self.y_range[0] + r + margin <= y <= self.y_range[1] - r - margin)

    def _obstacles(self, ignore: set[str]) -> np.ndarray:
        rows = [(o.position[0], o.position[1], *o.half_extents) for o in self.objects.values()
                if o.name not in ignore and not o.held and o.resting_on != "floor"]
        return np.array(rows, dtype=float).reshape(-1, 4)

    def is_free(self, x: float, y: float, half: tuple[float, float], clearance: float,
                ignore: Iterable[str] = ()) -> bool:
        obs = self._obstacles(set(ignore))
        if not len(obs):
            return True
        hit = (np.abs(obs[:, 0] - x) < obs[:, 2] + half[0] + clearance) & \
              (np.abs(obs[:, 1] - y) < obs[:, 3] + half[1] + clearance)
        return not bool(hit.any())

    def free_spot(self, preferred: tuple[float, float], half: tuple[float, float], clearance: float,
                  margin: float, step: float, radius: float, ignore: Iterable[str] = (),
                  accept: Callable[[float, float], bool] = lambda x, y: True) -> tuple[float, float] | None:
        """The free point on the table nearest `preferred` (grid search) that also satisfies `accept`."""
        px, py = preferred
        n = max(int(radius / step), 0)
        k = np.arange(-n, n + 1) * step
        gx, gy = np.meshgrid(k, k)
        gx, gy = gx.ravel(), gy.ravel()
        d = np.hypot(gx, gy)
        keep = d <= radius + 1e-9
        order = np.argsort(d[keep], kind="stable")
        xs, ys = (px + gx[keep])[order], (py + gy[keep])[order]
        ok = (xs >= self.x_range[0] + half[0] + margin) & (xs <= self.x_range[1] - half[0] - margin) & \
             (ys >= self.y_range[0] + half[1] + margin) & (ys <= self.y_range[1] - half[1] - margin) & \
             (xs >= self.area_x[0]) & (xs <= self.area_x[1]) & (ys >= self.area_y[0]) & (ys <= self.area_y[1])
        obs = self._obstacles(set(ignore))
        for ox, oy, hx, hy in obs:
            ok &= ~((np.abs(xs - ox) < hx + half[0] + clearance) & (np.abs(ys - oy) < hy + half[1] + clearance))
        for x, y in zip(xs[ok], ys[ok]):
            if accept(float(x), float(y)):
                return (round(float(x), 3), round(float(y), 3))
        return None
