"""Reading the simulated scene: object poses and extents, what rests on what, the state() and get_info() dicts."""

from __future__ import annotations

import difflib
import math
from typing import Any, Protocol

import mujoco
import numpy as np

from skillcomposer.sim.rig import Rig
from skillcomposer.sim.scenes.person import person_hand_weld
from skillcomposer.sim.scenes.specs import SceneInfo
from skillcomposer.sim.sleep import Contacts

FRAME = "x: user's right, y: away from user, z: up; metres"
_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


class Seen(Protocol):
    """What these readers need of a world. sim/body.py's Body has it; naming it here, not importing Body,
    lets the body use the readers without a circle."""

    scene: str
    model: mujoco.MjModel
    data: mujoco.MjData
    rig: Rig
    info: SceneInfo
    contacts: Contacts  # data.contact with sleeping bodies' contacts included (sim/sleep.py)

    @property
    def held(self) -> str | None: ...

    @property
    def gripper_open(self) -> bool: ...


def r(v: Any, nd: int = 4) -> list[float]:
    return [round(float(x), nd) for x in (v.tolist() if isinstance(v, np.ndarray) else v)]


def corners(world: Seen, name: str) -> np.ndarray:
    """The 8 world-frame corners of the object's body-frame bounding box."""
    rig = world.rig
    b = rig.object_bodies[name]
    lo, hi = rig.extent_lo[name], rig.extent_hi[name]
    c, h = (lo + hi) / 2, (hi - lo) / 2
    local = c + _SIGNS * h
    return local @ world.data.xmat[b].reshape(3, 3).T + world.data.xpos[b]


def all_corners(world: Seen, names: list[str], frames: tuple[list[int], np.ndarray] | None = None
                ) -> np.ndarray:
    """corners() of several objects at once, shape (len(names), 8, 3). `frames`: corner_frames(world, names),
    for a caller that asks again and again."""
    bodies, local = corner_frames(world, names) if frames is None else frames
    rot = world.data.xmat[bodies].reshape(-1, 3, 3)
    return local @ rot.transpose(0, 2, 1) + world.data.xpos[bodies][:, None, :]


def corner_frames(world: Seen, names: list[str]) -> tuple[list[int], np.ndarray]:
    """The objects' bodies and their bounding boxes' corners in the body frames (all_corners reads them)."""
    rig = world.rig
    lo = np.array([rig.extent_lo[n] for n in names])
    hi = np.array([rig.extent_hi[n] for n in names])
    local = ((lo + hi) / 2)[:, None, :] + _SIGNS[None, :, :] * ((hi - lo) / 2)[:, None, :]
    return [rig.object_bodies[n] for n in names], local


def center(world: Seen, name: str) -> np.ndarray:
    rig = world.rig
    b = rig.object_bodies[name]
    c = (rig.extent_lo[name] + rig.extent_hi[name]) / 2
    return world.data.xmat[b].reshape(3, 3) @ c + world.data.xpos[b]


def size(world: Seen, name: str) -> np.ndarray:
    return world.rig.extent_hi[name] - world.rig.extent_lo[name]


def yaw_deg(world: Seen, name: str) -> float:
    m = world.data.xmat[world.rig.object_bodies[name]].reshape(3, 3)
    return math.degrees(math.atan2(m[1, 0], m[0, 0]))


def tcp(world: Seen) -> np.ndarray:
    return world.data.site_xpos[world.rig.tcp_site].copy()


def tcp_yaw(world: Seen) -> float:
    m = world.data.site_xmat[world.rig.tcp_site].reshape(3, 3)
    return math.atan2(m[1, 0], m[0, 0])


def in_hand(world: Seen, name: str) -> np.ndarray:
    """The object's centre in the tool frame (constant while it is held firmly)."""
    rot = world.data.site_xmat[world.rig.tcp_site].reshape(3, 3)
    return rot.T @ (center(world, name) - tcp(world))


def gripper_opening(world: Seen) -> float:
    """Distance between the finger pads, metres (0.08 fully open)."""
    return float(world.data.qpos[world.rig.finger_qpos].sum())


def body_label(world: Seen, body: int) -> str | None:
    """What a body is called as something an object rests on or touches (an object, "Table", "floor", "Person");
    None for the robot and anything unnamed (Rig.support_labels, the table supports() reads)."""
    return world.rig.support_labels[body]


def resting_on(world: Seen, name: str) -> str | None:
    """What the object rests on: the supporting body touching it from below (highest contact wins)."""
    if world.held == name:
        return None
    return _supports(world, world.rig.object_bodies[name]).get(name)


def supports(world: Seen) -> dict[str, str]:
    """resting_on() of every object at once ({name: support}, objects resting on nothing left out): state()
    asks it of every object at every trajectory sample, so the contacts are filtered once for all of them."""
    out = _supports(world, None)
    if world.held is not None:
        out.pop(world.held, None)
    return out


def _supports(world: Seen, only: int | None) -> dict[str, str]:
    # A support touches the object (within 2 mm) from below (the contact normal, which points from geom1 to
    # geom2, pushes the object up) and has a label; the robot is no support. Among an object's supports the
    # highest contact wins, the first in contact order on a tie. A sleeping object still rests where it fell
    # asleep, but MuJoCo skips its contacts: they are read with every body counted awake.
    model, rig = world.model, world.rig
    data = world.contacts.of(model, world.data)
    n = data.ncon
    if n == 0:
        return {}
    con = data.contact
    bodies = model.geom_bodyid[con.geom[:n]]
    near = con.dist[:n] <= 0.002
    up = con.frame[:n, 2]
    picked = []
    for me_side, nz in ((1, up), (0, -up)):
        me, other = bodies[:, me_side], bodies[:, 1 - me_side]
        ok = near & rig.object_mask[me] & rig.support_mask[other] & ~(nz < 0.5)
        if only is not None:
            ok &= me == only
        picked += [(int(i), int(me[i]), int(other[i])) for i in np.nonzero(ok)[0]]
    picked.sort()
    z = con.pos[:n, 2]
    best: dict[int, tuple[float, int]] = {}
    for i, me, other in picked:
        if z[i] > best.get(me, (-np.inf, 0))[0]:
            best[me] = (z[i], other)
    return {rig.body_object[me]: rig.support_labels[other] for me, (_z, other) in best.items()}


def object_record(world: Seen, name: str, full: bool, person_holds: list[str] | None = None,
                  on: dict[str, str] | None = None) -> dict[str, Any]:
    """`on`: supports() when the caller has read it for every object."""
    rec: dict[str, Any] = {}
    if full:
        rec["name"] = name
    rec["position"] = r(center(world, name))
    rec["size"] = r(size(world, name), 3)
    rec["yaw_deg"] = round(yaw_deg(world, name), 1)
    if full:
        spec = world.info.object(name)
        rec.update(color=spec.color, shape=spec.shape, size_class=spec.size_class,
                   categories=list(spec.categories), graspable=spec.graspable, surface=spec.surface)
    rec["resting_on"] = resting_on(world, name) if on is None else on.get(name)
    rec["held"] = world.held == name
    if world.info.person is not None:
        rec["held_by_person"] = name in (person_holding(world) if person_holds is None else person_holds)
    return rec


def table_record(world: Seen) -> dict[str, Any]:
    info = world.info
    return {"height": info.table_height, "x_range": list(info.table_x), "y_range": list(info.table_y)}


def gripper_record(world: Seen) -> dict[str, Any]:
    return {"position": r(tcp(world)), "open": bool(world.gripper_open),
            "holding": world.held}


def state(world: Seen) -> dict[str, Any]:
    holds = person_holding(world) if world.info.person is not None else None
    on = supports(world)
    s: dict[str, Any] = {
        "objects": {o.name: object_record(world, o.name, False, holds, on) for o in world.info.objects},
        "gripper": gripper_record(world),
        "table": table_record(world),
    }
    if world.rig.mouth_site is not None:
        s["person"] = {"mouth": mouth(world), "holding": person_holding(world)}
    return s


def mouth(world: Seen) -> list[float]:
    return r(world.data.site_xpos[world.rig.mouth_site])


def person_record(world: Seen) -> dict[str, Any]:
    """The person as get_info states them. `serve_point` is what move_to_object("mouth") aims at before its
    offsets, as an object's position is for move_to_object(name): in front of the lips and below them by the
    scene's serve_offset, so a coder (or the planner) can tell how far from the mouth a hand-over stops; holding
    something, it stops short where needed so the held object's near end stays `serve_gap` in front of the mouth."""
    out: dict[str, Any] = {"mouth": mouth(world)}
    if world.info.person is not None:
        out["serve_point"] = r(world.data.site_xpos[world.rig.mouth_site] + np.asarray(world.info.person.serve_offset))
        out["serve_gap"] = world.info.person.serve_gap
    return out


def get_info(world: Seen, name: str | None = None) -> dict[str, Any]:
    names = [o.name for o in world.info.objects]
    if name is None or (isinstance(name, str) and not name.strip()):
        out: dict[str, Any] = {"scene": world.scene, "frame": FRAME,
                               "objects": [object_record(world, n, full=True) for n in names],
                               "gripper": gripper_record(world), "table": table_record(world)}
        if world.info.workspace_lo is not None and world.info.workspace_hi is not None:
            # The box the validator checks absolute targets against: coders that know it stay inside it.
            out["workspace"] = {"lo": [round(float(v), 4) for v in world.info.workspace_lo],
                                "hi": [round(float(v), 4) for v in world.info.workspace_hi]}
        if world.info.drop_zones:
            # Inside the workspace, past the table's edges: a release there puts the object on the floor.
            out["drop_zones"] = [z.record() for z in world.info.drop_zones]
        if world.rig.mouth_site is not None:
            out["person"] = {**person_record(world), "holding": person_holding(world)}
        return out
    if not isinstance(name, str):
        return {"error": f"get_info: 'name' must be a string, got {type(name).__name__}"}
    key = _norm(name)
    if key == "mouth" and world.rig.mouth_site is not None:
        return {"objects": [], "person": person_record(world)}
    hits = [n for n in names if key in _norm(n)]
    if not hits:
        return {"error": f"no object matches {name!r}{suggest(name, names)}"}
    return {"objects": [object_record(world, n, full=True) for n in hits]}


def _norm(s: str) -> str:
    return "".join(s.lower().split())


def suggest(name: str, names: list[str]) -> str:
    """A ' (did you mean ...?)' tail naming the closest objects, or the whole list."""
    lowered = {n.lower(): n for n in names}
    close = difflib.get_close_matches(str(name).lower(), list(lowered), n=3, cutoff=0.5)
    key = _norm(str(name))
    close += [n.lower() for n in names if key and (key in _norm(n) or _norm(n) in key) and n.lower() not in close]
    if close:
        return "; did you mean " + " or ".join(repr(lowered[c]) for c in close[:3]) + "?"
    return "; objects here: " + ", ".join(names)


def contacts_between(world: Seen, bodies_a: set[int] | frozenset[int], bodies_b: set[int] | frozenset[int]
                     ) -> float:
    """Total normal force (N) of contacts between the two body sets; 0 if none."""
    model, data = world.model, world.data
    if data.ncon == 0:
        return 0.0
    # Filter with array operations first: this runs every control chunk in the feeding scene.
    bodies = model.geom_bodyid[data.contact.geom[: data.ncon]]
    in_b = _member(model, bodies_b, bodies)
    if not in_b.any():
        return 0.0
    in_a = _member(model, bodies_a, bodies)
    hits = np.nonzero((in_a[:, 0] & in_b[:, 1]) | (in_a[:, 1] & in_b[:, 0]))[0]
    total = 0.0
    f = np.zeros(6)
    for i in hits:
        mujoco.mj_contactForce(model, data, int(i), f)
        total += abs(f[0])
    return total


def _member(model: mujoco.MjModel, bodies: set[int] | frozenset[int], ids: np.ndarray) -> np.ndarray:
    """Elementwise `ids in bodies`, by a lookup table over the model's bodies."""
    table = np.zeros(model.nbody, bool)
    table[list(bodies)] = True
    return table[ids]


def finger_contacts(world: Seen, name: str) -> tuple[bool, bool]:
    """Whether the left and the right finger touch the object."""
    model, data, rig = world.model, world.data, world.rig
    me = rig.object_bodies[name]
    left = right = False
    for i in range(data.ncon):
        con = data.contact[i]
        b1, b2 = model.geom_bodyid[con.geom1], model.geom_bodyid[con.geom2]
        if me not in (b1, b2) or con.dist > 0.001:
            continue
        other = b2 if b1 == me else b1
        left |= other == rig.finger_bodies[0]
        right |= other == rig.finger_bodies[1]
    return left, right


def person_hands(world: Seen) -> dict[str, str]:
    """{object: hand} for every object a person's hand holds, read off the active hand welds (Feeding)."""
    person = world.info.person
    if person is None or person.handover is None:
        return {}
    out = {}
    for eq in np.nonzero(world.data.eq_active)[0]:
        eq_name = world.model.equality(int(eq)).name
        for hand in person.handover.hands:
            prefix = person_hand_weld(hand, "")
            if eq_name.startswith(prefix):
                out[eq_name[len(prefix):]] = hand
    return out


def person_holding(world: Seen) -> list[str]:
    """Objects the person holds, in scene order."""
    held = person_hands(world)
    return [o.name for o in world.info.objects if o.name in held]
