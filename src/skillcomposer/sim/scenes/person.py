"""The person at the feeding table: a seated body with a head, lips and a mouth site, and the mocap hands that
take what the robot hands over."""

from __future__ import annotations

from typing import Any

import mujoco

from skillcomposer.sim.scenes.specs import MOUTH_SITE, PERSON_BODY, HandoverSpec, ObjectSpec, PersonSpec


def add_person(spec: mujoco.MjSpec, raw: dict[str, Any], th: float) -> PersonSpec:
    """A seated care recipient on the far side of the table, facing the user (-y): static geoms only."""
    px, py = raw["position"]
    head_r = float(raw["head_radius"])
    head_z = th + float(raw["head_height"])
    skin = [0.87, 0.7, 0.58, 1]
    shirt = [0.3, 0.45, 0.6, 1]
    body = spec.worldbody.add_body(name=PERSON_BODY, pos=[px, py, 0])
    seat_z = th - 0.30
    body.add_geom(name="chair_seat", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.22, 0.2, 0.03],
                  pos=[0, 0.05, seat_z - 0.03], rgba=[0.35, 0.25, 0.2, 1])
    body.add_geom(name="chair_back", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.22, 0.03, 0.3],
                  pos=[0, 0.25, seat_z + 0.3], rgba=[0.35, 0.25, 0.2, 1])
    body.add_geom(name="person_torso", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.13, 0.17],
                  pos=[0, 0.1, seat_z + 0.3], rgba=shirt)
    body.add_geom(name="person_neck", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.045, 0.04],
                  pos=[0, 0.06, head_z - head_r - 0.02], rgba=skin)
    body.add_geom(name="person_head", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[head_r, 0, 0],
                  pos=[0, 0, head_z], rgba=skin)
    for sx in (-1, 1):
        body.add_geom(name=f"person_arm{'L' if sx > 0 else 'R'}", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                      size=[0.04, 0], fromto=[sx * 0.17, 0.1, seat_z + 0.45, sx * 0.2, 0.05, seat_z + 0.15],
                      rgba=shirt)
    mo = raw["mouth_offset"]
    body.add_geom(name="person_lips", type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[0.022, 0.006, 0.008],
                  pos=[mo[0], mo[1] + 0.004, head_z + mo[2]], rgba=[0.75, 0.35, 0.35, 1])
    body.add_site(name=MOUTH_SITE, pos=[mo[0], mo[1], head_z + mo[2]], size=[0.01, 0, 0], rgba=[1, 0, 0, 0.0])
    return PersonSpec(position=(float(px), float(py)), head_radius=head_r, head_height=float(raw["head_height"]),
                      mouth_offset=tuple(mo), serve_offset=tuple(raw["serve_offset"]),
                      slow_zone=float(raw.get("slow_zone", 0.15)), slow_speed=float(raw.get("slow_speed", 0.1)),
                      serve_gap=float(raw["serve_gap"]))


PERSON_HAND_PREFIX = "person_hand_"


def person_hand_weld(hand: str, obj: str) -> str:
    return f"{hand}_holds_{obj}"


def add_person_hands(spec: mujoco.MjSpec, raw: dict[str, Any], person: PersonSpec, objects: tuple[ObjectSpec, ...],
                  th: float) -> HandoverSpec:
    """The person's hands, one per place a held thing is kept (`holds`: a person feeding on many things keeps
    each in front of them): mocap bodies resting at the ends of their arms, each with an inactive weld to every
    graspable object. A hand-over moves a free hand to the object and turns its weld on; the weld's relative
    pose is fixed here (the object's frame on the hand's), so taking it writes state only, never the model.
    The hands are visual: they never collide with the robot or the table."""
    h = raw["handover"]
    px, py = person.position
    seat_z = th - 0.30
    skin = [0.87, 0.7, 0.58, 1]
    names, rests = [], []
    for i, held in enumerate(h["holds"]):
        name = f"{PERSON_HAND_PREFIX}{i}"
        sx = -1 if held[0] < 0 else 1  # resting at the end of the arm on that side
        rest = (px + sx * 0.2, py + 0.02, seat_z + 0.15)
        hand = spec.worldbody.add_body(name=name, pos=list(rest), mocap=True)
        # A palm under the object's centre with the thumb beside it (object frame: the held thing is upright).
        for size, pos in (([0.03, 0.022, 0.01], [0, 0, -0.042]), ([0.008, 0.008, 0.022], [0.028, 0, -0.02])):
            g = hand.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=size, pos=pos, rgba=skin)
            g.contype = g.conaffinity = 0
        for o in objects:
            if o.graspable:
                eq = spec.add_equality(name=person_hand_weld(name, o.name), type=mujoco.mjtEq.mjEQ_WELD,
                                       objtype=mujoco.mjtObj.mjOBJ_BODY, name1=name, name2=o.name)
                eq.data[:11] = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1]
                eq.active = False
        names.append(name)
        rests.append(rest)
    return HandoverSpec(zone_offset=tuple(h["zone_offset"]), zone_radius=float(h["zone_radius"]),
                        min_above_table=float(h["min_above_table"]), person_reach=float(h["person_reach"]),
                        near_person=float(h["near_person"]),
                        retreat=float(h["retreat"]), retreat_up=float(h["retreat_up"]),
                        holds=tuple(tuple(float(v) for v in held) for held in h["holds"]), hands=tuple(names),
                        hand_rest=tuple(rests))
