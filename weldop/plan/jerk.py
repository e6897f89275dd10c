"""Jerk-limited timing with Ruckig: joint-space, rest-to-rest state-to-state segments
between the chosen IK solutions of consecutive targets, with the URDF's velocity
limits and the cell's acceleration and jerk limits. A segment whose sampled TCP speed
exceeds its limit (the speeddata of the move: air or approach) is stretched with
Ruckig's ``minimum_duration`` until it does not.

Only state-to-state segments: Ruckig's intermediate waypoints (``intermediate_positions``)
are computed by a remote server in the community build and are never used here.
Fly-by zones are not modelled (every target is reached at rest), so the times are an
upper bound of the controller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from weldop.kinematics import Robot, fk_tcp

SAMPLES = 40  # TCP speed checks per segment
STRETCH_ROUNDS = 6


@dataclass(frozen=True)
class Segment:
    qa: np.ndarray
    qb: np.ndarray
    duration: float  # s
    trajectory: object  # ruckig.Trajectory (None for a zero-length segment)

    def at(self, t: float) -> np.ndarray:
        if self.trajectory is None or t >= self.duration:
            return self.qb
        if t <= 0.0:
            return self.qa
        pos, _, _ = self.trajectory.at_time(t)
        return np.asarray(pos)


def _calculate(robot: Robot, qa, qb, minimum: float | None):
    otg = Ruckig(6)
    inp = InputParameter(6)
    inp.current_position = list(map(float, qa))
    inp.current_velocity = [0.0] * 6
    inp.current_acceleration = [0.0] * 6
    inp.target_position = list(map(float, qb))
    inp.target_velocity = [0.0] * 6
    inp.target_acceleration = [0.0] * 6
    inp.max_velocity = list(map(float, robot.velocity))
    inp.max_acceleration = list(map(float, robot.spec.accel_limits))
    inp.max_jerk = list(map(float, robot.spec.jerk_limits))
    if minimum is not None:
        inp.minimum_duration = float(minimum)
    traj = Trajectory(6)
    res = otg.calculate(inp, traj)
    if res not in (Result.Working, Result.Finished):
        raise RuntimeError(f"Ruckig could not time a segment: {res}")
    return traj


def tcp_peak_speed(robot: Robot, seg_traj, duration: float) -> float:
    ts = np.linspace(0.0, duration, SAMPLES + 1)
    pts = np.array([fk_tcp(robot, np.asarray(seg_traj.at_time(t)[0]))[:3, 3] for t in ts])
    return float(np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) / (duration / SAMPLES))


def time_segment(robot: Robot, qa: np.ndarray, qb: np.ndarray, tcp_limit: float) -> Segment:
    """Rest-to-rest jerk-limited move qa -> qb (rad), stretched to keep the TCP under ``tcp_limit`` (m/s)."""
    if np.max(np.abs(qb - qa)) < 1e-12:
        return Segment(qa, qb, 0.0, None)
    traj = _calculate(robot, qa, qb, None)
    if tcp_peak_speed(robot, traj, traj.duration) <= tcp_limit * 1.001:
        return Segment(qa, qb, traj.duration, traj)
    # stretch: find a long-enough duration, then bisect down to the shortest that keeps the limit
    lo, hi = traj.duration, traj.duration * 2.0
    best = None
    for _ in range(12):
        cand = _calculate(robot, qa, qb, hi)
        if tcp_peak_speed(robot, cand, cand.duration) <= tcp_limit * 1.001:
            best = cand
            break
        lo, hi = hi, hi * 2.0
    for _ in range(STRETCH_ROUNDS):
        mid = 0.5 * (lo + hi)
        cand = _calculate(robot, qa, qb, mid)
        if tcp_peak_speed(robot, cand, cand.duration) <= tcp_limit * 1.001:
            best, hi = cand, mid
        else:
            lo = mid
    return Segment(qa, qb, best.duration, best)
