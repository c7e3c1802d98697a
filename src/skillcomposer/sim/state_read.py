"""Reading a world state (the `World.state()` dict): positions, extents and what is held, and the `Check` verdict
every success predicate (sim/predicates.py) returns. Pure functions: no mujoco import, nothing mutated.

The state's shape and the geometry assumptions (bounding-box centres, upright yawed boxes, the user's frame) are
stated in sim/predicates.py's docstring.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..core.errors import SkillComposerError

State = dict[str, Any]
Vec = tuple[float, float, float]


@dataclass(frozen=True)
class Check:
    """A predicate's verdict: truthy iff `ok`; `why` is one short sentence for logs and benchmark output."""

    ok: bool
    why: str

    def __bool__(self) -> bool:
        return self.ok

    def __str__(self) -> str:
        return f"{'ok' if self.ok else 'FAIL'}: {self.why}"


def all_of(*checks: Check) -> Check:
    """Conjunction; the reason lists the failing checks (or all of them when everything holds)."""
    failed = [c for c in checks if not c.ok]
    shown = failed or list(checks)
    return Check(not failed, "; ".join(c.why for c in shown) or "nothing to check")


def negate(check: Check) -> Check:
    """The opposite verdict with the same reason (the reason describes the fact, not the verdict)."""
    return Check(not check.ok, check.why)


# ---------------------------------------------------------------- lookups


class UnknownName(SkillComposerError, LookupError):
    """A name that is not in the state. Predicates turn it into a failed Check; helpers raise it."""


def record(s: State, name: str) -> dict[str, Any]:
    objects = s.get("objects", {})
    if name not in objects:
        known = ", ".join(sorted(objects)) or "none"
        raise UnknownName(f"no object named {name!r} in this world (known: {known})")
    return objects[name]


def safe(fn):
    """Unknown names come back as a failed Check naming them, never as an exception mid-benchmark."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except UnknownName as e:
            return Check(False, str(e))

    return wrapper


def position(s: State, name: str) -> Vec:
    """Centre of an object, or the gripper / mouth point. Raises `UnknownName` for unknown names."""
    if name == "gripper":
        return as_vec(s["gripper"]["position"])
    if name == "mouth":
        if not s.get("person"):
            raise UnknownName("this scene has no person, so no mouth")
        return as_vec(s["person"]["mouth"])
    return as_vec(record(s, name)["position"])


def as_vec(v: Sequence[float]) -> Vec:
    return (float(v[0]), float(v[1]), float(v[2]))


def extents(s: State, name: str) -> Vec:
    if name in ("gripper", "mouth"):
        return (0.0, 0.0, 0.0)
    return as_vec(record(s, name)["size"])


def yaw_of(s: State, name: str) -> float:
    if name in ("gripper", "mouth"):
        return 0.0
    return math.radians(float(record(s, name).get("yaw_deg", 0.0) or 0.0))


def half_extents(s: State, name: str) -> Vec:
    """Half extents of the world-axis-aligned box around the (yawed) object."""
    dx, dy, dz = extents(s, name)
    c, sn = abs(math.cos(yaw_of(s, name))), abs(math.sin(yaw_of(s, name)))
    return (0.5 * (c * dx + sn * dy), 0.5 * (sn * dx + c * dy), 0.5 * dz)


def bottom(s: State, name: str) -> float:
    return position(s, name)[2] - 0.5 * extents(s, name)[2]


def top(s: State, name: str) -> float:
    return position(s, name)[2] + 0.5 * extents(s, name)[2]


def is_held(s: State, name: str) -> bool:
    return bool(record(s, name).get("held")) or s.get("gripper", {}).get("holding") == name


def cm(metres: float) -> str:
    return f"{round(metres * 100, 1) + 0.0:.1f} cm"  # + 0.0 turns -0.0 into 0.0
