"""Success predicates over world states (the `World.state()` dict), for tests and the benchmark.

Pure functions: no mujoco import, nothing mutated. Every predicate returns a `Check`, which is truthy when the
predicate holds and carries a short reason the benchmark prints either way.

State shape read here (see docs/ARCHITECTURE.md):
    {"objects": {name: {"position": [x,y,z], "size": [dx,dy,dz], "yaw_deg": float, "held": bool,
                        "resting_on": str|None, "held_by_person": bool (optional)}},
     "gripper": {"position": [x,y,z], "open": bool, "holding": str|None},
     "table": {"height": z, "x_range": [lo,hi], "y_range": [lo,hi]},
     "person": {"mouth": [x,y,z], "holding": [names]},    # feeding only; "holding": the hand-over, when present
     "zones": {name: {"x_range": [..], "y_range": [..]}}}  # optional: side/bin areas that count as off the table

Geometry assumptions, stated once so tolerances below make sense:
- `position` is the centre of the object's bounding box; `size` is its full extents in the object's own frame,
  which is rotated by `yaw_deg` about +z (objects are treated as upright boxes: tilt is ignored).
- Frame: x = the user's right, y = away from the user, z = up; metres.
- Besides object names, positions may be asked of "gripper" and "mouth" (points with no extent).

Tolerances are derived from object sizes where a fixed number would be wrong for either a 2 cm strawberry or a
20 cm crackers box; each is a keyword argument so a benchmark task can tighten it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence

from skillcomposer.sim.state_read import (
    Check,
    State,
    UnknownName,
    Vec,
    all_of,
    as_vec,
    bottom,
    cm,
    extents,
    half_extents,
    is_held,
    negate,
    position,
    record,
    safe,
    top,
    yaw_of,
)

# The public predicates, and the readers and verdict type (sim/state_read.py) callers take from here.
__all__ = [
    "PLATE",
    "TABLE",
    "Check",
    "State",
    "UnknownName",
    "Vec",
    "all_of",
    "at_mouth",
    "backmost",
    "behind",
    "bottom",
    "closest_to",
    "distance",
    "frontmost",
    "gap",
    "half_extents",
    "held",
    "held_by_person",
    "in_front_of",
    "left_of",
    "leftmost",
    "matching",
    "moved_by",
    "near",
    "negate",
    "off_table",
    "on",
    "on_plate",
    "on_table",
    "position",
    "right_of",
    "rightmost",
    "stacked",
    "top",
]

TABLE = "Table"
PLATE = "Plate"


# ---------------------------------------------------------------- distances and selection helpers


def distance(s: State, a: str, b: str) -> float:
    """Centre-to-centre distance (objects, "gripper" or "mouth")."""
    return math.dist(position(s, a), position(s, b))


def gap(s: State, a: str, b: str | Sequence[float]) -> float:
    """Distance between the boxes of a and b (0 when they overlap); b may be a point [x, y, z]."""
    pa, ha = position(s, a), half_extents(s, a)
    if isinstance(b, str):
        pb, hb = position(s, b), half_extents(s, b)
    else:
        pb, hb = as_vec(b), (0.0, 0.0, 0.0)
    return math.sqrt(sum(max(0.0, abs(pa[i] - pb[i]) - ha[i] - hb[i]) ** 2 for i in range(3)))


def matching(s: State, prefix: str) -> list[str]:
    """Object names starting with `prefix` (case-insensitive), e.g. matching(s, "banana") -> Banana1, Banana2."""
    p = prefix.lower()
    return sorted(n for n in s.get("objects", {}) if n.lower().startswith(p))


def _pick(s: State, names: Iterable[str], key) -> str:
    names = list(names)
    if not names:
        raise ValueError("no candidate objects to choose from")
    for n in names:
        record(s, n)
    return min(names, key=key)


def leftmost(s: State, names: Iterable[str]) -> str:
    """The candidate with the smallest x (furthest to the user's left)."""
    return _pick(s, names, lambda n: position(s, n)[0])


def rightmost(s: State, names: Iterable[str]) -> str:
    return _pick(s, names, lambda n: -position(s, n)[0])


def frontmost(s: State, names: Iterable[str]) -> str:
    """The candidate closest to the user (smallest y)."""
    return _pick(s, names, lambda n: position(s, n)[1])


def backmost(s: State, names: Iterable[str]) -> str:
    return _pick(s, names, lambda n: -position(s, n)[1])


def closest_to(s: State, names: Iterable[str], target: str | Sequence[float]) -> str:
    """The candidate whose centre is closest to an object / "gripper" / "mouth" or a point."""
    p = position(s, target) if isinstance(target, str) else as_vec(target)
    return _pick(s, names, lambda n: math.dist(position(s, n), p))


# ---------------------------------------------------------------- resting predicates


def _above_tol(s: State, a: str) -> float:
    # Bounding boxes of meshes are a little loose and objects settle: allow 1 cm plus 10% of a's height of air.
    return 0.01 + 0.1 * extents(s, a)[2]


@safe
def on(s: State, a: str, b: str) -> Check:
    """a rests on b: not held, a's bottom at b's top, a's centre over b's footprint.

    The bottom may sit below b's top by up to 90% of b's height, because plates and bowls hold things below their
    rim; a solid under or beside b cannot reach that band with its centre inside b's footprint. The footprint is
    b's own (yawed) rectangle grown by 5 mm. b = "Table" is `on_table`.
    """
    if b == TABLE:
        return on_table(s, a)
    if a == b:
        return Check(False, f"{a} cannot be on itself")
    if is_held(s, a):
        return Check(False, f"{a} is held by the gripper, not resting on {b}")
    g = bottom(s, a) - top(s, b)
    hb = extents(s, b)[2]
    if g > _above_tol(s, a):
        return Check(False, f"{a} is {cm(g)} above {b}'s top, not resting on it")
    if g < -max(0.005, 0.9 * hb):
        return Check(False, f"{a}'s bottom is {cm(-g)} below {b}'s top: it is beside or under {b}, not on it")
    out = _outside_footprint(s, a, b, margin=0.005)
    if out:
        return Check(False, f"{a}'s centre is {out} outside {b}'s footprint, so not on {b}")
    return Check(True, f"{a} rests on {b} (bottom {cm(g)} from {b}'s top, centre over {b})")


def _outside_footprint(s: State, a: str, b: str, margin: float) -> str:
    """'' if a's centre projects into b's rectangle (+margin); else how far out, e.g. '3.0 cm along x'."""
    pa, pb = position(s, a), position(s, b)
    yaw = yaw_of(s, b)
    dx, dy = pa[0] - pb[0], pa[1] - pb[1]
    # Into b's frame: rotate the offset by -yaw.
    u = math.cos(yaw) * dx + math.sin(yaw) * dy
    v = -math.sin(yaw) * dx + math.cos(yaw) * dy
    sx, sy, _ = extents(s, b)
    ou, ov = abs(u) - 0.5 * sx - margin, abs(v) - 0.5 * sy - margin
    axes = ("x", "y") if yaw == 0.0 else (f"{b}'s length", f"{b}'s width")
    return " and ".join(f"{cm(o)} along {axis}" for o, axis in zip((ou, ov), axes) if o > 0)


@safe
def on_table(s: State, a: str) -> Check:
    """a rests directly on the table top (not on another object), inside the table's x/y range, not held."""
    if is_held(s, a):
        return Check(False, f"{a} is held by the gripper, not resting on the table")
    t = s["table"]
    g = bottom(s, a) - float(t["height"])
    if g > _above_tol(s, a):
        return Check(False, f"{a}'s bottom is {cm(g)} above the table top (on something else or in the air)")
    if g < -0.01:
        return Check(False, f"{a}'s bottom is {cm(-g)} below the table top (fallen off)")
    x, y, _ = position(s, a)
    if not _in_range(x, t["x_range"]) or not _in_range(y, t["y_range"]):
        return Check(False, f"{a} at x={x:.2f}, y={y:.2f} is outside the table's area")
    return Check(True, f"{a} rests on the table")


def _in_range(v: float, r: Sequence[float], margin: float = 0.0) -> bool:
    return float(r[0]) - margin <= v <= float(r[1]) + margin


@safe
def on_plate(s: State, a: str) -> Check:
    return on(s, a, PLATE)


@safe
def off_table(s: State, a: str) -> Check:
    """a is off the table: its centre is outside the table's x/y area, or below the table top, or in a
    designated zone (the state's optional "zones", e.g. a bin or side shelf)."""
    for zone, z in (s.get("zones") or {}).items():
        x, y, _ = position(s, a)
        if _in_range(x, z["x_range"]) and _in_range(y, z["y_range"]):
            return Check(True, f"{a} is in the {zone} zone")
    t = s["table"]
    x, y, zc = position(s, a)
    if zc < float(t["height"]):
        return Check(True, f"{a}'s centre is {cm(float(t['height']) - zc)} below the table top")
    if not _in_range(x, t["x_range"]) or not _in_range(y, t["y_range"]):
        return Check(True, f"{a} at x={x:.2f}, y={y:.2f} is outside the table's area")
    return Check(False, f"{a} at x={x:.2f}, y={y:.2f} is still over the table")


@safe
def stacked(s: State, names: Sequence[str], ordered: bool = False) -> Check:
    """The objects form one stack.

    ordered=True: in the given order, top first: names[0] on names[1], names[1] on names[2], ...
    ordered=False: in whatever order their heights give (each on the next lower one).
    """
    names = list(names)
    if len(names) < 2:
        return Check(False, f"a stack needs at least two objects, got {names}")
    if len(set(names)) != len(names):
        return Check(False, f"an object appears twice in {names}")
    order = names if ordered else sorted(names, key=lambda n: -bottom(s, n))
    for upper, lower in itertools.pairwise(order):
        c = on(s, upper, lower)
        if not c:
            return Check(False, f"not stacked {' on '.join(order)}: {c.why}")
    return Check(True, f"stacked {' on '.join(order)}")


# ---------------------------------------------------------------- relations in the user's view


def _side_margin(s: State, a: str, b: str, axis: int) -> float:
    # Half the smaller object's extent along the axis, at least 1 cm: a 1 mm difference is not "left of".
    ha, hb = half_extents(s, a)[axis], half_extents(s, b)[axis]
    return max(0.01, min(ha, hb))


def _relation(s, a, b, axis, sign, word, margin):
    pa, pb = position(s, a), position(s, b)
    m = _side_margin(s, a, b, axis) if margin is None else margin
    d = sign * (pb[axis] - pa[axis])  # how far a is on the asked side of b
    if d >= m:
        return Check(True, f"{a} is {cm(d)} {word} {b}")
    return Check(False, f"{a} is {cm(d)} {word} {b}, needs at least {cm(m)}")


@safe
def left_of(s: State, a: str, b: str, margin: float | None = None) -> Check:
    """a's centre is to the user's left of b's (smaller x) by at least `margin` (default: half the smaller
    object's width along x, min 1 cm). Only x counts."""
    return _relation(s, a, b, 0, +1, "left of", margin)


@safe
def right_of(s: State, a: str, b: str, margin: float | None = None) -> Check:
    return _relation(s, a, b, 0, -1, "right of", margin)


@safe
def in_front_of(s: State, a: str, b: str, margin: float | None = None) -> Check:
    """a is closer to the user than b (smaller y) by at least `margin` (default as left_of, along y)."""
    return _relation(s, a, b, 1, +1, "in front of", margin)


@safe
def behind(s: State, a: str, b: str, margin: float | None = None) -> Check:
    return _relation(s, a, b, 1, -1, "behind", margin)


# ---------------------------------------------------------------- proximity, holding, motion


@safe
def near(s: State, a: str, target: str | Sequence[float], tol: float = 0.05) -> Check:
    """a is within `tol` of target. For a point [x, y, z]: a's centre distance. For an object name: the gap
    between the two boxes (so a big box next to another is near even though the centres are far apart)."""
    if isinstance(target, str):
        d, what = gap(s, a, target), target
    else:
        d, what = math.dist(position(s, a), as_vec(target)), _fmt_point(target)
    if d <= tol:
        return Check(True, f"{a} is {cm(d)} from {what} (within {cm(tol)})")
    return Check(False, f"{a} is {cm(d)} from {what}, more than {cm(tol)}")


def _fmt_point(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{float(c):.2f}" for c in p) + ")"


@safe
def at_mouth(s: State, a: str, tol: float = 0.05) -> Check:
    """Some part of a's box is within `tol` (default 5 cm) of the person's mouth. a may be "gripper"."""
    mouth = position(s, "mouth")
    d = gap(s, a, mouth)
    if d <= tol:
        return Check(True, f"{a} is {cm(d)} from the mouth")
    return Check(False, f"{a} is {cm(d)} from the mouth, more than {cm(tol)}")


@safe
def held(s: State, a: str) -> Check:
    obj_says = bool(record(s, a).get("held"))
    holding = s.get("gripper", {}).get("holding")
    if obj_says or holding == a:
        return Check(True, f"{a} is held by the gripper")
    other = f" (it holds {holding})" if holding else " (it holds nothing)"
    return Check(False, f"{a} is not held by the gripper{other}")


@safe
def held_by_person(s: State, a: str) -> Check:
    """The person holds a (a hand-over): the object's "held_by_person" flag or the person's "holding" list."""
    if record(s, a).get("held_by_person") or a in ((s.get("person") or {}).get("holding") or []):
        return Check(True, f"the person holds {a}")
    return Check(False, f"the person does not hold {a}")


@safe
def moved_by(s0: State, s1: State, a: str, vector: Sequence[float], tol: float | None = None) -> Check:
    """a's displacement from s0 to s1 equals `vector` within `tol`.

    A 2-vector compares x and y only (the height an object ends at is the support's business). Default tol:
    10% of the requested distance, at least 3 cm.
    """
    p0, p1 = position(s0, a), position(s1, a)
    n = len(vector)
    if n not in (2, 3):
        return Check(False, f"moved_by needs a 2- or 3-vector, got {list(vector)}")
    want = [float(v) for v in vector]
    got = [p1[i] - p0[i] for i in range(n)]
    t = max(0.03, 0.1 * math.hypot(*want)) if tol is None else tol
    err = math.dist(got, want)
    msg = f"{a} moved by {_fmt_point(got)}, wanted {_fmt_point(want)}: off by {cm(err)} (tol {cm(t)})"
    return Check(err <= t, msg)
