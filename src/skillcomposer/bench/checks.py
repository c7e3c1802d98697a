"""What a benchmark success check sees, the registry of checks, and the readings shared by the scene modules.

A check reads only the world: its state before the prompt (s0), the states sampled while the program ran (the
trajectory, `sim/trajectory.py`, a few per second and one at the end of every motion), its state after (s1), and
the object attributes the scene reported at the start (`World.get_info()`: colour, shape, categories). It never
reads the program: what a final state cannot show (an order of events, a wiping stroke, a cut) is asked of the
trajectory ("at some time ...").

One reading per verb, used by every prompt that says it, is written down once in `data/readings.yaml` (words and
distances; `READINGS` here): give / hand / feed / serve, put on, next to, left of (and the other sides), away
from the person, move, wipe, cut. Each check's docstring names the readings it uses; the README lists them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

import yaml

from ..sim import predicates as P
from ..sim.predicates import Check

State = dict[str, Any]


@dataclass(frozen=True)
class Reading:
    words: str
    distances: dict[str, float]


@lru_cache(maxsize=1)
def readings() -> dict[str, Reading]:
    raw = yaml.safe_load(resources.files("skillcomposer.bench").joinpath("data/readings.yaml").read_text("utf-8"))
    return {verb: Reading(" ".join(str(d["words"]).split()),
                          {k: float(v) for k, v in d.items() if k != "words"}) for verb, d in raw.items()}


READINGS = readings()
AT_MOUTH = READINGS["give"].distances["at_mouth"]  # some part of the object this close to the mouth point
NEXT_TO = READINGS["next_to"].distances["gap"]  # box gap of at most this
AWAY = READINGS["away_from_person"].distances["farther"]  # this much farther from the mouth than at the start
MOVED = READINGS["move"].distances["displaced"]  # displaced this far at some time, if never picked up
WIPE_REACH, WIPE_STROKE = READINGS["wipe"].distances["reach"], READINGS["wipe"].distances["stroke"]
CUT_REACH = READINGS["cut"].distances["reach"]


@dataclass
class Ctx:
    s0: State  # before the prompt
    s1: State  # after it
    info: dict[str, Any]  # get_info() at the start: the attributes
    traj: list[State] = field(default_factory=list)  # sampled during execution, full states (see trajectory.py)

    @property
    def timeline(self) -> list[State]:
        """Every state in time order: the start, the samples, the end."""
        return [self.s0, *self.traj, self.s1]

    def first(self, pred: Callable[[State], Any], after: int = -1) -> int | None:
        """Index into `timeline` of the first state after index `after` where pred holds; None if never."""
        for i, s in enumerate(self.timeline):
            if i > after and pred(s):
                return i
        return None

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


def at_mouth_held(s: State, name: str) -> Check:
    """"Put X up to the mouth": held by the gripper, some part of X within AT_MOUTH of the mouth."""
    return P.all_of(P.at_mouth(s, name, tol=AT_MOUTH), P.held(s, name))


def given(s: State, name: str) -> Check:
    """The give / hand / feed / serve reading: the person holds X, or the gripper holds X at the mouth."""
    by_person = P.held_by_person(s, name)
    return by_person if by_person else at_mouth_held(s, name)


def moved(c: Ctx, name: str) -> Check:
    """The "move" reading's second half: at some time during the prompt `name` was held by the gripper or its
    centre was at least MOVED away from where it started."""
    if c.first(lambda s: P.held(s, name)) is not None:
        return Check(True, f"{name} was picked up")
    p0 = P.position(c.s0, name)
    far = max((math.dist(P.position(s, name), p0) for s in c.timeline), default=0.0)
    return Check(far >= MOVED, f"{name} was never picked up and moved at most {far * 100:.1f} cm")


def table_centre(s: State) -> tuple[float, float]:
    t = s["table"]
    return (0.5 * (t["x_range"][0] + t["x_range"][1]), 0.5 * (t["y_range"][0] + t["y_range"][1]))


