"""What a benchmark success check sees, the registry of checks, and helpers shared by the scene modules.

A check reads the world state before and after the prompt (`World.state()` dicts), the object attributes the
scene reported at the start (`World.get_info()`: colour, shape, categories), and the primitive program that was
executed. The states decide wherever the final state can show the intent; the executed program is read only for
what a final state cannot show (an order of events, a wiping stroke, a cut), through `gripper_path`, an
estimate of where the gripper went and what it held after each call.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..program import bind
from ..program.model import Call
from ..sim import predicates as P
from ..sim.predicates import Check

State = dict[str, Any]


@dataclass
class Ctx:
    s0: State  # before the prompt
    s1: State  # after it
    info: dict[str, Any]  # get_info() at the start: the attributes
    calls: list[Call] = field(default_factory=list)  # the executed primitive program, expanded

    # ------------------------------------------------------------ attributes

    def attrs(self, name: str) -> dict[str, Any]:
        for o in self.info.get("objects", []):
            if o.get("name") == name:
                return o
        return {}

    def select(self, *, color: str | Iterable[str] | None = None, shape: str | Iterable[str] | None = None,
               category: str | Iterable[str] | None = None, prefix: str | None = None,
               graspable: bool | None = None) -> list[str]:
        """Object names (present in s0) whose attributes match every given filter; a filter given as several
        words matches any of them. Names are sorted for a stable order."""
        out = []
        for o in self.info.get("objects", []):
            name = o.get("name")
            if name not in self.s0.get("objects", {}):
                continue
            if color is not None and _lower(o.get("color")) not in _words(color):
                continue
            if shape is not None and _lower(o.get("shape")) not in _words(shape):
                continue
            if category is not None and not (_words(category) & {_lower(c) for c in o.get("categories") or []}):
                continue
            if prefix is not None and not name.lower().startswith(prefix.lower()):
                continue
            if graspable is not None and bool(o.get("graspable", True)) != graspable:
                continue
            out.append(name)
        return sorted(out)

    def volume(self, name: str, s: State | None = None) -> float:
        dx, dy, dz = (s or self.s0)["objects"][name]["size"]
        return float(dx) * float(dy) * float(dz)


def _lower(v: Any) -> str:
    return str(v).lower() if v is not None else ""


def _words(v: str | Iterable[str]) -> set[str]:
    return {v.lower()} if isinstance(v, str) else {w.lower() for w in v}


# Attribute vocabularies: the words the world's get_info uses for the same idea.
FOOD = ("food", "fruit")
FRUIT = ("fruit",)
DRINK = ("drink", "cup", "glass")


# ------------------------------------------------------------ registry


@dataclass(frozen=True)
class Task:
    prompt_id: int
    reading: str  # how the prompt is read, in words: the check's docstring
    fn: Callable[[Ctx], Check]

    def check(self, ctx: Ctx) -> Check:
        try:
            return self.fn(ctx)
        except (KeyError, ValueError, LookupError, TypeError, IndexError) as exc:
            # A state missing what the check needs is a failed episode with the reason, not a crashed benchmark.
            return Check(False, f"cannot check: {type(exc).__name__}: {exc}")


class TaskTable:
    """One scene's checks by prompt id: `TASKS = TaskTable()`, then `@TASKS.task(7)` on each check function,
    whose docstring is the reading of the prompt it checks."""

    def __init__(self) -> None:
        self.tasks: dict[int, Task] = {}

    def task(self, prompt_id: int):
        def deco(fn: Callable[[Ctx], Check]) -> Callable[[Ctx], Check]:
            if prompt_id in self.tasks:
                raise ValueError(f"two checks for prompt {prompt_id}")
            self.tasks[prompt_id] = Task(prompt_id, " ".join((fn.__doc__ or "").split()), fn)
            return fn
        return deco


def one(names: Sequence[str], what: str) -> str:
    if not names:
        raise LookupError(f"the scene has no {what}")
    return names[0]


def need(names: Sequence[str], what: str) -> list[str]:
    if not names:
        raise LookupError(f"the scene has no {what}")
    return list(names)


def passed(why: str) -> Check:
    return Check(True, why)


def failed(why: str) -> Check:
    return Check(False, why)


def not_held(s: State, name: str) -> Check:
    return P.negate(P.held(s, name))


def on_plate_pile(s: State, name: str) -> Check:
    """name rests on the plate, directly or on something that does (a sandwich, a heap of strawberries)."""
    direct = P.on_plate(s, name)
    if direct:
        return direct
    objects = s.get("objects", {})
    seen, cur = {name}, name
    while True:
        below = objects.get(cur, {}).get("resting_on")
        if below is None or below in seen or below not in objects and below != P.PLATE:
            return direct
        if below == P.PLATE:
            return P.all_of(not_held(s, name), Check(True, f"{name} rests on a pile on the plate"))
        if not P.on(s, cur, below):
            return direct
        seen.add(below)
        cur = below


def xy_dist(a: Sequence[float], b: Sequence[float]) -> float:
    return math.hypot(float(a[0]) - float(b[0]), float(a[1]) - float(b[1]))


def table_centre(s: State) -> tuple[float, float]:
    t = s["table"]
    return (0.5 * (t["x_range"][0] + t["x_range"][1]), 0.5 * (t["y_range"][0] + t["y_range"][1]))


# ------------------------------------------------------------ the gripper's path, estimated from the program


@dataclass(frozen=True)
class Waypoint:
    index: int  # the call's index in the executed program
    function: str
    position: tuple[float, float, float]  # where the gripper is estimated to be after the call
    holding: str | None


def gripper_path(ctx: Ctx) -> list[Waypoint]:
    """Where the gripper went, call by call, from s0's gripper position and the executed primitives.

    An estimate for checks about events between the two states: an object's position is taken from s0 until
    the program has picked it up, from s1 after (where it ended). Calls are the primitives' own arguments and
    defaults (move_to_object's 10 cm above the centre)."""
    pos = list(map(float, ctx.s0["gripper"]["position"]))
    holding = ctx.s0["gripper"].get("holding")
    touched: set[str] = set()
    out: list[Waypoint] = []

    def where(name: str) -> list[float] | None:
        if name == "mouth":
            mouth = (ctx.s0.get("person") or {}).get("mouth")
            return list(map(float, mouth)) if mouth else None
        src = ctx.s1 if name in touched else ctx.s0
        obj = src.get("objects", {}).get(name)
        return list(map(float, obj["position"])) if obj else None

    for i, call in enumerate(ctx.calls):
        a = call.args
        f = call.function
        if f == "move_to_object":
            target = where(str(a.get("name")))
            if target is not None:
                pos = [t + _num(a.get(k), bind.default(f, k))
                       for t, k in zip(target, ("offset_x", "offset_y", "offset_z"))]
        elif f == "move_to_position":
            xyz = [_num(a.get(k), 0.0) for k in ("x", "y", "z")]
            pos = [p + d for p, d in zip(pos, xyz)] if a.get("relative") is True else xyz
        elif f == "grasp_object":
            name = str(a.get("name"))
            target = where(name)
            if target is not None and holding is None:
                holding = name
                touched.add(name)
                pos = [target[0], target[1], target[2] + _num(a.get("lift_height"), bind.default(f, "lift_height"))]
        elif f == "release_object":
            holding = None
        out.append(Waypoint(i, f, (pos[0], pos[1], pos[2]), holding))
    return out


def _num(v: Any, default: float) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else default


def carried_to(path: list[Waypoint], name: str, point: Sequence[float], tol: float) -> list[Waypoint]:
    """Waypoints where the gripper held `name` within `tol` of `point`."""
    return [w for w in path if w.holding == name and math.dist(w.position, point) <= tol]
