"""Guidance: a braking-curve reference for DP moves, and a moving target along a path.

DP moves. The desired point approaches the target with the speed a constant deceleration
can still stop from, v_cmd = min(v_max, sqrt(2 a_b |e|), k |e|) toward the target (the
time-optimal braking curve of a double integrator, with a linear final approach), and the
desired velocity follows v_cmd through a first-order lag with its rate bounded by a_max.
Braking uses 0.8 a_max so the lag never asks for more deceleration than allowed. The
horizontal plane is shaped as a vector (a diagonal move goes straight), heading the short
way round. No overshoot by construction: v_cmd vanishes at the target.

Paths. A carrot moves along the polyline of waypoints at the commanded speed U, with
acceleration and braking bounded so that it stops at each waypoint (the vehicle follows a
corner without cutting it); it waits when the vehicle lags more than `path_max_lag` behind.
The heading follows line of sight, psi_d = pi_p - atan(e / Delta) (Fossen 2011 eq. 10.73).
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.altref.config import Guidance
from hilbench.frames import Vec3, wrap_pi


def braking_speed(distance: float, v_max: float, a: float, k: float) -> float:
    distance = max(distance, 0.0)
    return min(v_max, math.sqrt(2.0 * 0.8 * a * distance), k * distance)


def rate_limited(v: float, v_cmd: float, a_max: float, T: float, dt: float) -> float:
    a = max(-a_max, min(a_max, (v_cmd - v) / T))
    return v + a * dt


class Shaper:
    """One shaped DOF group: a vector of 1 (depth, heading) or 2 (north-east) dimensions."""

    def __init__(self, v_max: float, a_max: float, k: float, T: float, angular: bool) -> None:
        self.v_max, self.a_max, self.k, self.T = v_max, a_max, k, T
        self.angular = angular
        self.x: Vec3 = np.zeros(0)
        self.v: Vec3 = np.zeros(0)
        self.a: Vec3 = np.zeros(0)

    def start(self, x: Vec3) -> None:
        self.x = np.array(x, dtype=float)
        self.v = np.zeros_like(self.x)
        self.a = np.zeros_like(self.x)

    def step(self, target: Vec3, dt: float) -> None:
        e = np.array(target, dtype=float) - self.x
        if self.angular:
            e = np.array([wrap_pi(float(x)) for x in e])
        dist = float(np.linalg.norm(e))
        direction = e / dist if dist > 1e-9 else np.zeros_like(e)
        v_cmd = braking_speed(dist, self.v_max, self.a_max, self.k) * direction
        dv = v_cmd - self.v
        a = dv / self.T
        norm = float(np.linalg.norm(a))
        if norm > self.a_max:
            a *= self.a_max / norm
        self.a = a
        self.v = self.v + a * dt
        self.x = self.x + self.v * dt

    @property
    def moving(self) -> bool:
        """A manoeuvre is under way: faster than 5 % of v_max. The last centimetres of the
        linear approach, or the start-up's settling onto a setpoint a few centimetres off,
        are station keeping, not a move (and must not hold off failure detection)."""
        return bool(np.linalg.norm(self.v) > 0.05 * self.v_max)


class DpReference:
    """Desired [N, E, D, psi], its rate and acceleration, toward the setpoint."""

    def __init__(self, g: Guidance) -> None:
        self.ne = Shaper(g.speed, g.acceleration, g.approach_gain, g.velocity_time_constant, False)
        self.d = Shaper(
            g.heave_speed, g.heave_acceleration, g.heave_gain, g.velocity_time_constant, False
        )
        self.psi = Shaper(
            math.radians(g.yaw_rate),
            math.radians(g.yaw_acceleration),
            g.yaw_gain,
            g.velocity_time_constant,
            True,
        )

    def start(self, eta: Vec3) -> None:
        self.ne.start(eta[:2])
        self.d.start(eta[2:3])
        self.psi.start(eta[3:4])

    def step(self, setpoint: Vec3, dt: float) -> None:
        self.ne.step(setpoint[:2], dt)
        self.d.step(setpoint[2:3], dt)
        self.psi.step(setpoint[3:4], dt)

    def desired(self) -> tuple[Vec3, Vec3, Vec3]:
        x = np.concatenate([self.ne.x, self.d.x, self.psi.x])
        v = np.concatenate([self.ne.v, self.d.v, self.psi.v])
        a = np.concatenate([self.ne.a, self.d.a, self.psi.a])
        return x, v, a

    @property
    def moving(self) -> bool:
        return self.ne.moving or self.d.moving or self.psi.moving


class PathTracker:
    """A carrot along straight legs; see the module docstring."""

    def __init__(self, g: Guidance, points: list[list[float]], speed: float) -> None:
        self.g = g
        self.points = np.array([[float(c) for c in p[:3]] for p in points], dtype=float)
        self.U = max(float(speed), 0.01)
        self.leg = 0
        self.s = 0.0  # m along the current leg
        self.s_dot = 0.0
        self.s_ddot = 0.0
        self.done = len(self.points) < 2
        self.cross_track = 0.0

    def _leg(self) -> tuple[Vec3, Vec3, float]:
        a, b = self.points[self.leg], self.points[self.leg + 1]
        d = b - a
        length = float(np.linalg.norm(d[:2]))
        return a, d, max(length, 1e-9)

    def step(self, position: Vec3, dt: float) -> None:
        if self.done:
            return
        a, d, length = self._leg()
        t_hat = d[:2] / length
        along_vehicle = float(np.dot(position[:2] - a[:2], t_hat))
        n_hat = np.array([-t_hat[1], t_hat[0]])
        self.cross_track = float(np.dot(position[:2] - a[:2], n_hat))
        remaining = length - self.s
        v_cmd = braking_speed(remaining, self.U, self.g.path_acceleration, 10.0)
        if self.s - along_vehicle > self.g.path_max_lag:
            v_cmd = 0.0
        s_dot = rate_limited(self.s_dot, v_cmd, self.g.path_acceleration, 0.5, dt)
        self.s_ddot = (s_dot - self.s_dot) / dt if dt > 0 else 0.0
        self.s_dot = max(s_dot, 0.0)
        self.s = min(self.s + self.s_dot * dt, length)
        if self.s >= length - 0.02 and self.s_dot < 0.02:
            self.leg += 1
            self.s, self.s_dot, self.s_ddot = 0.0, 0.0, 0.0
            if self.leg >= len(self.points) - 1:
                self.done = True

    def desired(self) -> tuple[Vec3, Vec3, Vec3, float]:
        """(position NED, velocity NED, acceleration NED, path angle pi_p)."""
        leg = min(self.leg, len(self.points) - 2)
        a, d, length = self.points[leg], self.points[leg + 1] - self.points[leg], 0.0
        length = float(np.linalg.norm(d[:2])) or 1e-9
        t_hat3 = d / length
        s = length if self.done else self.s
        p = a + t_hat3 * s
        v = t_hat3 * (0.0 if self.done else self.s_dot)
        acc = t_hat3 * (0.0 if self.done else self.s_ddot)
        return p, v, acc, math.atan2(d[1], d[0])

    def heading(self) -> float:
        _, _, _, pi_p = self.desired()
        return pi_p - math.atan(self.cross_track / self.g.lookahead)
