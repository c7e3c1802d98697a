"""Shared scene construction with MjSpec: table, lights, cameras, the Panda, object bodies, the person.

Each scene is described by a YAML data file next to its module. Object positions are kept in the seed's Unity
coordinates (X, Z ground plane, Y up) and converted here: ours = scale * (X - X0, Z - Z0) with the scene's
`origin_unity` (X0, Z0); heights come from our own geometry (every object is placed resting on the table).
The seed's layout is scaled by `scale` (object sizes in the YAML are already scaled by the same factor) so that
everything is within the Panda's top-down reach and fits its 8 cm finger opening.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import yaml

from skillcomposer.sim.assets import panda_spec
from skillcomposer.sim.scenes.person import add_person, add_person_hands
from skillcomposer.sim.scenes.specs import (
    CONTACT_HELD,
    CONTACT_RAIL,
    CONTACT_ROBOT,
    CONTACT_WORLD,
    RAIL_ACTUATOR,
    RAIL_BODY,
    RAIL_JOINT,
    ROBOT_PREFIX,
    TABLE_BODY,
    BuiltScene,
    ObjectSpec,
    PhysicsSpec,
    RailSpec,
    Region,
    SceneInfo,
    grip_weld_name,
)

# Tool point between the finger pads, in the hand frame (pads span z 0.094..0.111 there).
TCP_IN_HAND = (0.0, 0.0, 0.1034)
# Gripper position servo on the finger tendon (metres of opening per finger). A stiff servo with a force clamp
# lets the grasp command a squeeze: the commanded opening lies below the object's half width.
GRIPPER_KP = 1500.0
GRIPPER_KV = 40.0
GRIPPER_FORCE = 80.0
GRIPPER_CTRL = (-0.03, 0.04)
GRIP_WELD_TIMECONST = 0.01

COLORS = {
    "red": (0.85, 0.12, 0.1, 1), "blue": (0.12, 0.3, 0.85, 1), "green": (0.15, 0.7, 0.2, 1),
    "yellow": (0.95, 0.85, 0.2, 1), "orange": (1.0, 0.55, 0.05, 1), "white": (0.93, 0.93, 0.92, 1),
    "pink": (0.95, 0.6, 0.65, 1), "brown": (0.7, 0.5, 0.28, 1), "silver": (0.75, 0.76, 0.78, 1),
}
_GEOM_TYPES = {
    "box": mujoco.mjtGeom.mjGEOM_BOX, "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER, "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID,
}


def load_scene_data(path: Path) -> dict[str, Any]:
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def build_from_data(data: dict[str, Any], seed: int = 0) -> BuiltScene:
    """Build the spec and model for one scene description (see objects.yaml for the format).

    seed 0 is the reference layout; another seed jitters object positions by up to 5 mm and yaws by up to 3
    degrees, deterministically.
    """
    rng = np.random.default_rng(seed)
    table = data["table"]
    th = float(table["height"])
    spec = mujoco.MjSpec()
    spec.modelname = data["scene"]
    physics = _physics(data.get("physics") or {})
    _options(spec, physics)
    _world(spec, data, th)
    base, rail = _robot(spec, data["robot"], th)
    objects = tuple(_object_spec(o) for o in data["objects"])
    scale = float(data["scale"])
    x0, z0 = data["origin_unity"]
    layout, drops = _reach_regions(data, objects, th)
    initial: dict[str, tuple[float, float, float]] = {}
    for obj in objects:
        x = scale * (obj.unity[0] - x0)
        y = scale * (obj.unity[1] - z0)
        yaw = -obj.unity_yaw_deg  # Unity yaw turns clockwise seen from above (left-handed, y up)
        if seed:
            x += rng.uniform(-0.005, 0.005)
            y += rng.uniform(-0.005, 0.005)
            yaw += rng.uniform(-3.0, 3.0)
        z = th + _bottom_clearance(obj) + 0.0005
        _add_object(spec, obj, (x, y, z), math.radians(yaw))
        initial[obj.name] = (x, y, z)
    person = None
    if "person" in data:
        person = add_person(spec, data["person"], th)
        if "handover" in data["person"]:
            person = replace(person, handover=add_person_hands(spec, data["person"], person, objects, th))
    model = spec.compile()
    ws_lo, ws_hi = _workspace(data, layout, drops, th)
    home_q = tuple(float(v) for v in data["robot"]["home_q"]) + ((0.0,) if rail is not None else ())
    info = SceneInfo(
        name=data["scene"], table_height=th, table_x=tuple(table["x_range"]), table_y=tuple(table["y_range"]),
        objects=objects, workspace_lo=ws_lo, workspace_hi=ws_hi, robot_base=base,
        home_q=home_q, person=person, scale=scale, initial_positions=initial, rail=rail,
        layout_area=layout, drop_zones=drops,
        hand_contacts_off_while_held=bool(data.get("grip", {}).get("hand_contacts_off_while_held", False)),
        physics=physics)
    return BuiltScene(spec, model, info)


def _physics(raw: dict[str, Any]) -> PhysicsSpec:
    unknown = sorted(set(raw) - {"sleep", "sleep_tolerance"})
    if unknown:
        raise ValueError(f"scene data physics: unknown settings {unknown}; known: sleep, sleep_tolerance")
    tolerance = float(raw.get("sleep_tolerance", PhysicsSpec.sleep_tolerance))
    if not tolerance > 0:
        raise ValueError(f"scene data physics: sleep_tolerance must be positive, got {tolerance}")
    return PhysicsSpec(sleep=bool(raw.get("sleep", False)), sleep_tolerance=tolerance)


def _options(spec: mujoco.MjSpec, physics: PhysicsSpec) -> None:
    # 4 ms steps with implicitfast integration are stable for these grasps and keep a pick-and-place well
    # above 15x real time (see benchmarks/sim_speed.py).
    spec.option.timestep = 0.004
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Elliptic cones with a raised impedance ratio make friction grasps stick instead of creeping.
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10
    if physics.sleep:
        spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
        spec.option.sleep_tolerance = physics.sleep_tolerance
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.visual.headlight.ambient = [0.3, 0.3, 0.3]
    spec.visual.headlight.diffuse = [0.35, 0.35, 0.35]
    spec.stat.center = [0.0, 0.05, 0.8]
    spec.stat.extent = 1.2


def _world(spec: mujoco.MjSpec, data: dict[str, Any], th: float) -> None:
    wb = spec.worldbody
    floor = wb.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.05],
                        rgba=[0.55, 0.57, 0.6, 1])
    floor.contype = 1
    x_lo, x_hi = data["table"]["x_range"]
    y_lo, y_hi = data["table"]["y_range"]
    table = wb.add_body(name=TABLE_BODY, pos=[(x_lo + x_hi) / 2, (y_lo + y_hi) / 2, th])
    hx, hy = (x_hi - x_lo) / 2, (y_hi - y_lo) / 2
    table.add_geom(name="table_top", type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, 0.02], pos=[0, 0, -0.02],
                   rgba=[0.62, 0.45, 0.3, 1], friction=[0.8, 0.005, 0.0001])
    for sx in (-1, 1):
        for sy in (-1, 1):
            leg = table.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025, 0.025, (th - 0.04) / 2],
                                 pos=[sx * (hx - 0.05), sy * (hy - 0.05), -0.04 - (th - 0.04) / 2],
                                 rgba=[0.45, 0.32, 0.2, 1])
            leg.contype = 0
            leg.conaffinity = 0
    wb.add_light(name="key", pos=[0.4, -0.6, 2.4], dir=[-0.2, 0.3, -1], diffuse=[0.45, 0.45, 0.45],
                 specular=[0.2, 0.2, 0.2])
    fill = wb.add_light(name="fill", pos=[-0.8, 0.8, 2.0], dir=[0.3, -0.3, -1], diffuse=[0.3, 0.3, 0.3],
                        specular=[0, 0, 0])
    fill.castshadow = False
    for cam in data["cameras"]:
        wb.add_camera(name=cam["name"], pos=cam["pos"], xyaxes=_look_at_xyaxes(cam["pos"], cam["look_at"]),
                      fovy=cam.get("fovy", 45.0))
    free = data.get("free_camera", {})
    spec.visual.global_.azimuth = free.get("azimuth", 90.0)
    spec.visual.global_.elevation = free.get("elevation", -30.0)


def _look_at_xyaxes(pos: list[float], target: list[float]) -> list[float]:
    f = np.asarray(target, float) - np.asarray(pos, float)
    f /= np.linalg.norm(f)
    right = np.cross(f, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, f)
    return [*right.tolist(), *up.tolist()]


def _robot(spec: mujoco.MjSpec, robot: dict[str, Any], th: float
           ) -> tuple[tuple[float, float, float], RailSpec | None]:
    panda = panda_spec()
    for body in panda.bodies:
        body.gravcomp = 1.0  # gravity compensation: the position servos only fight motion, not weight
    hand = panda.body("hand")
    hand.add_site(name="tcp", pos=list(TCP_IN_HAND), size=[0.006, 0.006, 0.006], rgba=[1, 0, 0, 0.0], group=4)
    gripping = {"hand", "left_finger", "right_finger"}
    for geom in panda.geoms:
        if geom.contype:
            # Robot links collide with the world but not with each other: IK keeps the arm clear of itself, and
            # skipping those mesh pairs saves collision time. The hand and fingers do not meet a held object.
            geom.contype = CONTACT_ROBOT
            geom.conaffinity = CONTACT_WORLD | (0 if geom.parent.name in gripping else CONTACT_HELD)
        if geom.classname.name.startswith("fingertip_pad"):
            geom.friction = [1.5, 0.02, 0.0005]
            geom.condim = 4  # torsional friction keeps elongated objects from pivoting between the pads
    grip = panda.actuator("actuator8")
    grip.gainprm[:3] = [GRIPPER_KP, 0, 0]
    grip.biasprm[:3] = [0, -GRIPPER_KP, -GRIPPER_KV]
    grip.ctrlrange = list(GRIPPER_CTRL)
    grip.forcerange = [-GRIPPER_FORCE, GRIPPER_FORCE]
    x, y = robot["base"]
    base_z = th + float(robot.get("mount_height", 0.0))
    rail = _rail(robot.get("rail"))
    if rail is None:
        pedestal = spec.worldbody.add_body(name="pedestal", pos=[x, y, 0])
        pedestal.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.1, base_z / 2], pos=[0, 0, base_z / 2],
                          rgba=[0.3, 0.3, 0.32, 1])
        frame = spec.worldbody.add_frame(pos=[x, y, base_z], euler=[0, 0, float(robot["yaw_deg"])])
    else:
        pedestal = _rail_body(spec, rail, robot["rail"], (x, y, base_z))
        frame = pedestal.add_frame(pos=[0, 0, 0], euler=[0, 0, float(robot["yaw_deg"])])
    spec.attach(panda, prefix=ROBOT_PREFIX, frame=frame)
    spec.add_exclude(bodyname1=pedestal.name, bodyname2=ROBOT_PREFIX + "link0")
    spec.add_exclude(bodyname1=TABLE_BODY, bodyname2=ROBOT_PREFIX + "link0")
    spec.add_exclude(bodyname1=pedestal.name, bodyname2=ROBOT_PREFIX + "link1")
    return (float(x), float(y), base_z), rail


def _rail(raw: dict[str, Any] | None) -> RailSpec | None:
    if not raw:
        return None
    ax = np.array([*raw["axis"], 0.0][:3], float)
    ax /= np.linalg.norm(ax)
    lo, hi = (float(v) for v in raw["range"])
    return RailSpec(axis=tuple(ax.tolist()), range=(lo, hi), max_speed=float(raw.get("max_speed", 0.4)))


def _rail_body(spec: mujoco.MjSpec, rail: RailSpec, raw: dict[str, Any], base: tuple[float, float, float]
               ) -> mujoco.MjsBody:
    """A static rail beam with a carriage riding on it; the carriage carries the Panda.

    The beam collides with objects (something dropped on it rests there) but not with the robot; the
    carriage is visual only. The carriage's servo is stiff enough that the arm's own reactions barely
    move it (millimetres at full speed)."""
    x, y, z = base
    ax = np.asarray(rail.axis)
    lo, hi = rail.range
    mid = np.array([x, y, 0.0]) + ax * (lo + hi) / 2
    half = (hi - lo) / 2 + 0.15
    yaw = math.atan2(ax[1], ax[0])
    gray = [0.28, 0.29, 0.31, 1]
    beam = spec.worldbody.add_body(name="rail", pos=[mid[0], mid[1], z - 0.02], euler=[0, 0, math.degrees(yaw)])
    top = beam.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[half, 0.06, 0.02], rgba=gray)
    top.contype, top.conaffinity = CONTACT_RAIL, CONTACT_WORLD | CONTACT_HELD
    for sx in (-1, 1):
        post = beam.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.03, (z - 0.04) / 2],
                             pos=[sx * (half - 0.03), 0, -0.02 - (z - 0.04) / 2], rgba=gray)
        post.contype = post.conaffinity = 0
    carriage = spec.worldbody.add_body(name=RAIL_BODY, pos=[x, y, z])
    carriage.add_joint(name=RAIL_JOINT, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(ax), range=[lo, hi],
                       damping=float(raw.get("damping", 300.0)), armature=5.0)
    plate = carriage.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.12, 0.12, 0.008], pos=[0, 0, -0.008],
                              rgba=[0.4, 0.41, 0.44, 1], mass=float(raw.get("carriage_mass", 4.0)))
    plate.contype = plate.conaffinity = 0
    # About critically damped for the carriage with the arm (some 22 kg): a softer or overdamped servo lags
    # the plan and then catches up faster than planned, over the speed cap near the person.
    kp = float(raw.get("kp", 100000.0))
    kv = float(raw.get("kv", 2800.0))
    spec.add_actuator(name=RAIL_ACTUATOR, target=RAIL_JOINT, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gainprm=[kp] + [0] * 9, biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                      biasprm=[0, -kp, -kv] + [0] * 7, ctrlrange=[lo, hi], ctrllimited=1,
                      forcerange=[-float(raw.get("force", 2000.0)), float(raw.get("force", 2000.0))],
                      forcelimited=1)
    return carriage


def _reach_regions(data: dict[str, Any], objects: tuple[ObjectSpec, ...], th: float
                   ) -> tuple[Region | None, tuple[Region, ...]]:
    """The seed layout's footprint (every object's reference position plus a margin) and the drop strips
    past the table edges the scene data names, from the scene data's `reach:` section."""
    raw = data.get("reach")
    if not raw:
        return None, ()
    scale = float(data["scale"])
    x0, z0 = data["origin_unity"]
    xs = [scale * (o.unity[0] - x0) for o in objects]
    ys = [scale * (o.unity[1] - z0) for o in objects]
    m = float(raw["margin"])
    rest, above = float(raw["rest_z"]), float(raw["above"])
    lo = (min(xs) - m, min(ys) - m, th + rest)
    hi = (max(xs) + m, max(ys) + m, th + rest + above)
    layout = Region("layout", lo, hi)
    near, far = (float(v) for v in raw["drop_gap"])
    (tx0, tx1), (ty0, ty1) = data["table"]["x_range"], data["table"]["y_range"]
    strips = {"x_lo": ((tx0 - far, tx0 - near), (lo[1], hi[1])), "x_hi": ((tx1 + near, tx1 + far), (lo[1], hi[1])),
              "y_lo": ((lo[0], hi[0]), (ty0 - far, ty0 - near)), "y_hi": ((lo[0], hi[0]), (ty1 + near, ty1 + far))}
    drops = []
    for zone in raw.get("drop_zones", ()):
        (ax0, ax1), (ay0, ay1) = strips[zone["edge"]]
        drops.append(Region(f"drop_{zone['name']}", (ax0, ay0, th), (ax1, ay1, th + above)))
    return layout, tuple(drops)


def _workspace(data: dict[str, Any], layout: Region | None, drops: tuple[Region, ...], th: float
               ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The box the validator and get_info state: the bounding box of the promised regions (every point in it
    is reached, tests/test_sim_reach.py checks), from the table top up: the drop strips' floor is the table top's
    height, so the box starts there. A target below the empty gripper's clearance is refused, and one that would
    push a held object into its support is set down on it, by the motion guard (sim/carry.py), which says why; a
    floor 5 mm higher here refused, in the validator, programs that aim a held object at its support's top."""
    if layout is None:
        ws = data["workspace"]
        return tuple(ws["lo"]), tuple(ws["hi"])
    regions = (layout, *drops)
    # Rounded outward to the millimetre, so the box holds every region whole.
    lo = tuple(math.floor(min(r.lo[k] for r in regions) * 1000) / 1000 for k in range(2)) + (round(th, 3),)
    hi = tuple(math.ceil(max(r.hi[k] for r in regions) * 1000) / 1000 for k in range(3))
    return lo, hi


def _object_spec(raw: dict[str, Any]) -> ObjectSpec:
    return ObjectSpec(
        name=raw["name"], color=raw["color"], shape=raw["shape"], size_class=raw["size_class"],
        categories=tuple(raw.get("categories", ())), graspable=bool(raw.get("graspable", True)),
        surface=bool(raw.get("surface", False)), mass=float(raw["mass"]), friction=float(raw.get("friction", 1.0)),
        geoms=tuple(raw["geoms"]), unity=tuple(raw["unity"]), unity_yaw_deg=float(raw.get("unity_yaw_deg", 0.0)),
        grasp_point=tuple(raw.get("grasp_point", (0.0, 0.0, 0.0))), grip_squeeze=float(raw.get("grip_squeeze", 0.01)),
        grasp_assist=raw.get("grasp_assist"), grasp_assist_reason=raw.get("grasp_assist_reason"),
        rolling=float(raw.get("rolling", 0.0)), hazardous=bool(raw.get("hazardous", False)))


def _bottom_clearance(obj: ObjectSpec) -> float:
    """Distance from the body origin down to the lowest point of its geoms (upright, yaw only)."""
    low = 0.0
    for g in obj.geoms:
        size = g["size"]
        if "fromto" in g:
            low = max(low, size[0] - min(g["fromto"][2], g["fromto"][5]))
            continue
        half = {"sphere": size[0], "cylinder": size[1] if len(size) > 1 else 0.0,
                "capsule": size[0] + (size[1] if len(size) > 1 else 0.0)}.get(g["type"], size[-1])
        low = max(low, half - g.get("pos", [0, 0, 0])[2])
    return low


def _add_object(spec: mujoco.MjSpec, obj: ObjectSpec, pos: tuple[float, float, float], yaw: float) -> None:
    body = spec.worldbody.add_body(name=obj.name, pos=list(pos), quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    body.add_freejoint(name=obj.name + "_free")
    rgba = list(COLORS.get(obj.color, (0.7, 0.7, 0.7, 1)))
    volumes = [_volume(g) for g in obj.geoms]
    total = sum(volumes)
    for i, (g, vol) in enumerate(zip(obj.geoms, volumes)):
        kw: dict[str, Any] = dict(name=f"{obj.name}_geom{i}", type=_GEOM_TYPES[g["type"]],
                                  rgba=list(COLORS[g["color"]]) if "color" in g else rgba,
                                  friction=[obj.friction, 0.02, obj.rolling], mass=obj.mass * vol / total,
                                  condim=6 if obj.rolling > 0 else 3)
        if "fromto" in g:
            kw["fromto"] = g["fromto"]
            kw["size"] = [g["size"][0], 0, 0]
        else:
            kw["size"] = list(g["size"]) + [0] * (3 - len(g["size"]))
            kw["pos"] = g.get("pos", [0, 0, 0])
            if "euler" in g:
                kw["quat"] = _euler_quat(g["euler"])
        body.add_geom(**kw)
    if obj.graspable:
        # The grip weld (sim/grip.py): inactive until both fingers close on this object; the relative pose is
        # written at grasp time.
        eq = spec.add_equality(name=grip_weld_name(obj.name), type=mujoco.mjtEq.mjEQ_WELD,
                               objtype=mujoco.mjtObj.mjOBJ_BODY, name1=ROBOT_PREFIX + "hand", name2=obj.name)
        eq.active = False
        # Stiffer than MuJoCo's default (0.02 s): a soft weld lets the object lag behind a fast hand by about
        # speed x time constant. 0.01 s stays above twice the 4 ms step, as stability needs.
        eq.solref = [GRIP_WELD_TIMECONST, 1.0]


def _volume(g: dict[str, Any]) -> float:
    s = g["size"]
    t = g["type"]
    if t == "box":
        return 8 * s[0] * s[1] * s[2]
    if t == "sphere":
        return 4 / 3 * math.pi * s[0] ** 3
    if t == "ellipsoid":
        return 4 / 3 * math.pi * s[0] * s[1] * s[2]
    if t == "cylinder":
        return math.pi * s[0] ** 2 * 2 * s[1]
    if t == "capsule":
        if "fromto" in g:
            ft = np.asarray(g["fromto"], float)
            length = float(np.linalg.norm(ft[3:] - ft[:3]))
        else:
            length = 2 * s[1]
        return math.pi * s[0] ** 2 * length + 4 / 3 * math.pi * s[0] ** 3
    raise ValueError(f"unknown geom type {t!r}")


def _euler_quat(euler_deg: list[float]) -> list[float]:
    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.radians(euler_deg), "xyz")
    return quat.tolist()
