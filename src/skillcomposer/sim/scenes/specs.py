"""What a built scene is: names of the robot's parts, the scene's typed description, and the built model.

Split from the builder so that readers of a scene (rig, reach, world, hand-overs) need not import how it is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import mujoco

ROBOT_PREFIX = "panda/"
TCP_SITE = ROBOT_PREFIX + "tcp"
MOUTH_SITE = "mouth"
TABLE_BODY = "Table"
PERSON_BODY = "Person"
ARM_JOINTS = tuple(f"{ROBOT_PREFIX}joint{i}" for i in range(1, 8))
ARM_ACTUATORS = tuple(f"{ROBOT_PREFIX}actuator{i}" for i in range(1, 8))
# The linear rail the Panda's base rides on (scenes whose data has `robot.rail`): a slide joint driven by a
# position servo, appended after the seven arm joints so arm vectors are (joint1..joint7, rail).
RAIL_JOINT = "rail"
RAIL_ACTUATOR = "rail_drive"
RAIL_BODY = "rail_carriage"
FINGER_JOINTS = (ROBOT_PREFIX + "finger_joint1", ROBOT_PREFIX + "finger_joint2")
GRIPPER_ACTUATOR = ROBOT_PREFIX + "actuator8"
# Collision bit masks. MuJoCo makes a contact between two geoms when either one's contype shares a bit with the
# other's conaffinity. World geoms (floor, table, objects, person) are type and affinity WORLD; robot links are type
# ROBOT (so links never touch each other), affinity WORLD; the rail beam type RAIL. A held object's geoms are
# switched to type HELD while its grip weld holds it (sim/grip.py): every geom but the hand's and the fingers'
# carries HELD in its affinity, so the held object still meets the world, the rail and the rest of the arm, and
# only its contacts with the gripping pads (which the weld makes redundant, and which cost most of a carry's
# solver time) are gone.
CONTACT_WORLD, CONTACT_ROBOT, CONTACT_RAIL, CONTACT_HELD = 1, 2, 4, 8

@dataclass(frozen=True)
class ObjectSpec:
    """One movable object as the scene data file describes it."""

    name: str
    color: str
    shape: str
    size_class: str
    categories: tuple[str, ...]
    graspable: bool
    surface: bool
    mass: float
    friction: float
    geoms: tuple[dict[str, Any], ...]
    unity: tuple[float, float]
    unity_yaw_deg: float
    grasp_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    grip_squeeze: float = 0.01
    grasp_assist: str | None = None
    grasp_assist_reason: str | None = None
    rolling: float = 0.0  # rolling friction (m); > 0 gives the object condim 6 contacts so balls stop rolling
    hazardous: bool = False  # kept away from the person's head by the safety stage (agent/safety.yaml)


@dataclass(frozen=True)
class HandoverSpec:
    """Where the person takes what the robot lets go of (see sim/handover.py and feeding.yaml)."""

    zone_offset: tuple[float, float, float]  # zone centre from the mouth
    zone_radius: float
    min_above_table: float                   # lower than this over the table top is a normal place
    person_reach: float                      # off the table within this of the person (horizontally): theirs
    near_person: float                       # a release with the tool this close to the head retreats
    retreat: float                           # how far the hand backs off from the head, horizontally
    retreat_up: float
    holds: tuple[tuple[float, float, float], ...]  # where each held thing is kept: (x, y) from the person, z
    #                                                  above the table top; one person hand (mocap body) each
    hands: tuple[str, ...]                   # body names of those hands, in the order of `holds`
    hand_rest: tuple[tuple[float, float, float], ...]  # where each hand rests, world frame


@dataclass(frozen=True)
class PersonSpec:
    position: tuple[float, float]
    head_radius: float
    head_height: float
    mouth_offset: tuple[float, float, float]
    serve_offset: tuple[float, float, float]
    slow_zone: float
    slow_speed: float
    handover: HandoverSpec | None = None
    serve_gap: float = 0.0  # a served held object's near end stops at least this far in front of the mouth


@dataclass(frozen=True)
class Region:
    """An axis-aligned box of tool-point targets (world frame, metres)."""

    name: str
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def contains(self, p: Any, tol: float = 1e-6) -> bool:
        return all(self.lo[k] - tol <= float(p[k]) <= self.hi[k] + tol for k in range(3))

    def record(self) -> dict[str, Any]:
        return {"name": self.name, "lo": [round(v, 4) for v in self.lo], "hi": [round(v, 4) for v in self.hi]}


@dataclass(frozen=True)
class RailSpec:
    axis: tuple[float, float, float]   # world direction the carriage slides along
    range: tuple[float, float]         # carriage travel from the base position, metres
    max_speed: float                   # m/s, the planner's speed limit for the carriage


@dataclass(frozen=True)
class PhysicsSpec:
    """Scene data `physics:`. `sleep`: MuJoCo's sleeping islands (sim/sleep.py); a body whose velocities stay under
    `sleep_tolerance` (m/s, MuJoCo's default 0.001) for 10 steps stops being simulated until something awake
    touches it. Off where the scene data does not ask for it, as in MuJoCo."""

    sleep: bool = False
    sleep_tolerance: float = 0.001


@dataclass(frozen=True)
class SceneInfo:
    """Everything about a built scene that is not in the MjModel itself."""

    name: str
    table_height: float
    table_x: tuple[float, float]
    table_y: tuple[float, float]
    objects: tuple[ObjectSpec, ...]
    workspace_lo: tuple[float, float, float]
    workspace_hi: tuple[float, float, float]
    robot_base: tuple[float, float, float]
    home_q: tuple[float, ...]
    person: PersonSpec | None = None
    scale: float = 1.0
    initial_positions: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    rail: RailSpec | None = None
    # What the arm is promised to reach pointing down (see sim/reach.py and the scene data's `reach:`).
    layout_area: Region | None = None
    drop_zones: tuple[Region, ...] = ()
    # Scene data `grip: {hand_contacts_off_while_held: true}`: a held object's contacts with the hand and fingers
    # are off while its weld holds (sim/grip.py). The built-in scenes turn it on; a scene file without it keeps the
    # pads pressing on a held object as well (docs/results/speed.md measured both).
    hand_contacts_off_while_held: bool = False
    physics: PhysicsSpec = PhysicsSpec()

    def object(self, name: str) -> ObjectSpec:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)


@dataclass
class BuiltScene:
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    info: SceneInfo


def grip_weld_name(obj: str) -> str:
    return f"grip_{obj}"
