"""Name-to-id lookups for one compiled scene model, computed once per model."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from skillcomposer.sim.scenes.specs import (
    ARM_ACTUATORS,
    ARM_JOINTS,
    FINGER_JOINTS,
    GRIPPER_ACTUATOR,
    MOUTH_SITE,
    PERSON_BODY,
    RAIL_ACTUATOR,
    RAIL_BODY,
    RAIL_JOINT,
    ROBOT_PREFIX,
    TABLE_BODY,
    TCP_SITE,
    SceneInfo,
    grip_weld_name,
)


@dataclass(frozen=True)
class Rig:
    arm_qpos: np.ndarray
    arm_dof: np.ndarray
    arm_act: np.ndarray
    finger_qpos: np.ndarray
    gripper_act: int
    tcp_site: int
    hand_body: int
    finger_bodies: tuple[int, int]
    robot_bodies: frozenset[int]
    object_bodies: dict[str, int]
    object_geoms: dict[str, tuple[int, ...]]
    body_object: dict[int, str]
    extent_lo: dict[str, np.ndarray]
    extent_hi: dict[str, np.ndarray]
    grip_eq: dict[str, int]  # the grip weld of every graspable object (sim/grip.py)
    table_body: int
    floor_geom: int
    person_body: int | None
    person_geoms: frozenset[int]
    head_geom: int | None
    mouth_site: int | None
    # per body of the model: whether it is an object, and what it is called as an object's support (an object,
    # "Table", "floor", "Person"; None for the robot and anything unnamed), for observe.supports()
    object_mask: np.ndarray
    support_labels: tuple[str | None, ...]
    support_mask: np.ndarray

    @staticmethod
    def of(model: mujoco.MjModel, info: SceneInfo) -> Rig:
        def jq(name: str) -> int:
            return int(model.jnt_qposadr[model.joint(name).id])

        def jd(name: str) -> int:
            return int(model.jnt_dofadr[model.joint(name).id])

        robot = frozenset(b for b in range(model.nbody) if model.body(b).name.startswith(ROBOT_PREFIX))
        # Arm vectors are the seven Panda joints, then the rail's slide joint where the scene has one.
        joints, acts = ARM_JOINTS, ARM_ACTUATORS
        if info.rail is not None:
            joints, acts = joints + (RAIL_JOINT,), acts + (RAIL_ACTUATOR,)
            robot = robot | {model.body(RAIL_BODY).id}
        objects = {o.name: model.body(o.name).id for o in info.objects}
        geoms = {n: tuple(int(g) for g in np.nonzero(model.geom_bodyid == b)[0]) for n, b in objects.items()}
        lo, hi = {}, {}
        for n, gs in geoms.items():
            lo[n], hi[n] = _body_frame_extent(model, gs)
        welds = {o.name: model.equality(grip_weld_name(o.name)).id for o in info.objects if o.graspable}
        person = model.body(PERSON_BODY).id if info.person is not None else None
        body_object = {b: n for n, b in objects.items()}
        support = {**body_object, model.body(TABLE_BODY).id: "Table", 0: "floor"}
        if person is not None:
            support[person] = "Person"
        labels = tuple(None if b in robot else support.get(b) for b in range(model.nbody))
        pgeoms = frozenset(int(g) for g in np.nonzero(model.geom_bodyid == person)[0]) if person is not None else frozenset()
        return Rig(
            arm_qpos=np.array([jq(j) for j in joints]), arm_dof=np.array([jd(j) for j in joints]),
            arm_act=np.array([model.actuator(a).id for a in acts]),
            finger_qpos=np.array([jq(j) for j in FINGER_JOINTS]), gripper_act=model.actuator(GRIPPER_ACTUATOR).id,
            tcp_site=model.site(TCP_SITE).id, hand_body=model.body(ROBOT_PREFIX + "hand").id,
            finger_bodies=(model.body(ROBOT_PREFIX + "left_finger").id, model.body(ROBOT_PREFIX + "right_finger").id),
            robot_bodies=robot, object_bodies=objects, object_geoms=geoms,
            body_object=body_object, extent_lo=lo, extent_hi=hi, grip_eq=welds,
            table_body=model.body(TABLE_BODY).id, floor_geom=model.geom("floor").id, person_body=person,
            person_geoms=pgeoms, head_geom=model.geom("person_head").id if person is not None else None,
            mouth_site=model.site(MOUTH_SITE).id if person is not None else None,
            object_mask=np.isin(np.arange(model.nbody), list(objects.values())),
            support_labels=labels, support_mask=np.array([lab is not None for lab in labels]))


def _body_frame_extent(model: mujoco.MjModel, geoms: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds of a body's geoms in the body frame."""
    pts = []
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    for g in geoms:
        aabb = model.geom_aabb[g]
        corners = aabb[:3] + signs * aabb[3:]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[g])
        pts.append(corners @ rot.reshape(3, 3).T + model.geom_pos[g])
    allp = np.vstack(pts)
    return allp.min(0), allp.max(0)
