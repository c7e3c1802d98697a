"""The seed's programs in our frame: a pure mapping from its Unity coordinates and primitive conventions to ours.

The seed (RCareWorld, Unity) uses X right, Y up, Z forward (away from the user), and its layout at full size.
Our scenes place the same layout scaled: ours = scale * (X - X0, Z - Z0) on the ground plane, with the scene
data's `scale` and `origin_unity` (X0, Z0), the table top at our `table.height` (sim/scenes/<scene>.yaml). So
  - an absolute point (X, Y, Z) maps to (scale (X - X0), scale (Z - Z0), table_height + scale (Y - Y_table)),
    Y_table being the seed's table top;
  - the seed's mouth point is our mouth: an absolute target within `mouth_radius` of it becomes
    move_to_object("mouth") (our primitive's safe serving point) plus the remainder as an offset. Our person is
    at real size (only the table setting is scaled), so the remainder and the relative moves made at the mouth
    (a wiping stroke) keep their size;
  - every other length the program uses (a relative move, an offset, a lift) is read off the seed's layout and
    scales with it, except a distance the prompt states ("20cm above", "50cm to the right"): that keeps its size;
  - an argument the seed's call leaves out takes the seed's default first (its grasp lifts 0.5 m, its release
    rises 0.1 m and drops by default; ours differ), so the call means what it meant there.
A call this module does not know (a macro, a misspelt name) and a value that is not a number pass through
unchanged: the validator then says what is wrong with them, as it would for any coder.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from ..program.model import Call

_UNITS = {"mm": 0.001, "cm": 0.01, "m": 1.0}
_DISTANCE = re.compile(r"(\d+(?:\.\d+)?)\s*(mm|cm|m|millimet(?:er|re)s?|centimet(?:er|re)s?|met(?:er|re)s?)\b",
                       re.IGNORECASE)
_MATCH_TOL = 1e-3  # metres: a program length within 1 mm of a stated distance is that distance
LENGTH_ARGS = {"grasp_object": ("lift_height",), "release_object": ("lift_height",)}


@dataclass(frozen=True)
class SeedFrame:
    """The seed's side: its table top height, mouth point and primitive defaults ({function: {arg: value}})."""

    table_top_y: float
    mouth: tuple[float, float, float]
    mouth_radius: float
    defaults: dict[str, dict[str, Any]] = field(default_factory=dict)


@dataclass(frozen=True)
class SceneFrame:
    """Our side, as a scene's data file states it."""

    name: str
    scale: float
    origin: tuple[float, float]  # the Unity (X0, Z0) our (0, 0) stands on
    table_height: float
    has_person: bool

    @staticmethod
    def from_scene_data(data: dict[str, Any]) -> SceneFrame:
        try:
            x0, z0 = data["origin_unity"]
            return SceneFrame(name=str(data["scene"]), scale=float(data["scale"]), origin=(float(x0), float(z0)),
                              table_height=float(data["table"]["height"]), has_person="person" in data)
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError(f"scene data lacks what the seed frame mapping needs (scene, scale, origin_unity, "
                             f"table.height): {e}") from None


def stated_distances(prompt: str) -> tuple[float, ...]:
    """The distances a prompt states, in metres: "Move 20cm above" -> (0.2,)."""
    out = []
    for num, unit in _DISTANCE.findall(prompt):
        u = unit.lower()
        key = "mm" if u.startswith("mil") or u == "mm" else "cm" if u.startswith("c") else "m"
        out.append(float(num) * _UNITS[key])
    return tuple(out)


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


@dataclass(frozen=True)
class FrameMap:
    seed: SeedFrame
    scene: SceneFrame
    ours_mouth_defaults: dict[str, float] = field(default_factory=dict)  # our move_to_object offset defaults

    # ---- geometry ---------------------------------------------------------------------------------------

    def point(self, X: float, Y: float, Z: float) -> tuple[float, float, float]:
        s, (x0, z0) = self.scene.scale, self.scene.origin
        return (s * (X - x0), s * (Z - z0), self.scene.table_height + s * (Y - self.seed.table_top_y))

    def length(self, v: float, stated: tuple[float, ...]) -> float:
        """One signed length: kept if the prompt states it, else scaled with the layout."""
        return v if _is_stated(abs(v), stated) else self.scene.scale * v

    def vector(self, dX: float, dY: float, dZ: float, stated: tuple[float, ...],
               written: tuple[bool, bool, bool] = (True, True, True)) -> tuple[float, float, float]:
        """A displacement in seed axes to ours. A vector whose length the prompt states keeps its size (a
        diagonal "down and to the right by 20cm"); otherwise each component is kept or scaled on its own.
        `written`: which components the program wrote (a default is never a stated distance)."""
        d = (dX, dY, dZ)
        if all(w or not v for w, v in zip(written, d)) and _is_stated(math.sqrt(sum(v * v for v in d)), stated):
            return (dX, dZ, dY)
        kx, ky, kz = (self.length(v, stated if w else ()) for v, w in zip(d, written))
        return (kx, kz, ky)

    def at_mouth(self, X: float, Y: float, Z: float) -> bool:
        if not self.scene.has_person:
            return False
        mx, my, mz = self.seed.mouth
        return math.dist((X, Y, Z), (mx, my, mz)) <= self.seed.mouth_radius

    # ---- calls ------------------------------------------------------------------------------------------

    def map_program(self, program: list[Call], prompt: str) -> list[Call]:
        stated = stated_distances(prompt)
        out: list[Call] = []
        at_mouth = False  # the gripper was last sent to the mouth, and only relative moves came since
        for c in program:
            m = self.map_call(c, stated, at_mouth=at_mouth)
            if m.function == "move_to_object":
                at_mouth = m.args.get("name") == "mouth"
            elif m.function == "grasp_object" or (m.function == "move_to_position" and m.args.get("relative") is not True):
                at_mouth = False
            out.append(m)
        return out

    def map_call(self, call: Call, stated: tuple[float, ...] = (), at_mouth: bool = False) -> Call:
        """One call in our frame. Only a value the seed's program wrote can be a distance the prompt states;
        a default it left out is the seed's habit and scales with the layout. `at_mouth`: the gripper is at
        the (real-size) person's mouth, where relative moves keep their size."""
        args = {**self.seed.defaults.get(call.function, {}), **call.args}
        if call.function == "move_to_position":
            return self._move_to_position(call, args, stated, at_mouth)
        if call.function == "move_to_object":
            return self._move_to_object(call, args, stated)
        if call.function in LENGTH_ARGS:
            for k in LENGTH_ARGS[call.function]:
                if _number(args.get(k)):
                    args[k] = round(self.length(float(args[k]), stated if k in call.args else ()), 6)
            return Call(call.function, args)
        return call

    def _move_to_object(self, call: Call, args: dict[str, Any], stated: tuple[float, ...]) -> Call:
        keys = ("offset_x", "offset_y", "offset_z")
        if not all(_number(args.get(k, 0.0)) for k in keys):
            return call
        ox, oy, oz = (float(args.pop(k, 0.0)) for k in keys)
        mx, my, mz = self.vector(ox, oy, oz, stated, tuple(k in call.args for k in keys))
        return Call(call.function, {**args, "offset_x": _r(mx), "offset_y": _r(my), "offset_z": _r(mz)})

    def _move_to_position(self, call: Call, args: dict[str, Any], stated: tuple[float, ...],
                          at_mouth: bool = False) -> Call:
        X, Y, Z = args.get("x"), args.get("y"), args.get("z")
        if not (_number(X) and _number(Y) and _number(Z)):
            return call
        relative = args.get("relative", False)
        rest = {k: v for k, v in args.items() if k not in ("x", "y", "z")}
        if relative is True:
            x, y, z = (float(X), float(Z), float(Y)) if at_mouth else self.vector(float(X), float(Y), float(Z), stated)
            return Call(call.function, {"x": _r(x), "y": _r(y), "z": _r(z), **rest})
        if relative is not False:
            return call  # not a boolean: the validator reports it
        if self.at_mouth(X, Y, Z):
            mx, my, mz = self.seed.mouth
            dx, dy, dz = X - mx, Z - mz, Y - my  # person scale: kept
            base = self.ours_mouth_defaults
            offsets = {"offset_x": _r(base.get("offset_x", 0.0) + dx), "offset_y": _r(base.get("offset_y", 0.0) + dy),
                       "offset_z": _r(base.get("offset_z", 0.0) + dz)}
            extra = {k: v for k, v in rest.items() if k == "duration"}
            return Call("move_to_object", {"name": "mouth", **offsets, **extra})
        x, y, z = self.point(float(X), float(Y), float(Z))
        return Call(call.function, {"x": _r(x), "y": _r(y), "z": _r(z), **rest})


def _is_stated(v: float, stated: tuple[float, ...]) -> bool:
    return v > _MATCH_TOL and any(abs(v - d) <= _MATCH_TOL for d in stated)


def _r(v: float) -> float:
    return round(v, 6)
