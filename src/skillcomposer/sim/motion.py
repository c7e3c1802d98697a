"""Smooth straight-line tool motions planned through IK before anything moves.

A motion is planned completely (IK every 2 cm along the path) before the simulation steps, so an
unreachable target fails up front and leaves the world untouched. Timing follows a minimum-jerk profile over the
requested duration, stretched wherever a joint would exceed `MAX_JOINT_SPEED` or the tool would exceed a local
speed cap (near the person's face).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from skillcomposer.sim.ik import ArmIK, top_down_rotation

MAX_JOINT_SPEED = 1.0  # rad/s: faster joint moves saturate the 87 N·m shoulder servos, which then limit-cycle at 4 ms steps
STEP = 0.02  # metres between IK waypoints (joint-space interpolation between them stays within 1 mm)
_TAU = np.linspace(0.0, 1.0, 401)
_S = 10 * _TAU ** 3 - 15 * _TAU ** 4 + 6 * _TAU ** 5


@dataclass(frozen=True)
class Trajectory:
    times: np.ndarray   # (K,) seconds from the start, increasing
    qs: np.ndarray      # (K, 7) arm joint targets
    points: np.ndarray  # (K, 3) tool-point targets

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def q_at(self, t: float) -> np.ndarray:
        if t >= self.times[-1]:
            return self.qs[-1]
        k = int(np.searchsorted(self.times, t, side="right"))
        k = min(max(k, 1), len(self.times) - 1)
        t0, t1 = self.times[k - 1], self.times[k]
        a = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
        return self.qs[k - 1] + a * (self.qs[k] - self.qs[k - 1])


@dataclass(frozen=True)
class PlanFailure:
    point: np.ndarray
    miss: float  # how far the closest IK solution stays from the point, metres


def plan_line(ik: ArmIK, q0: np.ndarray, p0: np.ndarray, yaw0: float, p1: np.ndarray, yaw1: float,
              duration: float, speed_cap: Callable[[np.ndarray], float | None] | None = None,
              reach: float = 0.0) -> Trajectory | PlanFailure:
    """`reach`: how far what the hand holds extends from the tool point; the speed cap then holds for those
    points too, which also move by the turn of the wrist."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    dyaw = _wrap(yaw1 - yaw0)
    first = _plan(ik, q0, p0, yaw0, p1, dyaw, duration, speed_cap, reach)
    if isinstance(first, Trajectory) or abs(dyaw) < 0.3:
        return first
    # The short way round may run the wrist into its limit; the long way round may not.
    other = _plan(ik, q0, p0, yaw0, p1, dyaw - math.copysign(2 * math.pi, dyaw), duration, speed_cap, reach)
    return other if isinstance(other, Trajectory) else first


def _plan(ik: ArmIK, q0: np.ndarray, p0: np.ndarray, yaw0: float, p1: np.ndarray, dyaw: float,
          duration: float, speed_cap: Callable[[np.ndarray], float | None] | None, reach: float = 0.0
          ) -> Trajectory | PlanFailure:
    dist = float(np.linalg.norm(p1 - p0))
    n = int(min(400, max(4, math.ceil(dist / STEP), math.ceil(abs(dyaw) / 0.05))))
    # Check the goal on its own first: a failure there is the clearest message.
    goal = ik.solve(q0, p1, top_down_rotation(yaw0 + dyaw), iterations=200)
    if not goal.ok():
        return PlanFailure(p1, goal.pos_error)
    s = np.linspace(0.0, 1.0, n + 1)
    qs = np.zeros((n + 1, len(q0)))
    pts = p0 + s[:, None] * (p1 - p0)
    qs[0] = q0
    q = np.asarray(q0, float)
    for k in range(1, n + 1):
        rot = top_down_rotation(yaw0 + s[k] * dyaw)
        res = ik.solve(q, pts[k], rot, iterations=40)
        if not res.ok(pos_tol=0.008, rot_tol=0.08):
            # Warm-starting from the previous waypoint can wander into a joint limit; the joint-space blend
            # towards the goal's solution is the other natural seed.
            res = ik.solve(q0 + s[k] * (goal.q - q0), pts[k], rot, iterations=200)
            # ...but only if it stays on the same branch: a jump would whip the wrist round mid-path.
            if not res.ok(pos_tol=0.008, rot_tol=0.08) or np.abs(res.q - q).max() > 0.3:
                return PlanFailure(pts[k], res.pos_error)
        q = res.q
        qs[k] = q
    times = max(duration, 0.05) * np.interp(s, _S, _TAU)
    dt = np.diff(times)
    dq = np.abs(np.diff(qs, axis=0)).max(axis=1)
    dt = np.maximum(dt, dq / MAX_JOINT_SPEED)
    if speed_cap is not None:
        # a point `reach` from the tool point moves at most the tool's step plus its arc of the wrist's turn
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1) + reach * abs(dyaw) / n
        for k in range(n):
            cap = speed_cap((pts[k] + pts[k + 1]) / 2)
            if cap:
                dt[k] = max(dt[k], seg[k] / cap)
    times = np.concatenate([[0.0], np.cumsum(dt)])
    return Trajectory(times, qs, pts)


def plan_joints(q0: np.ndarray, q1: np.ndarray, duration: float, points: Callable[[np.ndarray], np.ndarray]
                ) -> Trajectory:
    """Joint-space minimum-jerk motion (used by home())."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    n = 50
    s = np.interp(np.linspace(0, 1, n + 1), _TAU, _S)
    qs = q0 + s[:, None] * (q1 - q0)
    span = float(np.abs(q1 - q0).max())
    duration = max(duration, 1.875 * span / MAX_JOINT_SPEED)
    times = np.linspace(0.0, duration, n + 1)
    return Trajectory(times, qs, np.array([points(q) for q in qs]))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
