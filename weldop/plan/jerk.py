"""Jerk-limited timing with Ruckig: joint-space, rest-to-rest state-to-state segments
between the chosen IK solutions of consecutive targets, with the URDF's velocity
limits and the cell's acceleration and jerk limits. A segment whose sampled TCP speed
exceeds its limit (the speeddata of the move: air or approach) is stretched with
Ruckig's ``minimum_duration`` until it does not.

Only state-to-state segments: Ruckig's intermediate waypoints (``intermediate_positions``)
are computed by a remote server in the community build and are never used here. Via
and transition points are passed without stopping: each piece of an air route is its
own state-to-state segment into a velocity (``via_velocities``) and an acceleration
chosen at the point (``schedule._search_states``).
Welds, approach and retract points and home are reached at rest. The controller's
zone blending is not modelled (it cuts corners within the zone and is faster).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory

from weldop.geometry import longest_step
from weldop.kinematics import Robot, fk_tcp, tcp_points

SAMPLES = 40  # TCP speed checks per segment
TCP_TOLERANCE = 1.001  # a segment keeps the TCP limit when its sampled peak is at most this times it
STRETCH_ROUNDS = 8  # false-position steps of a stretch at most
STRETCH_PRECISION = 1e-3  # a stretch stops within this share of the TCP limit (peak) or of its duration


@dataclass(frozen=True)
class Segment:
    qa: np.ndarray
    qb: np.ndarray
    duration: float  # s
    trajectory: object  # ruckig.Trajectory (None for a zero-length segment)
    inputs: tuple | None = None  # what Ruckig was given: a pickled segment is calculated again from it

    def __reduce__(self):  # ruckig.Trajectory does not pickle; Ruckig is deterministic
        return (_rebuild, (self.qa, self.qb, self.duration, self.inputs))

    def at(self, t: float) -> np.ndarray:
        if self.trajectory is None or t >= self.duration:
            return self.qb
        if t <= 0.0:
            return self.qa
        pos, _, _ = self.trajectory.at_time(t)
        return np.asarray(pos)

    @cached_property  # frozen: cached_property writes the instance dict, not through __setattr__
    def peak_velocity(self) -> np.ndarray:
        """Per axis the largest |joint velocity| (rad/s) over the move, exactly: from
        Ruckig's profiles (constant-jerk phases, the braking ones first), at the
        phases' ends and where a phase's acceleration passes zero."""
        if self.trajectory is None:
            return np.zeros(len(self.qa))
        return np.array([max(_phases_peak(dof.brake.t, dof.brake.j, dof.brake.a, dof.brake.v),
                             _phases_peak(dof.t, dof.j, dof.a, dof.v))
                         for section in self.trajectory.profiles for dof in section]).reshape(-1, len(self.qa)).max(0)

    @cached_property
    def position_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Per axis the smallest and largest joint position (rad) over the move, exactly,
        from Ruckig's profiles (a fly-by may carry an axis beyond both its ends). Not
        Ruckig's ``position_extrema``: in 0.19.4 it misses a turn inside a phase (a
        fly-by piece it put at most 1.13256 rad passes 1.13475)."""
        if self.trajectory is None:
            return np.minimum(self.qa, self.qb), np.maximum(self.qa, self.qb)
        ranges = [[_phases_range(x.t, x.j, x.a, x.v, x.p) for x in (dof.brake, dof.accel, dof)]
                  for section in self.trajectory.profiles for dof in section]
        lo = np.array([min(r[0] for r in axis) for axis in ranges]).reshape(-1, len(self.qa)).min(0)
        hi = np.array([max(r[1] for r in axis) for axis in ranges]).reshape(-1, len(self.qa)).max(0)
        return lo, hi


def _phases_peak(durations, jerks, accels, velocities) -> float:
    """Largest |velocity| over constant-jerk phases, given each phase's duration (s), jerk,
    and its starting acceleration and velocity (the ends follow from them)."""
    peak = 0.0
    for t, j, a, v in zip(durations, jerks, accels, velocities):
        if t <= 0.0:
            continue
        end = v + a * t + 0.5 * j * t * t
        peak = max(peak, abs(v), abs(end))
        if j != 0.0 and 0.0 < -a / j < t:  # the acceleration passes zero inside: the velocity's extremum
            peak = max(peak, abs(v - 0.5 * a * a / j))
    return peak


def _phases_range(durations, jerks, accels, velocities, positions) -> tuple[float, float]:
    """Smallest and largest position over constant-jerk phases, given each phase's
    duration (s), jerk, and its starting acceleration, velocity and position: the phases'
    ends and where a phase's velocity passes zero (the roots of v + a t + j t^2 / 2)."""
    lo, hi = math.inf, -math.inf
    for t, j, a, v, p in zip(durations, jerks, accels, velocities, positions):
        if t <= 0.0:
            continue
        turns = [0.0, t]
        if j != 0.0:
            disc = a * a - 2.0 * j * v
            if disc >= 0.0:
                turns += [(-a + sign * math.sqrt(disc)) / j for sign in (1.0, -1.0)]
        elif a != 0.0:
            turns.append(-v / a)
        for tau in turns:
            if 0.0 <= tau <= t:
                x = p + v * tau + 0.5 * a * tau * tau + j * tau ** 3 / 6.0
                lo, hi = min(lo, x), max(hi, x)
    return lo, hi


ZERO = np.zeros(6)


def _rebuild(qa, qb, duration, inputs) -> Segment:
    traj = None if inputs is None else _ruckig(*inputs)
    return Segment(qa, qb, duration, traj, inputs)


def _calculate(robot: Robot, qa, qb, minimum: float | None, va=ZERO, vb=ZERO, aa=ZERO, ab=ZERO):
    return _ruckig(qa, qb, minimum, va, vb, *robot.ruckig_limits, aa, ab)


def _floats(x) -> list[float]:
    """A joint vector as Python floats for Ruckig (``tolist``: the values of
    ``list(map(float, x))``, a sixth of its time)."""
    return np.asarray(x, dtype=float).tolist()


def _ruckig(qa, qb, minimum, va, vb, v_max, a_max, j_max, aa=ZERO, ab=ZERO):
    otg = Ruckig(6)
    inp = InputParameter(6)
    boundary = [_floats(x) for x in (va, aa, vb, ab)]
    inp.current_position = _floats(qa)
    inp.current_velocity, inp.current_acceleration, inp.target_velocity, inp.target_acceleration = boundary
    inp.target_position = _floats(qb)
    inp.max_velocity = list(v_max)
    inp.max_acceleration = list(a_max)
    inp.max_jerk = list(j_max)
    if minimum is not None:
        inp.minimum_duration = float(minimum)
    traj = Trajectory(6)
    try:
        res = otg.calculate(inp, traj)
    except RuckigError as exc:  # input Ruckig refuses (e.g. a state beyond the limits): a failure like the others
        res = str(exc).strip()
    flyby = any(map(any, boundary))  # a non-zero (or NaN) boundary value, as np.any finds
    if res not in (Result.Working, Result.Finished):
        if flyby:
            return None  # a fly-by state Ruckig cannot join: the caller stops there instead
        raise RuntimeError(f"Ruckig could not time a segment: {res}")
    if flyby and any(d.brake.duration > 0.0 or d.accel.duration > 0.0 for sec in traj.profiles for d in sec):
        return None  # a state that carries an axis past its speed limit: Ruckig brakes beyond it first
    return traj


_SAMPLE_INDEX = np.arange(SAMPLES + 1, dtype=float)


def tcp_peak_speed(robot: Robot, seg_traj, duration: float) -> float:
    """The largest TCP speed (m/s) over the trajectory's SAMPLES chords: the times are
    ``np.linspace(0, duration, SAMPLES + 1)``'s to the bit (index times step, the last
    the duration), the chord lengths ``np.linalg.norm``'s (``geometry.longest_step``),
    without their per-call overheads (the fly-by search calls this some 10^5 times on a
    cell)."""
    step = duration / SAMPLES
    if step == 0.0:  # as linspace, for a denormal duration
        ts = np.linspace(0.0, duration, SAMPLES + 1)
    else:
        ts = _SAMPLE_INDEX * step
        ts[-1] = duration
    pts = tcp_points(robot, [seg_traj.at_time(t)[0] for t in ts.tolist()])
    return float(longest_step(pts) / step)  # numpy's division, as before


def ruckig_duration(robot: Robot, qa: np.ndarray, qb: np.ndarray, va: np.ndarray = ZERO,
                    vb: np.ndarray = ZERO, aa: np.ndarray = ZERO, ab: np.ndarray = ZERO) -> float | None:
    """Ruckig's duration (s) of the move, without the TCP limit: ``time_segment`` takes at
    least as long (it only ever stretches), so a caller can reject a candidate on it
    before the TCP checks. None where Ruckig cannot join the fly-by states."""
    traj = _calculate(robot, qa, qb, None, va, vb, aa, ab)
    return None if traj is None else traj.duration


def axis_durations(robot: Robot, qa: np.ndarray, qb: np.ndarray, va: np.ndarray = ZERO, vb: np.ndarray = ZERO,
                   aa: np.ndarray = ZERO, ab: np.ndarray = ZERO) -> tuple[float, np.ndarray, object] | None:
    """``ruckig_duration``, each axis's own shortest time (s) for its part of the move
    (Ruckig synchronises the axes to the slowest, so only that axis's boundary state can
    make the move quicker) and the trajectory (``time_segment``'s ``unstretched``). None
    where Ruckig cannot join the states."""
    traj = _calculate(robot, qa, qb, None, va, vb, aa, ab)
    return None if traj is None else (traj.duration, np.asarray(traj.independent_min_durations, dtype=float), traj)


def time_segment(robot: Robot, qa: np.ndarray, qb: np.ndarray, tcp_limit: float, va: np.ndarray = ZERO,
                 vb: np.ndarray = ZERO, aa: np.ndarray = ZERO, ab: np.ndarray = ZERO,
                 unstretched=None) -> Segment | None:
    """Jerk-limited move qa -> qb (rad) from joint velocity ``va`` and acceleration ``aa``
    to ``vb`` and ``ab`` (rad/s, rad/s^2; zero: rest to rest), stretched to keep the TCP
    under ``tcp_limit`` (m/s). None only for a fly-by move (a non-zero boundary state)
    that cannot be joined or kept under the TCP limit. ``unstretched``: Ruckig's
    trajectory of these very inputs without a minimum duration, where the caller has it
    (``axis_durations``), so it is not calculated again."""
    flyby = bool(np.any(va) or np.any(vb) or np.any(aa) or np.any(ab))
    if not flyby and np.max(np.abs(qb - qa)) < 1e-12:
        return Segment(qa, qb, 0.0, None)
    traj = _calculate(robot, qa, qb, None, va, vb, aa, ab) if unstretched is None else unstretched
    if traj is None:
        return None
    lim = robot.ruckig_limits
    limit = tcp_limit * TCP_TOLERANCE
    peak = tcp_peak_speed(robot, traj, traj.duration)
    if peak <= limit:
        return Segment(qa, qb, traj.duration, traj, (qa, qb, None, va, vb, *lim, aa, ab))
    found = _stretched(robot, qa, qb, va, vb, limit, traj.duration, peak, aa, ab)
    if found is None:
        if flyby:
            return None
        raise RuntimeError("Ruckig could not keep a rest-to-rest segment under the TCP speed limit")
    best, best_min = found
    return Segment(qa, qb, best.duration, best, (qa, qb, best_min, va, vb, *lim, aa, ab))


def _stretched(robot: Robot, qa, qb, va, vb, limit: float, duration: float, peak: float, aa=ZERO,
               ab=ZERO) -> tuple | None:
    """(trajectory, the minimum duration given to Ruckig) of the shortest move qa -> qb
    whose sampled TCP peak keeps ``limit`` (m/s), to ``STRETCH_PRECISION`` of its peak or
    duration: the Ruckig duration ``duration`` (s) peaks at ``peak`` > limit. A duration
    that keeps the limit is found from the peak's ratio (the peak falls faster than 1/T
    as Ruckig stretches a move, so this one mostly does), else by doubling; then false
    position (Illinois) on peak - aim between the longest that does not and the shortest
    that does. The peak is taken as falling with the duration, as a bisection would."""
    aim = limit * (1.0 - STRETCH_PRECISION)
    lo, f_lo, t, best = duration, peak - aim, duration * peak / aim, None
    for _ in range(12):
        cand = _calculate(robot, qa, qb, t, va, vb, aa, ab)
        p = math.inf if cand is None else tcp_peak_speed(robot, cand, cand.duration)
        if p <= limit:
            hi, f_hi, best = t, p - aim, cand
            break
        lo, f_lo, t = t, (p - aim if math.isfinite(p) else f_lo), 2.0 * t
    if best is None:
        return None
    side = 0
    for _ in range(STRETCH_ROUNDS):
        if f_hi >= -STRETCH_PRECISION * limit or hi - lo <= STRETCH_PRECISION * hi:
            break
        t = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        if not lo < t < hi:
            t = 0.5 * (lo + hi)
        cand = _calculate(robot, qa, qb, t, va, vb, aa, ab)
        p = math.inf if cand is None else tcp_peak_speed(robot, cand, cand.duration)
        if p <= limit:
            hi, f_hi, best = t, p - aim, cand
            if side == 1:  # Illinois: the end kept twice has its value halved
                f_lo *= 0.5
            side = 1
        else:
            lo, f_lo = t, (p - aim if math.isfinite(p) else f_lo)
            if side == -1:
                f_hi *= 0.5
            side = -1
    return best, hi


VIA_RULES = ("min", "mean", "central")


def via_velocities(robot: Robot, qs: list[np.ndarray], durations: list[float], tcp_limit: float,
                   rule: str = "min", scale: float = 1.0) -> list[np.ndarray]:
    """Joint velocities (rad/s) to pass the inner points of the chain ``qs`` without
    stopping (the ends are at rest), times ``scale``: per axis, where both neighbouring
    pieces move that axis the same way, the smaller ("min") or the mean ("mean") of
    their mean velocities, or the central difference over the two pieces ("central"),
    else zero (the axis does not overshoot the point itself; between the points the
    caller checks the joint limits). Clipped to the axis speed limits and scaled so the
    TCP passes at most at 0.9 x ``tcp_limit``."""
    out = [ZERO]
    for k in range(1, len(qs) - 1):
        s1 = (qs[k] - qs[k - 1]) / max(durations[k - 1], 1e-9)
        s2 = (qs[k + 1] - qs[k]) / max(durations[k], 1e-9)
        if rule == "central":  # zero on an axis that turns back at the point, as the other rules
            v = np.where(s1 * s2 > 0, (qs[k + 1] - qs[k - 1]) / max(durations[k - 1] + durations[k], 1e-9), 0.0)
        else:
            pick = np.minimum(np.abs(s1), np.abs(s2)) if rule == "min" else 0.5 * (np.abs(s1) + np.abs(s2))
            v = np.where(s1 * s2 > 0, np.sign(s1) * pick, 0.0)
        out.append(within_limits(robot, qs[k], scale * v, tcp_limit))
    out.append(ZERO)
    return out


def within_limits(robot: Robot, q: np.ndarray, v: np.ndarray, tcp_limit: float) -> np.ndarray:
    """The joint velocity ``v`` (rad/s) at ``q`` clipped to the axis speed limits, then
    scaled down until the TCP moves at most 0.9 x ``tcp_limit`` (m/s)."""
    v = np.clip(v, -robot.velocity, robot.velocity)
    h = 1e-4  # s, finite difference of the TCP position
    tcp = np.linalg.norm(fk_tcp(robot, q + h * v)[:3, 3] - fk_tcp(robot, q)[:3, 3]) / h
    return v * (0.9 * tcp_limit / tcp) if tcp > 0.9 * tcp_limit else v


def sample_positions(seg: Segment, step: float = 0.01) -> list[np.ndarray]:
    """Joint positions along a segment every ``step`` seconds, ends included."""
    n = max(1, int(np.ceil(seg.duration / step)))
    return [seg.at(seg.duration * i / n) for i in range(n + 1)]


def rest_to_rest_time(dq: np.ndarray, v: np.ndarray, a: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Shortest jerk-limited rest-to-rest time (s) of a move ``|dq|`` per axis (last axis),
    closed form, for cost matrices where calling Ruckig per pair is too slow: with the
    velocity limit v reached, t = d/v + v/a' + a'/j (a' = min(a, sqrt(v j))); otherwise
    the peak velocity solves d = vp (vp/a + a/j) if the acceleration limit is reached, or
    d = 2 j Tj^3 (t = 4 Tj) if not. Ruckig synchronises the axes of a rest-to-rest move
    to the slowest, so a move takes the maximum over its axes."""
    d = np.abs(np.asarray(dq, dtype=float))
    v, a, j = (np.broadcast_to(np.asarray(x, dtype=float), d.shape) for x in (v, a, j))
    a_v = np.minimum(a, np.sqrt(v * j))  # acceleration reached on the way to v
    ramp = v / a_v + a_v / j  # s, 0 -> v
    cruise = d / v + ramp
    vp_acc = 0.5 * (-(a * a / j) + np.sqrt((a * a / j) ** 2 + 4.0 * a * d))
    t_acc = 2.0 * (vp_acc / a + a / j)
    t_jerk = 4.0 * np.cbrt(d / (2.0 * j))
    t = np.where(d >= v * ramp, cruise, np.where(vp_acc >= a * a / j, t_acc, t_jerk))
    return np.max(t, axis=-1)
