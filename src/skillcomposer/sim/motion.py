"""Smooth straight-line tool motions planned through IK before anything moves.

A motion is planned completely (IK every 2 cm along the path) before the simulation steps, so an
unreachable target fails up front and leaves the world untouched. Timing follows a minimum-jerk profile over the
requested duration, stretched wherever a joint would exceed `MAX_JOINT_SPEED` or the tool would exceed a local
speed cap (near the person's face).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from skillcomposer.sim.ik import ArmIK, top_down_rotation

MAX_JOINT_SPEED = 1.0  # rad/s: faster joint moves saturate the 87 N·m shoulder servos, which then limit-cycle at 4 ms steps
JOINT_LEVER = 0.3  # metres: a joint's speed times this stays under a speed cap (see _plan)
CAP_LAG = 0.04  # metres of path the tool may trail its plan by, for speed caps (see _lagged_caps)
STEP = 0.02  # metres between IK waypoints (joint-space interpolation between them stays within 1 mm)
_TAU = np.linspace(0.0, 1.0, 401)
_S = 10 * _TAU ** 3 - 15 * _TAU ** 4 + 6 * _TAU ** 5


@dataclass(frozen=True)
class Trajectory:
    times: np.ndarray   # (K,) seconds from the start, increasing
    qs: np.ndarray      # (K, n) arm joint targets (n: the IK's arm vector size, 8 with a rail)
    points: np.ndarray  # (K, 3) tool-point targets

    def __post_init__(self) -> None:
        # q_at runs every control chunk: plain floats and the steps between waypoints, computed once (the same
        # float64 arithmetic as on the arrays, so the servo targets are bit for bit the same).
        object.__setattr__(self, "_t", self.times.tolist())
        object.__setattr__(self, "_dq", self.qs[1:] - self.qs[:-1])

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def q_at(self, t: float) -> np.ndarray:
        ts = self._t
        if t >= ts[-1]:
            return self.qs[-1]
        k = min(max(bisect_right(ts, t), 1), len(ts) - 1)
        t0, t1 = ts[k - 1], ts[k]
        a = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
        return self.qs[k - 1] + a * self._dq[k - 1]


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
    rail_goal = ik.rail_budget(np.asarray(q0, float), p1, dist)
    # Check the goal on its own first: a failure there is the clearest message.
    goal = ik.solve(q0, p1, top_down_rotation(yaw0 + dyaw), iterations=200, rail_rest=rail_goal)
    if not goal.ok() and abs(dyaw) > 0.3:
        # A half turn of the tool is ambiguous to the solver (it may turn the wrist the way that hits its
        # limit); seeding with the wrist already turned picks this plan's way round. With the tool pointing
        # down, a positive wrist turn turns the tool's yaw the negative way.
        seed = np.asarray(q0, float).copy()
        seed[ik.wrist] -= dyaw
        turned = ik.solve(seed, p1, top_down_rotation(yaw0 + dyaw), iterations=200, rail_rest=rail_goal)
        goal = turned if turned.ok() else goal
    if not goal.ok():
        return PlanFailure(p1, goal.pos_error)
    s = np.linspace(0.0, 1.0, n + 1)
    pts = p0 + s[:, None] * (p1 - p0)
    rots = [top_down_rotation(yaw0 + sk * dyaw) for sk in s]
    qs = _waypoints(ik, np.asarray(q0, float), goal.q, s, pts, rots, blend_first=False)
    if isinstance(qs, PlanFailure):
        # Warm starts can drift onto a branch that ends in a joint limit (a half turn of the wrist on the
        # way to the face); a path seeded from the joint-space blend toward the goal stays on the goal's branch.
        blended = _waypoints(ik, np.asarray(q0, float), goal.q, s, pts, rots, blend_first=True)
        if isinstance(blended, PlanFailure):
            return qs
        qs = blended
    times = max(duration, 0.05) * np.interp(s, _S, _TAU)
    dt = np.diff(times)
    dt = np.maximum(dt, (np.abs(np.diff(qs, axis=0)) / _speeds(ik.max_speed, qs.shape[1])).max(axis=1))
    if speed_cap is not None:
        # a point `reach` from the tool point moves at most the tool's step plus its arc of the wrist's turn
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1) + reach * abs(dyaw) / n
        caps = _lagged_caps(speed_cap, pts, seg)
        for k in range(n):
            if caps[k] is not None:
                # Internal motion (joints moving while the tool point barely does) is tracked worst: under a
                # cap, each joint also moves no faster than the cap over a JOINT_LEVER arm.
                dq = float(np.abs(qs[k + 1] - qs[k]).max())
                dt[k] = max(dt[k], seg[k] / caps[k], dq * JOINT_LEVER / caps[k])
    times = np.concatenate([[0.0], np.cumsum(dt)])
    return Trajectory(times, qs, pts)


def _waypoints(ik: ArmIK, q0: np.ndarray, q_goal: np.ndarray, s: np.ndarray, pts: np.ndarray,
               rots: list[np.ndarray], blend_first: bool) -> np.ndarray | PlanFailure:
    """IK at every waypoint, each seeded from the previous one or from the joint-space blend q0 -> q_goal."""
    qs = np.zeros((len(s), len(q0)))
    qs[0] = q = q0
    for k in range(1, len(s)):
        blend = q0 + s[k] * (q_goal - q0)
        # The carriage (if any) is pulled along the blend too: its travel spread evenly over the path.
        rail = None if ik.rail is None else float(blend[ik.rail.index])
        seeds = ((blend, 200, True), (q, 40, False)) if blend_first else ((q, 40, False), (blend, 200, True))
        res = None
        for seed, iterations, far_seed in seeds:
            res = ik.solve(seed, pts[k], rots[k], iterations=iterations, rail_rest=rail)
            # From the blend seed only a solution near the previous waypoint will do: a jump would whip the
            # wrist round mid-path.
            if res.ok(pos_tol=0.008, rot_tol=0.08) and not (far_seed and np.abs(res.q - q).max() > 0.3):
                break
        else:
            return PlanFailure(pts[k], res.pos_error)
        q = res.q
        qs[k] = q
    return qs


def _lagged_caps(speed_cap: Callable[[np.ndarray], float | None], pts: np.ndarray, seg: np.ndarray
                 ) -> list[float | None]:
    """Each segment's speed cap, lowered to the strictest cap of the path within CAP_LAG metres of it.

    The servos trail the plan by a centimetre or two and overshoot a little when it brakes, so when the plan
    leaves a slow zone and speeds up the tool is still inside it, and on the way in it arrives a little fast;
    holding the zone's cap for that stretch either side keeps the real tool under it."""
    own = [speed_cap((pts[k] + pts[k + 1]) / 2) for k in range(len(seg))]
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    mid = (arc[:-1] + arc[1:]) / 2
    out: list[float | None] = []
    for k in range(len(seg)):
        near = [c for j, c in enumerate(own) if c and abs(mid[j] - mid[k]) <= CAP_LAG]
        out.append(min(near) if near else None)
    return out


def _speeds(max_speed: np.ndarray | None, n: int) -> np.ndarray:
    return np.full(n, MAX_JOINT_SPEED) if max_speed is None else max_speed


def plan_joints(q0: np.ndarray, q1: np.ndarray, duration: float, points: Callable[[np.ndarray], np.ndarray],
                max_speed: np.ndarray | None = None) -> Trajectory:
    """Joint-space minimum-jerk motion (used by home())."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    n = 50
    s = np.interp(np.linspace(0, 1, n + 1), _TAU, _S)
    qs = q0 + s[:, None] * (q1 - q0)
    span = float((np.abs(q1 - q0) / _speeds(max_speed, len(q0))).max())
    duration = max(duration, 1.875 * span)
    times = np.linspace(0.0, duration, n + 1)
    return Trajectory(times, qs, np.array([points(q) for q in qs]))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
