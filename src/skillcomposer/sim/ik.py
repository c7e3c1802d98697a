"""Damped least-squares inverse kinematics for the Panda's tool point, on MuJoCo Jacobians.

The solver works on its own scratch MjData so that solving never disturbs the simulated state. Targets are a
tool-point position plus a top-down orientation with a yaw angle (the gripper always points down here: every
primitive approaches from above).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np


def top_down_rotation(yaw: float) -> np.ndarray:
    """Tool frame pointing straight down (tool z = world -z), rotated by `yaw` about world z.

    The fingers close along the tool y axis, which is (sin yaw, -cos yaw, 0) in the world.
    """
    c, s = np.cos(yaw), np.sin(yaw)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return rz @ np.diag([1.0, -1.0, -1.0])


def closing_direction(yaw: float) -> np.ndarray:
    return np.array([np.sin(yaw), -np.cos(yaw), 0.0])


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray
    pos_error: float
    rot_error: float

    def ok(self, pos_tol: float = 0.005, rot_tol: float = 0.05) -> bool:
        return self.pos_error <= pos_tol and self.rot_error <= rot_tol


RAIL_WEIGHT = 0.3
RAIL_GAIN = 0.2  # the carriage's pull toward its rest position: stronger than the joints', it is cheap to move


@dataclass(frozen=True)
class RailFollow:
    """The arm vector's rail entry: the carriage's rest position follows the target along the rail, so the
    redundant rail parks the arm square in front of what it reaches for (its most dexterous pose)."""

    index: int             # position of the rail joint in the arm vector
    axis: np.ndarray       # world direction of travel
    origin: float          # axis coordinate of the carriage at rail position 0


class ArmIK:
    """IK over the arm joints (`qpos_ids`, `dof_ids`: the seven Panda joints, plus a rail joint where the scene
    has one) for the site `site_id`. `max_speed` holds each joint's speed limit (rad/s, or m/s for the rail)."""

    def __init__(self, model: mujoco.MjModel, qpos_ids: np.ndarray, dof_ids: np.ndarray, site_id: int,
                 q_rest: np.ndarray, rail: RailFollow | None = None, max_speed: np.ndarray | None = None):
        self.model = model
        self.rail = rail
        self.wrist = 6  # the arm vector's last Panda joint (joint7) turns the tool about its pointing axis
        self.max_speed = None if max_speed is None else np.asarray(max_speed, float)
        # Joint weights of the least-squares step: the heavy carriage takes little of a small correction (its
        # servo tracks worst), the arm the rest; the carriage still travels by its pull toward its rest position.
        self.weight = np.ones(len(qpos_ids))
        if rail is not None:
            self.weight[rail.index] = RAIL_WEIGHT
        self.data = mujoco.MjData(model)
        self.qpos_ids = np.asarray(qpos_ids)
        self.dof_ids = np.asarray(dof_ids)
        self.site_id = site_id
        self.q_rest = np.asarray(q_rest, dtype=float)
        jnt = [int(np.nonzero(model.jnt_qposadr == a)[0][0]) for a in self.qpos_ids]
        margin = 0.02
        self.lo = model.jnt_range[jnt, 0] + margin
        self.hi = model.jnt_range[jnt, 1] - margin
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Site position and rotation matrix at arm configuration q (other joints at their scratch values)."""
        self.data.qpos[self.qpos_ids] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)  # the Jacobian needs cdof from here
        return self.data.site_xpos[self.site_id].copy(), self.data.site_xmat[self.site_id].reshape(3, 3).copy()

    def solve(self, q_init: np.ndarray, pos: np.ndarray, rot: np.ndarray, iterations: int = 60,
              damping: float = 0.03, rest_gain: float = 0.02, rail_rest: float | None = None) -> IKResult:
        """`rail_rest` overrides where the carriage is pulled to (a planner spreading its travel along a path);
        by default it is in front of the target."""
        pos = np.asarray(pos, dtype=float)
        rest = self._rest_for(pos)
        ideal = rest.copy()
        gain = np.full(len(rest), rest_gain)
        if self.rail is not None:
            gain[self.rail.index] = RAIL_GAIN
            if rail_rest is not None:
                rest[self.rail.index] = rail_rest
        res = self._solve(np.asarray(q_init, dtype=float), pos, rot, rest, gain, iterations, damping)
        if res.ok() or self.rail is None:
            return res
        # From far along the rail the arm alone may stretch into a dead end before the carriage follows;
        # starting with the carriage already in front of the target does not.
        q = np.asarray(q_init, dtype=float).copy()
        q[self.rail.index] = rest[self.rail.index] = ideal[self.rail.index]
        other = self._solve(q, pos, rot, rest, gain, iterations, damping)
        return other if other.pos_error + other.rot_error < res.pos_error + res.rot_error else res

    def _solve(self, q_init: np.ndarray, pos: np.ndarray, rot: np.ndarray, rest: np.ndarray, gain: np.ndarray,
               iterations: int, damping: float) -> IKResult:
        q = np.clip(q_init.copy(), self.lo, self.hi)
        err = np.zeros(6)
        for _ in range(iterations):
            p, r = self.forward(q)
            err[:3] = pos - p
            err[3:] = _rotation_error(rot, r)
            if vector_norm(err[:3]) < 1e-4 and vector_norm(err[3:]) < 1e-3:
                break
            mujoco.mj_jacSite(self.model, self.data, self._jacp, self._jacr, self.site_id)
            jac = np.vstack([self._jacp[:, self.dof_ids], self._jacr[:, self.dof_ids]])
            free = np.ones(len(q), bool)
            for _ in range(3):
                w = self.weight * free
                dq = w * _dls_step(jac * w, err, damping, free * gain * (rest - q) / self.weight)
                # A joint at its limit that the step pushes further is taken out and the step recomputed:
                # clipping it instead loses its share of the motion and stalls the solve there (the rail at
                # its end stop, reaching past the table's end).
                blocked = free & (((q <= self.lo + 1e-9) & (dq < 0)) | ((q >= self.hi - 1e-9) & (dq > 0)))
                if not blocked.any():
                    break
                free &= ~blocked
            step = vector_norm(dq)
            if step > 0.3:
                dq *= 0.3 / step
            q = np.clip(q + dq, self.lo, self.hi)
        p, r = self.forward(q)
        return IKResult(q, float(np.linalg.norm(pos - p)), float(np.linalg.norm(_rotation_error(rot, r))))

    def rail_budget(self, q0: np.ndarray, pos: np.ndarray, travel: float) -> float | None:
        """The carriage position a move of `travel` metres from q0 toward `pos` pulls to: in front of the target,
        but no farther from where it is than the tool itself travels. Internal motion (carriage one way, arm the
        other, tool still) is what the servos track worst; a short move near the face must not bring on a long one."""
        if self.rail is None:
            return None
        k = self.rail.index
        ideal = float(self._rest_for(np.asarray(pos, float))[k])
        return float(q0[k] + np.clip(ideal - q0[k], -travel, travel))

    def _rest_for(self, pos: np.ndarray) -> np.ndarray:
        if self.rail is None:
            return self.q_rest
        rest = self.q_rest.copy()
        k = self.rail.index
        rest[k] = np.clip(float(pos @ self.rail.axis) - self.rail.origin, self.lo[k], self.hi[k])
        return rest


def vector_norm(v: np.ndarray) -> float:
    """np.linalg.norm of a vector, bit for bit (its own formula: the root of v.v), without its overhead (IK
    iterations and the step loop ask it thousands of times a prompt)."""
    return math.sqrt(v.dot(v))


_EYE6 = np.eye(6)
_EXACT = 1e-9 * _EYE6


def _dls_step(jac: np.ndarray, err: np.ndarray, damping: float, pull: np.ndarray) -> np.ndarray:
    square = jac @ jac.T
    jjt = square + (damping ** 2) * _EYE6
    dq = jac.T @ np.linalg.solve(jjt, err)
    # A weak pull toward the rest posture in the Jacobian's exact null space (a damped one would leak into the
    # task and stall convergence) keeps the elbow up and away from joint limits, so consecutive solutions along
    # a path stay on one smooth branch.
    jjt_exact = square + _EXACT
    null = np.eye(jac.shape[1]) - jac.T @ np.linalg.solve(jjt_exact, jac)
    return dq + null @ pull


def _rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Axis-angle vector (world frame) that rotates `current` onto `target`."""
    rel = target @ current.T
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rel.reshape(-1))
    if quat[0] < 0:
        quat = -quat
    vec = np.zeros(3)
    mujoco.mju_quat2Vel(vec, quat, 1.0)
    return vec
